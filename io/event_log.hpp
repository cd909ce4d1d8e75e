#pragma once
// The append-only event log DIR/events.jsonl (SPEC.md §4): one JSON object a line, each
// with a sequence number, step, simulated time, wall-clock time, type, payload, state hash
// and the hash of the previous line (a chain: an edited line breaks it). Each line is
// written and synced before the call returns.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "json.hpp"

namespace shearcell {

class EventLog {
 public:
  EventLog() = default;
  explicit EventLog(const std::string& path);  // creates the file; throws on failure
  // Continue an existing log whose verified content is `kept` (its first lines): the file
  // is cut to exactly that, synced, and appending goes on from there.
  static std::unique_ptr<EventLog> continue_after(const std::string& path, const std::string& kept);
  EventLog(const EventLog&) = delete;
  EventLog& operator=(const EventLog&) = delete;
  ~EventLog();

  void append(const std::string& type, std::uint64_t step, double time_s,
              const std::string& state_hash, const JsonObject& payload = {});
  std::uint64_t next_seq() const { return seq_; }
  void write_head() const;

 private:
  int fd_ = -1;
  std::string path_;
  std::uint64_t seq_ = 0;
  std::string prev_ = "0000000000000000";
};

// Hash that chains a line to the next (hex of XXH64 over the line's bytes).
std::string line_hash(const std::string& line);

// One line of a log, as the reader sees it.
struct EventLine {
  std::uint64_t seq = 0, step = 0;
  double time_s = 0.0;
  std::string type, state_hash, prev, payload, wall_time, text;
};

struct LogCheck {
  std::vector<EventLine> events;  // the lines up to the first break
  std::string error;              // empty when every line parses and the chain holds
};

// Parse events.jsonl text and verify sequence numbers and the hash chain.
LogCheck check_event_log(const std::string& text);

// The chain protects every line but the last; DIR/events.head (written after each append:
// the last line's sequence number and hash) protects the end. Empty when `head_text` is
// empty (no head file) or agrees; a log one line past its head whose line continues the
// chain is a crash between the two writes, and agrees.
std::string check_event_head(const LogCheck& log, const std::string& head_text);

// Where the head of the log at `log_path` lives.
std::string event_head_path(const std::string& log_path);

}  // namespace shearcell
