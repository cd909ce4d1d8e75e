#pragma once
// The append-only event log DIR/events.jsonl (SPEC.md §4): one JSON object a line, each
// with a sequence number, step, simulated time, wall-clock time, type, payload, state hash
// and the hash of the previous line (a chain: an edited line breaks it). Each line is
// written and synced before the call returns.

#include <cstdint>
#include <string>

#include "json.hpp"

namespace shearcell {

class EventLog {
 public:
  EventLog() = default;
  explicit EventLog(const std::string& path);  // creates the file; throws on failure
  EventLog(const EventLog&) = delete;
  EventLog& operator=(const EventLog&) = delete;
  ~EventLog();

  void append(const std::string& type, std::uint64_t step, double time_s,
              const std::string& state_hash, const JsonObject& payload = {});
  std::uint64_t next_seq() const { return seq_; }

 private:
  int fd_ = -1;
  std::string path_;
  std::uint64_t seq_ = 0;
  std::string prev_ = "0000000000000000";
};

// Hash that chains a line to the next (hex of XXH64 over the line's bytes).
std::string line_hash(const std::string& line);

}  // namespace shearcell
