#include "export_vtk.hpp"

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <vector>

#include "frames.hpp"
#include "input_error.hpp"
#include "run_dir.hpp"

namespace shearcell {
namespace fs = std::filesystem;

namespace {

std::string base64(const std::vector<unsigned char>& in) {
  static const char* t = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((in.size() + 2) / 3 * 4);
  for (std::size_t i = 0; i < in.size(); i += 3) {
    const unsigned v = (unsigned{in[i]} << 16) |
                       (i + 1 < in.size() ? unsigned{in[i + 1]} << 8 : 0u) |
                       (i + 2 < in.size() ? unsigned{in[i + 2]} : 0u);
    out += t[(v >> 18) & 63];
    out += t[(v >> 12) & 63];
    out += i + 1 < in.size() ? t[(v >> 6) & 63] : '=';
    out += i + 2 < in.size() ? t[v & 63] : '=';
  }
  return out;
}

// A binary DataArray: base64 of a UInt32 byte count followed by the little-endian values.
template <class T>
std::string data_array(const char* type, const char* name, int components, const std::vector<T>& v,
                       bool field = false) {
  std::vector<unsigned char> bytes(4 + v.size() * sizeof(T));
  const auto n = static_cast<std::uint32_t>(v.size() * sizeof(T));
  std::memcpy(bytes.data(), &n, 4);
  if (!v.empty()) std::memcpy(bytes.data() + 4, v.data(), v.size() * sizeof(T));
  char head[256];
  std::snprintf(head, sizeof head,
                "        <DataArray type=\"%s\" Name=\"%s\" NumberOfComponents=\"%d\"%s "
                "format=\"binary\">\n          ",
                type, name, components, field ? " NumberOfTuples=\"1\"" : "");
  return head + base64(bytes) + "\n        </DataArray>\n";
}

// The arrays every frame shares: radius, kind, id and the vertices (one per disk).
struct DiskArrays {
  std::size_t n = 0;
  std::string radius, kind, id, verts;
};

DiskArrays disk_arrays(const DiskProperties& props) {
  const std::size_t n = props.size();
  std::vector<double> radius(props.radius_m.begin(), props.radius_m.end());
  std::vector<std::int32_t> kind(n), id(n), offs(n);
  for (std::size_t k = 0; k < n; ++k) {
    kind[k] = static_cast<std::int32_t>(props.kind[k]);
    id[k] = static_cast<std::int32_t>(k);
    offs[k] = static_cast<std::int32_t>(k + 1);
  }
  DiskArrays a;
  a.n = n;
  a.radius = data_array("Float64", "radius", 1, radius);
  a.kind = data_array("Int32", "kind", 1, kind);
  a.id = data_array("Int32", "id", 1, id);
  a.verts = data_array("Int32", "connectivity", 1, id) + data_array("Int32", "offsets", 1, offs);
  return a;
}

// One frame as VTK PolyData: the disks as points, with their radius, velocity, spin,
// kind and id; the frame's time and step as field data.
void write_vtp(const fs::path& file, const Frame& fr, const DiskArrays& disks) {
  const std::size_t n = disks.n;
  std::vector<double> pts(3 * n), vel(3 * n);
  for (std::size_t k = 0; k < n; ++k) {
    pts[3 * k] = fr.position[2 * k];
    pts[3 * k + 1] = fr.position[2 * k + 1];
    vel[3 * k] = fr.velocity[2 * k];
    vel[3 * k + 1] = fr.velocity[2 * k + 1];
  }
  std::ofstream out(file);
  if (!out) throw InputError(file.string() + ": cannot write");
  out << "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"1.0\" "
         "byte_order=\"LittleEndian\" header_type=\"UInt32\">\n  <PolyData>\n"
      << "    <FieldData>\n"
      << data_array("Float64", "TIME", 1, std::vector<double>{fr.time_s}, true)
      << data_array("UInt64", "step", 1, std::vector<std::uint64_t>{fr.step}, true)
      << "    </FieldData>\n"
      << "    <Piece NumberOfPoints=\"" << n << "\" NumberOfVerts=\"" << n
      << "\" NumberOfLines=\"0\" NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n"
      << "      <Points>\n"
      << data_array("Float64", "Points", 3, pts) << "      </Points>\n"
      << "      <PointData Scalars=\"radius\" Vectors=\"velocity\">\n"
      << disks.radius << data_array("Float64", "velocity", 3, vel)
      << data_array("Float64", "spin", 1, fr.spin) << disks.kind << disks.id
      << "      </PointData>\n"
      << "      <Verts>\n"
      << disks.verts << "      </Verts>\n    </Piece>\n  </PolyData>\n</VTKFile>\n";
}

}  // namespace

int run_export_vtk(const ExportOptions& opt) {
  if (opt.every < 1) throw InputError("--every must be at least 1");
  const RunRecord rec = read_run_record(opt.dir);
  if (fs::exists(opt.out_dir) && !fs::is_empty(opt.out_dir))
    throw InputError(opt.out_dir + ": --vtk directory is not empty");
  const DiskArrays disks = disk_arrays(run_properties(rec));
  const std::vector<Frame> frames = read_frames(opt.dir + "/frames");
  if (frames.empty()) throw InputError(opt.dir + ": no closed frame segment to export");
  fs::create_directories(opt.out_dir);
  std::string pvd =
      "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"1.0\" "
      "byte_order=\"LittleEndian\" header_type=\"UInt32\">\n  <Collection>\n";
  std::size_t written = 0;
  for (std::size_t f = 0; f < frames.size(); f += static_cast<std::size_t>(opt.every)) {
    char name[64];
    std::snprintf(name, sizeof name, "frame_%06zu.vtp", written);
    write_vtp(fs::path(opt.out_dir) / name, frames[f], disks);
    char line[160];
    std::snprintf(line, sizeof line, "    <DataSet timestep=\"%.10g\" part=\"0\" file=\"%s\"/>\n",
                  frames[f].time_s, name);
    pvd += line;
    ++written;
  }
  pvd += "  </Collection>\n</VTKFile>\n";
  std::ofstream(fs::path(opt.out_dir) / "frames.pvd") << pvd;
  std::cout << "vtk_dir = " << opt.out_dir << "\nfiles = " << written << "\npvd = " << opt.out_dir
            << "/frames.pvd\n";
  return 0;
}

}  // namespace shearcell
