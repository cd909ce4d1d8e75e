#pragma once
// Full-state checkpoints (SPEC.md §4): one HDF5 file each, written under a temporary name,
// synced, renamed, the directory synced, so a crash never leaves a half-written file under
// a final name. Contents: every state field (named, typed datasets, N x 2 row-major for
// vectors), the disk properties, the resolved config, the event log up to that point, the
// build identity, format name and version, and the state hash. A read recomputes the
// hash, so a flipped bit anywhere in the state is detected.

#include <cstdint>
#include <stdexcept>
#include <string>

#include "state.hpp"

namespace shearcell {

inline constexpr const char* kCheckpointFormat = "shearcell-checkpoint";
inline constexpr std::uint64_t kCheckpointVersion = 1;
inline constexpr const char* kCheckpointContents =
    "/state: what the step changes (the next step reads all of it); "
    "/properties: per-disk constants of the scene; /config: the resolved config; "
    "/events: the event log when this checkpoint was taken";

struct Checkpoint {
  State state;
  DiskProperties props;
  std::string config_toml;
  std::string events;         // events.jsonl as it was when the checkpoint was taken
  std::string state_hash;     // as recorded in the file
  std::string computed_hash;  // recomputed from the state read
  std::string build_version, build_commit, build_compiler, build_flags;
};

// Write atomically to `path`. Returns the state hash written.
std::string write_checkpoint(const std::string& path, const State& state,
                             const DiskProperties& props, const std::string& config_toml,
                             const std::string& events);

// Read and verify (format, version, shapes, state hash). Throws CheckpointError.
// With verify_hash = false a hash that does not match is not an error (replay compares the
// content field by field to say where it differs); computed_hash tells.
Checkpoint read_checkpoint(const std::string& path, bool verify_hash = true);

class CheckpointError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Write `path` through a temporary name with fsync and rename (also used for text files).
void write_file_atomic(const std::string& path, const std::string& text);
void fsync_path(const std::string& path);
void fsync_dir_of(const std::string& path);

}  // namespace shearcell
