// `stray albedo orbit`: the Earth-albedo irradiance at the baffle entrance (and through the PST
// curves) along one circular orbit (albedo/orbit.h), as a CSV time series and its summary
// (study/albedo_orbit_series.h).
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "albedo/orbit.h"
#include "albedo/solar_ephemeris.h"
#include "app/albedo_options.h"
#include "core/error.h"
#include "core/output_file.h"
#include "core/units.h"
#include "study/albedo_orbit_series.h"

namespace stray::app {
namespace {

using namespace stray::albedo;
using nlohmann::json;

struct OrbitOptions {
  CommonOptions common;
  double altitude_km = 600.0, inclination_deg = 98.0, raan_deg = 0.0, arg_lat_deg = 0.0;
  int samples = 120;
  std::string date;
  std::vector<double> sun_radec_deg;
  double gmst_deg = 0.0;
  std::string attitude = "orbital";
  double elevation_deg = 22.5, azimuth_deg = 0.0, spin_cone_deg = 90.0;
  int spin_phases = 12;
  std::string out;
};

void run_orbit(const OrbitOptions& o, const GlobalOptions& global) {
  LoadedInputs in = load_inputs(o.common);
  OrbitSweepSettings s;
  s.orbit.altitude_m = o.altitude_km * kKmToM;
  s.orbit.inclination_rad = deg_to_rad(o.inclination_deg);
  s.orbit.raan_rad = deg_to_rad(o.raan_deg);
  s.orbit.arg_latitude0_rad = deg_to_rad(o.arg_lat_deg);
  check_finite_positive(o.altitude_km, "--altitude-km");
  s.attitude.mode = o.attitude == "spin" ? AttitudeMode::spin : AttitudeMode::orbital;
  s.attitude.elevation_rad = deg_to_rad(o.elevation_deg);
  s.attitude.azimuth_rad = deg_to_rad(o.azimuth_deg);
  s.attitude.spin_cone_rad = deg_to_rad(o.spin_cone_deg);
  s.attitude.spin_phases = o.spin_phases;
  s.earth_radius_m = o.common.radius_km * kKmToM;
  s.solar_irradiance_w_m2 = o.common.solar_w_m2;
  if (!o.date.empty() && !o.sun_radec_deg.empty()) throw_input_error("--date: give either --date or --sun-radec-deg");
  if (!o.date.empty()) s.julian_date_utc = parse_utc_date(o.date, "--date");
  if (!o.sun_radec_deg.empty()) {
    if (o.sun_radec_deg.size() != 2) throw_input_error("--sun-radec-deg: expected RA,DEC");
    s.sun_dir_eci = direction_of_lat_lon(deg_to_rad(o.sun_radec_deg[1]), deg_to_rad(o.sun_radec_deg[0]));
  }
  s.gmst0_rad = deg_to_rad(o.gmst_deg);
  s.samples = o.samples;
  s.integration = in.integration;
  s.exit_pst = in.exit_pst ? &*in.exit_pst : nullptr;
  s.focal_pst = in.focal_pst ? &*in.focal_pst : nullptr;
  const std::vector<OrbitSample> series = sweep_orbit(in.grid, s);

  const study::OrbitSeriesColumns columns{s.attitude.mode == AttitudeMode::spin, s.exit_pst != nullptr,
                                          s.focal_pst != nullptr};
  auto csv = [&](std::ostream& out) { study::write_orbit_series_csv(out, series, columns); };
  if (!o.out.empty()) write_file_atomically(o.out, csv);
  write_grid_if_asked(o.common, in.grid);
  log_filled_cells(in.grid);
  const study::OrbitSummary sum = study::summarize_orbit(series);
  if (o.common.json) {
    json j = {{"grid", grid_json(in.grid)},
              {"period_s", orbit_period_s(s.earth_radius_m + s.orbit.altitude_m)},
              {"samples", series.size()},
              {"attitude", o.attitude},
              {"sun", s.julian_date_utc ? "low-precision ephemeris (Astronomical Almanac) from --date" : "fixed"},
              {"step_deg", o.common.step_deg},
              {"seed", global.seed},
              {"entrance_irradiance_mean_w_m2", sum.entrance_mean_w_m2},
              {"entrance_irradiance_max_w_m2", sum.entrance_max_w_m2},
              {"eclipse_fraction", sum.eclipse_fraction}};
    if (s.exit_pst) j["exit_irradiance_max_w_m2"] = sum.exit_max_w_m2;
    if (s.focal_pst) j["focal_irradiance_max_w_m2"] = sum.focal_max_w_m2;
    if (s.exit_pst || s.focal_pst) j["pst_convention"] = pst_convention();
    if (!o.out.empty()) j["out"] = o.out;
    fmt::print("{}\n", j.dump(2));
    return;
  }
  if (o.out.empty()) {
    std::ostringstream text;
    csv(text);
    fmt::print("{}", text.str());
    return;
  }
  fmt::print("orbit: period {:.1f} s, {} samples, entrance irradiance mean {:.6g} W/m², max {:.6g} W/m², "
             "eclipse fraction {:.3f}; series in {}\n",
             orbit_period_s(s.earth_radius_m + s.orbit.altitude_m), series.size(), sum.entrance_mean_w_m2,
             sum.entrance_max_w_m2, sum.eclipse_fraction, o.out);
}

}  // namespace

CLI::App* add_albedo_orbit_command(CLI::App& albedo, const GlobalOptions& global) {
  auto* orbit = albedo.add_subcommand("orbit",
                                    "Albedo along one circular orbit: CSV time series of entrance / exit / focal "
                                    "irradiance, Sun angle and eclipse flag");
  auto oo = std::make_shared<OrbitOptions>();
  add_common_options(orbit, oo->common);
  orbit->add_option("--altitude-km", oo->altitude_km, "Circular orbit altitude [km]")->capture_default_str();
  orbit->add_option("--inclination-deg", oo->inclination_deg, "Inclination [deg]")->capture_default_str();
  orbit->add_option("--raan-deg", oo->raan_deg, "Right ascension of the ascending node [deg]")->capture_default_str();
  orbit->add_option("--arg-lat-deg", oo->arg_lat_deg, "Argument of latitude at t = 0 [deg]")->capture_default_str();
  orbit->add_option("--samples", oo->samples, "Time samples over one period")->check(CLI::Range(1, 100000))->capture_default_str();
  orbit->add_option("--date", oo->date, "UTC start YYYY-MM-DD[THH:MM[:SS]]: Sun from the low-precision ephemeris, GMST from the date");
  orbit->add_option("--sun-radec-deg", oo->sun_radec_deg, "Fixed Sun RA,DEC in ECI [deg] (default 0,0)")->delimiter(',');
  orbit->add_option("--gmst-deg", oo->gmst_deg, "Sidereal angle of Greenwich at t = 0 without --date [deg]")->capture_default_str();
  orbit->add_option("--attitude", oo->attitude, "orbital: fixed in the local orbital frame; spin: spin axis to the Sun")
      ->check(CLI::IsMember({"orbital", "spin"}))->capture_default_str();
  orbit->add_option("--elevation-deg", oo->elevation_deg, "orbital: boresight elevation above the local horizontal [deg]")
      ->capture_default_str();
  orbit->add_option("--azimuth-deg", oo->azimuth_deg, "orbital: boresight azimuth from the velocity towards the orbit normal [deg]")
      ->capture_default_str();
  orbit->add_option("--spin-cone-deg", oo->spin_cone_deg, "spin: angle between spin axis (Sun) and boresight [deg]")
      ->capture_default_str();
  orbit->add_option("--spin-phases", oo->spin_phases, "spin: boresight phases per sample (mean and max reported)")
      ->capture_default_str();
  orbit->add_option("--out", oo->out, "Time-series CSV (default: printed on stdout)");
  orbit->callback([oo, &albedo, &global] {
    refuse_parent_options(albedo, "orbit");
    run_orbit(*oo, global);
  });
  return orbit;
}

}  // namespace stray::app
