// stray.albedo(...) → [stray.AlbedoCase]: the Earth-albedo cases of a scenario as `stray run`
// computes them (study::albedo_spectra: entrance irradiance and off-axis spectrum of every
// (altitude, elevation) case), through PST curves when given (study::convolve_cases).
#include <optional>
#include <string>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "albedo/pst_table.h"
#include "core/error.h"
#include "core/units.h"
#include "python/bindings.h"
#include "python/pst_result.h"
#include "study/chain.h"
#include "study/run_setup.h"

namespace stray::python {
namespace {

struct AlbedoCaseResult {
  study::AlbedoCase c;
  bool with_pst = false;
};

// A PST curve for the convolution: a stray.PstResult or the CSV of `stray pst --out FILE.csv`.
albedo::PstTable pst_table(const py::object& pst, const std::string& name) {
  if (py::isinstance<PstResult>(pst)) return study::to_pst_table(pst.cast<const PstResult&>().curve, name);
  return albedo::PstTable::read_csv(py::str(py::module_::import("os").attr("fspath")(pst)).cast<std::string>());
}

std::vector<double> numbers_arg(const py::object& value, const char* name) { return degrees_arg(value, name); }

py::object optional_value(const AlbedoCaseResult& r, double value) {
  return r.with_pst ? py::object(py::float_(value)) : py::object(py::none());
}

}  // namespace

void bind_albedo(py::module_& m) {
  py::options options;  // the docstrings start with their own signature, units named
  options.disable_function_signatures();
  py::class_<AlbedoCaseResult>(m, "AlbedoCase",
                               "One Earth-albedo case (altitude H, mounting elevation phi) of a scenario: irradiance at "
                               "the baffle entrance and its off-axis spectrum, in W/m^2.")
      .def_property_readonly("altitude_km", [](const AlbedoCaseResult& r) { return r.c.altitude_km; }, "Altitude H, km.")
      .def_property_readonly("elevation_deg", [](const AlbedoCaseResult& r) { return r.c.elevation_deg; },
                             "Mounting elevation phi of the boresight above the local horizontal, degrees.")
      .def_property_readonly("entrance_irradiance_w_m2", [](const AlbedoCaseResult& r) { return r.c.albedo.entrance_irradiance_w_m2; },
                             "E_G: irradiance on the entrance plane (cos theta weighted), W/m^2.")
      .def_property_readonly("normal_irradiance_w_m2", [](const AlbedoCaseResult& r) { return r.c.albedo.normal_irradiance_w_m2; },
                             "Sum of E_n: irradiance normal to each cell's direction (no cos theta), W/m^2.")
      .def_property_readonly("visible_cap_area_km2", [](const AlbedoCaseResult& r) { return r.c.albedo.cap_area_m2 / 1e6; },
                             "Area of the visible cap, km^2.")
      .def_property_readonly("contributing_area_km2", [](const AlbedoCaseResult& r) { return r.c.albedo.contributing_area_m2 / 1e6; },
                             "Sunlit, visible area in front of the entrance, km^2.")
      .def_property_readonly("min_earth_off_axis_deg", [](const AlbedoCaseResult& r) { return rad_to_deg(r.c.albedo.min_off_axis_rad); },
                             "Smallest off-axis angle of a contributing cell, degrees.")
      .def_property_readonly("sun_off_axis_deg", [](const AlbedoCaseResult& r) { return r.c.sun_off_axis_deg; }, "Sun's off-axis angle, degrees.")
      .def_property_readonly("sun_blocked", [](const AlbedoCaseResult& r) { return r.c.sun_blocked; }, "Whether the Earth hides the Sun.")
      .def_property_readonly("spectrum_theta_deg", [](const AlbedoCaseResult& r) {
        const auto& s = r.c.albedo.spectrum;
        py::array_t<double> a(s.theta_bins);
        for (int t = 0; t < s.theta_bins; ++t) a.mutable_at(t) = rad_to_deg(s.theta_centre_rad(t));
        return a;
      }, "Off-axis bin centres of the spectrum, degrees (theta_bins,).")
      .def_property_readonly("spectrum_psi_deg", [](const AlbedoCaseResult& r) {
        const auto& s = r.c.albedo.spectrum;
        py::array_t<double> a(s.psi_bins);
        for (int p = 0; p < s.psi_bins; ++p) a.mutable_at(p) = rad_to_deg(s.psi_centre_rad(p));
        return a;
      }, "Azimuth bin centres of the spectrum, degrees (psi_bins,).")
      .def_property_readonly("spectrum_entrance_w_m2", [](const AlbedoCaseResult& r) {
        const auto& s = r.c.albedo.spectrum;
        py::array_t<double> a({s.theta_bins, s.psi_bins});
        for (int t = 0; t < s.theta_bins; ++t)
          for (int p = 0; p < s.psi_bins; ++p) a.mutable_at(t, p) = s.entrance_w_m2[s.index(t, p)];
        return a;
      }, "E_G per (theta, psi) bin, W/m^2, shape (theta_bins, psi_bins).")
      .def_property_readonly("spectrum_normal_w_m2", [](const AlbedoCaseResult& r) {
        const auto& s = r.c.albedo.spectrum;
        py::array_t<double> a({s.theta_bins, s.psi_bins});
        for (int t = 0; t < s.theta_bins; ++t)
          for (int p = 0; p < s.psi_bins; ++p) a.mutable_at(t, p) = s.normal_w_m2[s.index(t, p)];
        return a;
      }, "E_n per (theta, psi) bin, W/m^2, shape (theta_bins, psi_bins); the PST convolution weights.")
      .def_property_readonly("exit_irradiance_w_m2", [](const AlbedoCaseResult& r) { return optional_value(r, r.c.exit.irradiance_w_m2); },
                             "Earth's irradiance at the exit aperture, sum of E_n * PST_exit, W/m^2 (None without PSTs).")
      .def_property_readonly("exit_irradiance_err_w_m2", [](const AlbedoCaseResult& r) { return optional_value(r, r.c.exit.error_w_m2); },
                             "1 sigma of exit_irradiance_w_m2 from the PST errors, W/m^2.")
      .def_property_readonly("focal_irradiance_w_m2", [](const AlbedoCaseResult& r) { return optional_value(r, r.c.focal.irradiance_w_m2); },
                             "Earth's irradiance on the focal receiver, W/m^2 (None without PSTs).")
      .def_property_readonly("focal_irradiance_err_w_m2", [](const AlbedoCaseResult& r) { return optional_value(r, r.c.focal.error_w_m2); },
                             "1 sigma of focal_irradiance_w_m2, W/m^2.")
      .def_property_readonly("sun_exit_irradiance_w_m2", [](const AlbedoCaseResult& r) { return optional_value(r, r.c.sun_exit.irradiance_w_m2); },
                             "The Sun's direct share E_s * PST_exit(theta_sun, psi_sun), W/m^2.")
      .def_property_readonly("sun_focal_irradiance_w_m2", [](const AlbedoCaseResult& r) { return optional_value(r, r.c.sun_focal.irradiance_w_m2); },
                             "The Sun's direct share on the focal receiver, W/m^2.")
      .def_property_readonly("meets_requirement", [](const AlbedoCaseResult& r) {
        return r.with_pst ? py::object(py::bool_(r.c.meets_requirement)) : py::object(py::none());
      }, "exit_irradiance_w_m2 <= the scenario's requirement (None without PSTs).")
      .def("__repr__", [](const AlbedoCaseResult& r) {
        return fmt::format("stray.AlbedoCase(H = {} km, phi = {} deg, E_G = {:.6g} W/m2)", r.c.altitude_km, r.c.elevation_deg,
                           r.c.albedo.entrance_irradiance_w_m2);
      });

  m.def(
      "albedo",
      [](const py::object& scenario, const py::object& pst_exit, const py::object& pst_focal, const py::object& altitudes_km,
         const py::object& elevations_deg, std::uint64_t seed, std::optional<int> threads) {
        study::RunSetup setup = study::setup_run(scenario_arg(scenario), false, seed);
        if (!altitudes_km.is_none()) setup.altitudes_km = numbers_arg(altitudes_km, "altitudes_km");
        for (double h : setup.altitudes_km)
          if (!(h > 0)) throw_input_error("altitudes_km: altitude {} must be positive", h);
        if (!elevations_deg.is_none()) setup.elevations_deg = numbers_arg(elevations_deg, "elevations_deg");
        for (double phi : setup.elevations_deg)
          if (phi < -90.0 || phi > 90.0) throw_input_error("elevations_deg: {} is outside -90..90", phi);
        if (pst_exit.is_none() != pst_focal.is_none())
          throw_input_error("albedo: give both pst_exit and pst_focal (the exit and focal curves), or neither");
        std::optional<albedo::PstTable> exit, focal;
        if (!pst_exit.is_none()) {
          exit = pst_table(pst_exit, "pst_exit");
          focal = pst_table(pst_focal, "pst_focal");
        }
        std::vector<study::AlbedoCase> cases = traced_call(threads, [&] {
          std::vector<study::AlbedoCase> c = study::albedo_spectra(setup);
          if (exit) study::convolve_cases(setup, c, *exit, *focal);
          return c;
        });
        std::vector<AlbedoCaseResult> out;
        for (auto& c : cases) out.push_back({std::move(c), exit.has_value()});
        return out;
      },
      py::arg("scenario") = py::none(), py::kw_only(), py::arg("pst_exit") = py::none(), py::arg("pst_focal") = py::none(),
      py::arg("altitudes_km") = py::none(), py::arg("elevations_deg") = py::none(), py::arg("seed") = 1,
      py::arg("threads") = py::none(),
      R"(albedo(scenario=None, *, pst_exit=None, pst_focal=None, altitudes_km=None, elevations_deg=None,
       seed=1, threads=None) -> list[AlbedoCase]

The Earth-albedo cases of the scenario, as `stray run` computes them: for every altitude H (km)
and mounting elevation phi (degrees) the irradiance at the baffle entrance E_G in W/m^2 and its
off-axis spectrum E_n(theta, psi) in W/m^2 per bin, over the scenario's reflectance grid
([earth]), Sun direction and integration step.

altitudes_km    altitudes in KM: 'A:B:STEP', a number or a sequence (default: albedo.altitudes_km).
elevations_deg  mounting elevations in DEGREES, likewise (default: albedo.elevations_deg).
pst_exit, pst_focal  PST curves (stray.PstResult, or the CSV path of `stray pst --out`) for the
                exit and focal receivers: each case then has exit/focal/sun_* irradiances in W/m^2
                (sum over bins of E_n * PST, log-linear in theta) with 1 sigma errors.)");
}

}  // namespace stray::python
