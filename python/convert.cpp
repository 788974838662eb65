// Conversions shared by the bindings (python/bindings.h).
#include <cmath>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <pybind11/stl.h>

#include "core/error.h"
#include "python/bindings.h"
#include "study/range_parse.h"

namespace stray::python {
namespace {

bool is_path_like(const py::handle& h) {
  return py::isinstance<py::str>(h) || py::hasattr(h, "__fspath__");
}

std::string path_text(const py::handle& h) {
  return py::str(py::module_::import("os").attr("fspath")(h)).cast<std::string>();
}

void flatten(const py::dict& d, const std::string& prefix, std::vector<std::pair<std::string, std::string>>& sets) {
  for (const auto& [k, v] : d) {
    const std::string key = prefix + py::str(k).cast<std::string>();
    bool schema_key = false;
    for (const auto& spec : study::scenario_schema()) schema_key = schema_key || spec.path == key;
    if (py::isinstance<py::dict>(v) && !schema_key) {
      flatten(py::reinterpret_borrow<py::dict>(v), key + ".", sets);
    } else {
      sets.emplace_back(key, toml_value(v));
    }
  }
}

}  // namespace

std::vector<std::pair<std::string, std::string>> scenario_settings(const py::dict& keys) {
  std::vector<std::pair<std::string, std::string>> sets;
  flatten(keys, "", sets);
  return sets;
}

std::string toml_value(const py::handle& value) {
  if (py::isinstance<py::bool_>(value)) return value.cast<bool>() ? "true" : "false";
  if (py::isinstance<py::int_>(value)) return py::str(value).cast<std::string>();
  if (py::isinstance<py::float_>(value)) {
    const double x = value.cast<double>();
    if (!std::isfinite(x)) return std::isnan(x) ? "nan" : (x > 0 ? "inf" : "-inf");
    std::string t = fmt::format("{}", x);  // shortest round-trip text
    if (t.find_first_of(".eE") == std::string::npos) t += ".0";
    return t;
  }
  if (py::isinstance<py::str>(value) || py::hasattr(value, "__fspath__"))
    return nlohmann::json(path_text(value)).dump();  // a JSON string is a TOML basic string
  if (py::isinstance<py::dict>(value)) {
    std::string t = "{";
    bool first = true;
    for (const auto& [k, v] : py::reinterpret_borrow<py::dict>(value)) {
      t += fmt::format("{}{} = {}", first ? "" : ", ", nlohmann::json(py::str(k).cast<std::string>()).dump(), toml_value(v));
      first = false;
    }
    return t + "}";
  }
  if (py::isinstance<py::sequence>(value) || py::hasattr(value, "tolist")) {
    const py::object list = py::hasattr(value, "tolist") ? value.attr("tolist")() : py::reinterpret_borrow<py::object>(value);
    std::string t = "[";
    bool first = true;
    for (const auto& v : list) {
      t += (first ? "" : ", ") + toml_value(v);
      first = false;
    }
    return t + "]";
  }
  if (py::hasattr(value, "item")) return toml_value(value.attr("item")());  // numpy scalars
  throw_input_error("scenario value {}: not a number, string, bool, list or dict",
                    py::repr(value).cast<std::string>());
}

study::Scenario scenario_arg(const py::object& scenario) {
  if (scenario.is_none()) return study::Scenario::from_command_line("", {});
  if (py::isinstance<study::Scenario>(scenario)) return scenario.cast<study::Scenario>();
  if (is_path_like(scenario)) return study::Scenario::from_command_line(path_text(scenario), {});
  if (py::isinstance<py::dict>(scenario)) {
    std::vector<std::string> sets;
    for (const auto& [key, value] : scenario_settings(py::reinterpret_borrow<py::dict>(scenario)))
      sets.push_back(key + "=" + value);
    return study::Scenario::from_command_line("", sets);
  }
  throw_input_error("scenario: expected None, a file path, a dict or a stray.Scenario, got {}",
                    py::repr(scenario.get_type()).cast<std::string>());
}

std::string scenario_label(const py::object& scenario) {
  if (scenario.is_none()) return "built-in default scenario (= assets/scenarios/starmapper.toml)";
  if (is_path_like(scenario)) return path_text(scenario);
  if (py::isinstance<study::Scenario>(scenario)) {
    const auto& file = scenario.cast<const study::Scenario&>().file();
    return file.empty() ? "stray.Scenario (over the built-in default)" : file.string();
  }
  return "dict (over the built-in default scenario)";
}

std::vector<double> degrees_arg(const py::handle& value, const char* name) {
  if (py::isinstance<py::str>(value)) return study::parse_range(value.cast<std::string>(), name, 100'000);
  if (py::isinstance<py::float_>(value) || py::isinstance<py::int_>(value)) return {value.cast<double>()};
  const py::object list = py::hasattr(value, "tolist") ? value.attr("tolist")() : py::reinterpret_borrow<py::object>(value);
  if (py::isinstance<py::float_>(list) || py::isinstance<py::int_>(list)) return {list.cast<double>()};
  std::vector<double> out;
  for (const auto& v : list) {
    const double x = v.cast<double>();
    if (!std::isfinite(x)) throw_input_error("{}: {} is not finite", name, x);
    out.push_back(x);
  }
  if (out.empty()) throw_input_error("{}: no angle given", name);
  return out;
}

py::object to_python(const nlohmann::json& j) {
  return py::module_::import("json").attr("loads")(j.dump());
}

}  // namespace stray::python
