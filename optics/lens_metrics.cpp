#include "optics/lens_metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "optics/paraxial.h"
#include "optics/real_ray.h"

namespace stray::optics {

BestFocus best_focus(const Prescription& lens, double wavelength_m, double field_angle_rad, int rings) {
  const PupilRays bundle = trace_pupil_rays(lens, wavelength_m, field_angle_rad, rings);
  BestFocus out;
  out.paraxial_image_z_m = bundle.image_z_m;
  // Weighted means of x, y, a = dx/dz, b = dy/dz and their second moments.
  double w = 0, mx = 0, my = 0, ma = 0, mb = 0;
  for (const PupilRay& p : bundle.rays) {
    if (p.ray.fate != RayFate::arrived || p.ray.direction.z() == 0.0) continue;
    const double a = p.ray.direction.x() / p.ray.direction.z(), b = p.ray.direction.y() / p.ray.direction.z();
    w += p.weight;
    mx += p.weight * p.ray.position_m.x(), my += p.weight * p.ray.position_m.y();
    ma += p.weight * a, mb += p.weight * b;
  }
  if (w == 0.0) return out;
  mx /= w, my /= w, ma /= w, mb /= w;
  double v0 = 0, c = 0, d = 0;
  for (const PupilRay& p : bundle.rays) {
    if (p.ray.fate != RayFate::arrived || p.ray.direction.z() == 0.0) continue;
    const double dx = p.ray.position_m.x() - mx, dy = p.ray.position_m.y() - my;
    const double da = p.ray.direction.x() / p.ray.direction.z() - ma, db = p.ray.direction.y() / p.ray.direction.z() - mb;
    v0 += p.weight * (dx * dx + dy * dy);
    c += p.weight * (dx * da + dy * db);
    d += p.weight * (da * da + db * db);
  }
  v0 /= w, c /= w, d /= w;
  out.paraxial_rms_radius_m = std::sqrt(v0);
  out.shift_m = d > 0.0 ? -c / d : 0.0;
  out.rms_radius_m = std::sqrt(std::max(0.0, v0 + 2.0 * out.shift_m * c + out.shift_m * out.shift_m * d));
  return out;
}

FieldPoint field_point(const Prescription& lens, double wavelength_m, double field_angle_rad) {
  const ParaxialResult paraxial = analyse_paraxial(lens, wavelength_m);
  FieldPoint out;
  out.angle_rad = field_angle_rad;
  out.paraxial_height_m = paraxial.efl_m * std::tan(field_angle_rad);
  const Eigen::Vector3d d(0.0, std::sin(field_angle_rad), std::cos(field_angle_rad));
  const Eigen::Vector3d origin = collimated_ray_origin(lens, field_angle_rad, 0.0, 0.0, paraxial.entrance_pupil_z_m);
  const RealRayResult chief = trace_real_ray(lens, wavelength_m, origin, d, paraxial.paraxial_image_z_m);
  out.chief_ray_height_m = chief.fate == RayFate::arrived ? chief.position_m.y() : std::numeric_limits<double>::quiet_NaN();
  out.distortion = out.paraxial_height_m != 0.0 ? (out.chief_ray_height_m - out.paraxial_height_m) / out.paraxial_height_m
                                                : 0.0;
  return out;
}

double vignetted_fraction(const Prescription& lens, double wavelength_m, double field_angle_rad, int rings) {
  const PupilRays bundle = trace_pupil_rays(lens, wavelength_m, field_angle_rad, rings);
  double lost = 0.0;
  for (const PupilRay& p : bundle.rays)
    if (p.ray.fate != RayFate::arrived) lost += p.weight;
  return lost;
}

}  // namespace stray::optics
