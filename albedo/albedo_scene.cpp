#include "albedo/albedo_scene.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

#include "core/error.h"
#include "core/units.h"

namespace stray::albedo {
namespace {

Eigen::Vector3d any_perpendicular(const Eigen::Vector3d& v) {
  const Eigen::Vector3d trial = std::abs(v.z()) < 0.9 ? Eigen::Vector3d(0, 0, 1) : Eigen::Vector3d(1, 0, 0);
  return (trial - trial.dot(v) * v).normalized();
}

// Rotation whose columns are the orthonormal triad (a, a×b/|a×b|, a × that).
Eigen::Matrix3d triad(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  Eigen::Matrix3d m;
  const Eigen::Vector3d t1 = a.normalized();
  const Eigen::Vector3d t2 = t1.cross(b).normalized();
  m.col(0) = t1;
  m.col(1) = t2;
  m.col(2) = t1.cross(t2);
  return m;
}

}  // namespace

void AlbedoScene::validate(const char* what) const {
  if (!(earth_radius_m > 0.0) || !std::isfinite(earth_radius_m))
    throw_input_error("{}: Earth radius must be positive", what);
  if (!satellite_m.allFinite() || !(satellite_m.norm() > earth_radius_m))
    throw_input_error("{}: the satellite must be above the Earth's surface (|G| = {} km, R = {} km)", what,
                      satellite_m.norm() / 1e3, earth_radius_m / 1e3);
  if (!sun_dir.allFinite() || std::abs(sun_dir.norm() - 1.0) > 1e-9)
    throw_input_error("{}: the Sun direction must be a unit vector", what);
  if (!boresight.allFinite() || std::abs(boresight.norm() - 1.0) > 1e-9)
    throw_input_error("{}: the boresight must be a unit vector", what);
  if (!(solar_irradiance_w_m2 >= 0.0) || !std::isfinite(solar_irradiance_w_m2))
    throw_input_error("{}: the solar irradiance must be finite and non-negative", what);
}

Eigen::Vector3d direction_of_lat_lon(double lat_rad, double lon_rad) {
  return {std::cos(lat_rad) * std::cos(lon_rad), std::cos(lat_rad) * std::sin(lon_rad), std::sin(lat_rad)};
}

void lat_lon_of_direction(const Eigen::Vector3d& d, double* lat_rad, double* lon_rad) {
  const Eigen::Vector3d u = d.normalized();
  *lat_rad = std::asin(std::clamp(u.z(), -1.0, 1.0));
  *lon_rad = std::atan2(u.y(), u.x());
}

Eigen::Vector3d default_psi_reference(const Eigen::Vector3d& satellite_m, const Eigen::Vector3d& boresight) {
  const Eigen::Vector3d b = boresight.normalized();
  Eigen::Vector3d down = -satellite_m.normalized();
  Eigen::Vector3d ref = down - down.dot(b) * b;
  if (ref.norm() > 1e-9) return ref.normalized();
  // Nadir or zenith boresight: use frame Z, else frame X.
  for (const Eigen::Vector3d& trial : {Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(1, 0, 0)}) {
    ref = trial - trial.dot(b) * b;
    if (ref.norm() > 1e-6) return ref.normalized();
  }
  return any_perpendicular(b);
}

AlbedoScene orbit_frame_scene(double earth_radius_m, double altitude_m, double elevation_rad,
                              double sun_theta_rad, double sun_phi_rad, const MapPlacement& placement,
                              double solar_irradiance_w_m2) {
  AlbedoScene s;
  s.earth_radius_m = earth_radius_m;
  s.satellite_m = Eigen::Vector3d(earth_radius_m + altitude_m, 0, 0);
  const double phi0 = kPi / 2 + elevation_rad;  // Φ0 = 90° + φ
  s.boresight = Eigen::Vector3d(-std::cos(phi0), 0, std::sin(phi0));
  s.sun_dir = direction_of_lat_lon(sun_phi_rad, sun_theta_rad);
  s.psi_reference = default_psi_reference(s.satellite_m, s.boresight);
  s.solar_irradiance_w_m2 = solar_irradiance_w_m2;

  const Eigen::Vector3d subsat = direction_of_lat_lon(placement.subsatellite_lat_rad, placement.subsatellite_lon_rad);
  const Eigen::Vector3d x_axis(1, 0, 0);
  if (placement.subsolar_lat_rad && placement.subsolar_lon_rad) {
    const Eigen::Vector3d subsolar = direction_of_lat_lon(*placement.subsolar_lat_rad, *placement.subsolar_lon_rad);
    const double angle_map = std::acos(std::clamp(subsat.dot(subsolar), -1.0, 1.0));
    const double angle_frame = std::acos(std::clamp(x_axis.dot(s.sun_dir), -1.0, 1.0));
    if (std::abs(angle_map - angle_frame) > deg_to_rad(0.01))
      throw_input_error("--subsolar-deg: the sub-solar point is {:.3f}° from the sub-satellite point, but "
                        "--sun-deg puts the Sun {:.3f}° from it", rad_to_deg(angle_map), rad_to_deg(angle_frame));
    if (angle_frame > 1e-9 && kPi - angle_frame > 1e-9) {
      s.earth_from_frame = triad(subsat, subsolar) * triad(x_axis, s.sun_dir).transpose();
      return s;
    }
  }
  const Eigen::Vector3d north(-std::sin(placement.subsatellite_lat_rad) * std::cos(placement.subsatellite_lon_rad),
                              -std::sin(placement.subsatellite_lat_rad) * std::sin(placement.subsatellite_lon_rad),
                              std::cos(placement.subsatellite_lat_rad));
  const Eigen::Vector3d east(-std::sin(placement.subsatellite_lon_rad), std::cos(placement.subsatellite_lon_rad), 0);
  const Eigen::Vector3d z_e = std::cos(placement.heading_rad) * north + std::sin(placement.heading_rad) * east;
  s.earth_from_frame.col(0) = subsat;
  s.earth_from_frame.col(1) = z_e.cross(subsat);
  s.earth_from_frame.col(2) = z_e;
  return s;
}

AlbedoScene vector_scene(const Eigen::Vector3d& satellite_m, const Eigen::Vector3d& sun_dir,
                         const Eigen::Vector3d& boresight, double earth_radius_m, double solar_irradiance_w_m2) {
  AlbedoScene s;
  s.earth_radius_m = earth_radius_m;
  s.satellite_m = satellite_m;
  s.sun_dir = sun_dir.normalized();
  s.boresight = boresight.normalized();
  s.psi_reference = default_psi_reference(satellite_m, s.boresight);
  s.earth_from_frame = Eigen::Matrix3d::Identity();
  s.solar_irradiance_w_m2 = solar_irradiance_w_m2;
  return s;
}

AlbedoScene rotated(const AlbedoScene& scene, const Eigen::Matrix3d& rotation) {
  AlbedoScene s = scene;
  s.satellite_m = rotation * scene.satellite_m;
  s.sun_dir = rotation * scene.sun_dir;
  s.boresight = rotation * scene.boresight;
  s.psi_reference = rotation * scene.psi_reference;
  s.earth_from_frame = scene.earth_from_frame * rotation.transpose();
  return s;
}

SunView sun_view(const AlbedoScene& scene) {
  SunView v;
  const double c = std::clamp(scene.boresight.dot(scene.sun_dir), -1.0, 1.0);
  v.off_axis_rad = std::acos(c);
  v.in_front = c > 0.0;
  const Eigen::Vector3d y_ref = scene.boresight.cross(scene.psi_reference);
  v.psi_rad = std::atan2(scene.sun_dir.dot(y_ref), scene.sun_dir.dot(scene.psi_reference));
  if (v.psi_rad < 0) v.psi_rad += 2 * kPi;
  // The ray G + t ŝ (t > 0) meets the sphere when it heads towards the Earth (G·ŝ < 0) and passes
  // closer than R to the centre.
  const double along = scene.satellite_m.dot(scene.sun_dir);
  const double closest2 = scene.satellite_m.squaredNorm() - along * along;
  v.blocked_by_earth = along < 0.0 && closest2 < scene.earth_radius_m * scene.earth_radius_m;
  return v;
}

}  // namespace stray::albedo
