#pragma once
// Source directions as fans of equal azimuth ψ, each sorted by off-axis angle θ (issue 16,
// docs/model.md §1.7). From a vertex x the directions whose rays cross the entrance cap (a disk
// of radius R_c in z = z_c, raytrace/escape_sampler.h) are one run of each fan's θ:
// |x_xy + dz·tan θ·(cos ψ, sin ψ)| ≤ R_c, dz = z_c − x_z, a quadratic in tan θ. The plain
// adjoint visits those directions only, so a vertex costs what it can score, not the grid size.
#include <algorithm>
#include <cmath>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "raytrace/collimated_source.h"
#include "raytrace/escape_sampler.h"

namespace stray::raytrace {

class DirectionFans {
 public:
  explicit DirectionFans(std::span<const SourceDirection> directions);
  // Calls f(j) for every direction j whose ray from x may cross the cap (a superset: 1e-9 rad of
  // margin at each end, the caller tests each exactly), or for every direction when `all`.
  template <class F>
  void for_each(const Eigen::Vector3d& x, const EntranceCap& cap, bool all, F&& f) const {
    for (const Fan& fan : fans_) {
      std::size_t lo = 0, hi = fan.index.size();
      if (!all) {
        // (dz·τ)² + 2·dz·τ·(x_xy·a) + |x_xy|² − R² ≤ 0 for τ = tan θ ≥ 0.
        const double dz = cap.z_m - x.z();
        if (!(dz > 0)) continue;
        const double b = x.x() * fan.axis.x() + x.y() * fan.axis.y();
        const double c = x.x() * x.x() + x.y() * x.y() - cap.radius_m * cap.radius_m;
        const double disc = b * b - c;  // of (dz·τ)² + 2b·(dz·τ) + c
        if (disc < 0) continue;
        const double u_hi = -b + std::sqrt(disc);
        if (u_hi < 0) continue;
        const double u_lo = std::max(0.0, -b - std::sqrt(disc));
        constexpr double kMargin = 1e-9;  // rad: the exact test decides at the ends
        const double t_lo = std::atan(u_lo / dz) - kMargin, t_hi = std::atan(u_hi / dz) + kMargin;
        lo = static_cast<std::size_t>(std::lower_bound(fan.theta.begin(), fan.theta.end(), t_lo) - fan.theta.begin());
        hi = static_cast<std::size_t>(std::upper_bound(fan.theta.begin(), fan.theta.end(), t_hi) - fan.theta.begin());
      }
      for (std::size_t k = lo; k < hi; ++k) f(fan.index[k]);
    }
    for (std::size_t j : always_) f(j);
  }

 private:
  struct Fan {
    double psi_rad;
    Eigen::Vector2d axis;
    std::vector<std::size_t> index;  // direction indices, by θ
    std::vector<double> theta;
  };
  std::vector<Fan> fans_;
  std::vector<std::size_t> always_;  // directions outside 0 ≤ θ < 90°
};


}  // namespace stray::raytrace
