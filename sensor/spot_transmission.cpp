#include "sensor/spot_transmission.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "core/units.h"

namespace stray::sensor {
namespace {

double cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

// Signed area of the disk of radius r at the origin ∩ triangle (origin, a, b).
double disk_triangle_signed_m2(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double r) {
  // Split segment ab at its intersections with the circle; each piece is either inside (a
  // triangle) or outside (a circular sector).
  const Eigen::Vector2d d = b - a;
  const double qa = d.squaredNorm(), qb = 2 * a.dot(d), qc = a.squaredNorm() - r * r;
  double ts[4] = {0.0, 0.0, 0.0, 1.0};
  int n = 1;
  const double disc = qb * qb - 4 * qa * qc;
  if (qa > 0 && disc > 0) {
    const double sq = std::sqrt(disc);
    const double t1 = (-qb - sq) / (2 * qa), t2 = (-qb + sq) / (2 * qa);
    if (t1 > 0 && t1 < 1) ts[n++] = t1;
    if (t2 > 0 && t2 < 1) ts[n++] = t2;
  }
  ts[n++] = 1.0;
  double area = 0.0;
  for (int i = 0; i + 1 < n; ++i) {
    const Eigen::Vector2d p = a + ts[i] * d, q = a + ts[i + 1] * d;
    const Eigen::Vector2d mid = a + 0.5 * (ts[i] + ts[i + 1]) * d;
    if (mid.squaredNorm() <= r * r)
      area += 0.5 * cross(p, q);
    else
      area += 0.5 * r * r * std::atan2(cross(p, q), p.dot(q));
  }
  return area;
}

}  // namespace

double disk_polygon_overlap_m2(const Eigen::Vector2d& centre, double radius_m,
                               const std::vector<Eigen::Vector2d>& polygon) {
  double area = 0.0;
  for (std::size_t i = 0; i < polygon.size(); ++i) {
    const Eigen::Vector2d a = polygon[i] - centre, b = polygon[(i + 1) % polygon.size()] - centre;
    area += disk_triangle_signed_m2(a, b, radius_m);
  }
  return std::max(0.0, area);
}

std::array<std::vector<Eigen::Vector2d>, 3> nslit_pieces(const geometry::FocalMask& mask) {
  STRAY_CHECK(mask.kind() == geometry::FocalMask::Kind::nslit);
  const double o = mask.slit_offset_m(), hl = mask.slit_half_length_m(), hw = mask.slit_width_m() / 2;
  const double k = hl / o;                                           // diagonal slope dy/dx
  const double hv = mask.slit_width_m() / std::sin(mask.diagonal_angle_rad()) / 2;  // vertical half-width
  const double x1 = o - hw;
  auto rect = [&](double xc) {
    return std::vector<Eigen::Vector2d>{{xc - hw, -hl}, {xc + hw, -hl}, {xc + hw, hl}, {xc - hw, hl}};
  };
  std::vector<Eigen::Vector2d> diag{{-x1, -k * x1 - hv}, {x1, k * x1 - hv}, {x1, k * x1 + hv}, {-x1, -k * x1 + hv}};
  return {rect(-o), diag, rect(o)};
}

SpotTransmission::SpotTransmission(const geometry::FocalMask& mask, const Spot& spot, SpotIntegration method,
                                   int raster_points)
    : mask_(mask), spot_(spot), method_(method), pieces_(nslit_pieces(mask)) {
  if (!(spot.radius_m > 0 && std::isfinite(spot.radius_m)))
    throw_input_error("spot radius must be positive (got {} m)", spot.radius_m);
  for (int i = 0; i < 3; ++i) {
    auto& bb = piece_bounds_[i];
    bb = {1e300, 1e300, -1e300, -1e300};
    for (const auto& v : pieces_[i]) {
      bb[0] = std::min(bb[0], v.x()), bb[1] = std::min(bb[1], v.y());
      bb[2] = std::max(bb[2], v.x()), bb[3] = std::max(bb[3], v.y());
    }
  }
  if (spot.profile == SpotProfile::uniform) {
    ring_radius_m_ = {spot.radius_m};
    ring_weight_ = {1.0};
  } else {
    // Midpoint rule on t ∈ [0, 8] (s ≤ 4σ) for the weight t e^{-t}; renormalised.
    const int n = 48;
    const double sigma = spot.radius_m / 2, tmax = 8.0, dt = tmax / n;
    double sum = 0.0;
    for (int i = 0; i < n; ++i) {
      const double t = (i + 0.5) * dt;
      ring_radius_m_.push_back(sigma * std::sqrt(2 * t));
      ring_weight_.push_back(t * std::exp(-t) * dt);
      sum += ring_weight_.back();
    }
    for (double& w : ring_weight_) w /= sum;
  }
  if (method == SpotIntegration::raster) {
    if (raster_points < 4) throw_input_error("spot raster needs at least 4 points a side (got {})", raster_points);
    const double ext = extent_m(), step = 2 * ext / raster_points, sigma = spot.radius_m / 2;
    double sum = 0.0;
    for (int i = 0; i < raster_points; ++i)
      for (int j = 0; j < raster_points; ++j) {
        const Eigen::Vector2d off{-ext + (i + 0.5) * step, -ext + (j + 0.5) * step};
        const double rho2 = off.squaredNorm();
        if (rho2 > ext * ext) continue;
        const double w = spot.profile == SpotProfile::uniform ? 1.0 : std::exp(-rho2 / (2 * sigma * sigma));
        raster_offset_m_.push_back(off);
        raster_weight_.push_back(w);
        sum += w;
      }
    for (double& w : raster_weight_) w /= sum;
  }
}

double SpotTransmission::extent_m() const {
  return spot_.profile == SpotProfile::uniform ? spot_.radius_m : 2 * spot_.radius_m;
}

double SpotTransmission::fraction(double x, double y) const {
  const double ext = extent_m();
  if (method_ == SpotIntegration::raster) {
    double f = 0.0;
    for (std::size_t i = 0; i < raster_offset_m_.size(); ++i)
      if (mask_.transmits(x + raster_offset_m_[i].x(), y + raster_offset_m_[i].y())) f += raster_weight_[i];
    return f;
  }
  double f = 0.0;
  const Eigen::Vector2d c{x, y};
  for (int p = 0; p < 3; ++p) {
    const auto& bb = piece_bounds_[p];
    if (x + ext < bb[0] || x - ext > bb[2] || y + ext < bb[1] || y - ext > bb[3]) continue;
    for (std::size_t i = 0; i < ring_radius_m_.size(); ++i) {
      const double r = ring_radius_m_[i];
      f += ring_weight_[i] * disk_polygon_overlap_m2(c, r, pieces_[p]) / (kPi * r * r);
    }
  }
  return std::clamp(f, 0.0, 1.0);
}

double spot_edge_fraction(const Spot& spot, double u_m) {
  if (spot.profile == SpotProfile::gaussian) {
    const double sigma = spot.radius_m / 2;
    return 0.5 * std::erfc(-u_m / (sigma * std::sqrt(2.0)));
  }
  const double s = std::clamp(u_m / spot.radius_m, -1.0, 1.0);
  return 0.5 + (s * std::sqrt(1 - s * s) + std::asin(s)) / kPi;
}

double spot_edge_offset_m(const Spot& spot, double p) {
  STRAY_CHECK(p > 0 && p < 1);
  double lo = -4 * spot.radius_m, hi = 4 * spot.radius_m;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (spot_edge_fraction(spot, mid) < p ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace stray::sensor
