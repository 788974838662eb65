// stray.pst(...) → stray.PstResult: the PST curve of `stray pst --scenario` (raytrace::compute_pst
// on the problem of study/lens_setup.h trace_problem, with the scenario's set-up from
// study::setup_run and the keyword arguments over it, as the CLI's flags).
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
#include "raytrace/material_map.h"
#include "study/lens_setup.h"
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

PstResult trace(const py::object& scenario, const std::string& receiver, const py::object& angles_deg,
                const py::object& azimuth_deg, std::optional<std::uint64_t> rays, std::optional<std::string> method,
                std::optional<int> max_order, std::optional<double> target_rel_err, const py::object& baffle,
                const std::optional<std::vector<std::string>>& materials, std::uint64_t seed, std::optional<int> threads) {
  if (receiver != "exit" && receiver != "focal") throw_input_error("receiver {}: exit or focal", receiver);
  study::RunSetup setup = study::setup_run(scenario_arg(scenario), false, seed);
  // The arguments given over the scenario's values, as `stray pst --scenario` flags.
  if (!angles_deg.is_none()) setup.angles_deg = degrees_arg(angles_deg, "--angles");
  for (double a : setup.angles_deg)
    if (a < 0 || a > 180) throw_input_error("--angles: off-axis angle {}° outside [0°, 180°]", a);
  if (!azimuth_deg.is_none()) setup.azimuths_deg = degrees_arg(azimuth_deg, "--azimuth-deg");
  if (rays) setup.pst_options.paths_per_angle = *rays;
  if (method) setup.method = method_arg(*method);
  if (max_order) setup.pst_options.max_order = *max_order;
  if (target_rel_err) setup.pst_options.target_rel_err = *target_rel_err;
  if (materials) {
    setup.rules.clear();
    for (const auto& m : *materials) setup.rules.push_back(raytrace::parse_material_rule(m, "--material"));
  }
  if (!baffle.is_none()) setup.mesh = baffle.cast<const Baffle&>().mesh;
  const bool focal = receiver == "focal";
  const study::TraceProblem traced = study::trace_problem(setup.mesh, setup.rules,
                                                          focal ? setup.focal_receiver : setup.exit_receiver,
                                                          focal && setup.lens ? &*setup.lens : nullptr);
  const std::vector<raytrace::SourceDirection> directions = study::source_directions(setup.angles_deg, setup.azimuths_deg);
  PstResult r;
  r.seed = seed;
  const auto start = std::chrono::steady_clock::now();
  r.curve = traced_call(threads, [&] {
    return study::with_progress("pst", setup.pst_options, [&](const raytrace::PstOptions& o) {
      return raytrace::compute_pst(traced.problem, directions, setup.method, o);
    });
  });
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  study::label_points(r.curve, setup.angles_deg, setup.azimuths_deg);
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
        const std::size_t k = part_names(r.curve).size();
        py::array_t<double> a({static_cast<py::ssize_t>(r.curve.points.size()), static_cast<py::ssize_t>(k)});
        auto out = a.mutable_unchecked<2>();
        for (std::size_t i = 0; i < r.curve.points.size(); ++i)
          for (std::size_t j = 0; j < k; ++j) out(i, j) = r.curve.points[i].by_part[j].second;
        return a;
      }, "Scattered PST by the part of the last scatter, shape (n, len(part_names)).")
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

  m.def("pst", &trace, py::arg("scenario") = py::none(), py::kw_only(), py::arg("receiver") = "exit",
        py::arg("angles_deg") = py::none(), py::arg("azimuth_deg") = py::none(), py::arg("rays") = py::none(),
        py::arg("method") = py::none(), py::arg("max_order") = py::none(), py::arg("target_rel_err") = py::none(),
        py::arg("baffle") = py::none(), py::arg("materials") = py::none(), py::arg("seed") = 1,
        py::arg("threads") = py::none(),
        R"(pst(scenario=None, *, receiver='exit', angles_deg=None, azimuth_deg=None, rays=None, method=None,
    max_order=None, target_rel_err=None, baffle=None, materials=None, seed=1, threads=None) -> PstResult

Point source transmittance PST(theta, psi) = E_out/E_in (dimensionless) of the scenario's baffle,
as `stray pst --scenario FILE --json`: the same numbers for the same seed, rays and angles.

scenario        None (built-in default), a TOML path, a dict of keys or a stray.Scenario.
receiver        'exit' (the exit-aperture disk) or 'focal' (the lens + focal_plane mask).
angles_deg      off-axis angles theta in DEGREES: 'A:B:STEP' (inclusive), a number or a sequence
                (default: pst.angles_deg).
azimuth_deg     source azimuth psi in DEGREES, a number or a sequence (default: pst.azimuths_deg).
rays            paths per angle (adjoint: per receiver) (default: pst.rays).
method          'forward', 'forward-analog', 'adjoint' or 'adjoint-binned' (default: pst.method).
max_order       most scatter events per path (default: pst.max_order).
target_rel_err  stop once every angle's 1 sigma is at most this fraction of its PST.
baffle          a stray.Baffle (generate_baffle / import_baffle) instead of the scenario's.
materials       rules 'PATTERN=MODEL[:PARAMS]' ('*=lambertian:0.04') instead of the scenario's.
seed            random seed (the CLI's --seed, default 1); results do not depend on threads.
threads         worker threads (None: all cores, as --threads).

Returns a PstResult with numpy arrays theta_deg, psi_deg (degrees), pst, pst_err, direct,
scattered (dimensionless, 1 sigma errors), by_order (n, max_order+1), by_part (n, parts).
Raises stray.InputError on bad input, KeyboardInterrupt on Ctrl-C.)");
}

}  // namespace stray::python
