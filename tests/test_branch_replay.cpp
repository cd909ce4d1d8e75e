// Branch, replay and diff (SPEC.md §3-§5): a branch with no changes is its parent
// continued, a changed Omega or a tiny perturbation makes the runs part where and as they
// should, and replay finds any changed value that only the state hash can catch.
#include <hdf5.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <filesystem>
#include <regex>

#include "event_log.hpp"
#include "hdf5_file.hpp"
#include "run_dir.hpp"
#include "test_support.hpp"

using namespace shearcell;
namespace fs = std::filesystem;

namespace {

const std::string kCell = test::source_path("tests/data/small_cell.toml");

// One parent run for the whole file: the small cell to t = 2 s (shear from 1 s).
const test::TempDir& shared_dir() {
  static test::TempDir dir;
  return dir;
}

const std::string& parent_run() {
  static const std::string dir = [] {
    const std::string d = shared_dir() / "parent";
    const auto r = test::run_cli({"run", kCell, "--out", d, "--until", "2", "--threads", "1"});
    REQUIRE(r.status == 0);
    return d;
  }();
  return dir;
}

// The parent continued without stopping, to t = 2.5 s (a run of its own from scratch).
const std::string& parent_continued() {
  static const std::string dir = [] {
    const std::string d = shared_dir() / "continued";
    REQUIRE(test::run_cli({"run", kCell, "--out", d, "--until", "2.5", "--threads", "2"}).status ==
            0);
    return d;
  }();
  return dir;
}

std::map<std::uint64_t, std::string> checkpoint_hashes(const std::string& dir) {
  std::map<std::uint64_t, std::string> out;
  for (const LoggedCheckpoint& c : read_run_record(dir).checkpoints) out[c.step] = c.state_hash;
  return out;
}

std::string copy_run(const std::string& from, const std::string& name) {
  const std::string to = shared_dir() / name;
  fs::remove_all(to);
  fs::copy(from, to, fs::copy_options::recursive);
  fs::remove(fs::path(to) / ".lock");
  return to;
}

}  // namespace

TEST_CASE("a branch with no changes is the parent continued, bit for bit", "[branch]") {
  const std::string b = shared_dir() / "same";
  const auto r = test::run_cli(
      {"branch", parent_run(), "--at", "1.6", "--out", b, "--until", "2.5", "--threads", "1"});
  REQUIRE(r.status == 0);
  // The newest checkpoint at or before 1.6 s is the one at 1.5 s (every 0.25 s).
  CHECK(r.err.find("(step 34458, t = 1.49998") != std::string::npos);
  const auto mine = checkpoint_hashes(b), theirs = checkpoint_hashes(parent_continued());
  REQUIRE(mine.size() >= 5);
  for (const auto& [step, hash] : mine) {
    INFO("checkpoint at step " << step);
    REQUIRE(theirs.count(step) == 1);
    CHECK(theirs.at(step) == hash);
  }
  CHECK(test::output_value(r.out, "state_hash") ==
        checkpoint_hashes(parent_continued()).rbegin()->second);
  const auto d = test::run_cli({"diff", parent_continued(), b, "--csv", shared_dir() / "same.csv"});
  CHECK(d.status == 0);
  CHECK(test::output_value(d.out, "identical") == "true");
  CHECK(std::stoi(test::output_value(d.out, "common_frames")) >= 10);
  CHECK(test::output_value(d.out, "first_difference_step").empty());
  // The branch's first event names its parent.
  const RunRecord rec = read_run_record(b);
  REQUIRE(rec.ancestry.size() == 1);
  CHECK(rec.ancestry[0].run_id == read_run_record(parent_run()).run_id);
  CHECK(rec.log.events[0].type == "branched");
}

TEST_CASE("a branch at half the wheel rate differs from its branch step on", "[branch]") {
  const std::string b = shared_dir() / "half";
  REQUIRE(test::run_cli({"branch", parent_run(), "--at", "1.5", "--out", b, "--set",
                         "shear.omega=0.05", "--until", "2.5"})
              .status == 0);
  const auto d = test::run_cli({"diff", parent_continued(), b, "--csv", shared_dir() / "half.csv"});
  CHECK(d.status == 1);
  CHECK(test::output_value(d.out, "identical") == "false");
  CHECK(test::output_value(d.out, "first_difference_step") == "34458");
  CHECK(d.out.find("B descends from A") == std::string::npos);  // A is a sibling, not the parent
  const auto p = test::run_cli({"diff", parent_run(), b, "--csv", shared_dir() / "half2.csv"});
  CHECK(p.status == 1);
  CHECK(test::output_value(p.out, "ancestry").rfind("B descends from A", 0) == 0);
  // The wheel turns at the new rate from the branch point: its angle is continuous.
  const auto hdr = test::read_text(b + "/events.jsonl");
  CHECK(hdr.find("\"key\":\"shear.omega\",\"from\":\"0.1\",\"to\":\"0.05\"") != std::string::npos);
}

TEST_CASE("a perturbation of 1e-12 d grows exponentially and the rate is fitted", "[branch]") {
  const std::string a = shared_dir() / "ref";
  const std::string b = shared_dir() / "perturbed";
  REQUIRE(test::run_cli({"branch", parent_run(), "--at", "1.5", "--out", a, "--until", "2.5",
                         "--set", "output.frame_every=0.05"})
              .status == 0);
  REQUIRE(test::run_cli({"branch", parent_run(), "--at", "1.5", "--out", b, "--until", "2.5",
                         "--set", "output.frame_every=0.05", "--perturb", "1e-12"})
              .status == 0);
  const std::string csv = shared_dir() / "perturbed.csv";
  const auto d = test::run_cli({"diff", a, b, "--csv", csv});
  CHECK(d.status == 1);
  const std::string rate = test::output_value(d.out, "growth_rate_per_s");
  REQUIRE(!rate.empty());
  CHECK(std::stod(rate) > 1.0);
  CHECK(!test::output_value(d.out, "growth_rate_err_per_s").empty());
  CHECK(d.out.find("growth_fit = ln(rms_pos) linear in t from ") != std::string::npos);
  const std::string table = test::read_text(csv);
  CHECK(table.find("# units: position in d = 0.00742 m") != std::string::npos);
  CHECK(table.find("rms_position_sep") != std::string::npos);
  CHECK(table.find(",local_rate_per_s\n") != std::string::npos);
  // The first common frame is the branch point: separation 1e-12 d by construction.
  CHECK(table.find("\n34458,1.49998368,0,1.00") != std::string::npos);
}

TEST_CASE("a branch to a torque-limited wheel: logged, slowed, replayed bit for bit", "[branch]") {
  const std::string b = shared_dir() / "motor";
  REQUIRE(test::run_cli({"branch", parent_run(), "--at", "1.5", "--out", b, "--set",
                         "shear.drive=\"torque_limited\"", "--set", "shear.max_torque=1e-9",
                         "--set", "shear.wheel_inertia=1e-4", "--until", "2.5"})
              .status == 0);
  const std::string log = test::read_text(b + "/events.jsonl");
  CHECK(log.find(R"("key":"shear.drive","from":"'rate'","to":"'torque_limited'")") !=
        std::string::npos);
  CHECK(log.find(R"("key":"shear.max_torque","from":"0.0","to":"1e-09")") != std::string::npos);
  const auto a = test::run_cli({"analyze", b, "--window", "1.5:2.5", "--no-plots"});
  INFO(a.out << a.err);
  REQUIRE(a.status == 0);
  // A motor of 1e-9 N m cannot hold 0.1 rad/s against the grains it touches: the wheel
  // slows with them (they coast, braked by the bottom; a stall takes longer than the window).
  CHECK(std::stod(test::output_value(a.out, "wheel_omega_mean_rad_s")) < 0.08);
  const auto r = test::run_cli({"replay", b});
  INFO(r.out << r.err);
  CHECK(r.status == 0);
  CHECK(test::output_value(r.out, "result") == "bit-identical");
}

TEST_CASE("a branch of a branch knows its whole ancestry", "[branch]") {
  const std::string b = shared_dir() / "gen1", c = shared_dir() / "gen2";
  REQUIRE(test::run_cli({"branch", parent_run(), "--at", "1.75", "--out", b, "--set",
                         "shear.omega=0.2", "--until", "2.2"})
              .status == 0);
  REQUIRE(test::run_cli(
              {"branch", b, "--at", "end", "--out", c, "--set", "contact.mu=0.3", "--until", "2.4"})
              .status == 0);
  const RunRecord ra = read_run_record(parent_run()), rb = read_run_record(b),
                  rc = read_run_record(c);
  REQUIRE(rc.ancestry.size() == 2);
  CHECK(rc.ancestry[0].run_id == ra.run_id);
  CHECK(rc.ancestry[1].run_id == rb.run_id);
  CHECK(rb.run_id == line_hash(rb.log.events[0].text));
  CHECK(rc.ancestry[1].time_s > 2.19);
  const auto log = test::run_cli({"log", c});
  CHECK(log.status == 0);
  CHECK(log.out.find("run " + ra.run_id) != std::string::npos);
  CHECK(log.out.find("run " + rb.run_id) != std::string::npos);
  CHECK(log.out.find("shear.omega 0.1 -> 0.2") != std::string::npos);
  CHECK(log.out.find("contact.mu 0.44 -> 0.3") != std::string::npos);
  const auto json = test::run_cli({"log", c, "--json"});
  CHECK(json.out.rfind("{\"seq\":0,\"type\":\"branched\"", 0) == 0);
  // A branch is a run like any other: it replays.
  CHECK(test::run_cli({"replay", c}).status == 0);
}

TEST_CASE("replay of an untouched run is bit-identical, with 1 or 2 jobs", "[replay]") {
  for (const char* jobs : {"1", "2"}) {
    const auto r = test::run_cli({"replay", parent_run(), "--jobs", jobs});
    INFO(r.out << r.err);
    CHECK(r.status == 0);
    CHECK(test::output_value(r.out, "result") == "bit-identical");
    CHECK(test::output_value(r.out, "checkpoints") == "9");
    CHECK(test::output_value(r.out, "frames") == "21");
    CHECK(std::stoi(test::output_value(r.out, "events")) ==
          static_cast<int>(read_run_record(parent_run()).log.events.size()));
    CHECK(test::output_value(r.out, "jobs") == jobs);
  }
}

TEST_CASE("replay --from/--to verifies only that stretch; analyze says when it clips the window",
          "[replay]") {
  const auto all = test::run_cli({"replay", parent_run(), "--jobs", "1"});
  const auto part =
      test::run_cli({"replay", parent_run(), "--from", "0.5", "--to", "1.2", "--jobs", "1"});
  INFO(part.out << part.err);
  REQUIRE(part.status == 0);
  CHECK(test::output_value(part.out, "result") == "bit-identical");
  // Fewer steps, checkpoints and frames than the whole run's, and more than none.
  const auto count = [](const test::CliResult& r, const char* key) {
    return std::stoull(test::output_value(r.out, key));
  };
  CHECK(count(part, "steps") < count(all, "steps"));
  CHECK(count(part, "steps") > 0);
  CHECK(count(part, "frames") < count(all, "frames"));
  CHECK(count(part, "checkpoints") < count(all, "checkpoints"));
  CHECK(test::run_cli({"replay", parent_run(), "--from", "1.5", "--to", "0.5"}).status == 2);
  // A window past the run's end is clipped to its frames, and the summary says so.
  const auto a = test::run_cli({"analyze", parent_run(), "--window", "1:5", "--no-plots"});
  INFO(a.out << a.err);
  REQUIRE(a.status == 0);
  CHECK(test::output_value(a.out, "window_note") == "window clipped to the run's frames");
  const auto inside = test::run_cli({"analyze", parent_run(), "--window", "1:1.9", "--no-plots"});
  CHECK(inside.out.find("window_note") == std::string::npos);
}

TEST_CASE("diff --plot draws the separation and its local rate", "[branch]") {
  const std::string png = shared_dir() / "sep.png";
  const std::string a = shared_dir() / "ref", b = shared_dir() / "perturbed";
  if (!fs::exists(a) || !fs::exists(b)) {  // the growth test's pair, when run alone
    REQUIRE(test::run_cli({"branch", parent_run(), "--at", "1.5", "--out", a, "--until", "2.5",
                           "--set", "output.frame_every=0.05"})
                .status == 0);
    REQUIRE(test::run_cli({"branch", parent_run(), "--at", "1.5", "--out", b, "--until", "2.5",
                           "--set", "output.frame_every=0.05", "--perturb", "1e-12"})
                .status == 0);
  }
  const auto d = test::run_cli({"diff", a, b, "--csv", shared_dir() / "sep.csv", "--plot", png});
  INFO(d.out << d.err);
  CHECK(d.status == 1);
  const auto [width, height] = test::png_size(png);
  CHECK(width >= 700);
  CHECK(height >= 700);  // two panels
}

TEST_CASE("replay finds a changed value, a deleted or edited event, and names it", "[replay]") {
  struct Case {
    const char* name;
    std::function<void(const std::string&)> damage;
    std::string expect;  // in the first mismatch
  };
  const std::vector<Case> cases = {
      {"frame value",
       [](const std::string& d) {
         std::vector<std::string> segments;
         for (const auto& e : fs::directory_iterator(d + "/frames"))
           segments.push_back(e.path().string());
         std::sort(segments.begin(), segments.end());
         REQUIRE(segments.size() > 3);
         test::rewrite_double(segments[2], "/velocity", 2 * 17, 1.0 + 1e-6);
       },
       "disk 17 velocity.x"},
      {"checkpoint velocity",
       [](const std::string& d) {
         test::rewrite_double(d + "/checkpoints/ckpt_000000028715_p2.h5", "/state/disks/velocity",
                              2 * 123 + 1, 1.0 + 1e-6);
       },
       "disk 123 velocity.y"},
      {"event deleted",
       [](const std::string& d) {
         std::string log = test::read_text(d + "/events.jsonl");
         const auto at = log.find("\"seq\":7,");
         const auto begin = log.rfind('\n', at) + 1, end = log.find('\n', at) + 1;
         test::write_text(d + "/events.jsonl", log.erase(begin, end - begin));
       },
       "has sequence number 8, expected 7"},
      {"event hash edited",
       [](const std::string& d) {
         // The last line's own hash: no later line's chain covers it.
         std::string log = test::read_text(d + "/events.jsonl");
         const auto at = log.rfind("\"state_hash\":\"") + 14;
         log[at] = log[at] == 'a' ? 'b' : 'a';
         test::write_text(d + "/events.jsonl", log);
       },
       "state hash recorded"},
  };
  for (const Case& c : cases) {
    SECTION(c.name) {
      const std::string d = copy_run(parent_run(), std::string("damaged-") + c.name);
      c.damage(d);
      std::string verdict[2];
      for (int j = 0; j < 2; ++j) {
        const auto r = test::run_cli({"replay", d, "--jobs", j == 0 ? "1" : "2"});
        INFO(r.out << r.err);
        CHECK(r.status == 1);
        CHECK(test::output_value(r.out, "result") == "mismatch");
        CHECK(test::output_value(r.out, "first_mismatch").find(c.expect) != std::string::npos);
        verdict[j] = test::output_value(r.out, "first_mismatch") + " @ " +
                     test::output_value(r.out, "first_mismatch_step");
      }
      CHECK(verdict[0] == verdict[1]);
    }
  }
}

TEST_CASE("branch, replay and diff refuse bad input with status 2 and write nothing", "[branch]") {
  const std::string out = shared_dir() / "refused";
  const std::string late = shared_dir() / "late";
  REQUIRE(test::run_cli({"branch", parent_run(), "--at", "1.5", "--out", late, "--until", "1.8"})
              .status == 0);
  const std::string other = shared_dir() / "other-scene";
  REQUIRE(
      test::run_cli({"run", kCell, "--out", other, "--until", "0.01", "--set", "disks.n_small=400"})
          .status == 0);
  const std::string garbled = copy_run(parent_run(), "garbled");
  test::write_text(garbled + "/frames/segment_000000000000.h5", "not HDF5");
  // A segment renamed: its name no longer gives its first step.
  const std::string misnamed = copy_run(parent_run(), "misnamed");
  std::vector<fs::path> segments;
  for (const auto& e : fs::directory_iterator(misnamed + "/frames"))
    if (e.path().extension() == ".h5") segments.push_back(e.path());
  std::sort(segments.begin(), segments.end());
  REQUIRE(segments.size() >= 2);
  fs::rename(segments[1], misnamed + "/frames/segment_000000000001.h5");
  fs::create_directories(shared_dir() / "full");
  test::write_text(shared_dir() / "full/x", "x");
  struct Case {
    std::vector<std::string> args;
    std::string message;
  };
  const std::vector<Case> cases = {
      {{"branch", late, "--at", "1.0", "--out", out}, "before the run's first checkpoint"},
      {{"branch", parent_run(), "--at", "9", "--out", out}, "after the run's newest checkpoint"},
      {{"branch", parent_run(), "--at", "soon", "--out", out}, "--at 'soon'"},
      {{"branch", parent_run(), "--at", "1", "--out", out, "--set", "shear.omegaa=1"},
       "shear.omegaa"},
      {{"branch", parent_run(), "--at", "1", "--out", out, "--set", "contact.k_n=400"},
       "contact.k_n: may not change on a branch"},
      {{"branch", parent_run(), "--at", "1", "--out", out, "--set", "disks.n_small=3"},
       "disks.n_small: may not change on a branch"},
      {{"branch", parent_run(), "--at", "1", "--out", out, "--set", "time.dt=1e-5"},
       "time.dt: may not change on a branch"},
      {{"branch", parent_run(), "--at", "1", "--out", shared_dir() / "full"}, "is not empty"},
      {{"branch", shared_dir() / "full", "--at", "1", "--out", out}, "not a shearcell run"},
      {{"replay", shared_dir() / "full"}, "not a shearcell run"},
      {{"diff", parent_run(), other}, "not the same scene"},
      {{"diff", parent_run(), garbled}, "segment_000000000000.h5: not a readable HDF5 file"},
      {{"diff", parent_run(), misnamed},
       "segment_000000000001.h5: its first_step, file name and first frame disagree"},
  };
  for (const Case& c : cases) {
    std::string line;
    for (const std::string& a : c.args) line += a + " ";
    INFO(line);
    const auto r = test::run_cli(c.args);
    CHECK(r.status == 2);
    CHECK(r.err.find(c.message) != std::string::npos);
    CHECK(!fs::exists(out));
  }
  CHECK(test::read_text(shared_dir() / "full/x") == "x");
}

TEST_CASE("a run directory has one writer: a second one is refused with the holder's pid",
          "[branch]") {
  const std::string d = copy_run(parent_run(), "locked");
  const std::string before = test::read_text(d + "/events.jsonl");
  {
    RunDirLock held(d);
    for (const std::vector<std::string>& args :
         {std::vector<std::string>{"resume", d, "--until", "2.2"},
          std::vector<std::string>{"run", kCell, "--out", d}}) {
      const auto r = test::run_cli(args);
      CHECK(r.status == 2);
      CHECK(r.err.find("in use by another process (pid " + std::to_string(::getpid())) !=
            std::string::npos);
    }
    CHECK(test::read_text(d + "/events.jsonl") == before);
  }
  // Released with its holder: the run resumes.
  CHECK(test::run_cli({"resume", d, "--until", "2.1"}).status == 0);
}
