#include "checkpoint.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <filesystem>

#include "build_info.hpp"
#include "fault_point.hpp"
#include "hdf5_file.hpp"
#include "state_hash.hpp"

namespace shearcell {
namespace fs = std::filesystem;

namespace {
constexpr const char* kKindMeaning = "0 free, 1 fixed, 2 wheel wall disk, 3 ring wall disk";
}

namespace {

std::vector<double> interleave(const DiskDoubles& a, const DiskDoubles& b) {
  std::vector<double> v(2 * a.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    v[2 * k] = a[k];
    v[2 * k + 1] = b[k];
  }
  return v;
}

void split(const std::vector<double>& v, DiskDoubles& a, DiskDoubles& b) {
  a.resize(v.size() / 2);
  b.resize(v.size() / 2);
  for (std::size_t k = 0; k < a.size(); ++k) {
    a[k] = v[2 * k];
    b[k] = v[2 * k + 1];
  }
}

template <class To>
void assign(To& to, const std::vector<double>& from) {
  to.assign(from.begin(), from.end());
}

}  // namespace

void fsync_path(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd >= 0) {
    ::fsync(fd);
    ::close(fd);
  }
}

void fsync_dir_of(const std::string& path) {
  const std::string dir = fs::path(path).parent_path().string();
  const int fd = ::open(dir.empty() ? "." : dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd >= 0) {
    ::fsync(fd);
    ::close(fd);
  }
}

void write_file_atomic(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw std::runtime_error(tmp + ": cannot create");
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t w = ::write(fd, text.data() + done, text.size() - done);
    if (w < 0) {
      ::close(fd);
      throw std::runtime_error(tmp + ": write failed");
    }
    done += static_cast<std::size_t>(w);
  }
  ::fsync(fd);
  ::close(fd);
  fault_point("file.tmp_written");
  fs::rename(tmp, path);
  fsync_dir_of(path);
}

std::string write_checkpoint(const std::string& path, const State& st, const DiskProperties& props,
                             const std::string& config_toml, const std::string& events) {
  const std::string hash = hash_hex(state_hash(st, props));
  const std::string tmp = path + ".tmp";
  {
    Hdf5File f = Hdf5File::create(tmp);
    f.attr("/", "format", kCheckpointFormat);
    f.attr("/", "format_version", kCheckpointVersion);
    f.attr("/", "state_hash", hash);
    f.attr("/", "build_version", build::version);
    f.attr("/", "build_commit", build::commit);
    f.attr("/", "build_compiler", build::compiler);
    f.attr("/", "build_flags", build::flags);
    f.attr("/", "contents", kCheckpointContents);
    f.create_group("/state");
    f.attr("/state", "step", st.step);
    f.attr("/state", "time_s", st.time_s);
    f.attr("/state", "phase", static_cast<std::uint64_t>(st.phase));
    f.attr("/state", "rng", st.rng);
    const WallState& w = st.walls;
    f.create_group("/state/walls");
    f.attr("/state/walls", "wheel_angle_rad", w.wheel_angle_rad);
    f.attr("/state/walls", "wheel_omega_rad_s", w.wheel_omega_rad_s);
    f.attr("/state/walls", "ring_radius_m", w.ring_radius_m);
    f.attr("/state/walls", "ring_velocity_m_s", w.ring_velocity_m_s);
    f.attr("/state/walls", "ramp_from_m", w.ramp_from_m);
    f.attr("/state/walls", "ramp_to_m", w.ramp_to_m);
    f.attr("/state/walls", "ramp_start_step", w.ramp_start_step);
    f.attr("/state/walls", "ramp_steps", w.ramp_steps);
    const DiskState& d = st.disks;
    f.create_group("/state/disks");
    f.write("/state/disks/position", interleave(d.x, d.y), 2);
    f.write("/state/disks/velocity", interleave(d.vx, d.vy), 2);
    f.write("/state/disks/angle", d.angle);
    f.write("/state/disks/spin", d.spin);
    f.write("/state/disks/force", interleave(d.fx, d.fy), 2);
    f.write("/state/disks/torque", d.torque);
    if (!d.gear.empty()) {
      f.write("/state/disks/gear", d.gear, DiskState::kGearValues);
      f.attr("/state/disks/gear", "meaning",
             "gear5 integrator: per disk dt^k/k! d^k q/dt^k for k = 2..5 of q = x, y, angle");
    }
    fault_point("checkpoint.half_written");
    f.create_group("/properties");
    f.write("/properties/radius", props.radius_m);
    f.write("/properties/mass", props.mass_kg);
    std::vector<std::uint8_t> kind(props.kind.size());
    for (std::size_t k = 0; k < kind.size(); ++k)
      kind[k] = static_cast<std::uint8_t>(props.kind[k]);
    f.write("/properties/kind", kind);
    f.attr("/properties/kind", "meaning", kKindMeaning);
    f.write_text("/config", config_toml);
    f.write_text("/events", events);
    f.close();
  }
  fsync_path(tmp);
  fs::rename(tmp, path);
  fsync_dir_of(path);
  fault_point("checkpoint.unlogged");
  return hash;
}

namespace {

// The file is a checkpoint of this build's format version, its contents attribute intact.
void require_format(const Hdf5File& f, const std::string& path) {
  if (f.attr_string("/", "format") != kCheckpointFormat)
    throw CheckpointError(path + ": not a shearcell checkpoint (format '" +
                          f.attr_string("/", "format") + "')");
  const std::uint64_t version = f.attr_u64("/", "format_version");
  if (version == kCheckpointVersion && f.attr_string("/", "contents") != kCheckpointContents)
    throw CheckpointError(path + ": its contents attribute is not this format's (damaged)");
  if (version != kCheckpointVersion)
    throw CheckpointError(path + ": checkpoint format version " + std::to_string(version) +
                          " is not supported by this build (it reads version " +
                          std::to_string(kCheckpointVersion) + ")");
}

// The state's step, time, phase, random state and walls (the attributes of /state).
void read_state_attrs(const Hdf5File& f, State& st) {
  st.step = f.attr_u64("/state", "step");
  st.time_s = f.attr_double("/state", "time_s");
  st.phase = static_cast<std::uint32_t>(f.attr_u64("/state", "phase"));
  st.rng = f.attr_u64("/state", "rng");
  WallState& w = st.walls;
  w.wheel_angle_rad = f.attr_double("/state/walls", "wheel_angle_rad");
  w.wheel_omega_rad_s = f.attr_double("/state/walls", "wheel_omega_rad_s");
  w.ring_radius_m = f.attr_double("/state/walls", "ring_radius_m");
  w.ring_velocity_m_s = f.attr_double("/state/walls", "ring_velocity_m_s");
  w.ramp_from_m = f.attr_double("/state/walls", "ramp_from_m");
  w.ramp_to_m = f.attr_double("/state/walls", "ramp_to_m");
  w.ramp_start_step = f.attr_u64("/state/walls", "ramp_start_step");
  w.ramp_steps = f.attr_u64("/state/walls", "ramp_steps");
}

// The disks' radii, masses and kinds; a free disk's inverse mass and inertia as the
// scenes compute them.
DiskProperties read_properties(const Hdf5File& f, const std::string& path) {
  const auto kind = f.read_bytes("/properties/kind");
  if (f.attr_string("/properties/kind", "meaning") != kKindMeaning)
    throw CheckpointError(path + ": /properties/kind@meaning is not this format's (damaged)");
  const std::size_t n = kind.size();
  DiskProperties p;
  assign(p.radius_m, f.read_doubles("/properties/radius", n));
  assign(p.mass_kg, f.read_doubles("/properties/mass", n));
  p.kind.resize(n);
  p.inv_mass.assign(n, 0.0);
  p.inv_inertia.assign(n, 0.0);
  for (std::size_t k = 0; k < n; ++k) {
    if (kind[k] > 3) throw CheckpointError(path + ": /properties/kind has an unknown value");
    p.kind[k] = static_cast<DiskKind>(kind[k]);
    if (p.kind[k] == DiskKind::free) {
      const double dia = 2.0 * p.radius_m[k];
      p.inv_mass[k] = 1.0 / p.mass_kg[k];
      p.inv_inertia[k] = 8.0 / (p.mass_kg[k] * dia * dia);  // as the scenes compute it
    }
  }
  return p;
}

// The n disks' state arrays (row-major N x 2 for the vectors), and the gear derivatives
// when the file holds them.
void read_disks(const Hdf5File& f, std::size_t n, DiskState& d) {
  split(f.read_doubles("/state/disks/position", n, 2), d.x, d.y);
  split(f.read_doubles("/state/disks/velocity", n, 2), d.vx, d.vy);
  assign(d.angle, f.read_doubles("/state/disks/angle", n));
  assign(d.spin, f.read_doubles("/state/disks/spin", n));
  split(f.read_doubles("/state/disks/force", n, 2), d.fx, d.fy);
  assign(d.torque, f.read_doubles("/state/disks/torque", n));
  if (f.exists("/state/disks/gear"))
    d.gear = f.read_doubles("/state/disks/gear", n, DiskState::kGearValues);
}

}  // namespace

Checkpoint read_checkpoint(const std::string& path, bool verify_hash) {
  try {
    const Hdf5File f = Hdf5File::open_read(path);
    require_format(f, path);
    Checkpoint c;
    c.state_hash = f.attr_string("/", "state_hash");
    c.build_version = f.attr_string("/", "build_version");
    c.build_commit = f.attr_string("/", "build_commit");
    c.build_compiler = f.attr_string("/", "build_compiler");
    c.build_flags = f.attr_string("/", "build_flags");
    read_state_attrs(f, c.state);
    c.props = read_properties(f, path);
    read_disks(f, c.props.size(), c.state.disks);
    c.config_toml = f.read_text("/config");
    c.events = f.read_text("/events");
    c.computed_hash = hash_hex(state_hash(c.state, c.props));
    if (verify_hash && c.computed_hash != c.state_hash)
      throw CheckpointError(path + ": state hash " + c.computed_hash +
                            " does not match the recorded " + c.state_hash +
                            " (corrupt checkpoint)");
    return c;
  } catch (const Hdf5Error& e) {
    throw CheckpointError(e.what());
  }
}

}  // namespace shearcell
