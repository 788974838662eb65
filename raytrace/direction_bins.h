#pragma once
// Solid-angle bins about the requested source directions, for estimators that sample directions
// rather than evaluate fixed ones (the binned adjoint, docs/model.md §1.11). Direction k gets the
// bin B_k = {θ ∈ [θ_k − Δθ/2, θ_k + Δθ/2] ∩ [0, π], |ψ − ψ_k| ≤ Δψ/2 (mod 2π)}, Δψ = 2π meaning
// the whole ring, of solid angle Ω_k = (cos θ_lo − cos θ_hi)·min(Δψ, 2π). A sampled direction s
// with weight w/p(s) adds w/(p(s)·Ω_k) to every bin containing it, which estimates the average of
// PST over B_k; the bins of different directions may overlap (each is its own estimate).
#include <algorithm>
#include <cmath>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "raytrace/collimated_source.h"

namespace stray::raytrace {

class DirectionBins {
 public:
  DirectionBins(std::span<const SourceDirection> directions, double theta_width_rad, double psi_width_rad);

  // Calls f(k, 1/Ω_k) for every bin k that contains the unit direction s.
  template <typename F>
  void for_each_bin(const Eigen::Vector3d& s, F&& f) const {
    const double theta = std::acos(std::clamp(s.z(), -1.0, 1.0));
    auto it = std::lower_bound(order_.begin(), order_.end(), theta - half_theta_,
                               [&](std::size_t k, double t) { return centre_[k] < t; });
    const bool ring = full_ring();
    const double psi = ring ? 0.0 : std::atan2(s.y(), s.x());
    for (; it != order_.end() && centre_[*it] <= theta + half_theta_; ++it) {
      const std::size_t k = *it;
      if (theta < lo_[k] || theta > hi_[k]) continue;
      if (!ring && std::abs(wrap(psi - psi_[k])) > half_psi_) continue;
      f(k, inv_solid_angle_[k]);
    }
  }
  double solid_angle_sr(std::size_t k) const { return 1.0 / inv_solid_angle_[k]; }
  // A direction uniform (in solid angle) in bin k, from two uniform numbers in [0, 1).
  Eigen::Vector3d sample(std::size_t k, double u1, double u2) const;
  double theta_width_rad() const { return 2 * half_theta_; }
  double psi_width_rad() const { return 2 * half_psi_; }
  bool full_ring() const;

 private:
  static double wrap(double a);
  double half_theta_, half_psi_;
  std::vector<double> centre_, lo_, hi_, psi_, inv_solid_angle_;
  std::vector<std::size_t> order_;  // directions by θ_k
};

}  // namespace stray::raytrace
