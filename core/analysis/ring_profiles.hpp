#pragma once
// Ring-averaged profiles of the Couette cell (SPEC.md §2), pure functions over arrays:
// x = (r - R)/d in bins of `bin_d`, packing fraction nu(x) with each disk's area split
// exactly between the radial bins it crosses (circle-annulus intersection), and the
// centre-binned means of v_theta/(Omega R) and S d/(Omega D) of the free disks.

#include <cstddef>
#include <cstdint>
#include <vector>

namespace shearcell {

struct RingBins {
  double wheel_radius_m = 0.0;  // R
  double ring_radius_m = 0.0;   // R_o
  double d_m = 0.0;             // the length unit (small diameter)
  double bin_d = 1.0;           // bin width in d
  std::size_t count() const;    // bins from R to R_o (the last may be narrower)
  double inner_m(std::size_t k) const;
  double outer_m(std::size_t k) const;
  double centre_d(std::size_t k) const;  // x of the bin's middle
  double area_m2(std::size_t k) const;
};

// Area of the disk of radius a whose centre is at distance rho from the origin that lies
// inside the circle of radius r_m about the origin.
double disk_area_inside(double rho_m, double a_m, double r_m);

// One frame: positions N x 2, velocities N x 2, spins N; `free_disk` marks the disks
// whose kinematics count; every disk (free or wall) adds its area to nu.
struct FrameInput {
  const double* position = nullptr;
  const double* velocity = nullptr;
  const double* spin = nullptr;
  const double* radius_m = nullptr;
  const std::uint8_t* free_disk = nullptr;
  std::size_t n = 0;
};

struct FrameProfile {
  std::vector<double> nu;     // area fraction per bin
  std::vector<double> v_sum;  // sum of v_theta/(Omega R) of free disks centred in the bin
  std::vector<double> s_sum;  // sum of S d/(Omega D)
  std::vector<double> count;  // free disks centred in the bin
};

FrameProfile frame_profile(const RingBins& bins, const FrameInput& frame, double omega_rad_s);

// Tangential velocity (counter-clockwise positive) of a disk at (x, y) moving with (vx, vy).
double tangential_velocity(double x, double y, double vx, double vy);

}  // namespace shearcell
