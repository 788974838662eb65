#include "study/scenario.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <sstream>

#include <fmt/format.h>
#include <toml++/toml.h>

#include "core/checkpoint.h"
#include "core/error.h"

namespace stray::study {
namespace {

const KeySpec* find_spec(const std::string& path) {
  for (const auto& s : scenario_schema())
    if (s.path == path) return &s;
  return nullptr;
}

bool is_section(const std::string& path) {
  const std::string prefix = path + ".";
  for (const auto& s : scenario_schema())
    if (s.path.compare(0, prefix.size(), prefix) == 0) return true;
  return false;
}

const char* kind_name(KeyKind k) {
  switch (k) {
    case KeyKind::number: return "a number";
    case KeyKind::integer: return "an integer";
    case KeyKind::string: return "a string";
    case KeyKind::boolean: return "true or false";
    case KeyKind::number_list: return "a list of numbers";
    case KeyKind::string_list: return "a list of strings";
    case KeyKind::free_table: return "a table";
  }
  return "?";
}

std::string where(const std::string& file, const toml::node& node) {
  const auto& src = node.source();
  return src.begin.line > 0 ? fmt::format("{}:{}", file, src.begin.line) : file;
}

void check_bounds(const KeySpec& spec, double v, const std::string& at) {
  if (!std::isfinite(v))
    throw_input_error("{}: key '{}': value must be finite", at, spec.path);
  if (v < spec.min || v > spec.max)
    throw_input_error("{}: key '{}': {} is out of range [{}, {}]{}", at, spec.path, v, spec.min, spec.max,
                      spec.unit.empty() ? "" : " " + spec.unit);
}

std::optional<double> as_number(const toml::node& n) {
  if (auto f = n.as_floating_point()) return f->get();
  if (auto i = n.as_integer()) return static_cast<double>(i->get());
  return std::nullopt;
}

ScenarioValue convert(const KeySpec& spec, const toml::node& node, const std::string& at) {
  auto wrong = [&]() -> ScenarioValue {
    throw_input_error("{}: key '{}': expected {}", at, spec.path, kind_name(spec.kind));
  };
  switch (spec.kind) {
    case KeyKind::number: {
      auto v = as_number(node);
      if (!v) return wrong();
      check_bounds(spec, *v, at);
      return *v;
    }
    case KeyKind::integer: {
      auto i = node.as_integer();
      if (!i) {
        // Accept 1e6-style floats that are whole numbers.
        auto f = node.as_floating_point();
        if (!f || f->get() != std::floor(f->get()) || std::abs(f->get()) > 9e18) return wrong();
        check_bounds(spec, f->get(), at);
        return static_cast<long long>(f->get());
      }
      check_bounds(spec, static_cast<double>(i->get()), at);
      return static_cast<long long>(i->get());
    }
    case KeyKind::string: {
      auto s = node.as_string();
      if (!s) return wrong();
      std::string v = s->get();
      if (!spec.choices.empty() && std::find(spec.choices.begin(), spec.choices.end(), v) == spec.choices.end())
        throw_input_error("{}: key '{}': '{}' is not one of: {}", at, spec.path, v, fmt::join(spec.choices, ", "));
      return v;
    }
    case KeyKind::boolean: {
      auto b = node.as_boolean();
      if (!b) return wrong();
      return b->get();
    }
    case KeyKind::number_list: {
      auto a = node.as_array();
      if (!a) return wrong();
      std::vector<double> v;
      for (const auto& e : *a) {
        auto x = as_number(e);
        if (!x) return wrong();
        check_bounds(spec, *x, at);
        v.push_back(*x);
      }
      return v;
    }
    case KeyKind::string_list: {
      auto a = node.as_array();
      if (!a) return wrong();
      std::vector<std::string> v;
      for (const auto& e : *a) {
        auto s = e.as_string();
        if (!s) return wrong();
        v.push_back(s->get());
      }
      return v;
    }
    case KeyKind::free_table: {
      auto t = node.as_table();
      if (!t) return wrong();
      std::map<std::string, std::string> v;
      for (auto&& [k, e] : *t) {
        if (auto s = e.as_string()) v[std::string(k.str())] = s->get();
        else if (auto x = as_number(e)) v[std::string(k.str())] = fmt::format("{}", *x);
        else if (auto b = e.as_boolean()) v[std::string(k.str())] = b->get() ? "true" : "false";
        else throw_input_error("{}: key '{}.{}': expected a number or a string", where(at, e), spec.path, k.str());
      }
      return v;
    }
  }
  return wrong();
}

ScenarioValue parse_literal(const KeySpec& spec, const std::string& toml_text, const std::string& at) {
  toml::table t;
  try {
    t = toml::parse("v = " + toml_text);
  } catch (const toml::parse_error& e) {
    throw_input_error("{}: key '{}': '{}' is not a TOML value ({})", at, spec.path, toml_text, e.description());
  }
  return convert(spec, *t.get("v"), at);
}

void walk(const toml::table& table, const std::string& prefix, const std::string& file,
          std::map<std::string, ScenarioValue>& values, std::map<std::string, std::string>& origins) {
  for (auto&& [k, node] : table) {
    const std::string path = prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
    const std::string at = where(file, node);
    if (const KeySpec* spec = find_spec(path)) {
      values[path] = convert(*spec, node, at);
      origins[path] = at;
    } else if (node.is_table() && is_section(path)) {
      walk(*node.as_table(), path, file, values, origins);
    } else {
      throw_input_error("{}: unknown key '{}' (see `stray run --print-defaults` for every key)", at, path);
    }
  }
}

}  // namespace

Scenario Scenario::defaults() {
  Scenario s;
  for (const auto& spec : scenario_schema())
    if (!spec.default_toml.empty()) s.values_[spec.path] = parse_literal(spec, spec.default_toml, "schema");
  return s;
}

Scenario Scenario::load(const std::filesystem::path& file) {
  Scenario s = defaults();
  s.file_ = file;
  if (!std::filesystem::is_regular_file(file))
    throw_input_error("{}: scenario file not found", file.string());
  note_input_file(file);
  toml::table table;
  try {
    table = toml::parse_file(file.string());
  } catch (const toml::parse_error& e) {
    throw_input_error("{}:{}: {}", file.string(), e.source().begin.line, e.description());
  }
  walk(table, "", file.string(), s.values_, s.origins_);
  return s;
}

Scenario Scenario::parse(const std::string& toml_text, const std::filesystem::path& file) {
  Scenario s = defaults();
  s.file_ = file;
  toml::table table;
  try {
    table = toml::parse(toml_text, file.string());
  } catch (const toml::parse_error& e) {
    throw_input_error("{}:{}: {}", file.string(), e.source().begin.line, e.description());
  }
  walk(table, "", file.string(), s.values_, s.origins_);
  return s;
}

Scenario Scenario::from_command_line(const std::string& file, const std::vector<std::string>& sets) {
  Scenario s = file.empty() ? defaults() : load(file);
  for (const auto& kv : sets) {
    const auto eq = kv.find('=');
    if (eq == std::string::npos || eq == 0) throw_input_error("--set '{}': expected KEY=VALUE", kv);
    s.set(kv.substr(0, eq), kv.substr(eq + 1));
  }
  return s;
}

void Scenario::set(const std::string& key, const std::string& toml_value) {
  const KeySpec* spec = find_spec(key);
  if (!spec) throw_input_error("--set {}: unknown scenario key", key);
  values_[key] = parse_literal(*spec, toml_value, "--set");
  origins_[key] = "--set";
}

const ScenarioValue& Scenario::value(const std::string& key) const {
  auto it = values_.find(key);
  if (it == values_.end()) {
    if (!find_spec(key)) check_failed(("scenario key '" + key + "' is not in the schema").c_str(), __FILE__, __LINE__);
    throw_input_error("{}: key '{}' is required here", file_.empty() ? "scenario" : file_.string(), key);
  }
  return it->second;
}

double Scenario::number(const std::string& key) const { return std::get<double>(value(key)); }
long long Scenario::integer(const std::string& key) const { return std::get<long long>(value(key)); }
const std::string& Scenario::string(const std::string& key) const { return std::get<std::string>(value(key)); }
bool Scenario::flag(const std::string& key) const { return std::get<bool>(value(key)); }
const std::vector<double>& Scenario::numbers(const std::string& key) const {
  return std::get<std::vector<double>>(value(key));
}
const std::vector<std::string>& Scenario::strings(const std::string& key) const {
  return std::get<std::vector<std::string>>(value(key));
}
const std::map<std::string, std::string>& Scenario::table(const std::string& key) const {
  return std::get<std::map<std::string, std::string>>(value(key));
}
bool Scenario::has(const std::string& key) const { return values_.count(key) > 0; }
bool Scenario::given(const std::string& key) const { return origins_.count(key) > 0; }

std::filesystem::path Scenario::path(const std::string& key) const {
  std::filesystem::path p = string(key);
  if (p.is_relative() && !file_.empty()) p = file_.parent_path() / p;
  return p;
}

std::string Scenario::origin(const std::string& key) const {
  auto it = origins_.find(key);
  return it == origins_.end() ? "default" : it->second;
}

nlohmann::json Scenario::to_json() const {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& [key, v] : values_)
    std::visit([&j, &k = key](const auto& x) { j[k] = x; }, v);  // clang 14: no capture of a binding
  return j;
}

namespace {

// A scatter model with its relative `table:FILE` terms made absolute against `folder`.
std::string absolute_tables(const std::string& model, const std::filesystem::path& folder) {
  std::vector<std::string> terms = scatter_model_terms(model);
  if (terms.empty()) return model;
  for (auto& term : terms)
    if (term.rfind("table:", 0) == 0) {
      const std::filesystem::path file = term.substr(6);
      if (file.is_relative() && !folder.empty()) term = "table:" + (folder / file).string();
    }
  return fmt::format("{}", fmt::join(terms, "+"));
}

std::string toml_number(double v) { return fmt::format("{}", v); }

}  // namespace

std::vector<std::string> scatter_model_terms(const std::string& model) {
  std::vector<std::string> out;
  if (model == "none") return out;
  std::size_t begin = 0;
  while (true) {
    const std::size_t plus = model.find('+', begin);
    out.push_back(model.substr(begin, plus == std::string::npos ? std::string::npos : plus - begin));
    if (plus == std::string::npos) break;
    begin = plus + 1;
  }
  return out;
}

std::string toml_inline_table(const std::map<std::string, std::string>& table) {
  std::vector<std::string> items;
  for (const auto& [k, x] : table) {
    char* end = nullptr;
    std::strtod(x.c_str(), &end);
    const bool number = !x.empty() && end == x.c_str() + x.size();
    items.push_back(fmt::format("{} = {}", k, number ? x : nlohmann::json(x).dump()));
  }
  return fmt::format("{{{}}}", fmt::join(items, ", "));
}

std::string Scenario::to_toml() const {
  std::ostringstream out;
  std::string section;
  const std::filesystem::path folder = file_.empty() ? std::filesystem::path() : std::filesystem::absolute(file_).parent_path();
  for (const auto& spec : scenario_schema()) {
    if (!given(spec.path)) continue;
    const auto dot = spec.path.rfind('.');
    const std::string sec = spec.path.substr(0, dot), name = spec.path.substr(dot + 1);
    if (sec != section) {
      out << (section.empty() ? "" : "\n") << "[" << sec << "]\n";
      section = sec;
    }
    const ScenarioValue& v = values_.at(spec.path);
    std::string text;
    if (const auto* d = std::get_if<double>(&v)) {
      text = toml_number(*d);
    } else if (const auto* i = std::get_if<long long>(&v)) {
      text = std::to_string(*i);
    } else if (const auto* str = std::get_if<std::string>(&v)) {
      std::string value = *str;
      if (spec.path == "baffle.mesh" || spec.path == "optics.lens_file" || spec.path == "earth.grid_file")
        value = std::filesystem::absolute(path(spec.path)).string();
      if (spec.path == "optics.lens_scatter" || spec.path == "optics.surface_scatter") value = absolute_tables(value, folder);
      text = nlohmann::json(value).dump();
    } else if (const auto* b = std::get_if<bool>(&v)) {
      text = *b ? "true" : "false";
    } else if (const auto* list = std::get_if<std::vector<double>>(&v)) {
      std::vector<std::string> items;
      for (double x : *list) items.push_back(toml_number(x));
      text = fmt::format("[{}]", fmt::join(items, ", "));
    } else if (const auto* strings = std::get_if<std::vector<std::string>>(&v)) {
      text = nlohmann::json(*strings).dump();
    } else {
      text = toml_inline_table(std::get<std::map<std::string, std::string>>(v));
    }
    out << name << " = " << text << "\n";
  }
  return out.str();
}

const std::vector<std::string>& lens_model_keys() {
  static const std::vector<std::string> keys = {"optics.lens_file", "optics.image_plane", "optics.detector_reflectance",
                                                "optics.lens_gap_mm", "optics.surface_scatter"};
  return keys;
}

std::string scenario_reference() {
  std::ostringstream out;
  out << "# stray scenario reference: every key with its unit and default.\n"
      << "# Generated by `stray run --print-defaults`; keys not given in a file take these values.\n";
  std::string section;
  for (const auto& s : scenario_schema()) {
    const auto dot = s.path.rfind('.');
    const std::string sec = dot == std::string::npos ? "" : s.path.substr(0, dot);
    const std::string name = dot == std::string::npos ? s.path : s.path.substr(dot + 1);
    if (sec != section) {
      out << "\n[" << sec << "]\n";
      section = sec;
    }
    out << "# " << s.help;
    if (!s.unit.empty()) out << " [" << s.unit << "]";
    if (!s.choices.empty()) out << " (one of: " << fmt::format("{}", fmt::join(s.choices, ", ")) << ")";
    if (s.min > -1e308 || s.max < 1e308) out << fmt::format(" (range {} .. {})", s.min, s.max);
    out << "\n";
    const auto& lens_only = lens_model_keys();
    if (s.default_toml.empty())
      out << "# " << name << " = (no default: optional)\n";
    else if (std::find(lens_only.begin(), lens_only.end(), s.path) != lens_only.end())
      out << "# " << name << " = " << s.default_toml << "  (with model = \"lens\" only)\n";
    else
      out << name << " = " << s.default_toml << "\n";
  }
  return out.str();
}

}  // namespace stray::study
