#pragma once
// Time averages of per-frame ring profiles with standard errors that allow for the
// correlation between frames: the frames are cut into `blocks` consecutive blocks
// (block length = frames / blocks, stated in the output) and the error of a mean is the
// standard deviation of the block means over sqrt(blocks).

#include <cstddef>
#include <vector>

#include "ring_profiles.hpp"

namespace shearcell {

struct ProfileStats {
  std::vector<double> nu, nu_err;  // packing fraction
  std::vector<double> v, v_err;    // v_theta/(Omega R), free disks centred in the bin
  std::vector<double> s, s_err;    // S d/(Omega D)
  std::vector<double> count;       // free disks per frame in the bin
  std::size_t frames = 0, blocks = 0, block_frames = 0;
  std::vector<ProfileStats> per_block;  // the block means themselves (no errors)
};

ProfileStats profile_stats(const std::vector<FrameProfile>& frames, std::size_t blocks = 10);

// The standard error of a mean from its blocks' means: sqrt(sum (m_b - mean)^2 / (B (B - 1))),
// 0 for fewer than 2 blocks.
double block_error(const std::vector<double>& block_means, double mean);

// Mean and block-averaged standard error of a per-frame scalar series.
void block_mean(const std::vector<double>& series, std::size_t blocks, double& mean, double& err);

}  // namespace shearcell
