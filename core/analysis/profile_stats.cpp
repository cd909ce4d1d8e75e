#include "profile_stats.hpp"

#include <algorithm>
#include <cmath>

namespace shearcell {
namespace {

// Means over frames [begin, end): nu per frame; v and s weighted by the disk counts.
ProfileStats mean_over(const std::vector<FrameProfile>& f, std::size_t begin, std::size_t end) {
  ProfileStats m;
  const std::size_t nb = f.empty() ? 0 : f[0].nu.size();
  m.nu.assign(nb, 0.0);
  m.v.assign(nb, 0.0);
  m.s.assign(nb, 0.0);
  m.count.assign(nb, 0.0);
  for (std::size_t t = begin; t < end; ++t)
    for (std::size_t k = 0; k < nb; ++k) {
      m.nu[k] += f[t].nu[k];
      m.v[k] += f[t].v_sum[k];
      m.s[k] += f[t].s_sum[k];
      m.count[k] += f[t].count[k];
    }
  const double n = static_cast<double>(end - begin);
  for (std::size_t k = 0; k < nb; ++k) {
    m.nu[k] /= n;
    m.v[k] = m.count[k] > 0 ? m.v[k] / m.count[k] : 0.0;
    m.s[k] = m.count[k] > 0 ? m.s[k] / m.count[k] : 0.0;
    m.count[k] /= n;
  }
  m.frames = end - begin;
  return m;
}

double spread(const std::vector<ProfileStats>& b, std::vector<double> ProfileStats::*field,
              std::size_t k, double mean) {
  std::vector<double> means;
  for (const ProfileStats& x : b) means.push_back((x.*field)[k]);
  return block_error(means, mean);
}

}  // namespace

ProfileStats profile_stats(const std::vector<FrameProfile>& frames, std::size_t blocks) {
  if (frames.empty()) return {};
  ProfileStats all = mean_over(frames, 0, frames.size());
  all.blocks = std::max<std::size_t>(1, std::min(blocks, frames.size()));
  all.block_frames = frames.size() / all.blocks;
  for (std::size_t b = 0; b < all.blocks; ++b)
    all.per_block.push_back(mean_over(frames, b * all.block_frames, (b + 1) * all.block_frames));
  const std::size_t nb = all.nu.size();
  all.nu_err.resize(nb);
  all.v_err.resize(nb);
  all.s_err.resize(nb);
  for (std::size_t k = 0; k < nb; ++k) {
    all.nu_err[k] = spread(all.per_block, &ProfileStats::nu, k, all.nu[k]);
    all.v_err[k] = spread(all.per_block, &ProfileStats::v, k, all.v[k]);
    all.s_err[k] = spread(all.per_block, &ProfileStats::s, k, all.s[k]);
  }
  return all;
}

void block_mean(const std::vector<double>& x, std::size_t blocks, double& mean, double& err) {
  mean = 0.0;
  err = 0.0;
  if (x.empty()) return;
  for (double v : x) mean += v;
  mean /= static_cast<double>(x.size());
  const std::size_t nb = std::max<std::size_t>(1, std::min(blocks, x.size()));
  const std::size_t len = x.size() / nb;
  std::vector<double> means(nb, 0.0);
  for (std::size_t b = 0; b < nb; ++b) {
    for (std::size_t t = b * len; t < (b + 1) * len; ++t) means[b] += x[t];
    means[b] /= static_cast<double>(len);
  }
  err = block_error(means, mean);
}

double block_error(const std::vector<double>& block_means, double mean) {
  if (block_means.size() < 2) return 0.0;
  double ss = 0.0;
  for (const double m : block_means) ss += (m - mean) * (m - mean);
  const double nb = static_cast<double>(block_means.size());
  return std::sqrt(ss / (nb * (nb - 1.0)));
}

}  // namespace shearcell
