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

}  // namespace

int main(int argc, char** argv) {
  int rounds = 8, threads = 1;
  double seconds = 2.0;
  std::vector<std::string> dirs;
  for (int k = 1; k < argc; ++k) {
    const std::string a = argv[k];
    const auto value = [&]() -> const char* {
      if (k + 1 >= argc) usage(a + " needs a value");
      return argv[++k];
    };
    if (a == "--rounds")
      rounds = std::atoi(value());
    else if (a == "--seconds")
      seconds = std::atof(value());
    else if (a == "--threads")
      threads = std::atoi(value());
    else if (a.rfind("--", 0) == 0)
      usage("unknown option " + a);
    else
      dirs.push_back(a);
  }
  if (dirs.empty()) usage("no run directory");
  if (rounds < 1 || threads < 1 || !(seconds > 0.0))
    usage("--rounds, --threads and --seconds must be positive");
  omp_set_num_threads(threads);
  std::vector<Scenario> states;
  std::vector<std::uint64_t> chunk;  // steps per turn
  for (const std::string& d : dirs) {
    Config config;
    try {
      if (!std::filesystem::is_directory(d)) usage(d + ": not a run directory");
      states.push_back(bench_scenario(d, {}, 1e6, config));
    } catch (const InputError& e) {
      usage(e.what());
    }
    Simulation& sim = states.back().sim;
    sim.advance(1);  // the list and the table as a step leaves them
    const double per_step = seconds_of(sim, 10) / 10;
    chunk.push_back(std::max<std::uint64_t>(1, static_cast<std::uint64_t>(seconds / per_step)));
  }
  std::printf(
      "# %d threads, %d rounds of about %.2g s per state; ns per particle-step (all disks)\n",
      threads, rounds, seconds);
  for (std::size_t s = 0; s < dirs.size(); ++s)
    std::printf("# [%zu] %s: %zu disks (%zu free), %llu steps per turn\n", s, dirs[s].c_str(),
                states[s].sim.properties().size(), states[s].sim.mobile_ids().size(),
                static_cast<unsigned long long>(chunk[s]));
  std::vector<std::vector<double>> ns(dirs.size()), ratio(dirs.size()), free_ratio(dirs.size());
  const auto free_per_all = [&](std::size_t s) {
    return static_cast<double>(states[s].sim.mobile_ids().size()) /
           static_cast<double>(states[s].sim.properties().size());
  };
  for (int r = 0; r < rounds; ++r) {
    std::printf("round %2d:", r + 1);
    for (std::size_t s = 0; s < dirs.size(); ++s) {
      Simulation& sim = states[s].sim;
      const double wall = seconds_of(sim, chunk[s]);
      ns[s].push_back(1e9 * wall / static_cast<double>(chunk[s] * sim.properties().size()));
      std::printf("  [%zu] %.3f", s, ns[s].back());
    }
    for (std::size_t s = 1; s < dirs.size(); ++s) {
      ratio[s].push_back(ns[s].back() / ns[0].back());
      free_ratio[s].push_back(ratio[s].back() * free_per_all(0) / free_per_all(s));
      std::printf("  [%zu]/[0] %.3f", s, ratio[s].back());
    }
    std::printf("\n");
    std::fflush(stdout);
  }
  std::printf("median:  ");
  for (std::size_t s = 0; s < dirs.size(); ++s) std::printf("  [%zu] %.3f", s, median(ns[s]));
  for (std::size_t s = 1; s < dirs.size(); ++s)
    std::printf("  [%zu]/[0] %.3f", s, median(ratio[s]));
  std::printf("\nmedian per free disk:");
  for (std::size_t s = 1; s < dirs.size(); ++s)
    std::printf("  [%zu]/[0] %.3f", s, median(free_ratio[s]));
  std::printf("\n");
  for (std::size_t s = 0; s < dirs.size(); ++s)
    std::printf("# [%zu] state_hash %016llx at step %llu\n", s,
                static_cast<unsigned long long>(
                    state_hash(states[s].sim.state(), states[s].sim.properties())),
                static_cast<unsigned long long>(states[s].sim.state().step));
  return 0;
}
