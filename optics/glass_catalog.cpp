#include "optics/glass_catalog.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <optional>

#include <fmt/format.h>
#include <toml++/toml.h>

#include "core/checkpoint.h"
#include "core/error.h"
#include "optics/toml_support.h"

#ifndef STRAY_GLASS_CATALOG_PATH
#error "STRAY_GLASS_CATALOG_PATH must be defined (optics/CMakeLists.txt)"
#endif

namespace stray::optics {
namespace {

std::string upper(std::string_view s) {
  std::string u(s);
  for (char& ch : u) ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
  return u;
}

// Levenshtein distance, ignoring case.
std::size_t edit_distance(std::string_view a, std::string_view b) {
  const std::string ua = upper(a), ub = upper(b);
  std::vector<std::size_t> row(ub.size() + 1);
  for (std::size_t j = 0; j <= ub.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= ua.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= ub.size(); ++j) {
      const std::size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (ua[i - 1] == ub[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[ub.size()];
}

using toml_support::as_number;
using toml_support::where;

std::array<double, 3> three_numbers(const toml::node& node, std::string_view key, const std::string& at) {
  const auto* a = node.as_array();
  std::array<double, 3> v{};
  if (!a || a->size() != 3) throw_input_error("{}: key '{}': expected a list of 3 numbers", at, key);
  for (std::size_t j = 0; j < 3; ++j) {
    auto x = as_number(*a->get(j));
    if (!x || !std::isfinite(*x)) throw_input_error("{}: key '{}': expected a list of 3 finite numbers", at, key);
    v[j] = *x;
  }
  return v;
}

Glass read_glass(const toml::table& table, const std::string& file, const std::string& table_at) {
  Glass g;
  std::optional<std::array<double, 3>> c_um2, resonance_um;
  bool have_b = false, have_range = false;
  for (auto&& [k, node] : table) {
    const std::string key(k.str());
    const std::string at = where(file, node);
    if (key == "name" || key == "source") {
      auto s = node.as_string();
      if (!s) throw_input_error("{}: key '{}': expected a string", at, key);
      (key == "name" ? g.name : g.source) = s->get();
    } else if (key == "aliases") {
      // Read by the catalogue (it needs the glass's name); only the type is checked here.
      const auto* a = node.as_array();
      if (!a || !a->is_homogeneous(toml::node_type::string))
        throw_input_error("{}: key 'aliases': expected a list of strings", at);
    } else if (key == "b") {
      g.b = three_numbers(node, key, at);
      have_b = true;
    } else if (key == "c_um2") {
      c_um2 = three_numbers(node, key, at);
    } else if (key == "resonance_um") {
      resonance_um = three_numbers(node, key, at);
    } else if (key == "wavelength_range_um") {
      const auto* a = node.as_array();
      std::optional<double> lo, hi;
      if (a && a->size() == 2) lo = as_number(*a->get(0)), hi = as_number(*a->get(1));
      if (!lo || !hi || !(*lo > 0.0) || !(*hi > *lo))
        throw_input_error("{}: key 'wavelength_range_um': expected [min, max] with 0 < min < max", at);
      g.min_wavelength_m = *lo * 1e-6;
      g.max_wavelength_m = *hi * 1e-6;
      have_range = true;
    } else if (key == "nd" || key == "vd") {
      auto x = as_number(node);
      if (!x || !(*x > 0.0) || !std::isfinite(*x)) throw_input_error("{}: key '{}': expected a positive number", at, key);
      (key == "nd" ? g.nd : g.vd) = *x;
    } else {
      throw_input_error("{}: unknown key '{}' in a [[glass]] table (known: name, aliases, b, c_um2, "
                        "resonance_um, wavelength_range_um, nd, vd, source)", at, key);
    }
  }
  if (g.name.empty()) throw_input_error("{}: [[glass]] without a 'name'", table_at);
  if (!have_b) throw_input_error("{}: glass '{}': key 'b' is required", table_at, g.name);
  if (c_um2.has_value() == resonance_um.has_value())
    throw_input_error("{}: glass '{}': give exactly one of 'c_um2' and 'resonance_um'", table_at, g.name);
  if (!have_range) throw_input_error("{}: glass '{}': key 'wavelength_range_um' is required", table_at, g.name);
  if (c_um2) g.c_um2 = *c_um2;
  else for (std::size_t j = 0; j < 3; ++j) g.c_um2[j] = (*resonance_um)[j] * (*resonance_um)[j];
  g.dispersion = Dispersion::sellmeier;
  return g;
}

}  // namespace

double Glass::index(double wavelength_m) const {
  if (!(wavelength_m > 0.0) || !std::isfinite(wavelength_m))
    throw_input_error("glass '{}': wavelength {} m is not a positive number", name, wavelength_m);
  if (wavelength_m < min_wavelength_m * (1 - 1e-12) || wavelength_m > max_wavelength_m * (1 + 1e-12))
    throw_input_error("glass '{}': wavelength {:.1f} nm is outside the range of its data, {:.0f} to {:.0f} nm",
                      name, wavelength_m * 1e9, min_wavelength_m * 1e9, max_wavelength_m * 1e9);
  if (dispersion == Dispersion::model) {
    const auto inv2 = [](double l) { return 1.0 / (l * l); };
    return nd + (nd - 1.0) / vd * (inv2(wavelength_m) - inv2(kLineD_m)) / (inv2(kLineF_m) - inv2(kLineC_m));
  }
  const double l2 = (wavelength_m * 1e6) * (wavelength_m * 1e6);
  double n2 = 1.0;
  for (std::size_t j = 0; j < 3; ++j) n2 += b[j] * l2 / (l2 - c_um2[j]);
  return std::sqrt(n2);
}

double Glass::abbe_number() const {
  return (index(kLineD_m) - 1.0) / (index(kLineF_m) - index(kLineC_m));
}

Glass model_glass(std::string name, double nd, double vd) {
  if (!(nd >= 1.0) || !std::isfinite(nd)) throw_input_error("model glass '{}': n_d = {} must be at least 1", name, nd);
  if (!(vd > 0.0) || !std::isfinite(vd)) throw_input_error("model glass '{}': V_d = {} must be positive", name, vd);
  Glass g;
  g.name = std::move(name);
  g.dispersion = Dispersion::model;
  g.nd = nd;
  g.vd = vd;
  g.source = fmt::format("model glass n_d = {}, V_d = {} (linear in 1/lambda^2)", nd, vd);
  return g;
}

GlassCatalog GlassCatalog::load(const std::filesystem::path& file) {
  const std::string f = file.string();
  if (!std::filesystem::is_regular_file(file)) throw_input_error("{}: glass catalogue not found", f);
  note_input_file(file);
  toml::table root;
  try {
    root = toml::parse_file(f);
  } catch (const toml::parse_error& e) {
    throw_input_error("{}:{}: {}", f, e.source().begin.line, e.description());
  }
  GlassCatalog catalog;
  auto add_key = [&](const std::string& spelling, std::size_t index, const std::string& at) {
    const std::string key = upper(spelling);
    if (auto it = catalog.by_key_.find(key); it != catalog.by_key_.end())
      throw_input_error("{}: '{}' is already the name or an alias of glass '{}'", at, spelling,
                        catalog.glasses_[it->second].name);
    catalog.by_key_[key] = index;
    catalog.spellings_.push_back(spelling);
  };
  for (auto&& [k, node] : root) {
    if (k.str() != "glass" || !node.is_array_of_tables())
      throw_input_error("{}: unknown key '{}' (a catalogue holds [[glass]] tables only)", where(f, node), k.str());
    for (const auto& entry : *node.as_array()) {
      const auto& table = *entry.as_table();
      const std::string at = where(f, entry);
      Glass g = read_glass(table, f, at);
      const std::size_t index = catalog.glasses_.size();
      add_key(g.name, index, at);
      if (const auto* aliases = table.get_as<toml::array>("aliases")) {
        for (const auto& a : *aliases) {
          const std::string alias = a.as_string()->get();
          add_key(alias, index, where(f, a));
          catalog.aliases_[alias] = g.name;
        }
      }
      catalog.glasses_.push_back(std::move(g));
    }
  }
  if (catalog.glasses_.empty()) throw_input_error("{}: the catalogue holds no [[glass]]", f);
  return catalog;
}

std::filesystem::path GlassCatalog::standard_path() { return STRAY_GLASS_CATALOG_PATH; }

const GlassCatalog& GlassCatalog::standard() {
  static const GlassCatalog catalog = load(standard_path());
  return catalog;
}

const Glass* GlassCatalog::try_find(std::string_view name) const {
  auto it = by_key_.find(upper(name));
  return it == by_key_.end() ? nullptr : &glasses_[it->second];
}

const Glass& GlassCatalog::find(std::string_view name) const {
  if (const Glass* g = try_find(name)) return *g;
  throw_input_error("glass '{}' is not in the catalogue; nearest names: {}", name, fmt::join(closest_names(name), ", "));
}

std::vector<std::string> GlassCatalog::closest_names(std::string_view name, std::size_t count) const {
  std::vector<std::pair<std::size_t, std::string>> ranked;
  for (const auto& s : spellings_) ranked.emplace_back(edit_distance(name, s), s);
  std::stable_sort(ranked.begin(), ranked.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<std::string> names;
  for (std::size_t i = 0; i < ranked.size() && names.size() < count; ++i) names.push_back(ranked[i].second);
  return names;
}

}  // namespace stray::optics
