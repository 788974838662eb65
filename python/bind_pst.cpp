// stray.pst(...) → stray.PstResult: the PST curve of `stray pst` (raytrace::compute_pst on the
// problem of study/lens_setup.h trace_problem): with baffle= and no scenario the --baffle mode and
// its defaults (study/pst_baffle_mode.h), else the scenario's set-up from study::setup_run with the
// keyword arguments over it, as the CLI's flags.
#include <chrono>
#include <optional>
#include <string>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "core/error.h"
#include "core/units.h"
#include "python/baffle.h"
#include "python/bindings.h"
#include "python/pst_result.h"
#include "geometry/mesh_io.h"
#include "raytrace/material_map.h"
#include "study/lens_setup.h"
#include "study/pst_baffle_mode.h"
#include "study/pst_output.h"
#include "study/pst_trace.h"
#include "study/run_setup.h"

namespace stray::python {
namespace {

raytrace::PstMethod method_arg(const std::string& name) {
  for (auto m : {raytrace::PstMethod::forward, raytrace::PstMethod::forward_analog, raytrace::PstMethod::adjoint,
                 raytrace::PstMethod::adjoint_binned})
    if (name == raytrace::method_name(m)) return m;
  throw_input_error("method {}: not one of forward, forward-analog, adjoint, adjoint-binned", name);
}

template <typename Value>
py::array_t<double> column(const raytrace::PstCurve& c, Value value) {
  py::array_t<double> a(static_cast<py::ssize_t>(c.points.size()));
  auto out = a.mutable_unchecked<1>();
  for (std::size_t i = 0; i < c.points.size(); ++i) out(static_cast<py::ssize_t>(i)) = value(c.points[i]);
  return a;
}

std::vector<std::string> part_names(const raytrace::PstCurve& c) {
  std::vector<std::string> names;
  if (!c.points.empty())
    for (const auto& [name, value] : c.points.front().by_part) names.push_back(name);
  return names;
}

// material=: one rule or a sequence of rules, as --material.
std::vector<raytrace::MaterialRule> material_arg(const py::object& material) {
  std::vector<std::string> texts;
  if (py::isinstance<py::str>(material)) texts.push_back(material.cast<std::string>());
  else texts = material.cast<std::vector<std::string>>();
  if (texts.empty())
    throw_input_error("--material: no material rule given; map every part, e.g. --material '*=lambertian:0.04'");
  std::vector<raytrace::MaterialRule> rules;
  for (const auto& m : texts) rules.push_back(raytrace::parse_material_rule(m, "--material"));
  return rules;
}

// baffle=: a stray.Baffle, or a mesh file (str or os.PathLike) read in `units`.
geometry::Mesh baffle_arg(const py::object& baffle, const std::string& units) {
  if (py::isinstance<Baffle>(baffle)) return baffle.cast<const Baffle&>().mesh;
  const std::string path = py::str(py::module_::import("os").attr("fspath")(baffle)).cast<std::string>();
  return geometry::import_mesh(path, geometry::parse_length_unit(units, "--units"));
}

struct PstArgs {
  py::object scenario, baffle, material, angles, azimuth_deg;
  std::optional<std::uint64_t> rays;
  std::optional<std::string> method;
  std::string receiver = "exit";
  std::optional<std::string> mask;
  std::optional<double> aperture_radius_mm, focal_length_mm, slit_width_deg;
  std::string units = "mm";
  std::optional<int> max_order;
  std::optional<double> target_rel_err;
  std::uint64_t seed = 1;
  std::optional<int> threads;
};

// What one trace needs: the problem, the directions, the method and the options.
struct PstCall {
  std::optional<study::TraceProblem> traced;
  std::vector<double> angles_deg, azimuths_deg;
  raytrace::PstMethod method = raytrace::PstMethod::forward;
  raytrace::PstOptions options;
};

// baffle= without a scenario: `stray pst --baffle FILE` with its defaults (study/pst_baffle_mode.h).
PstCall baffle_mode(const PstArgs& a) {
  PstCall c;
  c.method = method_arg(a.method.value_or(study::kPstMethod));
  if (a.angles.is_none()) throw_input_error("stray pst: --angles A:B:STEP is required with --baffle");
  c.angles_deg = degrees_arg(a.angles, "--angles");
  c.azimuths_deg = a.azimuth_deg.is_none() ? std::vector<double>{0.0} : degrees_arg(a.azimuth_deg, "--azimuth-deg");
  if (a.material.is_none())
    throw_input_error("--material: no material rule given; map every part, e.g. --material '*=lambertian:0.04'");
  const std::vector<raytrace::MaterialRule> rules = material_arg(a.material);
  const double r_mm = a.aperture_radius_mm.value_or(study::kPstApertureRadiusMm);
  const double f_mm = a.focal_length_mm.value_or(study::kPstFocalLengthMm);
  study::check_pst_optics(r_mm, f_mm);
  const std::string mask = a.mask.value_or("none");
  raytrace::Receiver receiver = raytrace::Receiver::exit_aperture(r_mm * kMmToM);
  if (a.receiver == "exit") {
    if (mask != "none") throw_input_error("--mask {}: a mask needs --receiver focal", mask);
  } else {
    receiver = raytrace::Receiver::focal_plane(r_mm * kMmToM, f_mm * kMmToM,
                                               study::pst_focal_mask(mask, f_mm * kMmToM, a.slit_width_deg.value_or(0.0)));
  }
  c.options.paths_per_angle = a.rays.value_or(study::kPstRays);
  c.options.max_order = a.max_order.value_or(study::kPstMaxOrder);
  c.options.max_ghost_order = study::kPstMaxGhostOrder;
  c.options.target_rel_err = a.target_rel_err.value_or(0.0);
  c.options.seed = a.seed;
  c.traced.emplace(study::trace_problem(baffle_arg(a.baffle, a.units), rules, receiver, nullptr));
  return c;
}

// A scenario (or the built-in default) with the arguments given over its values, as
// `stray pst --scenario FILE` flags.
PstCall scenario_mode(const PstArgs& a) {
  for (const auto& [name, given] : {std::pair{"mask", a.mask.has_value()}, std::pair{"aperture_radius_mm", a.aperture_radius_mm.has_value()},
                                    std::pair{"focal_length_mm", a.focal_length_mm.has_value()},
                                    std::pair{"slit_width_deg", a.slit_width_deg.has_value()}})
    if (given)
      throw_input_error("{}=: with a scenario, set its [optics] / [focal_plane] keys instead (or give baffle= without "
                        "a scenario)", name);
  study::RunSetup setup = study::setup_run(scenario_arg(a.scenario), false, a.seed);
  PstCall c;
  c.angles_deg = a.angles.is_none() ? setup.angles_deg : degrees_arg(a.angles, "--angles");
  c.azimuths_deg = a.azimuth_deg.is_none() ? setup.azimuths_deg : degrees_arg(a.azimuth_deg, "--azimuth-deg");
  c.method = a.method ? method_arg(*a.method) : setup.method;
  c.options = setup.pst_options;
  if (a.rays) c.options.paths_per_angle = *a.rays;
  if (a.max_order) c.options.max_order = *a.max_order;
  if (a.target_rel_err) c.options.target_rel_err = *a.target_rel_err;
  if (!a.material.is_none()) setup.rules = material_arg(a.material);
  if (!a.baffle.is_none()) setup.mesh = baffle_arg(a.baffle, a.units);
  const bool focal = a.receiver == "focal";
  c.traced.emplace(study::trace_problem(setup.mesh, setup.rules, focal ? setup.focal_receiver : setup.exit_receiver,
                                        focal && setup.lens ? &*setup.lens : nullptr));
  return c;
}

PstResult trace(const PstArgs& a) {
  if (a.receiver != "exit" && a.receiver != "focal") throw_input_error("--receiver {}: exit or focal", a.receiver);
  // The bound of --rays and pst.rays (docs/cli.md "Size limits").
  if (a.rays && !(*a.rays >= 1 && *a.rays <= study::kPstMaxRays))
    throw_input_error("--rays: {} is outside [1, {}]", *a.rays, study::kPstMaxRays);
  const PstCall c = a.scenario.is_none() && !a.baffle.is_none() ? baffle_mode(a) : scenario_mode(a);
  for (double angle : c.angles_deg)
    if (angle < 0 || angle > 180) throw_input_error("--angles: off-axis angle {}° outside [0°, 180°]", angle);
  const std::vector<raytrace::SourceDirection> directions = study::source_directions(c.angles_deg, c.azimuths_deg);
  PstResult r;
  r.seed = a.seed;
  const auto start = std::chrono::steady_clock::now();
  r.curve = traced_call(a.threads, [&] {
    return study::with_progress("pst", c.options, [&](const raytrace::PstOptions& o) {
      return raytrace::compute_pst(c.traced->problem, directions, c.method, o);
    });
  });
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  study::label_points(r.curve, c.angles_deg, c.azimuths_deg);
  return r;
}

}  // namespace

void bind_pst(py::module_& m) {
  py::options options;  // the docstrings start with their own signature, units named
  options.disable_function_signatures();
  using raytrace::PstPoint;
  py::class_<PstResult>(m, "PstResult",
                        "A traced PST curve: one entry per source direction (theta outer, psi inner). PST = E_out/E_in, "
                        "dimensionless (the receiver's irradiance per unit irradiance normal to the source); errors 1 sigma.")
      .def_property_readonly("theta_deg", [](const PstResult& r) { return column(r.curve, [](const PstPoint& p) { return p.theta_deg; }); },
                             "Off-axis angle theta of each point, degrees (numpy, shape (n,)).")
      .def_property_readonly("psi_deg", [](const PstResult& r) { return column(r.curve, [](const PstPoint& p) { return p.psi_deg; }); },
                             "Source azimuth psi of each point, degrees (n,).")
      .def_property_readonly("pst", [](const PstResult& r) { return column(r.curve, [](const PstPoint& p) { return p.pst.mean; }); },
                             "PST(theta, psi), dimensionless (n,).")
      .def_property_readonly("pst_err", [](const PstResult& r) { return column(r.curve, [](const PstPoint& p) { return p.pst.std_error; }); },
                             "1 sigma standard error of pst (n,).")
      .def_property_readonly("direct", [](const PstResult& r) { return column(r.curve, [](const PstPoint& p) { return p.direct.mean; }); },
                             "Direct part (no scatter, order 0) of the PST (n,).")
      .def_property_readonly("direct_err", [](const PstResult& r) { return column(r.curve, [](const PstPoint& p) { return p.direct.std_error; }); },
                             "1 sigma of direct (n,).")
      .def_property_readonly("scattered", [](const PstResult& r) { return column(r.curve, [](const PstPoint& p) { return p.scattered.mean; }); },
                             "Scattered part (orders >= 1) of the PST (n,).")
      .def_property_readonly("scattered_err", [](const PstResult& r) { return column(r.curve, [](const PstPoint& p) { return p.scattered.std_error; }); },
                             "1 sigma of scattered (n,).")
      .def_property_readonly("truncated_fraction", [](const PstResult& r) { return column(r.curve, [](const PstPoint& p) { return p.truncated_fraction; }); },
                             "Fraction of the injected power still travelling at the max_order cut (n,).")
      .def_property_readonly("by_order", [](const PstResult& r) {
        std::size_t k = 0;
        for (const auto& p : r.curve.points) k = std::max(k, p.by_order.size());
        py::array_t<double> a({static_cast<py::ssize_t>(r.curve.points.size()), static_cast<py::ssize_t>(k)});
        auto out = a.mutable_unchecked<2>();
        for (std::size_t i = 0; i < r.curve.points.size(); ++i)
          for (std::size_t j = 0; j < k; ++j) out(i, j) = j < r.curve.points[i].by_order.size() ? r.curve.points[i].by_order[j] : 0.0;
        return a;
      }, "PST carried by exactly k scatter events, shape (n, max_order + 1); column 0 is the direct part.")
      .def_property_readonly("part_names", [](const PstResult& r) { return part_names(r.curve); },
                             "Names of the columns of by_part: the scene's parts, then lens-scatter terms.")
      .def_property_readonly("by_part", [](const PstResult& r) {
        py::dict parts;
        const std::vector<std::string> names = part_names(r.curve);
        for (std::size_t j = 0; j < names.size(); ++j)
          parts[py::str(names[j])] = column(r.curve, [j](const PstPoint& p) { return p.by_part[j].second; });
        return parts;
      }, "Scattered PST by the part of the last scatter: a dict part name -> numpy array (n,), dimensionless.")
      .def_property_readonly("mechanism_names", [](const PstResult&) {
        return std::vector<std::string>(raytrace::kMechanismNames.begin(), raytrace::kMechanismNames.end());
      }, "Names of the columns of by_mechanism: direct, baffle, optics_scatter, ghost.")
      .def_property_readonly("by_mechanism", [](const PstResult& r) {
        py::array_t<double> a({static_cast<py::ssize_t>(r.curve.points.size()), static_cast<py::ssize_t>(4)});
        auto out = a.mutable_unchecked<2>();
        for (std::size_t i = 0; i < r.curve.points.size(); ++i)
          for (std::size_t j = 0; j < 4; ++j) out(i, j) = r.curve.points[i].by_mechanism[j];
        return a;
      }, "PST by mechanism (focal receiver; sums to pst), shape (n, 4).")
      .def_property_readonly("receiver", [](const PstResult& r) { return r.curve.receiver; }, "The receiver traced ('exit aperture', 'focal plane …').")
      .def_property_readonly("method", [](const PstResult& r) { return r.curve.method; }, "The estimator.")
      .def_property_readonly("rays", [](const PstResult& r) { return r.curve.paths_per_angle; },
                             "Paths traced per angle (adjoint: per receiver); fewer than asked when target_rel_err stopped the run.")
      .def_property_readonly("target_reached", [](const PstResult& r) { return r.curve.target_reached; }, "Whether target_rel_err was met.")
      .def_property_readonly("seed", [](const PstResult& r) { return r.seed; }, "The random seed.")
      .def_property_readonly("seconds", [](const PstResult& r) { return r.seconds; }, "Wall time of the trace, s.")
      .def("points", [](const PstResult& r) { return to_python(study::pst_points_json(r.curve)); },
           "The points as `stray pst --json` lists them (dicts with by_order, by_part, …).")
      .def("csv", [](const PstResult& r) { return study::pst_csv(r.curve); },
           "The CSV of `stray pst --out FILE.csv` (theta_deg,psi_deg,pst,pst_err,direct,scattered,order1,order2,order3plus).")
      .def("__len__", [](const PstResult& r) { return r.curve.points.size(); })
      .def("__repr__", [](const PstResult& r) {
        return fmt::format("stray.PstResult({} points, {}, {}, {} paths, seed {})", r.curve.points.size(), r.curve.receiver,
                           r.curve.method, r.curve.paths_per_angle, r.seed);
      });

  m.def(
      "pst",
      [](const py::object& scenario, const py::object& baffle, const py::object& material, const py::object& angles,
         const py::object& azimuth_deg, std::optional<std::uint64_t> rays, std::optional<std::string> method,
         const std::string& receiver, std::optional<std::string> mask, std::optional<double> aperture_radius_mm,
         std::optional<double> focal_length_mm, std::optional<double> slit_width_deg, const std::string& units,
         std::optional<int> max_order, std::optional<double> target_rel_err, std::uint64_t seed,
         std::optional<int> threads) {
        return trace(PstArgs{scenario, baffle, material, angles, azimuth_deg, rays, method, receiver, mask,
                             aperture_radius_mm, focal_length_mm, slit_width_deg, units, max_order, target_rel_err,
                             seed, threads});
      },
      py::arg("scenario") = py::none(), py::kw_only(), py::arg("baffle") = py::none(), py::arg("material") = py::none(),
      py::arg("angles") = py::none(), py::arg("azimuth_deg") = py::none(), py::arg("rays") = py::none(),
      py::arg("method") = py::none(), py::arg("receiver") = "exit", py::arg("mask") = py::none(),
      py::arg("aperture_radius_mm") = py::none(), py::arg("focal_length_mm") = py::none(),
      py::arg("slit_width_deg") = py::none(), py::arg("units") = "mm", py::arg("max_order") = py::none(),
      py::arg("target_rel_err") = py::none(), py::arg("seed") = 1, py::arg("threads") = 0,
      R"(pst(scenario=None, *, baffle=None, material=None, angles=None, azimuth_deg=None, rays=None,
    method=None, receiver='exit', mask=None, aperture_radius_mm=None, focal_length_mm=None,
    slit_width_deg=None, units='mm', max_order=None, target_rel_err=None, seed=1, threads=0) -> PstResult

Point source transmittance PST(theta, psi) = E_out/E_in (dimensionless), as `stray pst --json`:
the same numbers for the same inputs and seed. Two modes, as the CLI's:

  pst(baffle=PATH, material=[...], angles='A:B:STEP', ...)   # stray pst --baffle PATH ...
  pst(scenario, ...)                                         # stray pst --scenario FILE ...

scenario            a TOML path, a dict of keys or a stray.Scenario; None with baffle= given: the
                    --baffle mode; None without baffle=: the built-in default scenario.
baffle              a mesh file (str or os.PathLike, read in `units`) or a stray.Baffle; with a
                    scenario it replaces the scenario's baffle.
material            rule(s) 'PATTERN=MODEL[:PARAMS]' ('*=lambertian:0.04'), as --material; required
                    in the --baffle mode, with a scenario they replace its [materials].
angles              off-axis angles theta in DEGREES: 'A:B:STEP' (inclusive), a number or a
                    sequence; required in the --baffle mode (scenario: default pst.angles_deg).
azimuth_deg         source azimuth psi in DEGREES, a number or a sequence (default 0, or
                    pst.azimuths_deg).
rays                paths per angle (adjoint: per receiver) (default 100000, or pst.rays).
method              'forward', 'forward-analog', 'adjoint' or 'adjoint-binned' (default 'forward',
                    or pst.method).
receiver            'exit' (the exit-aperture disk) or 'focal' (ideal lens + focal-plane mask; a
                    scenario's traced lens).
mask                --baffle mode, focal receiver: 'none' (the 3 x 6 deg field) or 'nslit'.
aperture_radius_mm  --baffle mode: exit-aperture / lens clear radius, MM (default 28).
focal_length_mm     --baffle mode: focal length of the ideal lens, MM (default 100).
slit_width_deg      --baffle mode, mask='nslit': slit width, DEGREES (default: from B = 0.54 deg^2).
units               length unit of a mesh file: 'mm' or 'm'.
max_order           most scatter events per path (default 6, or pst.max_order).
target_rel_err      stop once every angle's 1 sigma is at most this fraction of its PST.
seed                random seed (the CLI's --seed, default 1); results do not depend on threads.
threads             worker threads (0 or None: all cores, as --threads).

Returns a PstResult with numpy arrays theta_deg, psi_deg (degrees), pst, pst_err, direct,
scattered (dimensionless, 1 sigma errors), by_order (n, max_order+1) and the dict by_part
(part name -> (n,) array). Raises stray.InputError on bad input, KeyboardInterrupt on Ctrl-C.)");
}

}  // namespace stray::python
