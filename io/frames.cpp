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

std::vector<Frame> read_frames(const std::string& dir, bool with_data) {
  std::vector<fs::path> files;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return {};
  for (const auto& e : fs::directory_iterator(dir)) {
    unsigned long long first = 0;
    const std::string name = e.path().filename().string();
    if (e.path().extension() == ".h5" && std::sscanf(name.c_str(), "segment_%llu.h5", &first) == 1)
      files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  std::vector<Frame> out;
  for (const fs::path& path : files) {
    const Hdf5File f = Hdf5File::open_read(path.string());
    if (f.attr_string("/", "format") != kFramesFormat)
      throw Hdf5Error(path.string() + ": not a shearcell frame segment");
    const std::uint64_t version = f.attr_u64("/", "format_version");
    if (!(version == kFramesVersion && f.attr_string("/", "contents") == kFramesContents) &&
        !(version == 1 && f.attr_string("/", "contents") == kFramesContentsV1))
      throw Hdf5Error(path.string() +
                      ": its format version or contents attribute is not this "
                      "build's (damaged or foreign frame segment)");
    std::size_t n = 0, n_time = 0, n_hash = 0;
    const auto steps = f.read_series_u64("/step", n);
    unsigned long long named = 0;
    std::sscanf(path.filename().string().c_str(), "segment_%llu.h5", &named);
    if (f.attr_u64("/", "first_step") != named || (n > 0 && steps[0] != named))
      throw Hdf5Error(path.string() + ": its first_step, file name and first frame disagree");
    const auto times = f.read_series_doubles("/time_s", 1, 0, n_time);
    const auto hashes = f.read_series_u64("/state_hash", n_hash);
    if (n_time != n || n_hash != n) throw Hdf5Error(path.string() + ": frame counts differ");
    std::vector<double> mech;
    if (version >= 2) {
      if (f.attr_string("/mechanics", "columns") != kMechanicsColumns)
        throw Hdf5Error(path.string() + ": its mechanics columns are not this build's");
      std::size_t n_mech = 0;
      mech = f.read_series_doubles("/mechanics", kMechanicsCount, 0, n_mech);
      if (n_mech != n) throw Hdf5Error(path.string() + ": frame counts differ");
    }
    std::vector<double> pos, vel, spin;
    std::size_t disks = 0;
    if (with_data && n > 0) {
      H5Id ds(H5Dopen2(f.id(), "/spin", H5P_DEFAULT), H5Dclose);
      H5Id space(H5Dget_space(ds.get()), H5Sclose);
      hsize_t dims[2] = {0, 0};
      H5Sget_simple_extent_dims(space.get(), dims, nullptr);
      disks = static_cast<std::size_t>(dims[1]);
      std::size_t a = 0, b = 0, c = 0;
      pos = f.read_series_doubles("/position", disks, 2, a);
      vel = f.read_series_doubles("/velocity", disks, 2, b);
      spin = f.read_series_doubles("/spin", disks, 0, c);
      if (a != n || b != n || c != n) throw Hdf5Error(path.string() + ": frame counts differ");
    }
    for (std::size_t k = 0; k < n; ++k) {
      Frame fr;
      fr.step = steps[k];
      fr.time_s = times[k];
      fr.state_hash = hashes[k];
      fr.file = path.filename().string();
      fr.index = k;
      if (!mech.empty())
        fr.mechanics.assign(mech.begin() + static_cast<std::ptrdiff_t>(k * kMechanicsCount),
                            mech.begin() + static_cast<std::ptrdiff_t>((k + 1) * kMechanicsCount));
      if (with_data) {
        fr.position.assign(pos.begin() + 2 * k * disks, pos.begin() + 2 * (k + 1) * disks);
        fr.velocity.assign(vel.begin() + 2 * k * disks, vel.begin() + 2 * (k + 1) * disks);
        fr.spin.assign(spin.begin() + k * disks, spin.begin() + (k + 1) * disks);
      }
      out.push_back(std::move(fr));
    }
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
