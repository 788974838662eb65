// stray.focal_map(...) → stray.FocalMap: the focal-plane irradiance map of `stray render
// --scenario` (study::scenario_focal_map: the Earth or the Sun of one albedo case, W/m²), or of a
// collimated source at (theta, psi) with E_in = 1 W/m² (raytrace::estimate_focal_map on the
// scenario's focal receiver, as `stray render --pst-map`).
#include <algorithm>
#include <cmath>
#include <optional>
#include <string>

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "core/error.h"
#include "core/units.h"
#include "python/bindings.h"
#include "raytrace/focal_map.h"
#include "study/lens_setup.h"
#include "study/pst_trace.h"
#include "study/run_setup.h"
#include "study/scenario_focal_map.h"

namespace stray::python {
namespace {

struct FocalMap {
  raytrace::FocalMapResult map;
  std::string source;
};

FocalMap focal_map(const py::object& scenario, std::optional<double> altitude_km, std::optional<double> elevation_deg,
                   const std::string& source, std::optional<double> theta_deg, double psi_deg, std::uint64_t rays,
                   int pixels, std::optional<double> size_mm, std::optional<int> max_order, std::uint64_t seed,
                   std::optional<int> threads) {
  if (pixels < 8 || pixels > 4096) throw_input_error("--pixels {}: must be between 8 and 4096", pixels);
  if (size_mm && !(*size_mm > 0 && std::isfinite(*size_mm))) throw_input_error("--size-mm {}: must be positive", *size_mm);
  if (source != "earth" && source != "sun") throw_input_error("source {}: earth or sun", source);
  if (theta_deg && !(std::isfinite(*theta_deg) && *theta_deg >= 0 && *theta_deg < 90))
    throw_input_error("--theta-deg {}: off-axis angle must be in [0°, 90°) (the source must face the entrance)", *theta_deg);
  const study::RunSetup setup = study::setup_run(scenario_arg(scenario), false, seed);
  raytrace::FocalMapSpec spec;
  spec.cols = spec.rows = pixels;
  spec.width_m = spec.height_m =
      size_mm ? *size_mm * kMmToM
              : study::default_map_width_m(setup.focal_mask, setup.focal_length_m, theta_deg ? deg_to_rad(*theta_deg) : 0.0);
  raytrace::PstOptions options = setup.pst_options;
  options.paths_per_angle = rays;
  if (max_order) options.max_order = *max_order;
  FocalMap out;
  if (theta_deg) {
    out.source = fmt::format("collimated theta = {:g} deg, psi = {:g} deg, E_in = 1 W/m2", *theta_deg, psi_deg);
    const study::TraceProblem traced = study::trace_problem(setup.mesh, setup.rules, setup.focal_receiver,
                                                            setup.lens ? &*setup.lens : nullptr);
    const raytrace::SourceDirection dir{deg_to_rad(*theta_deg), deg_to_rad(psi_deg)};
    out.map = traced_call(threads, [&] {
      return study::with_progress("render", options, [&](const raytrace::PstOptions& o) {
        return raytrace::estimate_focal_map(traced.problem, dir, o, spec);
      });
    });
  } else {
    const double h_km = altitude_km.value_or(setup.altitudes_km.front());
    const double phi_deg = elevation_deg.value_or(setup.elevations_deg.front());
    if (!(std::isfinite(h_km) && h_km > 0)) throw_input_error("--altitude-km {}: must be a positive altitude", h_km);
    if (!(std::isfinite(phi_deg) && std::abs(phi_deg) <= 90))
      throw_input_error("--elevation-deg {}: must be within -90..90", phi_deg);
    out.source = fmt::format("{} of the albedo case H = {:g} km, phi = {:g} deg", source == "sun" ? "the Sun" : "the Earth",
                             h_km, phi_deg);
    out.map = traced_call(threads, [&] {
      return study::scenario_focal_map(setup, h_km, phi_deg, source == "sun" ? study::MapSource::sun : study::MapSource::earth,
                                       options, spec)
          .map;
    });
  }
  return out;
}

}  // namespace

void bind_focal_map(py::module_& m) {
  py::options options;  // the docstrings start with their own signature, units named
  options.disable_function_signatures();
  py::class_<FocalMap>(m, "FocalMap",
                       "A focal-plane irradiance map: rows x cols pixels centred on the boresight image point, row 0 at "
                       "+y (top), column 0 at -x (left), as `stray render` writes it.")
      .def_property_readonly("irradiance_w_m2", [](const FocalMap& f) {
        const auto& s = f.map.spec;
        py::array_t<double> a({s.rows, s.cols});
        std::copy(f.map.irradiance_w_m2.begin(), f.map.irradiance_w_m2.end(), a.mutable_data());
        return a;
      }, "Irradiance per pixel in W/m^2, shape (rows, cols) (a collimated source: per unit E_in = 1 W/m^2, a local PST).")
      .def_property_readonly("extent_mm", [](const FocalMap& f) {
        const double w = f.map.spec.width_m * kMToMm, h = f.map.spec.height_m * kMToMm;
        return std::vector<double>{-w / 2, w / 2, -h / 2, h / 2};
      }, "(left, right, bottom, top) of the map on the focal plane in mm: matplotlib's imshow(extent=...).")
      .def_property_readonly("pixel_area_m2", [](const FocalMap& f) { return f.map.pixel_area_m2(); }, "Area of one pixel, m^2.")
      .def_property_readonly("integral_w", [](const FocalMap& f) { return f.map.integral_w(); },
                             "sum(irradiance_w_m2 * pixel_area_m2): the power landing on the map, W.")
      .def_property_readonly("direct_power_w", [](const FocalMap& f) { return f.map.direct_power_w; }, "Power landing on the map unscattered, W.")
      .def_property_readonly("scattered_power_w", [](const FocalMap& f) { return f.map.scattered_power_w; }, "Power landing on the map after scatter, W.")
      .def_property_readonly("mean_w_m2", [](const FocalMap& f) { return f.map.pst.pst.mean; }, "Mean irradiance over the map rectangle, W/m^2.")
      .def_property_readonly("mean_err_w_m2", [](const FocalMap& f) { return f.map.pst.pst.std_error; }, "1 sigma of mean_w_m2, W/m^2.")
      .def_property_readonly("focal_length_mm", [](const FocalMap& f) { return f.map.focal_length_m * kMToMm; }, "Focal length, mm.")
      .def_property_readonly("source", [](const FocalMap& f) { return f.source; }, "What was traced.")
      .def("__repr__", [](const FocalMap& f) {
        return fmt::format("stray.FocalMap({}x{} px over {:.4g} mm, {})", f.map.spec.cols, f.map.spec.rows,
                           f.map.spec.width_m * kMToMm, f.source);
      });

  m.def("focal_map", &focal_map, py::arg("scenario") = py::none(), py::kw_only(), py::arg("altitude_km") = py::none(),
        py::arg("elevation_deg") = py::none(), py::arg("source") = "earth", py::arg("theta_deg") = py::none(),
        py::arg("psi_deg") = 0.0, py::arg("rays") = 1'000'000, py::arg("pixels") = 256, py::arg("size_mm") = py::none(),
        py::arg("max_order") = py::none(), py::arg("seed") = 1, py::arg("threads") = py::none(),
        R"(focal_map(scenario=None, *, altitude_km=None, elevation_deg=None, source='earth', theta_deg=None,
          psi_deg=0.0, rays=1000000, pixels=256, size_mm=None, max_order=None, seed=1, threads=None) -> FocalMap

The focal-plane irradiance map of the scenario, as `stray render --scenario`: the Earth (or with
source='sun' the Sun) of the albedo case at altitude_km (KM) and elevation_deg (DEGREES; default
the scenario's first case) traced through the baffle and lens, each pixel in W/m^2. With theta_deg
(DEGREES, and psi_deg) a collimated source of E_in = 1 W/m^2 instead (`stray render --pst-map`):
each pixel is then a local PST. pixels x pixels over size_mm (MM; default: the focal mask with a
25 % margin). The map is in .irradiance_w_m2 (numpy (rows, cols)), its extent in .extent_mm.)");
}

}  // namespace stray::python
