#include "geometry/baffle_builder.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <functional>
#include <map>
#include <set>

#include <fmt/format.h>

#include "core/error.h"
#include "core/units.h"
#include "geometry/solid_of_revolution.h"

namespace stray::geometry {

namespace {

// The starmapper defaults (assets/baffles/README.md): optics clear aperture 56 mm, N-slit field
// 6° × 3° (half-diagonal 3.354°) + 0.5° margin, exclusion angle 25°.
BaffleSpec default_spec(BafflePreset preset) {
  BaffleSpec s;
  s.preset = preset;
  s.radius_m = 55.0 * kMmToM;
  s.length_m = 250.0 * kMmToM;
  s.wall_m = 2.0 * kMmToM;
  s.segments = 128;
  s.vane_thickness_m = 1.0 * kMmToM;
  s.bevel_angle_rad = deg_to_rad(45.0);
  s.tip_radius_m = 0.025 * kMmToM;  // a machined knife edge is never sharp (issue 16)
  s.tip_clearance_m = 0.5 * kMmToM;
  s.min_gap_m = 1.0 * kMmToM;
  s.exit_radius_m = 28.0 * kMmToM;
  s.field_x_rad = deg_to_rad(6.0);
  s.field_y_rad = deg_to_rad(3.0);
  s.field_margin_rad = deg_to_rad(0.5);
  s.exclusion_angle_rad = deg_to_rad(25.0);
  s.front_radius_m = 65.0 * kMmToM;
  s.front_length_m = 100.0 * kMmToM;
  if (preset == BafflePreset::two_stage) s.radius_m = 45.0 * kMmToM;
  s.field_half_angle_rad = field_half_diagonal_rad(s.field_x_rad, s.field_y_rad) + s.field_margin_rad;
  return s;
}

constexpr const char* kAll = "tube vaned two-stage";
constexpr const char* kVaned = "vaned two-stage";
constexpr const char* kTwoStage = "two-stage";

bool applies(const std::string& presets, BafflePreset preset) {
  const std::string name = preset_name(preset);
  std::size_t at = 0;
  while ((at = presets.find(name, at)) != std::string::npos) {
    const std::size_t end = at + name.size();
    if ((at == 0 || presets[at - 1] == ' ') && (end == presets.size() || presets[end] == ' ')) return true;
    at = end;
  }
  return false;
}

double parse_number(const std::string& key, const std::string& text) {
  double value = 0.0;
  const char* first = text.data();
  const char* last = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(first, last, value);
  if (text.empty() || ec != std::errc() || ptr != last || !std::isfinite(value))
    throw_input_error("--set {}: '{}' is not a number", key, text);
  return value;
}

double parse_in(const std::string& key, const std::string& text, double lo, double hi, bool lo_open, bool hi_open) {
  const double v = parse_number(key, text);
  const bool ok = (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi);
  if (!ok)
    throw_input_error("--set {}={}: out of range, expected {}{}, {}{}", key, text, lo_open ? "(" : "[", lo, hi,
                      hi_open ? ")" : "]");
  return v;
}

int parse_int_in(const std::string& key, const std::string& text, int lo, int hi) {
  int value = 0;
  const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (text.empty() || ec != std::errc() || ptr != text.data() + text.size())
    throw_input_error("--set {}: '{}' is not a whole number", key, text);
  if (value < lo || value > hi) throw_input_error("--set {}={}: out of range, expected {} to {}", key, text, lo, hi);
  return value;
}

constexpr double kHuge = 1e6;

struct KeyHandler {
  BaffleKeyInfo info;
  std::function<void(BaffleSpec&, const std::string&)> apply;
};

std::string mm(double m) { return fmt::format("{:g}", m * kMToMm); }
std::string deg(double rad) { return fmt::format("{:g}", rad_to_deg(rad)); }

const std::vector<KeyHandler>& key_handlers() {
  static const std::vector<KeyHandler> handlers = [] {
    const BaffleSpec v = default_spec(BafflePreset::vaned);
    const BaffleSpec t = default_spec(BafflePreset::two_stage);
    auto length_key = [](double BaffleSpec::*field) {
      return [field](BaffleSpec& s, const std::string& x) { s.*field = kMmToM * parse_in("", x, 0, kHuge, true, true); };
    };
    std::vector<KeyHandler> h;
    auto add = [&h](std::string name, std::string unit, std::string def, std::string help, std::string presets,
                    std::function<void(BaffleSpec&, const std::string&)> fn) {
      h.push_back({{std::move(name), std::move(unit), std::move(def), std::move(help), std::move(presets)}, std::move(fn)});
    };
    add("radius_mm", "mm", fmt::format("{} (two-stage: {})", mm(v.radius_m), mm(t.radius_m)),
        "inner radius of the (main) tube wall", kAll, length_key(&BaffleSpec::radius_m));
    add("length_mm", "mm", mm(v.length_m), "baffle length, exit plane z = 0 to entrance z = length", kAll,
        length_key(&BaffleSpec::length_m));
    add("wall_mm", "mm", mm(v.wall_m), "wall thickness of tubes and the stage step", kAll, length_key(&BaffleSpec::wall_m));
    add("segments", "facets", std::to_string(v.segments), "facets around the axis (N-gon tangent to each circle)", kAll,
        [](BaffleSpec& s, const std::string& x) { s.segments = parse_int_in("segments", x, 8, 4096); });
    add("vanes", "count", "auto", "number of vanes (evenly spaced) or auto (classic construction)", kVaned,
        [](BaffleSpec& s, const std::string& x) {
          s.auto_vanes = x == "auto";
          if (!s.auto_vanes) s.vane_count = parse_int_in("vanes", x, 0, 60);
        });
    add("vane_aperture_mm", "mm", "auto", "vane aperture radius, or auto (field envelope + tip_clearance_mm)", kVaned,
        [](BaffleSpec& s, const std::string& x) {
          if (x == "auto") s.vane_aperture_m.reset();
          else s.vane_aperture_m = kMmToM * parse_in("", x, 0, kHuge, true, true);
        });
    add("entrance_radius_mm", "mm", "auto", "entrance-lip aperture radius, or auto (envelope + tip_clearance_mm)",
        kVaned, [](BaffleSpec& s, const std::string& x) {
          if (x == "auto") s.entrance_radius_m.reset();
          else s.entrance_radius_m = kMmToM * parse_in("", x, 0, kHuge, true, true);
        });
    add("vane_thickness_mm", "mm", mm(v.vane_thickness_m), "vane and entrance-lip thickness at the root", kVaned,
        length_key(&BaffleSpec::vane_thickness_m));
    add("bevel_angle_deg", "deg", deg(v.bevel_angle_rad), "knife-edge bevel angle from the vane plane (bevel faces the exit)",
        kVaned, [](BaffleSpec& s, const std::string& x) { s.bevel_angle_rad = deg_to_rad(parse_in("", x, 0, 90, true, true)); });
    add("tip_radius_mm", "mm", mm(v.tip_radius_m),
        "radius of the rounded knife edges of vanes and lip (0: sharp); the innermost point stays at the aperture radius",
        kVaned, [](BaffleSpec& s, const std::string& x) { s.tip_radius_m = kMmToM * parse_in("", x, 0, kHuge, false, true); });
    add("tip_land_mm", "mm", mm(v.tip_land_m),
        "height of the cylindrical land at each knife edge, below the top face (0: none; its two corners are rounded by tip_radius_mm)",
        kVaned, [](BaffleSpec& s, const std::string& x) { s.tip_land_m = kMmToM * parse_in("", x, 0, kHuge, false, true); });
    add("tip_clearance_mm", "mm", mm(v.tip_clearance_m), "radial gap between vane tips and the field envelope", kVaned,
        [](BaffleSpec& s, const std::string& x) { s.tip_clearance_m = kMmToM * parse_in("", x, 0, kHuge, false, true); });
    add("min_gap_mm", "mm", mm(v.min_gap_m), "least clear gap between neighbouring vanes", kVaned,
        [](BaffleSpec& s, const std::string& x) { s.min_gap_m = kMmToM * parse_in("", x, 0, kHuge, false, true); });
    add("exit_radius_mm", "mm", mm(v.exit_radius_m), "exit aperture (optics clear aperture) radius at z = 0", kVaned,
        length_key(&BaffleSpec::exit_radius_m));
    add("field_x_deg", "deg", deg(v.field_x_rad), "full field along the slits (N-slit η)", kVaned,
        [](BaffleSpec& s, const std::string& x) { s.field_x_rad = deg_to_rad(parse_in("", x, 0, 90, true, true)); });
    add("field_y_deg", "deg", deg(v.field_y_rad), "full field across the slits (N-slit a)", kVaned,
        [](BaffleSpec& s, const std::string& x) { s.field_y_rad = deg_to_rad(parse_in("", x, 0, 90, true, true)); });
    add("field_margin_deg", "deg", deg(v.field_margin_rad), "margin added to the field half-diagonal", kVaned,
        [](BaffleSpec& s, const std::string& x) { s.field_margin_rad = deg_to_rad(parse_in("", x, 0, 45, false, true)); });
    add("field_half_angle_deg", "deg",
        fmt::format("auto (= half-diagonal {:.3f} + margin = {:.3f})",
                    rad_to_deg(field_half_diagonal_rad(v.field_x_rad, v.field_y_rad)), rad_to_deg(v.field_half_angle_rad)),
        "field half-angle of the envelope; auto: from field_x/y_deg and field_margin_deg", kVaned,
        [](BaffleSpec& s, const std::string& x) {
          s.field_half_angle_rad = x == "auto" ? -1.0 : deg_to_rad(parse_in("", x, 0, 45, true, true));
        });
    add("exclusion_angle_deg", "deg", deg(v.exclusion_angle_rad),
        "off-axis angle beyond which no directly lit wall is seen from the exit", kVaned,
        [](BaffleSpec& s, const std::string& x) { s.exclusion_angle_rad = deg_to_rad(parse_in("", x, 0, 90, true, true)); });
    add("front_radius_mm", "mm", mm(t.front_radius_m), "inner radius of the front stage", kTwoStage,
        length_key(&BaffleSpec::front_radius_m));
    add("front_length_mm", "mm", mm(t.front_length_m), "length of the front stage (part of length_mm)", kTwoStage,
        length_key(&BaffleSpec::front_length_m));
    return h;
  }();
  return handlers;
}

}  // namespace

BafflePreset parse_baffle_preset(const std::string& text) {
  if (text == "tube") return BafflePreset::tube;
  if (text == "vaned") return BafflePreset::vaned;
  if (text == "two-stage") return BafflePreset::two_stage;
  throw_input_error("--preset: unknown preset '{}' (expected tube, vaned or two-stage)", text);
}

const char* preset_name(BafflePreset preset) {
  switch (preset) {
    case BafflePreset::tube: return "tube";
    case BafflePreset::vaned: return "vaned";
    case BafflePreset::two_stage: return "two-stage";
  }
  return "?";
}

double field_half_diagonal_rad(double field_x_rad, double field_y_rad) {
  return std::atan(std::hypot(std::tan(field_x_rad / 2), std::tan(field_y_rad / 2)));
}

const std::vector<BaffleKeyInfo>& baffle_keys() {
  static const std::vector<BaffleKeyInfo> keys = [] {
    std::vector<BaffleKeyInfo> out;
    for (const auto& h : key_handlers()) out.push_back(h.info);
    return out;
  }();
  return keys;
}

bool baffle_key_is_integer(const std::string& key) { return key == "vanes" || key == "segments"; }

std::optional<double> baffle_key_value(const BaffleSpec& s, const std::string& key) {
  const std::map<std::string, std::function<std::optional<double>()>> get = {
      {"radius_mm", [&] { return s.radius_m * kMToMm; }},
      {"length_mm", [&] { return s.length_m * kMToMm; }},
      {"wall_mm", [&] { return s.wall_m * kMToMm; }},
      {"segments", [&] { return double(s.segments); }},
      {"vanes", [&]() -> std::optional<double> { if (s.auto_vanes) return std::nullopt; return double(s.vane_count); }},
      {"vane_aperture_mm", [&]() -> std::optional<double> { if (!s.vane_aperture_m) return std::nullopt; return *s.vane_aperture_m * kMToMm; }},
      {"entrance_radius_mm", [&]() -> std::optional<double> { if (!s.entrance_radius_m) return std::nullopt; return *s.entrance_radius_m * kMToMm; }},
      {"vane_thickness_mm", [&] { return s.vane_thickness_m * kMToMm; }},
      {"bevel_angle_deg", [&] { return rad_to_deg(s.bevel_angle_rad); }},
      {"tip_clearance_mm", [&] { return s.tip_clearance_m * kMToMm; }},
      {"tip_radius_mm", [&] { return s.tip_radius_m * kMToMm; }},
      {"tip_land_mm", [&] { return s.tip_land_m * kMToMm; }},
      {"min_gap_mm", [&] { return s.min_gap_m * kMToMm; }},
      {"exit_radius_mm", [&] { return s.exit_radius_m * kMToMm; }},
      {"field_x_deg", [&] { return rad_to_deg(s.field_x_rad); }},
      {"field_y_deg", [&] { return rad_to_deg(s.field_y_rad); }},
      {"field_margin_deg", [&] { return rad_to_deg(s.field_margin_rad); }},
      {"field_half_angle_deg", [&] { return rad_to_deg(s.field_half_angle_rad); }},
      {"exclusion_angle_deg", [&] { return rad_to_deg(s.exclusion_angle_rad); }},
      {"front_radius_mm", [&] { return s.front_radius_m * kMToMm; }},
      {"front_length_mm", [&] { return s.front_length_m * kMToMm; }},
  };
  const auto it = get.find(key);
  if (it == get.end()) return std::nullopt;
  return it->second();
}

std::pair<std::string, std::string> split_setting(const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0) throw_input_error("--set '{}': expected KEY=VALUE", text);
  return {text.substr(0, eq), text.substr(eq + 1)};
}

BaffleSpec baffle_spec(BafflePreset preset, const std::vector<std::pair<std::string, std::string>>& settings) {
  BaffleSpec spec = default_spec(preset);
  bool explicit_half_angle = false;
  std::set<std::string> seen;
  for (const auto& [key, value] : settings) {
    const auto& handlers = key_handlers();
    const std::string& wanted = key;  // clang 14 cannot capture a structured binding
    const auto it = std::find_if(handlers.begin(), handlers.end(), [&](const KeyHandler& h) { return h.info.name == wanted; });
    if (it == handlers.end()) throw_input_error("--set {}: unknown key (see stray baffle generate --help)", key);
    if (!applies(it->info.presets, preset))
      throw_input_error("--set {}: not used by preset {} (only by: {})", key, preset_name(preset), it->info.presets);
    if (!seen.insert(key).second) throw_input_error("--set {}: given twice", key);
    try {
      it->apply(spec, value);
    } catch (const InputError& e) {
      const std::string msg = e.what();
      // Range helpers report "--set =VALUE"-style messages without the key: name it.
      if (msg.rfind("--set " + key, 0) == 0) throw;
      throw_input_error("--set {}{}", key, msg.substr(std::string("--set ").size()));
    }
    if (key == "field_half_angle_deg") explicit_half_angle = spec.field_half_angle_rad > 0.0;
  }
  if (!explicit_half_angle)
    spec.field_half_angle_rad = field_half_diagonal_rad(spec.field_x_rad, spec.field_y_rad) + spec.field_margin_rad;
  return spec;
}

// build_baffle lives in baffle_assembly.cpp.

}  // namespace stray::geometry
