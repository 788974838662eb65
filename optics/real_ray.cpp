#include "optics/real_ray.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>
#include <vector>

#include "optics/paraxial.h"

namespace stray::optics {
namespace {

// Distance along the ray to the surface (local frame, vertex at the origin), or none.
std::optional<double> intersect(const Surface& s, const Eigen::Vector3d& origin, const Eigen::Vector3d& d) {
  // Move to the vertex's tangent plane first: from there the hit on the branch through the vertex
  // is the root of smaller magnitude (Spencer & Murty).
  const double t0 = d.z() != 0.0 ? -origin.z() / d.z() : 0.0;
  const Eigen::Vector3d p = origin + t0 * d;
  // Conic: c (x² + y² + (1+k) z²) − 2 z = 0, i.e. A t² + 2 B t + C = 0, whose smaller root is
  // C / q with q = −B − sign(B) √(B² − A C) (it tends to −p_z/d_z as c → 0).
  const double c = s.curvature_per_m, kk = 1.0 + s.conic;
  const double a = c * (d.x() * d.x() + d.y() * d.y() + kk * d.z() * d.z());
  const double b = c * (p.x() * d.x() + p.y() * d.y() + kk * p.z() * d.z()) - d.z();
  const double cc = c * (p.x() * p.x() + p.y() * p.y() + kk * p.z() * p.z()) - 2.0 * p.z();
  const double disc = b * b - a * cc;
  if (disc < 0.0) return std::nullopt;
  const double q = -b - std::copysign(std::sqrt(disc), b);
  if (q == 0.0) return cc == 0.0 ? std::optional<double>(t0) : std::nullopt;
  double t = t0 + cc / q;
  if (s.aspheric.empty()) return t;
  // Even asphere: Newton on f(t) = z(t) − sag(r(t)) from the conic's hit.
  for (int iteration = 0; iteration < 50; ++iteration) {
    const Eigen::Vector3d at = origin + t * d;
    const double r = std::hypot(at.x(), at.y());
    const double sag = s.sag_m(r), slope = s.sag_slope(r);
    if (!std::isfinite(sag) || !std::isfinite(slope)) return std::nullopt;
    const double f = at.z() - sag;
    const double df = d.z() - (r > 0.0 ? slope * (at.x() * d.x() + at.y() * d.y()) / r : 0.0);
    if (df == 0.0) return std::nullopt;
    const double step = f / df;
    t -= step;
    if (std::abs(step) < 1e-13 * (1.0 + std::abs(t))) return t;
  }
  return std::nullopt;  // no convergence: treated as a miss
}

// Unit normal of z = sag(r) at a local point (+z at the vertex).
Eigen::Vector3d normal_at(const Surface& s, const Eigen::Vector3d& q) {
  const double r = std::hypot(q.x(), q.y());
  if (r == 0.0) return Eigen::Vector3d::UnitZ();
  const double slope = s.sag_slope(r);
  return Eigen::Vector3d(-slope * q.x() / r, -slope * q.y() / r, 1.0).normalized();
}

}  // namespace

RealRayResult trace_real_ray(const Prescription& lens, double wavelength_m, const Eigen::Vector3d& origin_m,
                             const Eigen::Vector3d& direction, double image_z_m,
                             std::vector<Eigen::Vector3d>* path) {
  RealRayResult out;
  Eigen::Vector3d o = origin_m, d = direction.normalized();
  if (path) path->push_back(o);
  for (std::size_t i = 0; i < lens.surfaces.size(); ++i) {
    const Surface& s = lens.surfaces[i];
    const Eigen::Vector3d vertex(0.0, 0.0, lens.vertex_z_m(i));
    out.surface = i;
    const auto t = intersect(s, o - vertex, d);
    const Eigen::Vector3d q = t ? Eigen::Vector3d(o - vertex + *t * d) : Eigen::Vector3d::Zero();
    const double r = std::hypot(q.x(), q.y());
    if (!t || !std::isfinite(s.sag_m(r))) {
      out.fate = RayFate::missed;
      out.position_m = o, out.direction = d;
      return out;
    }
    o = vertex + q;
    if (path) path->push_back(o);
    if (s.semi_diameter_m && r > *s.semi_diameter_m) {
      out.fate = RayFate::vignetted;
      out.position_m = o, out.direction = d;
      return out;
    }
    // Snell's law in vector form, the normal turned against the ray: cos_i = −N·d ≥ 0.
    Eigen::Vector3d normal = normal_at(s, q);
    if (normal.dot(d) > 0.0) normal = -normal;
    const double cos_i = -normal.dot(d);
    if (s.material.kind == MaterialKind::mirror) {
      d = (d + 2.0 * cos_i * normal).normalized();
      continue;
    }
    const double mu = lens.index_before(i, wavelength_m) / lens.index_after(i, wavelength_m);
    const double k = 1.0 - mu * mu * (1.0 - cos_i * cos_i);
    if (k < 0.0) {
      out.fate = RayFate::total_internal_reflection;
      out.position_m = o, out.direction = d;
      return out;
    }
    d = (mu * d + (mu * cos_i - std::sqrt(k)) * normal).normalized();
  }
  out.surface = lens.surfaces.size();
  if (d.z() == 0.0) {
    out.fate = RayFate::missed;
    out.position_m = o, out.direction = d;
    return out;
  }
  out.position_m = o + (image_z_m - o.z()) / d.z() * d;
  out.direction = d;
  out.fate = RayFate::arrived;
  if (path) path->push_back(out.position_m);
  return out;
}

Eigen::Vector3d collimated_ray_origin(const Prescription& lens, double field_angle_rad, double pupil_x_m,
                                      double pupil_y_m, double z_pupil_m) {
  const Eigen::Vector3d d(0.0, std::sin(field_angle_rad), std::cos(field_angle_rad));
  // Start well in front of the first surface (past the deepest a sphere of its radius can reach).
  const double c1 = lens.surfaces.front().curvature_per_m;
  const double z_start = std::min(0.0, z_pupil_m) - 0.01 - (c1 != 0.0 ? 2.0 / std::abs(c1) : 0.0);
  const Eigen::Vector3d at_pupil(pupil_x_m, pupil_y_m, z_pupil_m);
  return at_pupil + (z_start - z_pupil_m) / d.z() * d;
}

PupilRays trace_pupil_rays(const Prescription& lens, double wavelength_m, double field_angle_rad, int rings) {
  const ParaxialResult paraxial = analyse_paraxial(lens, wavelength_m);
  const double pupil_radius = 0.5 * paraxial.entrance_pupil_diameter_m;
  const double z_pupil = paraxial.entrance_pupil_z_m;
  const Eigen::Vector3d d(0.0, std::sin(field_angle_rad), std::cos(field_angle_rad));
  PupilRays out;
  out.image_z_m = paraxial.paraxial_image_z_m;
  rings = std::max(rings, 1);
  for (int k = 0; k < rings; ++k) {
    const double rho = pupil_radius * std::sqrt((k + 0.5) / rings);
    const int spokes = 6 * k + 6;
    const double weight = 1.0 / (static_cast<double>(rings) * spokes);
    for (int m = 0; m < spokes; ++m) {
      const double phi = 2.0 * std::numbers::pi * (m + 0.5) / spokes;
      const Eigen::Vector3d origin =
          collimated_ray_origin(lens, field_angle_rad, rho * std::cos(phi), rho * std::sin(phi), z_pupil);
      out.rays.push_back({weight, trace_real_ray(lens, wavelength_m, origin, d, out.image_z_m)});
    }
  }
  return out;
}

SpotResult real_ray_spot_rms(const Prescription& lens, double wavelength_m, double field_angle_rad, int rings) {
  const PupilRays bundle = trace_pupil_rays(lens, wavelength_m, field_angle_rad, rings);
  SpotResult spot;
  spot.image_z_m = bundle.image_z_m;
  struct Hit {
    double weight, x, y;
  };
  std::vector<Hit> hits;
  for (const PupilRay& p : bundle.rays) {
    ++spot.rays;
    switch (p.ray.fate) {
      case RayFate::arrived:
        ++spot.arrived;
        spot.transmitted_fraction += p.weight;
        hits.push_back({p.weight, p.ray.position_m.x(), p.ray.position_m.y()});
        break;
      case RayFate::vignetted: ++spot.vignetted; break;
      case RayFate::total_internal_reflection: ++spot.total_internal_reflection; break;
      case RayFate::missed: ++spot.missed; break;
    }
  }
  if (hits.empty()) return spot;
  double sw = 0.0, sx = 0.0, sy = 0.0;
  for (const Hit& h : hits) sw += h.weight, sx += h.weight * h.x, sy += h.weight * h.y;
  const double cx = sx / sw, cy = sy / sw;
  double s2 = 0.0;
  for (const Hit& h : hits) s2 += h.weight * ((h.x - cx) * (h.x - cx) + (h.y - cy) * (h.y - cy));
  spot.rms_radius_m = std::sqrt(s2 / sw);
  spot.centroid_y_m = cy;
  return spot;
}

}  // namespace stray::optics
