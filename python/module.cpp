// The Python module `stray` (docs/python.md): errors, logging and the version here; each topic's
// functions in its own bind_<topic>.cpp, the shared conversions in python/convert.cpp.
#include <pybind11/pybind11.h>

#include "core/error.h"
#include "core/interrupt.h"
#include "core/log.h"
#include "python/bindings.h"
#include "stray/version.h"

namespace py = pybind11;

PYBIND11_MODULE(stray, m) {

  m.doc() =
      "stray: ray-traced stray-light and baffle analysis for satellite star sensors (docs/python.md).\n\n"
      "The library behind the `stray` command line: scenarios, baffles, PST curves, Earth albedo, focal-plane\n"
      "maps, detection verdicts and the whole chain of `stray run`. Units as on the command line: angles in\n"
      "degrees (theta_deg, psi_deg), lengths in mm or km as named, irradiance in W/m^2, PST dimensionless\n"
      "(E_out/E_in). Every traced function takes seed= (default 1, as --seed) and threads= (None: all cores,\n"
      "as --threads); the same seed gives the same numbers as the CLI for any thread count. Ctrl-C raises\n"
      "KeyboardInterrupt within a second. Bad input raises stray.InputError with the CLI's message.";
  m.attr("__version__") = stray::kVersion;

  // InputError: the same text the CLI prints after "stray: error: " (exit 2).
  static py::exception<stray::InputError> input_error(m, "InputError", PyExc_ValueError);
  input_error.doc() =
      "Bad input (a file, an argument, a scenario key): the message names it and the reason, word for word as "
      "the CLI's exit-2 message after 'stray: error: '.";
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const stray::InputError& e) {
      PyErr_SetString(input_error.ptr(), e.what());
    } catch (const stray::Interrupted&) {
      PyErr_SetString(PyExc_KeyboardInterrupt, "stray: interrupted");
    }
  });

  m.def(
      "set_log_level",
      [](const std::string& level) {
        if (level == "debug") stray::set_log_level(stray::LogLevel::debug);
        else if (level == "info") stray::set_log_level(stray::LogLevel::info);
        else if (level == "warn") stray::set_log_level(stray::LogLevel::warn);
        else if (level == "error") stray::set_log_level(stray::LogLevel::error);
        else stray::throw_input_error("set_log_level: unknown level '{}' (debug, info, warn, error)", level);
      },
      py::arg("level"),
      "Messages on stderr at this level and above: 'debug', 'info' (the default, as the CLI), 'warn' (as --quiet), "
      "'error'.");

  stray::python::bind_scenario(m);
  stray::python::bind_pst(m);
  stray::python::bind_albedo(m);
  stray::python::bind_focal_map(m);
  stray::python::bind_detect(m);
  stray::python::bind_run(m);
}
