#include "raytrace/dielectric_interface.h"

#include <algorithm>
#include <cmath>

namespace stray::raytrace {

double fresnel_reflectance(double cos_i, double n1, double n2) {
  cos_i = std::clamp(cos_i, 0.0, 1.0);
  const double eta = n1 / n2;
  const double sin2_t = eta * eta * (1.0 - cos_i * cos_i);
  if (sin2_t >= 1.0) return 1.0;
  const double cos_t = std::sqrt(1.0 - sin2_t);
  const double rs = (n1 * cos_i - n2 * cos_t) / (n1 * cos_i + n2 * cos_t);
  const double rp = (n2 * cos_i - n1 * cos_t) / (n2 * cos_i + n1 * cos_t);
  return 0.5 * (rs * rs + rp * rp);
}

bool refract(const Eigen::Vector3d& d, const Eigen::Vector3d& n, double eta, Eigen::Vector3d& out) {
  const double cos_i = -d.dot(n);
  const double sin2_t = eta * eta * (1.0 - cos_i * cos_i);
  if (sin2_t >= 1.0) return false;
  const double cos_t = std::sqrt(1.0 - sin2_t);
  out = (eta * d + (eta * cos_i - cos_t) * n).normalized();
  return true;
}

InterfaceFork fork_interface(const Eigen::Vector3d& d, const Eigen::Vector3d& normal_up, double index_above,
                             double index_below, double coating_reflectance) {
  // Orient the normal against the light: coming from above (d·n_up < 0) the light is in the
  // medium above and enters the one below.
  const bool from_above = d.dot(normal_up) < 0.0;
  const Eigen::Vector3d n = from_above ? normal_up : Eigen::Vector3d(-normal_up);
  const double n1 = from_above ? index_above : index_below;
  const double n2 = from_above ? index_below : index_above;
  const double cos_i = std::min(1.0, -d.dot(n));
  InterfaceFork f;
  f.reflected = reflect(d, n).normalized();
  if (!refract(d, n, n1 / n2, f.transmitted)) {
    f.total_internal = true;
    f.reflectance = 1.0;
  } else {
    f.reflectance = coating_reflectance >= 0.0 ? coating_reflectance : fresnel_reflectance(cos_i, n1, n2);
  }
  return f;
}

InterfaceEvent sample_interface(const Eigen::Vector3d& d, const Eigen::Vector3d& normal_up, double index_above,
                                double index_below, double coating_reflectance, Rng& rng) {
  const InterfaceFork f = fork_interface(d, normal_up, index_above, index_below, coating_reflectance);
  InterfaceEvent e;
  e.total_internal = f.total_internal;
  e.reflectance = f.reflectance;
  const double u = rng.uniform();  // drawn under total internal reflection too: one draw per event
  e.reflected = f.total_internal || u < f.reflectance;
  e.direction = e.reflected ? f.reflected : f.transmitted;
  return e;
}

}  // namespace stray::raytrace
