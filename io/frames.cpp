#include "frames.hpp"

#include <algorithm>
#include <cinttypes>
#include <cstdio>
#include <filesystem>

#include "checkpoint.hpp"
#include "fault_point.hpp"

namespace shearcell {
namespace fs = std::filesystem;

FrameSegment::FrameSegment(const std::string& dir, std::uint64_t first_step, std::size_t disks)
    : disks_(disks) {
  char name[64];
  std::snprintf(name, sizeof name, "segment_%012" PRIu64 ".h5", first_step);
  final_ = (fs::path(dir) / name).string();
  part_ = final_ + ".part";
  file_ = Hdf5File::create(part_);
  file_.attr("/", "format", kFramesFormat);
  file_.attr("/", "format_version", kFramesVersion);
  file_.attr("/", "first_step", first_step);
  file_.attr("/", "contents", kFramesContents);
  file_.create_series("/position", H5T_IEEE_F64LE, disks, 2);
  file_.create_series("/velocity", H5T_IEEE_F64LE, disks, 2);
  file_.create_series("/spin", H5T_IEEE_F64LE, disks, 0);
  file_.create_series("/step", H5T_STD_U64LE, 1, 0);
  file_.create_series("/time_s", H5T_IEEE_F64LE, 1, 0);
  file_.create_series("/state_hash", H5T_STD_U64LE, 1, 0);
  file_.create_series("/mechanics", H5T_IEEE_F64LE, kMechanicsCount, 0);
  file_.attr("/mechanics", "columns", kMechanicsColumns);
}

std::vector<double> mechanics_row(const WallReactions& w, const WallState& walls) {
  return {w.wheel_torque_Nm,
          w.ring_torque_Nm,
          w.bottom_torque_Nm,
          w.wheel_pressure_N_m,
          w.ring_pressure_N_m,
          static_cast<double>(w.grain_contacts),
          static_cast<double>(w.wheel_contacts),
          static_cast<double>(w.ring_contacts),
          walls.wheel_omega_rad_s};
}

void FrameSegment::append(const State& st, std::uint64_t state_hash,
                          const std::vector<double>& mechanics) {
  const DiskState& d = st.disks;
  buf_.resize(2 * disks_);
  for (std::size_t k = 0; k < disks_; ++k) buf_[2 * k] = d.x[k], buf_[2 * k + 1] = d.y[k];
  file_.append("/position", H5T_NATIVE_DOUBLE, buf_.data(), disks_, 2);
  fault_point("frame.half_appended");
  for (std::size_t k = 0; k < disks_; ++k) buf_[2 * k] = d.vx[k], buf_[2 * k + 1] = d.vy[k];
  file_.append("/velocity", H5T_NATIVE_DOUBLE, buf_.data(), disks_, 2);
  file_.append("/spin", H5T_NATIVE_DOUBLE, d.spin.data(), disks_, 0);
  file_.append("/step", H5T_NATIVE_UINT64, &st.step, 1, 0);
  file_.append("/time_s", H5T_NATIVE_DOUBLE, &st.time_s, 1, 0);
  file_.append("/state_hash", H5T_NATIVE_UINT64, &state_hash, 1, 0);
  file_.append("/mechanics", H5T_NATIVE_DOUBLE, mechanics.data(), kMechanicsCount, 0);
  ++frames_;
}

void FrameSegment::close() {
  file_.close();
  fsync_path(part_);
  fault_point("segment.closed");
  fs::rename(part_, final_);
  fsync_dir_of(final_);
}

namespace {

// The closed segments in `dir` (segment_<first step>.h5), in the order of their names.
std::vector<fs::path> segment_files(const std::string& dir) {
  std::vector<fs::path> files;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return files;
  for (const auto& e : fs::directory_iterator(dir)) {
    unsigned long long first = 0;
    const std::string name = e.path().filename().string();
    if (e.path().extension() == ".h5" && std::sscanf(name.c_str(), "segment_%llu.h5", &first) == 1)
      files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

// The segment's format version: this build's, or version 1 (no mechanics) with its own
// contents attribute.
std::uint64_t segment_version(const Hdf5File& f, const fs::path& path) {
  if (f.attr_string("/", "format") != kFramesFormat)
    throw Hdf5Error(path.string() + ": not a shearcell frame segment");
  const std::uint64_t version = f.attr_u64("/", "format_version");
  if (!(version == kFramesVersion && f.attr_string("/", "contents") == kFramesContents) &&
      !(version == 1 && f.attr_string("/", "contents") == kFramesContentsV1))
    throw Hdf5Error(path.string() +
                    ": its format version or contents attribute is not this "
                    "build's (damaged or foreign frame segment)");
  return version;
}

// A segment's per-frame arrays, all of its n frames.
struct SegmentSeries {
  std::size_t n = 0, disks = 0;
  std::vector<std::uint64_t> steps, hashes;
  std::vector<double> times, mech, pos, vel, spin;
};

SegmentSeries read_series(const Hdf5File& f, const fs::path& path, std::uint64_t version,
                          bool with_data) {
  SegmentSeries s;
  std::size_t n_time = 0, n_hash = 0;
  s.steps = f.read_series_u64("/step", s.n);
  unsigned long long named = 0;
  std::sscanf(path.filename().string().c_str(), "segment_%llu.h5", &named);
  if (f.attr_u64("/", "first_step") != named || (s.n > 0 && s.steps[0] != named))
    throw Hdf5Error(path.string() + ": its first_step, file name and first frame disagree");
  s.times = f.read_series_doubles("/time_s", 1, 0, n_time);
  s.hashes = f.read_series_u64("/state_hash", n_hash);
  if (n_time != s.n || n_hash != s.n) throw Hdf5Error(path.string() + ": frame counts differ");
  if (version >= 2) {
    if (f.attr_string("/mechanics", "columns") != kMechanicsColumns)
      throw Hdf5Error(path.string() + ": its mechanics columns are not this build's");
    std::size_t n_mech = 0;
    s.mech = f.read_series_doubles("/mechanics", kMechanicsCount, 0, n_mech);
    if (n_mech != s.n) throw Hdf5Error(path.string() + ": frame counts differ");
  }
  if (with_data && s.n > 0) {
    H5Id ds(H5Dopen2(f.id(), "/spin", H5P_DEFAULT), H5Dclose);
    H5Id space(H5Dget_space(ds.get()), H5Sclose);
    hsize_t dims[2] = {0, 0};
    H5Sget_simple_extent_dims(space.get(), dims, nullptr);
    s.disks = static_cast<std::size_t>(dims[1]);
    std::size_t a = 0, b = 0, c = 0;
    s.pos = f.read_series_doubles("/position", s.disks, 2, a);
    s.vel = f.read_series_doubles("/velocity", s.disks, 2, b);
    s.spin = f.read_series_doubles("/spin", s.disks, 0, c);
    if (a != s.n || b != s.n || c != s.n) throw Hdf5Error(path.string() + ": frame counts differ");
  }
  return s;
}

// Frame k of a segment's series.
Frame frame_of(const SegmentSeries& s, std::size_t k, const std::string& file, bool with_data) {
  Frame fr;
  fr.step = s.steps[k];
  fr.time_s = s.times[k];
  fr.state_hash = s.hashes[k];
  fr.file = file;
  fr.index = k;
  if (!s.mech.empty())
    fr.mechanics.assign(s.mech.begin() + static_cast<std::ptrdiff_t>(k * kMechanicsCount),
                        s.mech.begin() + static_cast<std::ptrdiff_t>((k + 1) * kMechanicsCount));
  if (with_data) {
    const std::size_t d = s.disks;
    fr.position.assign(s.pos.begin() + 2 * k * d, s.pos.begin() + 2 * (k + 1) * d);
    fr.velocity.assign(s.vel.begin() + 2 * k * d, s.vel.begin() + 2 * (k + 1) * d);
    fr.spin.assign(s.spin.begin() + k * d, s.spin.begin() + (k + 1) * d);
  }
  return fr;
}

}  // namespace

std::vector<Frame> read_frames(const std::string& dir, bool with_data) {
  std::vector<Frame> out;
  for (const fs::path& path : segment_files(dir)) {
    const Hdf5File f = Hdf5File::open_read(path.string());
    const SegmentSeries s = read_series(f, path, segment_version(f, path), with_data);
    for (std::size_t k = 0; k < s.n; ++k)
      out.push_back(frame_of(s, k, path.filename().string(), with_data));
  }
  return out;
}

void remove_segments_from(const std::string& dir, std::uint64_t step) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    unsigned long long first = 0;
    if (std::sscanf(name.c_str(), "segment_%llu.h5", &first) != 1) continue;
    const bool open = e.path().extension() == ".part";
    if (open || first > step) fs::remove(e.path());
  }
}

}  // namespace shearcell
