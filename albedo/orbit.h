#pragma once
// Albedo along one circular orbit.
//
// Frames: ECI (x to the vernal equinox, z to the celestial pole) and the Earth-fixed frame of the
// maps, ECEF = Rz(−GMST(t)) · ECI, with GMST(t) = GMST0 + ω_E t (ω_E sidereal rate).
// Orbit: radius a = R + H; at time t the argument of latitude is u = u0 + 2π t / T,
// T = 2π sqrt(a³/μ); position a·(cos u cos Ω − sin u sin Ω cos i, cos u sin Ω + sin u cos Ω cos i,
// sin u sin i).
// Sun: fixed in ECI, or from a date by the low-precision ephemeris (solar_ephemeris.h).
// Attitude:
//  - orbital: fixed in the local orbital frame (up r̂, velocity v̂, orbit normal ĥ = r̂ × v̂):
//    b = cos φ (cos A v̂ + sin A ĥ) + sin φ r̂ (φ elevation above the local horizontal, A azimuth
//    from the velocity towards the orbit normal); φ, A = 0 is the orbit frame of docs/model.md §2 with
//    Z along the velocity.
//  - spin: spin axis towards the Sun, boresight at the cone angle β from it, sweeping the circle
//    b(χ) = cos β ŝ + sin β (cos χ p̂ + sin χ q̂) (p̂ the celestial-north direction projected
//    perpendicular to ŝ, q̂ = ŝ × p̂), sampled at `spin_phases` equal phases χ per time sample;
//    the outputs are the mean and the maximum over the phases.
// Each time sample is one entrance_irradiance() case (with the spectrum when a PST is given).
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "albedo/entrance_irradiance.h"
#include "albedo/pst_table.h"
#include "albedo/reflectance_grid.h"

namespace stray::albedo {

inline constexpr double kEarthGravityM3_s2 = 3.986004418e14;  // μ (WGS-84)

struct CircularOrbit {
  double altitude_m = 600e3;
  double inclination_rad = 0.0;
  double raan_rad = 0.0;
  double arg_latitude0_rad = 0.0;  // u at t = 0
};

enum class AttitudeMode { orbital, spin };

struct SensorAttitude {
  AttitudeMode mode = AttitudeMode::orbital;
  double elevation_rad = 0.0;
  double azimuth_rad = 0.0;
  double spin_cone_rad = 1.5707963267948966;
  int spin_phases = 12;
};

struct OrbitSweepSettings {
  CircularOrbit orbit;
  SensorAttitude attitude;
  double earth_radius_m = kEarthRadiusM;
  double solar_irradiance_w_m2 = kBandSolarIrradianceW_m2;
  std::optional<double> julian_date_utc;     // Sun and GMST0 from the date when set
  Eigen::Vector3d sun_dir_eci{1, 0, 0};      // fixed Sun otherwise
  double gmst0_rad = 0.0;                    // used without a date
  int samples = 120;                         // time samples over one period
  IntegrationOptions integration;
  const PstTable* exit_pst = nullptr;
  const PstTable* focal_pst = nullptr;
};

struct OrbitSample {
  double time_s = 0, arg_latitude_rad = 0;
  double subsatellite_lat_rad = 0, subsatellite_lon_rad = 0;
  double sun_off_axis_rad = 0;     // orbital: the Sun's off-axis angle; spin: the cone angle β
  bool eclipse = false;            // the Earth blocks the Sun as seen from the satellite
  double entrance_w_m2 = 0, entrance_max_w_m2 = 0;
  double exit_w_m2 = 0, exit_max_w_m2 = 0, exit_err_w_m2 = 0;
  double focal_w_m2 = 0, focal_max_w_m2 = 0, focal_err_w_m2 = 0;
  double sun_exit_w_m2 = 0, sun_focal_w_m2 = 0;   // the Sun's direct share through the PSTs
};

double orbit_period_s(double semi_major_axis_m);

// Position (m) and unit velocity direction in ECI at time t.
void orbit_state(const CircularOrbit& orbit, double earth_radius_m, double time_s,
                 Eigen::Vector3d* position_m, Eigen::Vector3d* velocity_dir, double* arg_latitude_rad);

// Samples t = k T / samples, k = 0..samples−1. Deterministic for any thread count.
std::vector<OrbitSample> sweep_orbit(const ReflectanceGrid& grid, const OrbitSweepSettings& settings);

}  // namespace stray::albedo
