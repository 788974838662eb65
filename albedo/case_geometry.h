#pragma once
// The geometry of the entrance-irradiance integral of one albedo case on the ground, in
// Earth-fixed coordinates (mapped from the case's frame F with its earth_from_frame rotation,
// albedo/albedo_scene.h): the sub-satellite and sub-solar points, the visible cap (Ω2, half-angle
// acos(R/(R+H)) about the sub-satellite point), the terminator (Ω3's edge, 90° from the sub-solar
// point) and the edge of the entrance plane's half-space (Ω1) where it meets the sphere.
#include <vector>

#include <Eigen/Core>

#include "albedo/albedo_scene.h"

namespace stray::albedo {

struct LatLonDeg {
  double lat = 0, lon = 0;  // degrees
};

// Latitude and longitude in degrees of an Earth-fixed direction.
LatLonDeg lat_lon_deg(const Eigen::Vector3d& earth_fixed);

// The circle of angular radius `radius_rad` about the Earth-fixed direction `centre`, as
// `segments` + 1 points (the first repeated at the end), for an equirectangular overlay.
std::vector<LatLonDeg> circle_on_sphere(const Eigen::Vector3d& centre, double radius_rad, int segments = 720);

struct CaseGeometry {
  Eigen::Vector3d subsatellite{1, 0, 0};   // Earth-fixed unit vectors
  Eigen::Vector3d subsolar{1, 0, 0};
  Eigen::Vector3d plane_centre{1, 0, 0};   // the boresight n1, Earth-fixed
  double cap_half_angle_rad = 0.0;         // acos(R/(R+H))
  // Ω1 on the ground: the plane n1·(P − G) = 0 meets the sphere in the circle about n1 of angular
  // radius acos(n1·G / R) (when |n1·G| < R); points with n1·P > n1·G are in front of the entrance.
  bool plane_meets_earth = false;
  double plane_radius_rad = 0.0;           // 0 when the plane misses the Earth
  LatLonDeg subsatellite_deg, subsolar_deg, plane_centre_deg;
};

CaseGeometry case_geometry(const AlbedoScene& scene);

}  // namespace stray::albedo
