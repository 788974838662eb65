// The ground geometry of one albedo case (albedo/case_geometry.h): the sub-satellite and sub-solar
// points are the Earth-fixed directions of G and ŝ; the visible cap has the half-angle
// acos(R/(R+H)); the entrance plane n1·(P − G) = 0 meets the sphere in the circle about n1 of
// angular radius acos(n1·G/R) only when |n1·G| < R (so not for a nadir boresight, and at 90° for a
// horizontal one); every point of circle_on_sphere lies at its radius from the centre.
#include "albedo/case_geometry.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "albedo/albedo_scene.h"
#include "core/units.h"

namespace stray::albedo {
namespace {

constexpr double kR = kEarthRadiusM;

TEST(CaseGeometry, NadirBoresightSunOverhead) {
  const double h = 700e3;
  const AlbedoScene s = vector_scene(Eigen::Vector3d(kR + h, 0, 0), Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(-1, 0, 0));
  const CaseGeometry g = case_geometry(s);
  EXPECT_NEAR(g.subsatellite_deg.lat, 0.0, 1e-12);
  EXPECT_NEAR(g.subsatellite_deg.lon, 0.0, 1e-12);
  EXPECT_NEAR(g.subsolar_deg.lat, 0.0, 1e-12);
  EXPECT_NEAR(g.subsolar_deg.lon, 0.0, 1e-12);
  EXPECT_NEAR(g.cap_half_angle_rad, std::acos(kR / (kR + h)), 1e-12);
  EXPECT_FALSE(g.plane_meets_earth);  // |n1·G| = R + H > R
  EXPECT_EQ(g.plane_radius_rad, 0.0);
}

TEST(CaseGeometry, HorizontalBoresightPlaneIsAGreatCircle) {
  // Satellite over 0°N 90°E looking north: n1·G = 0, the plane cuts the Earth through its centre.
  const AlbedoScene s =
      vector_scene(Eigen::Vector3d(0, kR + 600e3, 0), Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, 0, 1));
  const CaseGeometry g = case_geometry(s);
  EXPECT_NEAR(g.subsatellite_deg.lon, 90.0, 1e-9);
  EXPECT_NEAR(g.subsolar_deg.lon, 0.0, 1e-9);
  ASSERT_TRUE(g.plane_meets_earth);
  EXPECT_NEAR(g.plane_radius_rad, kPi / 2, 1e-12);
  EXPECT_NEAR(g.plane_centre_deg.lat, 90.0, 1e-9);
}

TEST(CaseGeometry, OrbitFramePlacementPutsTheSubSatellitePoint) {
  MapPlacement place;
  place.subsatellite_lat_rad = deg_to_rad(20);
  place.subsatellite_lon_rad = deg_to_rad(-40);
  place.heading_rad = deg_to_rad(10);
  const AlbedoScene s = orbit_frame_scene(kR, 700e3, deg_to_rad(30), deg_to_rad(60), deg_to_rad(25), place);
  const CaseGeometry g = case_geometry(s);
  EXPECT_NEAR(g.subsatellite_deg.lat, 20.0, 1e-9);
  EXPECT_NEAR(g.subsatellite_deg.lon, -40.0, 1e-9);
  // The Sun direction keeps its angle to the zenith: cos = cos Φ_sun cos θ_sun in the orbit frame.
  EXPECT_NEAR(g.subsolar.dot(g.subsatellite), std::cos(deg_to_rad(25)) * std::cos(deg_to_rad(60)), 1e-12);
  // Boresight elevation φ = 30° above the horizontal: its angle to the zenith is 60°.
  EXPECT_NEAR(g.plane_centre.dot(g.subsatellite), std::cos(deg_to_rad(60)), 1e-12);
}

TEST(CaseGeometry, CircleOnSphereKeepsItsRadius) {
  const Eigen::Vector3d centre = direction_of_lat_lon(deg_to_rad(35), deg_to_rad(120));
  const double radius = deg_to_rad(25);
  const std::vector<LatLonDeg> pts = circle_on_sphere(centre, radius, 90);
  ASSERT_EQ(pts.size(), 91u);
  EXPECT_NEAR(pts.front().lat, pts.back().lat, 1e-9);
  EXPECT_NEAR(pts.front().lon, pts.back().lon, 1e-9);
  for (const LatLonDeg& p : pts) {
    const Eigen::Vector3d d = direction_of_lat_lon(deg_to_rad(p.lat), deg_to_rad(p.lon));
    EXPECT_NEAR(std::acos(std::clamp(d.dot(centre), -1.0, 1.0)), radius, 1e-9);
  }
  // Near a pole the helper axis changes; the circle is still right.
  for (const LatLonDeg& p : circle_on_sphere(Eigen::Vector3d(0, 0, 1), deg_to_rad(10)))
    EXPECT_NEAR(p.lat, 80.0, 1e-9);
}

}  // namespace
}  // namespace stray::albedo
