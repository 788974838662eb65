#include "albedo/case_geometry.h"

#include <cmath>

#include "albedo/entrance_irradiance.h"
#include "core/units.h"

namespace stray::albedo {

LatLonDeg lat_lon_deg(const Eigen::Vector3d& earth_fixed) {
  double lat = 0, lon = 0;
  lat_lon_of_direction(earth_fixed, &lat, &lon);
  return {rad_to_deg(lat), rad_to_deg(lon)};
}

std::vector<LatLonDeg> circle_on_sphere(const Eigen::Vector3d& centre, double radius_rad, int segments) {
  const Eigen::Vector3d c = centre.normalized();
  const Eigen::Vector3d helper = std::abs(c.z()) < 0.9 ? Eigen::Vector3d(0, 0, 1) : Eigen::Vector3d(1, 0, 0);
  const Eigen::Vector3d u = c.cross(helper).normalized(), v = c.cross(u);
  std::vector<LatLonDeg> pts;
  for (int i = 0; i <= segments; ++i) {
    const double b = 2 * kPi * i / segments;
    pts.push_back(lat_lon_deg(std::cos(radius_rad) * c + std::sin(radius_rad) * (std::cos(b) * u + std::sin(b) * v)));
  }
  return pts;
}

CaseGeometry case_geometry(const AlbedoScene& scene) {
  CaseGeometry g;
  const Eigen::Matrix3d& earth_from_frame = scene.earth_from_frame;
  const double R = scene.earth_radius_m, distance = scene.satellite_m.norm();
  g.subsatellite = earth_from_frame * scene.satellite_m.normalized();
  g.subsolar = earth_from_frame * scene.sun_dir;
  g.cap_half_angle_rad = visible_cap_half_angle_rad(R, distance);
  const double n1_dot_g = scene.boresight.dot(scene.satellite_m);
  g.plane_meets_earth = std::abs(n1_dot_g) < R;
  g.plane_radius_rad = g.plane_meets_earth ? std::acos(n1_dot_g / R) : 0.0;
  g.plane_centre = earth_from_frame * scene.boresight;
  g.subsatellite_deg = lat_lon_deg(g.subsatellite);
  g.subsolar_deg = lat_lon_deg(g.subsolar);
  g.plane_centre_deg = lat_lon_deg(g.plane_centre);
  return g;
}

}  // namespace stray::albedo
