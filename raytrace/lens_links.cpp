#include "raytrace/lens_links.h"

#include <cmath>

#include "core/units.h"
#include "raytrace/optical_surface.h"

namespace stray::raytrace {

bool inside_lens(const Receiver& r, const Eigen::Vector3d& p) {
  return p.z() < r.lens().inner_top_z_m && p.z() > r.lens().detector_z_m;
}

DetectorLink sample_detector(const Receiver& r, const Eigen::Vector3d& p, Rng& rng) {
  DetectorLink link;
  const Eigen::Vector2d m = r.mask().sample_uniform(rng.uniform(), rng.uniform());
  link.target = Eigen::Vector3d(m.x(), m.y(), r.lens().detector_z_m);
  const Eigen::Vector3d v = link.target - p;
  link.distance_m = v.norm();
  link.direction = v / link.distance_m;
  const double cos_d = -link.direction.z();
  if (!(cos_d > 0)) return link;
  link.factor = cos_d * r.mask().area_m2() / (link.distance_m * link.distance_m);
  link.valid = true;
  return link;
}

double detector_pdf(const Receiver& r, const Eigen::Vector3d& p, const Eigen::Vector3d& d) {
  if (!(d.z() < 0)) return 0.0;
  const double t = (p.z() - r.lens().detector_z_m) / (-d.z());
  const Eigen::Vector3d y = p + t * d;
  if (!r.mask().transmits(y.x(), y.y())) return 0.0;
  return t * t / (-d.z() * r.mask().area_m2());
}

EntranceLink sample_entrance(const Scene& scene, const Eigen::Vector3d& p, Rng& rng) {
  EntranceLink link;
  const OpticalSurface& s = *scene.optical(entrance_part(scene));
  const double a = s.radius_m;
  const double r = a * std::sqrt(rng.uniform()), phi = 2 * kPi * rng.uniform();
  const double x = r * std::cos(phi), y = r * std::sin(phi);
  const double z = s.z_at(r);
  if (!std::isfinite(z)) return link;
  const Eigen::Vector3d target(x, y, z);
  const Eigen::Vector3d v = target - p;
  link.distance_m = v.norm();
  link.direction = v / link.distance_m;
  const Eigen::Vector3d n = s.normal_up(target);
  const double cos_y = -link.direction.dot(n);
  if (!(cos_y > 0)) return link;  // the surface must be met from above (the object side)
  // The caller accepts the connection only where its ray first meets anything at the target (a
  // ray can cross a cap twice): the density is then that of the first crossing, as entrance_pdf.
  link.factor = cos_y * kPi * a * a / (std::abs(n.z()) * link.distance_m * link.distance_m);
  link.valid = true;
  return link;
}

double entrance_pdf(const Scene& scene, const Eigen::Vector3d& p, const Eigen::Vector3d& d, double t) {
  const OpticalSurface& s = *scene.optical(entrance_part(scene));
  const Eigen::Vector3d y = p + t * d;
  const Eigen::Vector3d n = s.normal_up(y);
  const double cos_y = -d.dot(n);
  if (!(cos_y > 0)) return 0.0;
  return t * t * std::abs(n.z()) / (cos_y * kPi * s.radius_m * s.radius_m);
}

}  // namespace stray::raytrace
