// tools/bench/ab_steps: the program ab_steps.sh builds. Advances tree A and tree B (each core/
// built in a namespace of its own, reached through wrap.cpp) by `chunk` steps in turn.
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "checkpoint.hpp"
#include "config.hpp"
#include "scene_setup.hpp"
extern "C" void* a_make(const void*, const void*, const void*, const void*);
extern "C" void a_advance(void*, unsigned long);
extern "C" unsigned long a_hash(void*);
extern "C" void* b_make(const void*, const void*, const void*, const void*);
extern "C" void b_advance(void*, unsigned long);
extern "C" unsigned long b_hash(void*);
using namespace shearcell;
namespace fs = std::filesystem;
int main(int argc, char** argv) {
  const std::string dir = argc > 1 ? argv[1] : "/tmp/r0804";
  const int rounds = argc > 2 ? std::atoi(argv[2]) : 40;
  const unsigned long chunk = argc > 3 ? std::strtoul(argv[3], nullptr, 10) : 250;
  const int threads = argc > 4 ? std::atoi(argv[4]) : 1;
  omp_set_num_threads(threads);
  Config config = load_config(dir + "/config.toml", {"shear.until=1e6"});
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(fs::path(dir) / "checkpoints"))
    if (e.path().extension() == ".h5") files.push_back(e.path());
  const Checkpoint c = read_checkpoint(std::max_element(files.begin(), files.end())->string());
  Scenario sc = restore_scenario(config, c.state, c.props);
  const Simulation& s = sc.sim;
  void* A = a_make(&s.model(), &s.properties(), &s.wall_geometry(), &s.state());
  void* B = b_make(&s.model(), &s.properties(), &s.wall_geometry(), &s.state());
  auto time = [&](auto f, void* sim) {
    const auto t0 = std::chrono::steady_clock::now();
    f(sim, chunk);
    return std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0)
               .count() /
           chunk;
  };
  a_advance(A, 1);
  b_advance(B, 1);
  std::vector<double> a, b, r;
  for (int k = 0; k < rounds; ++k) {
    double x, y;
    if (k % 2) {
      y = time(b_advance, B);
      x = time(a_advance, A);
    } else {
      x = time(a_advance, A);
      y = time(b_advance, B);
    }
    a.push_back(x);
    b.push_back(y);
    r.push_back(y / x);
  }
  auto med = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
  };
  double sa = 0, sb = 0;
  for (double v : a) sa += v;
  for (double v : b) sb += v;
  const bool same = a_hash(A) == b_hash(B);
  std::printf(
      "us/step A min %.1f med %.1f | B min %.1f med %.1f | B/A: median of pairs %.3f, of sums "
      "%.3f, of minima %.3f | hashes %s %016lx\n",
      *std::min_element(a.begin(), a.end()), med(a), *std::min_element(b.begin(), b.end()), med(b),
      med(r), sb / sa,
      *std::min_element(b.begin(), b.end()) / *std::min_element(a.begin(), a.end()),
      same ? "equal" : "DIFFER", a_hash(A));
  return same ? 0 : 1;
}
