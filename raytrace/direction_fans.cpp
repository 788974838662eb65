#include "raytrace/direction_fans.h"

#include "core/units.h"

namespace stray::raytrace {

DirectionFans::DirectionFans(std::span<const SourceDirection> directions) {
  std::vector<std::size_t> order(directions.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    if (directions[a].psi_rad != directions[b].psi_rad) return directions[a].psi_rad < directions[b].psi_rad;
    return directions[a].theta_rad < directions[b].theta_rad;
  });
  for (std::size_t k = 0; k < order.size(); ++k) {
    const SourceDirection& d = directions[order[k]];
    // Only 0 ≤ θ < 90° makes a fan (tan θ ≥ 0 along its azimuth); any other θ is always visited.
    if (!(d.theta_rad >= 0 && d.theta_rad < kPi / 2)) {
      always_.push_back(order[k]);
      continue;
    }
    if (fans_.empty() || d.psi_rad != fans_.back().psi_rad) fans_.push_back({d.psi_rad, {std::cos(d.psi_rad), std::sin(d.psi_rad)}, {}, {}});
    fans_.back().index.push_back(order[k]);
    fans_.back().theta.push_back(d.theta_rad);
  }
}

}  // namespace stray::raytrace
