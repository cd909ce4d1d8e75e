#pragma once
// Trajectory frames (SPEC.md §4): positions, velocities and spins of all disks, with step,
// time and state hash, in zstd-compressed HDF5 segment files DIR/frames/segment_<step>.h5.
// A segment is written as segment_<step>.h5.part and renamed when it closes (at each
// checkpoint), so a crash loses only the open segment, which resume writes again.

#include <cstdint>
#include <memory>
#include <string>

#include "hdf5_file.hpp"
#include "state.hpp"
#include "wall_reactions.hpp"

namespace shearcell {

inline constexpr const char* kFramesFormat = "shearcell-frames";
inline constexpr std::uint64_t kFramesVersion = 2;
inline constexpr const char* kFramesContents =
    "per frame: position [frame, disk, xy] m, velocity [frame, disk, xy] m/s, spin [frame, disk] "
    "rad/s counter-clockwise, step, time_s, state_hash (XXH64 of the full state, as printed in "
    "hex), mechanics [frame, column] (columns: its attribute 'columns')";
// Version 1 (no mechanics) is still read.
inline constexpr const char* kFramesContentsV1 =
    "per frame: position [frame, disk, xy] m, velocity [frame, disk, xy] m/s, spin [frame, disk] "
    "rad/s counter-clockwise, step, time_s, state_hash (XXH64 of the full state, as printed in "
    "hex)";

// What each frame records of the cell as a rheometer (wall_reactions.hpp: torques on the
// grains about the axis, counter-clockwise positive), in this order.
inline constexpr const char* kMechanicsColumns =
    "wheel_torque_Nm,ring_torque_Nm,bottom_torque_Nm,wheel_pressure_N_m,ring_pressure_N_m,"
    "grain_contacts,wheel_contacts,ring_contacts,wheel_omega_rad_s";
inline constexpr std::size_t kMechanicsCount = 9;
enum MechanicsColumn : std::size_t {
  kWheelTorque, kRingTorque, kBottomTorque, kWheelPressure, kRingPressure,
  kGrainContacts, kWheelContacts, kRingContacts, kWheelOmega
};
std::vector<double> mechanics_row(const WallReactions& w, const WallState& walls);

class FrameSegment {
 public:
  FrameSegment(const std::string& frames_dir, std::uint64_t first_step, std::size_t disks);
  void append(const State& state, std::uint64_t state_hash, const std::vector<double>& mechanics);
  void close();  // finish and rename to its final name
  std::uint64_t frames() const { return frames_; }

 private:
  std::string part_, final_;
  Hdf5File file_;
  std::size_t disks_;
  std::uint64_t frames_ = 0;
  std::vector<double> buf_;
};

// One recorded frame, as read back.
struct Frame {
  std::uint64_t step = 0;
  double time_s = 0.0;
  std::uint64_t state_hash = 0;
  std::string file;                              // segment file name
  std::size_t index = 0;                         // frame index in that file
  std::vector<double> position, velocity, spin;  // N x 2, N x 2, N (empty without data)
  std::vector<double> mechanics;                 // kMechanicsCount (empty: a version-1 frame)
};

// Every frame of the closed segments in `frames_dir`, in step order (open .part segments
// are past the last checkpoint and are skipped). Throws Hdf5Error naming the file.
std::vector<Frame> read_frames(const std::string& frames_dir, bool with_data = true);

// Remove the frame segments that resuming from a checkpoint at `step` writes again,
// identically: closed ones that start after `step`, and every open (.part) one. A segment
// that starts at `step` itself holds only the frame written just before that checkpoint
// (a new run's first frame, a branch point), which resume does not write again.
void remove_segments_from(const std::string& frames_dir, std::uint64_t step);

}  // namespace shearcell
