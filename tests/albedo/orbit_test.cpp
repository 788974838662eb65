// Orbit sweep and the low-precision solar ephemeris.
// Ephemeris checks: J2000.0 is JD 2451545.0 and GMST(J2000.0) = 280.46061837°; the Sun's
// declination is ≈ 0 at the March equinox (2005-03-20 12:33 UTC) and ≈ +23.44° at the June
// solstice (2005-06-21 06:46 UTC), to the 0.01° accuracy of the formulae (plus the minute rounding
// of those instants: the declination moves 0.4°/day at the equinox).
// Orbit checks: an equatorial orbit with the Sun fixed on the ECI x axis, starting at the
// sub-solar point: sample 0 is the orbit-frame case of docs/model.md §2 with the Sun at (0°, 0°) and
// the boresight along the velocity tilted up by φ, so it must give the same E_G as
// orbit_frame_scene(); half an orbit later the satellite is behind the Earth (eclipse).
#include <gtest/gtest.h>

#include <cmath>

#include "albedo/orbit.h"
#include "albedo/solar_ephemeris.h"
#include "core/error.h"
#include "core/units.h"

namespace stray::albedo {
namespace {

TEST(SolarEphemeris, ReferenceEpochsAndSeasons) {
  EXPECT_DOUBLE_EQ(julian_date(2000, 1, 1, 12), 2451545.0);
  EXPECT_NEAR(rad_to_deg(gmst_rad(2451545.0)), 280.46061837, 1e-9);
  auto dec = [](double jd) { return rad_to_deg(std::asin(sun_position(jd).direction_eci.z())); };
  EXPECT_NEAR(dec(julian_date(2005, 3, 20, 12, 33)), 0.0, 0.02);
  EXPECT_NEAR(dec(julian_date(2005, 6, 21, 6, 46)), 23.44, 0.02);
  EXPECT_NEAR(dec(julian_date(2005, 12, 21, 18, 35)), -23.44, 0.02);
  EXPECT_NEAR(sun_position(julian_date(2005, 1, 3)).distance_au, 0.9833, 1e-3);  // perihelion
  EXPECT_DOUBLE_EQ(parse_utc_date("2000-01-01T12:00", "--date"), 2451545.0);
  EXPECT_THROW(parse_utc_date("2000-13-01", "--date"), InputError);
  EXPECT_THROW(parse_utc_date("yesterday", "--date"), InputError);
}

TEST(OrbitSweep, MatchesTheOrbitFrameCaseAndFindsTheEclipse) {
  OrbitSweepSettings s;
  s.orbit.altitude_m = 600e3;
  s.orbit.inclination_rad = 0.0;
  s.attitude.elevation_rad = deg_to_rad(22.5);
  s.sun_dir_eci = Eigen::Vector3d(1, 0, 0);
  s.samples = 8;
  s.integration.step_rad = deg_to_rad(0.25);
  const ReflectanceGrid grid = ReflectanceGrid::constant(0.3);
  const auto series = sweep_orbit(grid, s);
  ASSERT_EQ(series.size(), 8u);
  const AlbedoScene ref = orbit_frame_scene(kEarthRadiusM, 600e3, deg_to_rad(22.5), 0.0, 0.0, {});
  const double e_ref = entrance_irradiance(ref, grid, s.integration).entrance_irradiance_w_m2;
  EXPECT_NEAR(series[0].entrance_w_m2 / e_ref, 1.0, 1e-9);
  EXPECT_NEAR(rad_to_deg(series[0].sun_off_axis_rad), 90.0 - 22.5, 1e-6);
  EXPECT_FALSE(series[0].eclipse);
  EXPECT_TRUE(series[4].eclipse);
  EXPECT_NEAR(series[4].time_s, orbit_period_s(kEarthRadiusM + 600e3) / 2, 1e-9);
  EXPECT_NEAR(orbit_period_s(kEarthRadiusM + 600e3), 5801.0, 5.0);  // ≈ 96.7 min at 600 km
  // Facing away from the Sun over the night side, the albedo falls.
  EXPECT_LT(series[4].entrance_w_m2, 0.05 * series[0].entrance_w_m2);
}

// Spin-stabilised: the boresight sweeps the great circle at 90° from the Sun; the mean is below
// the maximum, and the sweep is symmetric in time about the sub-solar point of an equatorial orbit.
TEST(OrbitSweep, SpinAttitudeMeanAndMax) {
  OrbitSweepSettings s;
  s.orbit.altitude_m = 700e3;
  s.attitude.mode = AttitudeMode::spin;
  s.attitude.spin_phases = 8;
  s.samples = 6;
  s.integration.step_rad = deg_to_rad(0.5);
  const auto series = sweep_orbit(ReflectanceGrid::constant(0.3), s);
  for (const auto& p : series) {
    EXPECT_NEAR(rad_to_deg(p.sun_off_axis_rad), 90.0, 1e-9);
    EXPECT_LE(p.entrance_w_m2, p.entrance_max_w_m2 + 1e-12);
  }
  // At the sub-solar point the swept circle is the local horizontal: every phase sees the same E.
  EXPECT_NEAR(series[0].entrance_max_w_m2, series[0].entrance_w_m2, 1e-6 * series[0].entrance_w_m2);
  EXPECT_GT(series[1].entrance_max_w_m2, 1.01 * series[1].entrance_w_m2);
  EXPECT_NEAR(series[1].entrance_w_m2, series[5].entrance_w_m2, 1e-6 * series[1].entrance_w_m2 + 1e-9);
}

}  // namespace
}  // namespace stray::albedo
