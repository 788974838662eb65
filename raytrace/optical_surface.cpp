#include "raytrace/optical_surface.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace stray::raytrace {
namespace {

// Roots of a s² + b s + c = 0 (real ones), in a numerically stable form.
int solve_quadratic(double a, double b, double c, std::array<double, 2>& roots) {
  const double scale = std::max({std::abs(a), std::abs(b), std::abs(c)});
  if (scale == 0.0) return 0;
  if (std::abs(a) <= 1e-14 * scale) {
    if (b == 0.0) return 0;
    roots[0] = -c / b;
    return 1;
  }
  const double disc = b * b - 4 * a * c;
  if (disc < 0.0) return 0;
  const double q = -0.5 * (b + std::copysign(std::sqrt(disc), b));
  roots[0] = q / a;
  roots[1] = q != 0.0 ? c / q : roots[0];
  if (roots[0] > roots[1]) std::swap(roots[0], roots[1]);
  return 2;
}

struct Local {
  double ox, oy, ou, dx, dy, du;  // u = vertex_z − z (depth along the light)
};

// On the vertex branch and inside the aperture at distance s?
bool accept(const OpticalSurface& surf, const Local& l, double s) {
  const double x = l.ox + s * l.dx, y = l.oy + s * l.dy, u = l.ou + s * l.du;
  const double r2 = x * x + y * y;
  if (r2 > surf.radius_m * surf.radius_m * (1.0 + 1e-12)) return false;  // rounding at the rim
  const double c = surf.shape.curvature_per_m, k = surf.shape.conic;
  if (c == 0.0 && surf.shape.aspheric.empty()) return true;
  if (1.0 - (1.0 + k) * c * c * r2 < -1e-12) return false;
  const double sag = surf.shape.sag_m(std::sqrt(r2));
  // The other sheet of the quadric lies ~2/((1+k)c) away; a root on the vertex branch matches its sag.
  return std::abs(u - sag) <= 1e-9 + 1e-9 * std::abs(sag);
}

// Newton on g(s) = u(s) − sag(r(s)) for an even asphere, from s0.
std::optional<double> newton_asphere(const OpticalSurface& surf, const Local& l, double s) {
  for (int it = 0; it < 30; ++it) {
    const double x = l.ox + s * l.dx, y = l.oy + s * l.dy, u = l.ou + s * l.du;
    const double r = std::hypot(x, y);
    const double sag = surf.shape.sag_m(r);
    if (!std::isfinite(sag)) return std::nullopt;
    const double g = u - sag;
    const double drds = r > 0 ? (x * l.dx + y * l.dy) / r : 0.0;
    const double dg = l.du - surf.shape.sag_slope(r) * drds;
    if (!(std::abs(dg) > 1e-300)) return std::nullopt;
    const double step = g / dg;
    s -= step;
    if (std::abs(step) <= 1e-13 * std::max(1.0, std::abs(s))) return s;
  }
  return std::nullopt;
}

}  // namespace

Eigen::Vector3d OpticalSurface::normal_up(const Eigen::Vector3d& p) const {
  // G(x, y, z) = z − vertex_z + u(r) = 0; ∇G = (u'(r) x/r, u'(r) y/r, 1).
  const double r = std::hypot(p.x(), p.y());
  if (r == 0.0) return Eigen::Vector3d::UnitZ();
  const double slope = shape.sag_slope(r);
  if (!std::isfinite(slope)) return Eigen::Vector3d::UnitZ();
  return Eigen::Vector3d(slope * p.x() / r, slope * p.y() / r, 1.0).normalized();
}

void OpticalSurface::z_range(double& z_min, double& z_max) const {
  z_min = z_max = vertex_z_m;
  constexpr int kSamples = 256;
  for (int i = 1; i <= kSamples; ++i) {
    const double r = std::min(radius_m, radius_m * i / kSamples);
    const double z = z_at(r);
    if (!std::isfinite(z)) continue;
    z_min = std::min(z_min, z);
    z_max = std::max(z_max, z);
  }
  // Between samples an asphere may bulge a little beyond them.
  const double pad = 1e-6 + 1e-3 * (z_max - z_min);
  z_min -= pad;
  z_max += pad;
}

std::optional<double> intersect_optical(const OpticalSurface& surf, const Eigen::Vector3d& o,
                                        const Eigen::Vector3d& d, double tnear, double tfar) {
  const Local l{o.x(), o.y(), surf.vertex_z_m - o.z(), d.x(), d.y(), -d.z()};
  const double c = surf.shape.curvature_per_m, k1 = 1.0 + surf.shape.conic;
  std::array<double, 2> roots{};
  int n = 0;
  if (c == 0.0) {
    if (l.du != 0.0) roots[n++] = -l.ou / l.du;
  } else {
    const double a = c * (l.dx * l.dx + l.dy * l.dy) + c * k1 * l.du * l.du;
    const double b = 2.0 * (c * (l.ox * l.dx + l.oy * l.dy) + c * k1 * l.ou * l.du - l.du);
    const double cc = c * (l.ox * l.ox + l.oy * l.oy) + c * k1 * l.ou * l.ou - 2.0 * l.ou;
    n = solve_quadratic(a, b, cc, roots);
  }
  std::optional<double> best;
  for (int i = 0; i < n; ++i) {
    double s = roots[i];
    if (!surf.shape.aspheric.empty()) {
      const auto refined = newton_asphere(surf, l, s);
      if (!refined) continue;
      s = *refined;
    }
    if (!(s > tnear && s < tfar)) continue;
    if (!accept(surf, l, s)) continue;
    if (!best || s < *best) best = s;
  }
  return best;
}

}  // namespace stray::raytrace
