#include "raytrace/collimated_source.h"

#include <algorithm>
#include <cmath>

#include "core/units.h"
#include "raytrace/scatter_frame.h"

namespace stray::raytrace {

Eigen::Vector3d SourceDirection::towards_source() const {
  return {std::sin(theta_rad) * std::cos(psi_rad), std::sin(theta_rad) * std::sin(psi_rad), std::cos(theta_rad)};
}

CollimatedSource::CollimatedSource(const SourceDirection& direction, const std::vector<Eigen::Vector3d>& points_m,
                                   double extra_disk_radius_m) {
  const Eigen::Vector3d s = direction.towards_source();
  travel_ = -s;
  const Frame frame = Frame::from_normal(s);
  u_ = frame.x;
  v_ = frame.y;
  // Bounding box of the projections on the (u, v) plane, and the most upstream point along s.
  double umin = -extra_disk_radius_m, umax = extra_disk_radius_m;  // the aperture's centre projects to 0
  double vmin = -extra_disk_radius_m, vmax = extra_disk_radius_m;
  double hmax = 0.0;
  for (const auto& p : points_m) {
    umin = std::min(umin, p.dot(u_));
    umax = std::max(umax, p.dot(u_));
    vmin = std::min(vmin, p.dot(v_));
    vmax = std::max(vmax, p.dot(v_));
    hmax = std::max(hmax, p.dot(s));
  }
  const double cu = 0.5 * (umin + umax), cv = 0.5 * (vmin + vmax);
  // Radius: the farthest projected vertex, and the aperture disk (its projection lies within R of
  // the projected centre, here (0, 0)).
  double r2 = 0.0;
  for (const auto& p : points_m) {
    const double du = p.dot(u_) - cu, dv = p.dot(v_) - cv;
    r2 = std::max(r2, du * du + dv * dv);
  }
  radius_m_ = std::max(std::sqrt(r2), std::hypot(cu, cv) + extra_disk_radius_m);
  radius_m_ *= 1.0 + 1e-6;
  const double margin = 1e-3 * std::max(radius_m_, 1e-6);
  centre_m_ = cu * u_ + cv * v_ + (hmax + margin) * s;
}

CollimatedSource::CollimatedSource(const Eigen::Vector3d& towards_source, const Eigen::Vector3d& centre_m,
                                   double radius_m)
    : travel_(-towards_source), centre_m_(centre_m), radius_m_(radius_m) {
  const Frame frame = Frame::from_normal(towards_source);
  u_ = frame.x;
  v_ = frame.y;
}

double CollimatedSource::disk_area_m2() const { return kPi * radius_m_ * radius_m_; }

Ray CollimatedSource::sample(Rng& rng) const {
  const double r = radius_m_ * std::sqrt(rng.uniform());
  const double phi = 2 * kPi * rng.uniform();
  Ray ray;
  ray.origin_m = centre_m_ + r * std::cos(phi) * u_ + r * std::sin(phi) * v_;
  ray.direction = travel_;
  return ray;
}

}  // namespace stray::raytrace
