#include "optics/lens_toml.h"

#include <cmath>
#include <optional>

#include <fmt/format.h>
#include <toml++/toml.h>

#include "core/error.h"
#include "core/units.h"
#include "optics/text_encoding.h"
#include "optics/toml_support.h"

namespace stray::optics {
namespace {

using toml_support::as_number;
using toml_support::where;

class SurfaceReader {
 public:
  SurfaceReader(const std::string& file, std::size_t number) : file_(file), number_(number) {}

  [[noreturn]] void fail(const toml::node& node, std::string_view key, const std::string& why) const {
    throw_input_error("{}: surface {}: key '{}': {}", where(file_, node), number_, key, why);
  }
  double number(const toml::node& node, std::string_view key) const {
    auto v = as_number(node);
    if (!v) fail(node, key, "expected a number");
    if (std::isnan(*v)) fail(node, key, "NaN is not a value");
    return *v;
  }
  double finite(const toml::node& node, std::string_view key) const {
    const double v = number(node, key);
    if (!std::isfinite(v)) fail(node, key, "must be finite");
    return v;
  }
  std::string text(const toml::node& node, std::string_view key) const {
    auto s = node.as_string();
    if (!s) fail(node, key, "expected a string");
    return s->get();
  }

 private:
  const std::string& file_;
  std::size_t number_;
};

Surface read_surface(const toml::table& table, const std::string& file, std::size_t number, const GlassCatalog& catalog) {
  const SurfaceReader r(file, number);
  Surface s;
  const toml::node* radius = nullptr;
  const toml::node* curvature = nullptr;
  bool have_thickness = false, have_material = false, have_semi_diameter = false;
  std::string scatter, roughness, cleanliness;  // the scatter terms, joined after the loop
  for (auto&& [k, node] : table) {
    const std::string key(k.str());
    if (key == "radius_mm") {
      const double v = r.number(node, key);
      if (v == 0.0) r.fail(node, key, "0 is not a radius (omit it, or write inf, for a plane)");
      s.curvature_per_m = std::isinf(v) ? 0.0 : 1.0 / (v * kMmToM);
      radius = &node;
    } else if (key == "curvature_per_mm") {
      s.curvature_per_m = r.finite(node, key) / kMmToM;
      curvature = &node;
    } else if (key == "conic") {
      s.conic = r.finite(node, key);
    } else if (key == "thickness_mm") {
      s.thickness_m = r.finite(node, key) * kMmToM;
      have_thickness = true;
    } else if (key == "material") {
      try {
        s.material = material_from_name(r.text(node, key), catalog);
      } catch (const InputError& e) {
        r.fail(node, key, e.what());
      }
      have_material = true;
    } else if (key == "semi_diameter_mm") {
      const double v = r.finite(node, key);
      if (!(v > 0.0)) r.fail(node, key, fmt::format("{} must be positive", v));
      s.semi_diameter_m = v * kMmToM;
      have_semi_diameter = true;
    } else if (key == "coating") {
      const std::string c = r.text(node, key);
      if (c != "uncoated") {
        double reflectance = -1.0;
        if (c.rfind("ar:", 0) == 0) {
          try {
            std::size_t used = 0;
            reflectance = std::stod(c.substr(3), &used);
            if (used != c.size() - 3) reflectance = -1.0;
          } catch (const std::exception&) {
            reflectance = -1.0;
          }
        }
        if (!(reflectance >= 0.0 && reflectance < 1.0))
          r.fail(node, key, fmt::format("'{}' is not \"ar:R\" with 0 <= R < 1, or \"uncoated\"", c));
        s.coating_reflectance = reflectance;
      }
    } else if (key == "scatter") {
      scatter = r.text(node, key);
      if (scatter.empty() || scatter.find_first_of(" \t") != std::string::npos)
        r.fail(node, key, fmt::format("'{}' is not a scatter model (e.g. \"roughness:1+cl:300\", \"abg:A,B,G\", "
                                      "\"table:FILE.csv\", \"none\")", scatter));
    } else if (key == "roughness_nm") {
      const double v = r.finite(node, key);
      if (!(v > 0.0 && v <= 100.0)) r.fail(node, key, fmt::format("{} nm rms is outside (0, 100]", v));
      roughness = fmt::format("roughness:{:g}", v);
    } else if (key == "cleanliness_level") {
      const double v = r.finite(node, key);
      if (!(v >= 1.0 && v <= 1000.0)) r.fail(node, key, fmt::format("{} is outside the IEST-STD-CC1246E levels [1, 1000]", v));
      cleanliness = fmt::format("cl:{:g}", v);
    } else if (key == "stop") {
      auto b = node.as_boolean();
      if (!b) r.fail(node, key, "expected true or false");
      s.is_stop = b->get();
    } else {
      r.fail(node, key, "unknown key (known: radius_mm, curvature_per_mm, conic, thickness_mm, material, "
                        "semi_diameter_mm, coating, stop, scatter, roughness_nm, cleanliness_level)");
    }
  }
  // `none` states no scatter (overriding a run-wide default); the shorthand keys add their terms.
  if (scatter == "none" && (!roughness.empty() || !cleanliness.empty()))
    throw_input_error("{}: surface {}: scatter = \"none\" with roughness_nm or cleanliness_level", where(file, table), number);
  for (const std::string* term : {&scatter, &roughness, &cleanliness})
    if (!term->empty()) s.scatter += (s.scatter.empty() ? "" : "+") + *term;
  if (!s.scatter.empty()) s.scatter_context = fmt::format("{}: surface {} scatter", where(file, table), number);
  if (radius && curvature) r.fail(*curvature, "curvature_per_mm", "give radius_mm or curvature_per_mm, not both");
  const std::string at = where(file, table);
  if (!have_thickness) throw_input_error("{}: surface {}: key 'thickness_mm' is required", at, number);
  if (!have_material) throw_input_error("{}: surface {}: key 'material' is required", at, number);
  if (!have_semi_diameter) throw_input_error("{}: surface {}: key 'semi_diameter_mm' is required", at, number);
  return s;
}

}  // namespace

Prescription parse_lens_toml(const std::string& text, const std::string& file, const GlassCatalog& catalog) {
  toml::table root;
  try {
    root = toml::parse(text, file);
  } catch (const toml::parse_error& e) {
    throw_input_error("{}:{}: {}", file, e.source().begin.line, e.description());
  }
  Prescription p;
  p.source = file;
  p.wavelengths_m = {550e-9};
  int stops = 0;
  for (auto&& [k, node] : root) {
    const std::string key(k.str());
    const std::string at = where(file, node);
    if (key == "name") {
      auto s = node.as_string();
      if (!s) throw_input_error("{}: key 'name': expected a string", at);
      p.name = s->get();
    } else if (key == "wavelength_nm") {
      auto v = as_number(node);
      if (!v || !(*v > 0.0) || !std::isfinite(*v)) throw_input_error("{}: key 'wavelength_nm': expected a positive number", at);
      p.wavelengths_m = {*v * 1e-9};
      p.wavelengths_given = true;
    } else if (key == "surface") {
      if (!node.is_array_of_tables()) throw_input_error("{}: key 'surface': write [[surface]] tables", at);
      for (const auto& entry : *node.as_array()) {
        p.surfaces.push_back(read_surface(*entry.as_table(), file, p.surfaces.size() + 1, catalog));
        if (p.surfaces.back().is_stop && ++stops > 1)
          throw_input_error("{}: surface {}: key 'stop': a second stop (one surface only may be the stop)",
                            where(file, entry), p.surfaces.size());
      }
    } else {
      throw_input_error("{}: unknown key '{}' (known: name, wavelength_nm, [[surface]])", at, key);
    }
  }
  if (p.surfaces.empty()) throw_input_error("{}: no [[surface]] tables", file);
  p.primary_wavelength = 0;
  p.validate();
  return p;
}

Prescription read_lens_toml(const std::filesystem::path& file, const GlassCatalog& catalog) {
  return parse_lens_toml(read_text_file(file), file.string(), catalog);
}

}  // namespace stray::optics
