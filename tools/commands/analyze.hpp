#pragma once
// `shearcell analyze`: the paper's observables from a run's frames (SPEC.md §2): profiles,
// distributions next to the wheel, shear band, flow regime; numbers in DIR/analysis/,
// figures through tools/plots/plot_analysis.py. With several runs and --compare, one figure per
// profile with every run and OUT/summary.csv.

#include <initializer_list>
#include <string>
#include <utility>
#include <vector>

namespace shearcell {

struct AnalyzeOptions {
  std::vector<std::string> dirs;
  std::string window = "180:360";  // T0:T1, simulated s
  bool window_given = false;
  double bin_d = 1.0;
  int threads = 1;
  std::string compare_out;  // non-empty: also the comparison of all runs
  bool plots = true;
};

int run_analyze(const AnalyzeOptions& options);

// Analyze one run into DIR/analysis/ (no figures); the printed keys, in order.
std::vector<std::pair<std::string, std::string>> analyze_run(const std::string& dir,
                                                             const AnalyzeOptions& options);

// The shear band's summary keys, in the order the tables (compare's summary.csv, a sweep's
// summary.csv and relaxation.csv) list them, with `before` and `after` around them.
inline std::vector<const char*> keys_around_band(std::initializer_list<const char*> before,
                                                 std::initializer_list<const char*> after) {
  std::vector<const char*> keys(before);
  for (const char* k :
       {"v0", "v0_err", "lambda_d", "lambda_d_err", "band_width_velocity_d",
        "band_width_velocity_d_err", "band_width_density_d", "band_width_density_d_err"})
    keys.push_back(k);
  keys.insert(keys.end(), after);
  return keys;
}

}  // namespace shearcell
