#include "raytrace/direction_bins.h"

#include <numeric>

#include "core/error.h"
#include "core/units.h"

namespace stray::raytrace {

DirectionBins::DirectionBins(std::span<const SourceDirection> directions, double theta_width_rad, double psi_width_rad)
    : half_theta_(0.5 * theta_width_rad), half_psi_(0.5 * std::min(psi_width_rad, 2 * kPi)) {
  STRAY_CHECK(theta_width_rad > 0 && psi_width_rad > 0);
  for (const SourceDirection& d : directions) {
    centre_.push_back(d.theta_rad);
    lo_.push_back(std::max(0.0, d.theta_rad - half_theta_));
    hi_.push_back(std::min(kPi, d.theta_rad + half_theta_));
    psi_.push_back(d.psi_rad);
    const double omega = (std::cos(lo_.back()) - std::cos(hi_.back())) * 2 * half_psi_;
    STRAY_CHECK(omega > 0);
    inv_solid_angle_.push_back(1.0 / omega);
  }
  order_.resize(directions.size());
  std::iota(order_.begin(), order_.end(), std::size_t{0});
  std::stable_sort(order_.begin(), order_.end(), [&](std::size_t a, std::size_t b) { return centre_[a] < centre_[b]; });
}

Eigen::Vector3d DirectionBins::sample(std::size_t k, double u1, double u2) const {
  const double c_hi = std::cos(lo_[k]), c_lo = std::cos(hi_[k]);
  const double cz = c_lo + (c_hi - c_lo) * u1, sz = std::sqrt(std::max(0.0, 1 - cz * cz));
  const double psi = psi_[k] + (2 * u2 - 1) * half_psi_;
  return {sz * std::cos(psi), sz * std::sin(psi), cz};
}

bool DirectionBins::full_ring() const { return half_psi_ >= kPi; }

double DirectionBins::wrap(double a) { return std::remainder(a, 2 * kPi); }

}  // namespace stray::raytrace
