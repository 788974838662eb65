#include "albedo/orbit.h"

#include <cmath>

#include <Eigen/Geometry>
#include <oneapi/tbb/parallel_for.h>

#include "albedo/solar_ephemeris.h"
#include "core/error.h"
#include "core/interrupt.h"
#include "core/units.h"

namespace stray::albedo {

double orbit_period_s(double a) { return 2.0 * kPi * std::sqrt(a * a * a / kEarthGravityM3_s2); }

void orbit_state(const CircularOrbit& o, double earth_radius_m, double t, Eigen::Vector3d* position_m,
                 Eigen::Vector3d* velocity_dir, double* arg_latitude_rad) {
  const double a = earth_radius_m + o.altitude_m;
  const double u = o.arg_latitude0_rad + 2.0 * kPi * t / orbit_period_s(a);
  const double cu = std::cos(u), su = std::sin(u), cO = std::cos(o.raan_rad), sO = std::sin(o.raan_rad);
  const double ci = std::cos(o.inclination_rad), si = std::sin(o.inclination_rad);
  *position_m = a * Eigen::Vector3d(cu * cO - su * sO * ci, cu * sO + su * cO * ci, su * si);
  *velocity_dir = Eigen::Vector3d(-su * cO - cu * sO * ci, -su * sO + cu * cO * ci, cu * si);
  if (arg_latitude_rad) *arg_latitude_rad = std::fmod(u, 2 * kPi);
}

namespace {

struct Through {
  double entrance = 0, exit = 0, exit_err = 0, focal = 0, focal_err = 0, sun_exit = 0, sun_focal = 0;
};

Through one_case(const ReflectanceGrid& grid, const OrbitSweepSettings& s, const AlbedoScene& scene) {
  IntegrationOptions opt = s.integration;
  opt.spectrum = s.exit_pst || s.focal_pst;
  const AlbedoResult r = entrance_irradiance(scene, grid, opt);
  Through out;
  out.entrance = r.entrance_irradiance_w_m2;
  if (s.exit_pst) {
    const auto c = convolve(r.spectrum, *s.exit_pst);
    out.exit = c.irradiance_w_m2, out.exit_err = c.error_w_m2;
    out.sun_exit = sun_through_pst(scene, *s.exit_pst).irradiance_w_m2;
  }
  if (s.focal_pst) {
    const auto c = convolve(r.spectrum, *s.focal_pst);
    out.focal = c.irradiance_w_m2, out.focal_err = c.error_w_m2;
    out.sun_focal = sun_through_pst(scene, *s.focal_pst).irradiance_w_m2;
  }
  return out;
}

}  // namespace

std::vector<OrbitSample> sweep_orbit(const ReflectanceGrid& grid, const OrbitSweepSettings& s) {
  if (s.samples < 1 || s.samples > 100000) throw_input_error("--samples: must be 1..100000, got {}", s.samples);
  if (!(s.orbit.altitude_m > 0)) throw_input_error("--altitude-km: must be positive");
  if (s.attitude.mode == AttitudeMode::spin && (s.attitude.spin_phases < 1 || s.attitude.spin_phases > 3600))
    throw_input_error("--spin-phases: must be 1..3600, got {}", s.attitude.spin_phases);
  const double period = orbit_period_s(s.earth_radius_m + s.orbit.altitude_m);
  std::vector<OrbitSample> out(static_cast<std::size_t>(s.samples));
  tbb::parallel_for(0, s.samples, [&](int k) {
    throw_if_stopped();  // Ctrl-C (core/interrupt.h)
    OrbitSample& o = out[static_cast<std::size_t>(k)];
    o.time_s = period * k / s.samples;
    Eigen::Vector3d pos_eci, vel_eci;
    orbit_state(s.orbit, s.earth_radius_m, o.time_s, &pos_eci, &vel_eci, &o.arg_latitude_rad);
    Eigen::Vector3d sun_eci = s.sun_dir_eci.normalized();
    double gmst = s.gmst0_rad + kEarthRotationRad_s * o.time_s;
    if (s.julian_date_utc) {
      const double jd = *s.julian_date_utc + o.time_s / 86400.0;
      sun_eci = sun_position(jd).direction_eci;
      gmst = gmst_rad(jd);
    }
    const Eigen::Matrix3d ecef_from_eci = Eigen::AngleAxisd(-gmst, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    const Eigen::Vector3d pos = ecef_from_eci * pos_eci, vel = ecef_from_eci * vel_eci;
    const Eigen::Vector3d sun = ecef_from_eci * sun_eci;
    lat_lon_of_direction(pos, &o.subsatellite_lat_rad, &o.subsatellite_lon_rad);
    auto scene_for = [&](const Eigen::Vector3d& bore) {
      return vector_scene(pos, sun, bore, s.earth_radius_m, s.solar_irradiance_w_m2);
    };
    if (s.attitude.mode == AttitudeMode::orbital) {
      const Eigen::Vector3d up = pos.normalized(), h = up.cross(vel).normalized();
      const double ce = std::cos(s.attitude.elevation_rad), se = std::sin(s.attitude.elevation_rad);
      const Eigen::Vector3d bore =
          (ce * (std::cos(s.attitude.azimuth_rad) * vel + std::sin(s.attitude.azimuth_rad) * h) + se * up).normalized();
      const AlbedoScene scene = scene_for(bore);
      const SunView sv = sun_view(scene);
      o.sun_off_axis_rad = sv.off_axis_rad;
      o.eclipse = sv.blocked_by_earth;
      const Through t = one_case(grid, s, scene);
      o.entrance_w_m2 = o.entrance_max_w_m2 = t.entrance;
      o.exit_w_m2 = o.exit_max_w_m2 = t.exit;
      o.focal_w_m2 = o.focal_max_w_m2 = t.focal;
      o.exit_err_w_m2 = t.exit_err, o.focal_err_w_m2 = t.focal_err;
      o.sun_exit_w_m2 = t.sun_exit, o.sun_focal_w_m2 = t.sun_focal;
    } else {
      Eigen::Vector3d north = ecef_from_eci * Eigen::Vector3d::UnitZ();
      Eigen::Vector3d p = north - north.dot(sun) * sun;
      if (p.norm() < 1e-9) p = Eigen::Vector3d::UnitX() - sun.x() * sun;
      p.normalize();
      const Eigen::Vector3d q = sun.cross(p);
      const double cb = std::cos(s.attitude.spin_cone_rad), sb = std::sin(s.attitude.spin_cone_rad);
      const int n = s.attitude.spin_phases;
      double exit_var = 0, focal_var = 0;
      for (int j = 0; j < n; ++j) {
        const double chi = 2.0 * kPi * j / n;
        const Eigen::Vector3d bore = (cb * sun + sb * (std::cos(chi) * p + std::sin(chi) * q)).normalized();
        const AlbedoScene scene = scene_for(bore);
        if (j == 0) {
          o.sun_off_axis_rad = sun_view(scene).off_axis_rad;
          o.eclipse = sun_view(scene).blocked_by_earth;
        }
        const Through t = one_case(grid, s, scene);
        o.entrance_w_m2 += t.entrance / n, o.entrance_max_w_m2 = std::max(o.entrance_max_w_m2, t.entrance);
        o.exit_w_m2 += t.exit / n, o.exit_max_w_m2 = std::max(o.exit_max_w_m2, t.exit);
        o.focal_w_m2 += t.focal / n, o.focal_max_w_m2 = std::max(o.focal_max_w_m2, t.focal);
        o.sun_exit_w_m2 += t.sun_exit / n, o.sun_focal_w_m2 += t.sun_focal / n;
        // Phases share the PST samples: errors add linearly (fully correlated), an upper bound.
        exit_var += t.exit_err / n, focal_var += t.focal_err / n;
      }
      o.exit_err_w_m2 = exit_var, o.focal_err_w_m2 = focal_var;
    }
  });
  return out;
}

}  // namespace stray::albedo
