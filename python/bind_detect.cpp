// stray.detect(...) → dict: the detection verdict of the design star against a focal-plane stray
// irradiance, as `stray detect --stray-w-m2 E [--scenario FILE] --json` writes it (the same
// writer, study/detection_json.h): the CLI's default photomultiplier, or the scenario's detector.
#include <cmath>

#include "core/error.h"
#include "python/bindings.h"
#include "study/detection_json.h"
#include "study/run_setup.h"

namespace stray::python {

void bind_detect(py::module_& m) {
  py::options options;  // the docstrings start with their own signature, units named
  options.disable_function_signatures();
  m.def(
      "detect",
      [](double stray_w_m2, const py::object& scenario, std::uint64_t seed) -> py::object {
        if (!(stray_w_m2 >= 0 && std::isfinite(stray_w_m2)))
          throw_input_error("--stray-w-m2: must be finite and >= 0 (got {})", stray_w_m2);
        // The verdict object of `stray detect --stray-w-m2 E --json` (study/detection_json.h).
        if (scenario.is_none())
          return to_python(study::pmt_detection_report(sensor::StarmapperInputs{}, sensor::DetectionSettings{}, stray_w_m2).json);
        const study::RunSetup setup = study::setup_run(scenario_arg(scenario), false, seed);
        if (setup.detector == "pmt") return to_python(study::pmt_detection_report(setup.pmt, setup.detection, stray_w_m2).json);
        return to_python(study::array_detection_report(setup.array, setup.detection.snr_threshold, stray_w_m2).json);
      },
      py::arg("stray_w_m2"), py::kw_only(), py::arg("scenario") = py::none(), py::arg("seed") = 1,
      R"(detect(stray_w_m2, *, scenario=None, seed=1) -> dict

Detection verdict of the design star against a focal-plane stray irradiance stray_w_m2 in W/m^2,
as `stray detect --stray-w-m2 E --json`: without scenario the default photomultiplier starmapper
(docs/model.md §4), with one its [detector] (pmt or array). Keys: detector, detected, snr,
threshold, margin (snr/threshold), limiting_magnitude, star_magnitude, stray_irradiance_w_m2
(W/m^2), stray_power_w (W; array: per pixel) and, for the photomultiplier, slit_area_m2 (m^2),
stray_current_a, signal_a, noise_a, background_a, dark_a (A), false_pulse_rate_hz (Hz), hv_cut,
hv_cut_current_a (A), margin_mag; for the array, margin_mag, stray_power_is_per_pixel,
star_electrons, stray_electrons_per_pixel, dark_electrons_per_pixel, read_noise_e, spot_pixels,
noise_electrons.)");
}

}  // namespace stray::python
