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
    if (v[8] != 0.0 && v[8] != 1.0) fail("column 'fixed' must be 0 or 1");
    out.push_back(
        {static_cast<long long>(v[0]), v[1], v[2], v[3], v[4], v[5], v[6], v[7], v[8] == 1.0});
  }
  if (line_no == 0) throw InputError(path + ": the particle file is empty");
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
