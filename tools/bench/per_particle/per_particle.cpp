// tools/bench/per_particle: the cost per particle-step of several run directories' states, in one
// sitting, interleaved: each state is restored from its newest checkpoint and advanced in
// turn for about --seconds of wall time, round after round, so that the machine's drifts
// (this project's VM changes speed by 1.5x within minutes) hit every state alike. Prints
// each round's ns per particle-step (disks as `shearcell bench` counts them: all of
// them) and its ratios to the first directory's, then the medians over the rounds, and
// the medians of the same ratios per free disk (the wall disks, a tenth of the paper's
// cell and a fortieth of a 30k ring, are placed, not integrated).
//
//   build/per_particle [--rounds R] [--seconds S] [--threads T] RUN_DIR...
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "bench.hpp"
#include "input_error.hpp"
#include "state_hash.hpp"

using namespace shearcell;

namespace {

[[noreturn]] void usage(const std::string& why) {
  std::fprintf(
      stderr,
      "per_particle: %s\nusage: per_particle [--rounds R] [--seconds S] [--threads T] RUN_DIR...\n",
      why.c_str());
  std::exit(2);
}

double seconds_of(Simulation& sim, std::uint64_t steps) {
  const auto t0 = std::chrono::steady_clock::now();
  sim.advance(steps);
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

struct Options {
  int rounds = 8, threads = 1;
  double seconds = 2.0;
  std::vector<std::string> dirs;
};

Options parse_options(int argc, char** argv) {
  Options o;
  for (int k = 1; k < argc; ++k) {
    const std::string a = argv[k];
    const auto value = [&]() -> const char* {
      if (k + 1 >= argc) usage(a + " needs a value");
      return argv[++k];
    };
    if (a == "--rounds")
      o.rounds = std::atoi(value());
    else if (a == "--seconds")
      o.seconds = std::atof(value());
    else if (a == "--threads")
      o.threads = std::atoi(value());
    else if (a.rfind("--", 0) == 0)
      usage("unknown option " + a);
    else
      o.dirs.push_back(a);
  }
  if (o.dirs.empty()) usage("no run directory");
  if (o.rounds < 1 || o.threads < 1 || !(o.seconds > 0.0))
    usage("--rounds, --threads and --seconds must be positive");
  return o;
}

// One run directory's state, restored and stepped once, and the steps of about
// `seconds` of wall time it advances each turn.
struct Timed {
  explicit Timed(Scenario s) : scenario(std::move(s)) {}

  Scenario scenario;
  std::uint64_t chunk = 1;
  std::vector<double> ns, ratio, free_ratio;  // per round; ratios to the first state's

  Simulation& sim() { return scenario.sim; }
  double free_share() {
    return static_cast<double>(sim().mobile_ids().size()) /
           static_cast<double>(sim().properties().size());
  }
};

Scenario load(const std::string& dir) {
  Config config;
  try {
    if (!std::filesystem::is_directory(dir)) usage(dir + ": not a run directory");
    return bench_scenario(dir, {}, 1e6, config);
  } catch (const InputError& e) {
    usage(e.what());
  }
}

Timed restore(const std::string& dir, double seconds) {
  Timed t(load(dir));
  t.sim().advance(1);  // the list and the table as a step leaves them
  const double per_step = seconds_of(t.sim(), 10) / 10;
  t.chunk = std::max<std::uint64_t>(1, static_cast<std::uint64_t>(seconds / per_step));
  return t;
}

// One round: each state advanced its chunk in turn; prints its ns and ratios.
void run_round(int r, std::vector<Timed>& states) {
  std::printf("round %2d:", r + 1);
  for (std::size_t s = 0; s < states.size(); ++s) {
    Timed& t = states[s];
    const double wall = seconds_of(t.sim(), t.chunk);
    t.ns.push_back(1e9 * wall / static_cast<double>(t.chunk * t.sim().properties().size()));
    std::printf("  [%zu] %.3f", s, t.ns.back());
  }
  for (std::size_t s = 1; s < states.size(); ++s) {
    Timed& t = states[s];
    t.ratio.push_back(t.ns.back() / states[0].ns.back());
    t.free_ratio.push_back(t.ratio.back() * states[0].free_share() / t.free_share());
    std::printf("  [%zu]/[0] %.3f", s, t.ratio.back());
  }
  std::printf("\n");
  std::fflush(stdout);
}

void print_medians(std::vector<Timed>& states) {
  std::printf("median:  ");
  for (std::size_t s = 0; s < states.size(); ++s)
    std::printf("  [%zu] %.3f", s, median(states[s].ns));
  for (std::size_t s = 1; s < states.size(); ++s)
    std::printf("  [%zu]/[0] %.3f", s, median(states[s].ratio));
  std::printf("\nmedian per free disk:");
  for (std::size_t s = 1; s < states.size(); ++s)
    std::printf("  [%zu]/[0] %.3f", s, median(states[s].free_ratio));
  std::printf("\n");
  for (std::size_t s = 0; s < states.size(); ++s)
    std::printf("# [%zu] state_hash %016llx at step %llu\n", s,
                static_cast<unsigned long long>(
                    state_hash(states[s].sim().state(), states[s].sim().properties())),
                static_cast<unsigned long long>(states[s].sim().state().step));
}

}  // namespace

int main(int argc, char** argv) {
  const Options o = parse_options(argc, argv);
  omp_set_num_threads(o.threads);
  std::vector<Timed> states;
  for (const std::string& d : o.dirs) states.push_back(restore(d, o.seconds));
  std::printf(
      "# %d threads, %d rounds of about %.2g s per state; ns per particle-step (all disks)\n",
      o.threads, o.rounds, o.seconds);
  for (std::size_t s = 0; s < states.size(); ++s)
    std::printf("# [%zu] %s: %zu disks (%zu free), %llu steps per turn\n", s, o.dirs[s].c_str(),
                states[s].sim().properties().size(), states[s].sim().mobile_ids().size(),
                static_cast<unsigned long long>(states[s].chunk));
  for (int r = 0; r < o.rounds; ++r) run_round(r, states);
  print_medians(states);
  return 0;
}
