// The design space (study/design_space.h): variables, their start values, constraints.
#include "study/design_space.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <map>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "core/error.h"
#include "geometry/baffle_builder.h"

namespace stray::study {
namespace {

double parse_finite(const std::string& text, const std::string& what) {
  double v = 0;
  const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (text.empty() || ec != std::errc() || ptr != text.data() + text.size() || !std::isfinite(v))
    throw_input_error("{}: '{}' is not a number", what, text);
  return v;
}

// The optics keys: the first parameter of every term of that kind in optics.lens_scatter.
const char* optics_term(const std::string& key) {
  if (key == "cl_level") return "cl";
  if (key == "roughness_nm") return "roughness";
  return nullptr;
}

// materials.assign index of the rule whose pattern is `pattern`, or -1.
int rule_index(const std::vector<std::string>& rules, const std::string& pattern) {
  for (std::size_t i = 0; i < rules.size(); ++i) {
    const auto eq = rules[i].find('=');
    if (eq != std::string::npos && rules[i].substr(0, eq) == pattern) return static_cast<int>(i);
  }
  return -1;
}

// "PATTERN=lambertian:0.04" → ("lambertian", "0.04").
std::pair<std::string, std::string> rule_model(const std::string& rule) {
  const std::string model = rule.substr(rule.find('=') + 1);
  const auto colon = model.find(':');
  if (colon == std::string::npos) return {model, ""};
  return {model.substr(0, colon), model.substr(colon + 1)};
}

}  // namespace

std::string with_term_parameter(const std::string& model, const std::string& term, double value) {
  std::vector<std::string> pieces = scatter_model_terms(model);
  bool found = false;
  for (auto& piece : pieces)
    if (piece.rfind(term + ":", 0) == 0) {
      const std::size_t comma = piece.find(',');
      piece = fmt::format("{}:{}{}", term, value, comma == std::string::npos ? "" : piece.substr(comma));
      found = true;
    }
  if (!found) pieces.push_back(fmt::format("{}:{}", term, value));
  return fmt::format("{}", fmt::join(pieces, "+"));
}

DesignVariable parse_design_variable(const std::string& text, const Scenario& base) {
  const auto eq = text.rfind('=');
  if (eq == std::string::npos || eq == 0) throw_input_error("--vary '{}': expected KEY=MIN:MAX", text);
  DesignVariable v;
  v.key = text.substr(0, eq);
  const std::string range = text.substr(eq + 1);
  const auto colon = range.find(':');
  if (colon == std::string::npos || range.find(':', colon + 1) != std::string::npos)
    throw_input_error("--vary {}: '{}' is not MIN:MAX", v.key, range);
  v.min = parse_finite(range.substr(0, colon), "--vary " + v.key + " MIN");
  v.max = parse_finite(range.substr(colon + 1), "--vary " + v.key + " MAX");
  if (!(v.min < v.max)) throw_input_error("--vary {}: MIN {} must be below MAX {}", v.key, v.min, v.max);

  if (v.key.rfind("reflectance:", 0) == 0) {
    v.kind = DesignVariable::Kind::reflectance;
    v.pattern = v.key.substr(std::string("reflectance:").size());
    const auto& rules = base.strings("materials.assign");
    const int i = rule_index(rules, v.pattern);
    if (i < 0)
      throw_input_error("--vary {}: no materials.assign rule has the pattern '{}' (the rules: {})", v.key, v.pattern,
                        fmt::join(rules, ", "));
    const auto [model, params] = rule_model(rules[i]);
    if (model != "lambertian" && model != "mirror")
      throw_input_error("--vary {}: the rule '{}' is {}; only lambertian:RHO and mirror:R have one reflectance to vary",
                        v.key, rules[i], model);
    if (v.min < 0 || v.max > 1) throw_input_error("--vary {}: a reflectance must lie in [0, 1]", v.key);
    return v;
  }
  if (optics_term(v.key)) {
    v.kind = DesignVariable::Kind::optics;
    v.unit = v.key == "cl_level" ? "" : "nm";
    if (base.string("optics.model") == "lens")
      throw_input_error("--vary {}: varies the ideal lens's optics.lens_scatter; the scenario traces a lens", v.key);
    if (v.min < 0) throw_input_error("--vary {}: must not be negative", v.key);
    return v;
  }
  const auto& keys = geometry::baffle_keys();
  const auto it = std::find_if(keys.begin(), keys.end(), [&](const auto& k) { return k.name == v.key; });
  if (it == keys.end())
    throw_input_error("--vary {}: not a baffle generator key (see stray baffle generate --help), reflectance:PATTERN "
                      "(a materials.assign rule) nor an optics key (cl_level, roughness_nm)", v.key);
  if (base.has("baffle.mesh"))
    throw_input_error("--vary {}: the scenario gives baffle.mesh; a generator key varies a generated baffle", v.key);
  const auto preset = geometry::parse_baffle_preset(base.string("baffle.preset"));
  const std::string name = geometry::preset_name(preset);
  if ((" " + it->presets + " ").find(" " + name + " ") == std::string::npos)
    throw_input_error("--vary {}: not used by preset {} (only by: {})", v.key, name, it->presets);
  if (v.key == "field_x_deg" || v.key == "field_y_deg" || v.key == "field_margin_deg" || v.key == "field_half_angle_deg" ||
      v.key == "exit_radius_mm")
    throw_input_error("--vary {}: a requirement of the sensor (its field or its optics), not a baffle design freedom",
                      v.key);
  v.integer = geometry::baffle_key_is_integer(v.key);
  v.unit = it->unit;
  if (v.integer) {
    if (v.min != std::round(v.min) || v.max != std::round(v.max))
      throw_input_error("--vary {}: a whole-number key takes whole-number bounds, not {}:{}", v.key, v.min, v.max);
    if (v.max - v.min > 40) throw_input_error("--vary {}: {} values to enumerate (at most 41)", v.key, v.max - v.min + 1);
  }
  return v;
}

Scenario apply_design(const Scenario& base, const std::vector<DesignVariable>& vars, const std::vector<double>& values) {
  Scenario s = base;
  auto table = s.table("baffle.set");
  bool baffle_changed = false;
  std::vector<std::string> rules = s.strings("materials.assign");
  std::string lens_scatter = s.string("optics.lens_scatter");
  for (std::size_t i = 0; i < vars.size(); ++i) {
    const DesignVariable& v = vars[i];
    const double x = v.integer ? std::round(values[i]) : values[i];
    switch (v.kind) {
      case DesignVariable::Kind::generator:
        table[v.key] = v.integer ? fmt::format("{}", static_cast<long long>(x)) : fmt::format("{}", x);
        baffle_changed = true;
        break;
      case DesignVariable::Kind::reflectance: {
        const int k = rule_index(rules, v.pattern);
        rules[k] = fmt::format("{}={}:{}", v.pattern, rule_model(rules[k]).first, x);
        break;
      }
      case DesignVariable::Kind::optics: lens_scatter = with_term_parameter(lens_scatter, optics_term(v.key), x); break;
    }
  }
  if (baffle_changed) s.set("baffle.set", toml_inline_table(table));
  if (rules != s.strings("materials.assign")) {
    nlohmann::json list = rules;
    s.set("materials.assign", list.dump());
  }
  if (lens_scatter != s.string("optics.lens_scatter")) s.set("optics.lens_scatter", nlohmann::json(lens_scatter).dump());
  return s;
}

std::vector<DesignStart> design_start(const Scenario& base, const std::vector<DesignVariable>& vars) {
  std::vector<DesignStart> out;
  std::optional<geometry::BaffleDesign> built;  // the scenario's baffle (for vanes = auto)
  for (const DesignVariable& v : vars) {
    switch (v.kind) {
      case DesignVariable::Kind::generator: {
        const auto& table = base.table("baffle.set");
        std::vector<std::pair<std::string, std::string>> settings(table.begin(), table.end());
        const auto spec = geometry::baffle_spec(geometry::parse_baffle_preset(base.string("baffle.preset")), settings);
        std::optional<double> x = geometry::baffle_key_value(spec, v.key);
        const bool exact = x.has_value();
        if (!x && v.key == "vanes") {  // the construction's count: an even spacing of it is another design
          if (!built) built = geometry::build_baffle(spec);
          int count = 0;
          for (const auto& stop : built->stops)
            if (stop.name.find("vane_") != std::string::npos) ++count;
          x = count;
        }
        out.push_back({x, exact});
        break;
      }
      case DesignVariable::Kind::reflectance: {
        const auto& rules = base.strings("materials.assign");
        out.push_back({std::strtod(rule_model(rules[rule_index(rules, v.pattern)]).second.c_str(), nullptr), true});
        break;
      }
      case DesignVariable::Kind::optics: {
        std::optional<double> x;
        const std::string term = optics_term(v.key);
        for (const auto& piece : scatter_model_terms(base.string("optics.lens_scatter")))
          if (piece.rfind(term + ":", 0) == 0 && !x) x = std::strtod(piece.c_str() + term.size() + 1, nullptr);
        out.push_back({x.value_or(0.0), x.has_value()});  // no such term: none of it (adding one changes the model)
        break;
      }
    }
  }
  return out;
}

DesignConstraint parse_design_constraint(const std::string& text) {
  const auto le = text.find("<=");
  if (le == std::string::npos || le == 0) throw_input_error("--constraint '{}': expected NAME<=LIMIT", text);
  DesignConstraint c;
  c.name = text.substr(0, le);
  c.limit = parse_finite(text.substr(le + 2), "--constraint " + c.name + " LIMIT");
  const auto at = c.name.find('@');
  if (at != std::string::npos) {
    const std::string base = c.name.substr(0, at);
    if (base != "pst-exit" && base != "pst-focal")
      throw_input_error("--constraint {}: only pst-exit@DEG and pst-focal@DEG take an angle", c.name);
    c.at_deg = parse_finite(c.name.substr(at + 1), "--constraint " + c.name + " angle");
    if (*c.at_deg < 0 || *c.at_deg > 180) throw_input_error("--constraint {}: the angle must lie in [0, 180] deg", c.name);
    c.name = base;
  } else if (c.name == "pst-exit" || c.name == "pst-focal") {
    throw_input_error("--constraint {}: give the angle, {}@DEG<=LIMIT", c.name, c.name);
  }
  static const std::map<std::string, std::string> units = {
      {"length_mm", "mm"}, {"outer_radius_mm", "mm"}, {"wall_area_cm2", "cm²"}, {"pst-exit", ""},
      {"pst-focal", ""},   {"exit", "W/m²"},          {"focal", "W/m²"},        {"elevation", "deg"}};
  const auto it = units.find(c.name);
  if (it == units.end())
    throw_input_error("--constraint {}: unknown (length_mm, outer_radius_mm, wall_area_cm2, pst-exit@DEG, "
                      "pst-focal@DEG, exit, focal, elevation)", c.name);
  c.unit = it->second;
  if (c.name != "elevation" && !(c.limit > 0)) throw_input_error("--constraint {}: the limit must be positive", c.name);
  return c;
}

}  // namespace stray::study
