// stray.detect(...) → dict: the detection verdict of the design star against a focal-plane stray
// irradiance, as `stray detect --stray-w-m2 E [--scenario FILE]` (sensor::detect_pmt with the
// CLI's default photomultiplier, or the scenario's detector through study::detect).
#include <cmath>
#include <optional>
#include <string>

#include <pybind11/stl.h>

#include "core/error.h"
#include "python/bindings.h"
#include "sensor/detection.h"
#include "sensor/pmt_budget.h"
#include "study/chain.h"
#include "study/run_setup.h"

namespace stray::python {
namespace {

py::dict pmt_dict(const sensor::StarmapperInputs& in, const sensor::DetectionSettings& settings, double e) {
  const sensor::PmtDetection d = sensor::detect_pmt(in, settings, e);
  py::dict j;
  j["detector"] = "pmt";
  j["detected"] = d.detected;
  j["snr"] = d.snr;
  j["threshold"] = d.threshold;
  j["margin"] = d.margin;
  j["margin_mag"] = d.margin_mag;
  j["limiting_magnitude"] = d.limiting_magnitude;
  j["star_magnitude"] = in.star_magnitude;
  j["stray_irradiance_w_m2"] = e;
  j["slit_area_m2"] = d.slit_area_m2;
  j["stray_power_w"] = d.stray_power_w;
  j["stray_current_a"] = d.budget.stray_a;
  j["signal_a"] = d.budget.signal_a;
  j["noise_a"] = d.budget.noise_a;
  j["background_a"] = d.budget.background_a;
  j["dark_a"] = d.budget.dark_a;
  j["false_pulse_rate_hz"] = d.false_pulse_rate_hz;
  j["hv_cut"] = d.hv_cut;
  j["hv_cut_current_a"] = settings.hv_cut_cathode_current_a;
  return j;
}

}  // namespace

void bind_detect(py::module_& m) {
  py::options options;  // the docstrings start with their own signature, units named
  options.disable_function_signatures();
  m.def(
      "detect",
      [](double stray_w_m2, const py::object& scenario, std::uint64_t seed) -> py::dict {
        if (!(stray_w_m2 >= 0 && std::isfinite(stray_w_m2)))
          throw_input_error("--stray-w-m2: must be finite and >= 0 (got {})", stray_w_m2);
        if (scenario.is_none()) return pmt_dict(sensor::StarmapperInputs{}, sensor::DetectionSettings{}, stray_w_m2);
        const study::RunSetup setup = study::setup_run(scenario_arg(scenario), false, seed);
        if (setup.detector == "pmt") return pmt_dict(setup.pmt, setup.detection, stray_w_m2);
        const study::Verdict v = study::detect(setup, stray_w_m2);
        py::dict j;
        j["detector"] = setup.detector;
        j["detected"] = v.detected;
        j["snr"] = v.snr;
        j["threshold"] = v.threshold;
        j["margin"] = v.margin;
        j["limiting_magnitude"] = v.limiting_magnitude;
        j["star_magnitude"] = setup.array.star_magnitude;
        j["stray_irradiance_w_m2"] = stray_w_m2;
        j["stray_power_w"] = v.stray_power_w;
        j["stray_power_is_per_pixel"] = true;
        return j;
      },
      py::arg("stray_w_m2"), py::kw_only(), py::arg("scenario") = py::none(), py::arg("seed") = 1,
      R"(detect(stray_w_m2, *, scenario=None, seed=1) -> dict

Detection verdict of the design star against a focal-plane stray irradiance stray_w_m2 in W/m^2,
as `stray detect --stray-w-m2 E --json`: without scenario the default photomultiplier starmapper
(docs/model.md §4), with one its [detector] (pmt or array). Keys: detector, detected, snr,
threshold, margin (snr/threshold), limiting_magnitude, star_magnitude, stray_irradiance_w_m2
(W/m^2), stray_power_w (W; array: per pixel) and, for the photomultiplier, slit_area_m2 (m^2),
stray_current_a, signal_a, noise_a, background_a, dark_a (A), false_pulse_rate_hz (Hz), hv_cut.)");
}

}  // namespace stray::python
