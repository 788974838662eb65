#pragma once
// Shared pieces of the bindings (python/module.cpp and the bind_<topic>.cpp files): the scenario
// argument every function takes, the traced call with the GIL released, thread limit and Ctrl-C,
// and JSON results as Python objects. Conversions only; every number comes from the library.
#include <chrono>
#include <condition_variable>
#include <exception>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>
#include <oneapi/tbb/global_control.h>
#include <pybind11/pybind11.h>

#include "core/interrupt.h"
#include "study/scenario.h"

namespace stray::python {

namespace py = pybind11;

void bind_scenario(py::module_& m);
void bind_pst(py::module_& m);
void bind_albedo(py::module_& m);
void bind_focal_map(py::module_& m);
void bind_detect(py::module_& m);
void bind_run(py::module_& m);

// The scenario of a call: None → the built-in default, a path (str or os.PathLike) → that file,
// a dict → the default with the dict's keys over it ({"pst": {"rays": 2000}}), a Scenario → itself.
study::Scenario scenario_arg(const py::object& scenario);
// The scenario file's name as `stray run` reports it ("built-in default …", the path, or "dict").
std::string scenario_label(const py::object& scenario);

// {"pst": {"rays": 2000}, "baffle.set": {...}} → {("pst.rays", "2000"), ("baffle.set", "{...}")}: a
// nested dict stops at a schema key (a free table such as baffle.set takes the whole dict).
std::vector<std::pair<std::string, std::string>> scenario_settings(const py::dict& keys);

// A Python value as TOML text for Scenario::set (True → true, 1.5 → 1.5, "a" → "a", [..], {..}).
std::string toml_value(const py::handle& value);

// Degrees given as "A:B:STEP" (study/range_parse.h, inclusive), one number, or a sequence.
std::vector<double> degrees_arg(const py::handle& value, const char* name);

// nlohmann JSON → the Python object json.loads gives (floats round-trip exactly).
py::object to_python(const nlohmann::json& j);

// Run `work` on a worker thread with the GIL released and at most `threads` TBB workers
// (None/0: all cores, as the CLI's --threads). The calling thread wakes every 100 ms, takes the
// GIL and runs Python's signal handlers: on Ctrl-C it asks the library to stop
// (core/interrupt.h; the loops throw stray::Interrupted within a block), joins the worker and
// raises the Python error (KeyboardInterrupt). Exceptions of `work` are rethrown in the caller.
template <typename Work>
auto traced_call(std::optional<int> threads, Work&& work) -> decltype(work()) {
  using Result = decltype(work());
  std::unique_ptr<tbb::global_control> limit;
  if (threads && *threads > 0)
    limit = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                                  static_cast<std::size_t>(*threads));
  std::optional<Result> result;
  std::exception_ptr failure;
  std::optional<py::error_already_set> python_error;
  {
    std::mutex mutex;
    std::condition_variable done_cv;
    bool done = false;
    py::gil_scoped_release release;
    std::thread worker([&] {
      try {
        result.emplace(work());
      } catch (...) {
        failure = std::current_exception();
      }
      std::lock_guard<std::mutex> lock(mutex);
      done = true;
      done_cv.notify_all();
    });
    std::unique_lock<std::mutex> lock(mutex);
    while (!done) {
      if (done_cv.wait_for(lock, std::chrono::milliseconds(100), [&] { return done; })) break;
      if (python_error) continue;  // stop already asked; wait for the worker's next block
      lock.unlock();
      {
        py::gil_scoped_acquire gil;
        if (PyErr_CheckSignals() != 0) {
          python_error.emplace();  // fetches the error (KeyboardInterrupt) while the GIL is held
          request_stop();
        }
      }
      lock.lock();
    }
    lock.unlock();
    worker.join();
  }
  if (python_error) {
    clear_stop_request();
    throw std::move(*python_error);
  }
  if (failure) std::rethrow_exception(failure);
  return std::move(*result);
}

}  // namespace stray::python
