// Same config, same bits: twice over, and with 1 or 2 threads (SPEC.md §3.1).
#include <catch2/catch.hpp>

#include "test_support.hpp"

using namespace shearcell;

namespace {

// The state_hash of every event, in order: what a run's log says it went through.
std::vector<std::string> event_hashes(const std::string& events_path) {
  std::vector<std::string> out;
  std::istringstream in(test::read_text(events_path));
  std::string line;
  while (std::getline(in, line)) {
    const auto at = line.find("\"state_hash\":\"");
    out.push_back(at == std::string::npos ? "" : line.substr(at + 14, 16));
  }
  return out;
}

}  // namespace

TEST_CASE("the same config run twice, on 1 or 2 threads, gives the same bits", "[determinism]") {
  test::TempDir dir;
  const std::string cfg = test::source_path("configs/quickstart.toml");
  const auto a =
      test::run_cli({"run", cfg, "--out", dir / "a", "--until", "2.3", "--threads", "1"});
  const auto b =
      test::run_cli({"run", cfg, "--out", dir / "b", "--until", "2.3", "--threads", "1"});
  const auto c =
      test::run_cli({"run", cfg, "--out", dir / "c", "--until", "2.3", "--threads", "2"});
  REQUIRE(a.status == 0);
  REQUIRE(b.status == 0);
  REQUIRE(c.status == 0);
  const std::string hash = test::output_value(a.out, "state_hash");
  REQUIRE(hash.size() == 16);
  CHECK(test::output_value(b.out, "state_hash") == hash);
  CHECK(test::output_value(c.out, "state_hash") == hash);
  // The files agree too: the final state byte for byte, the log hash for hash.
  const std::string final_a = test::read_text(dir / "a/final_state.csv");
  CHECK(final_a.size() > 100000);
  CHECK(test::read_text(dir / "b/final_state.csv") == final_a);
  CHECK(test::read_text(dir / "c/final_state.csv") == final_a);
  CHECK(test::read_text(dir / "c/config.toml") == test::read_text(dir / "a/config.toml"));
  const auto hashes = event_hashes(dir / "a/events.jsonl");
  CHECK(hashes.size() >= 7);  // run_started, 3 phases started and finished, run_finished
  CHECK(event_hashes(dir / "b/events.jsonl") == hashes);
  CHECK(event_hashes(dir / "c/events.jsonl") == hashes);
  CHECK(hashes.back() == hash);
}

TEST_CASE("a different seed gives a different run", "[determinism]") {
  test::TempDir dir;
  const std::string cfg = test::source_path("configs/quickstart.toml");
  const auto a = test::run_cli({"run", cfg, "--out", dir / "a", "--until", "0.05"});
  const auto b =
      test::run_cli({"run", cfg, "--out", dir / "b", "--until", "0.05", "--set", "seed=2"});
  REQUIRE(a.status == 0);
  REQUIRE(b.status == 0);
  CHECK(test::output_value(a.out, "state_hash") != test::output_value(b.out, "state_hash"));
}
