#include "particles_csv.hpp"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "input_error.hpp"

namespace shearcell {

std::vector<DiskRecord> read_particles_csv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open the particle file for reading");
  std::string line;
  std::size_t line_no = 0;
  std::vector<DiskRecord> out;
  std::vector<std::size_t> lines;  // the line of each record
  const auto fail = [&](const std::string& what) {
    throw InputError(path + ":" + std::to_string(line_no) + ": " + what);
  };
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line_no == 1) {
      if (line != kParticlesHeader)
        fail(std::string("the header must be exactly '") + kParticlesHeader + "'");
      continue;
    }
    if (line.empty()) continue;
    std::vector<std::string> cells;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) cells.push_back(cell);
    if (!line.empty() && line.back() == ',') cells.emplace_back();
    if (cells.size() != 9) fail("expected 9 columns, found " + std::to_string(cells.size()));
    static const char* names[] = {"id", "x", "y", "vx", "vy", "spin", "diameter", "mass", "fixed"};
    double v[9];
    for (int c = 0; c < 9; ++c) {
      const char* s = cells[c].c_str();
      char* end = nullptr;
      errno = 0;
      v[c] = std::strtod(s, &end);
      if (end == s || *end != '\0' || errno == ERANGE || !std::isfinite(v[c]))
        fail(std::string("column '") + names[c] + "' is not a finite number: '" + cells[c] + "'");
    }
    if (v[0] != std::floor(v[0])) fail("column 'id' must be a whole number");
    if (std::fabs(v[0]) > 1e15) fail("column 'id' is too large: '" + cells[0] + "'");
    if (v[8] != 0.0 && v[8] != 1.0) fail("column 'fixed' must be 0 or 1");
    if (!(v[6] > 0.0)) fail("column 'diameter' must be positive");
    if (v[8] == 0.0 && !(v[7] > 0.0)) fail("column 'mass' must be positive for a free disk");
    out.push_back(
        {static_cast<long long>(v[0]), v[1], v[2], v[3], v[4], v[5], v[6], v[7], v[8] == 1.0});
    lines.push_back(line_no);
  }
  if (line_no == 0) throw InputError(path + ":1: the particle file is empty (no header line)");
  // Ids are 0..N-1, each once, in any order: say which line breaks that.
  std::vector<std::size_t> first_line(out.size(), 0);
  for (std::size_t k = 0; k < out.size(); ++k) {
    line_no = lines[k];
    const long long id = out[k].id;
    if (id < 0 || static_cast<std::size_t>(id) >= out.size())
      fail("column 'id': disk id " + std::to_string(id) + " is outside 0.." +
           std::to_string(out.size() - 1) + " (the ids of " + std::to_string(out.size()) +
           " disks are 0..N-1, each once)");
    if (first_line[id] != 0)
      fail("column 'id': disk id " + std::to_string(id) + " is already on line " +
           std::to_string(first_line[id]));
    first_line[id] = line_no;
  }
  return out;
}

std::string particles_csv(const Simulation& sim) {
  const auto& p = sim.properties();
  const auto& s = sim.state().disks;
  std::string out = std::string(kParticlesHeader) + "\n";
  char buf[512];
  for (std::size_t d = 0; d < p.size(); ++d) {
    std::snprintf(buf, sizeof buf, "%zu,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%d\n", d, s.x[d],
                  s.y[d], s.vx[d], s.vy[d], s.spin[d], 2.0 * p.radius_m[d], p.mass_kg[d],
                  is_mobile(p.kind[d]) ? 0 : 1);
    out += buf;
  }
  return out;
}

}  // namespace shearcell
