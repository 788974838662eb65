// Parametric baffle builder.
// Expected: every preset gives closed solids (no open edge, no degenerate triangle) with named
// parts; a tube of N facets has 2·4·N triangles (a rectangle profile revolved) and its inner facet
// centred at azimuth π/N is the plane at distance `radius` from the axis (facets tangent to the
// nominal circle), so a ray from the axis towards that azimuth hits the wall at exactly `radius`;
// the default vaned baffle has its entrance plane at z = length, its vanes ordered from the
// entrance down with every aperture at or outside the field envelope a + z·tan α (+ clearance);
// the default field half-angle is the half-diagonal of the 6° × 3° field plus the 0.5° margin,
// atan(√(tan²3° + tan²1.5°)) + 0.5° ≈ 3.853°. Bad keys and values throw InputError naming the key.
#include <cmath>
#include <optional>
#include <set>

#include <fmt/format.h>

#include <gtest/gtest.h>

#include "core/error.h"
#include "core/units.h"
#include "geometry/baffle_builder.h"
#include "geometry/mesh_checks.h"
#include "geometry/mesh_raycast.h"

namespace stray::geometry {
namespace {

std::vector<std::string> names(const Mesh& m) {
  std::vector<std::string> out;
  for (const auto& p : m.parts) out.push_back(p.name);
  return out;
}

void expect_closed(const Mesh& m) {
  const MeshReport r = check_mesh(m);
  EXPECT_EQ(r.open_edges, 0u);
  EXPECT_EQ(r.degenerate_triangles, 0u);
  EXPECT_EQ(r.nonmanifold_edges, 0u);
}

TEST(BaffleBuilder, TubeIsClosedAndHitsWallAtRadius) {
  const BaffleDesign d = build_baffle(baffle_spec(BafflePreset::tube, {{"radius_mm", "40"}, {"length_mm", "100"},
                                                                        {"segments", "64"}}));
  ASSERT_EQ(d.mesh.parts.size(), 1u);
  EXPECT_EQ(d.mesh.parts[0].name, "tube");
  EXPECT_EQ(d.mesh.triangle_count(), 2u * 4u * 64u);
  expect_closed(d.mesh);
  const BoundingBox box = bounding_box(d.mesh);
  EXPECT_NEAR(box.max_m.x(), 0.042 / std::cos(kPi / 64), 1e-12);
  EXPECT_NEAR(box.min_m.z(), 0.0, 1e-15);
  EXPECT_NEAR(box.max_m.z(), 0.100, 1e-15);
  const MeshRaycaster rc(d.mesh);
  const double phi = kPi / 64;  // centre of the first facet
  const auto hit = rc.closest_hit({0, 0, 0.05}, {std::cos(phi), std::sin(phi), 0.0}, 0.0, 1.0);
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->t, 0.040, 1e-12);
  // Inner wall normals point towards the axis (outward from the solid).
  EXPECT_LT(hit->normal.x(), -0.99);
}

TEST(BaffleBuilder, DefaultVanedParts) {
  const BaffleDesign d = build_baffle(baffle_spec(BafflePreset::vaned, {}));
  const auto n = names(d.mesh);
  ASSERT_GE(n.size(), 3u);
  EXPECT_EQ(n[0], "tube");
  EXPECT_EQ(n[1], "entrance_lip");
  for (std::size_t k = 2; k < n.size(); ++k) EXPECT_EQ(n[k], "vane_" + std::to_string(k - 1));
  EXPECT_EQ(d.stops.size(), n.size() - 1);  // the lip and every vane
  expect_closed(d.mesh);
  EXPECT_NEAR(bounding_box(d.mesh).max_m.z(), 0.250, 1e-12);
  EXPECT_NEAR(d.spec.field_half_angle_rad,
              std::atan(std::hypot(std::tan(deg_to_rad(3.0)), std::tan(deg_to_rad(1.5)))) + deg_to_rad(0.5), 1e-15);
  EXPECT_NEAR(rad_to_deg(d.spec.field_half_angle_rad), 3.853, 1e-3);
  double previous_z = 1.0;
  for (const Stop& s : d.stops) {
    EXPECT_LT(s.z_m, previous_z);
    previous_z = s.z_m;
    EXPECT_GE(s.radius_m, field_envelope_radius(d.rules, s.z_m) + d.spec.tip_clearance_m - 1e-12) << s.name;
    EXPECT_LT(s.radius_m, d.spec.radius_m) << s.name;
  }
}

TEST(BaffleBuilder, TwoStageParts) {
  const BaffleDesign d = build_baffle(baffle_spec(BafflePreset::two_stage, {}));
  const auto n = names(d.mesh);
  for (const char* expected : {"tube", "stage_step", "front_tube", "entrance_lip", "front_vane_1", "vane_1"})
    EXPECT_NE(std::find(n.begin(), n.end(), expected), n.end()) << expected;
  expect_closed(d.mesh);
  for (const auto& p : d.mesh.parts)
    if (p.name.rfind("front_vane_", 0) == 0) {
      for (const auto& v : p.vertices_m) EXPECT_GE(v.z(), 0.250 - 0.100 - 1e-9);
    }
}

TEST(BaffleBuilder, GivenVaneCountIsEvenlySpaced) {
  const BaffleDesign d = build_baffle(baffle_spec(BafflePreset::vaned, {{"vanes", "3"}, {"segments", "16"}}));
  EXPECT_EQ(d.mesh.parts.size(), 5u);
  std::vector<double> z;
  for (const auto& s : d.stops)
    if (s.name.rfind("vane_", 0) == 0) z.push_back(s.z_m);
  ASSERT_EQ(z.size(), 3u);
  EXPECT_NEAR(z[0] - z[1], z[1] - z[2], 1e-12);
}

void expect_key_error(BafflePreset preset, std::vector<std::pair<std::string, std::string>> set, const std::string& key) {
  try {
    build_baffle(baffle_spec(preset, set));
    ADD_FAILURE() << "accepted " << set.front().first << "=" << set.front().second;
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
  }
}

TEST(BaffleBuilder, BadKeysNameTheKey) {
  expect_key_error(BafflePreset::vaned, {{"colour", "black"}}, "colour");
  expect_key_error(BafflePreset::vaned, {{"radius_mm", "wide"}}, "radius_mm");
  expect_key_error(BafflePreset::vaned, {{"radius_mm", "-3"}}, "radius_mm");
  expect_key_error(BafflePreset::vaned, {{"segments", "2"}}, "segments");
  expect_key_error(BafflePreset::vaned, {{"vanes", "many"}}, "vanes");
  expect_key_error(BafflePreset::tube, {{"vanes", "3"}}, "vanes");
  expect_key_error(BafflePreset::vaned, {{"length_mm", "nan"}}, "length_mm");
  // Geometry that cannot work names the key that makes it so.
  expect_key_error(BafflePreset::vaned, {{"vane_aperture_mm", "30"}}, "vane_aperture_mm");
  expect_key_error(BafflePreset::vaned, {{"entrance_radius_mm", "40"}}, "entrance_radius_mm");
  expect_key_error(BafflePreset::vaned, {{"min_gap_mm", "45"}}, "min_gap_mm");
  expect_key_error(BafflePreset::vaned, {{"radius_mm", "44"}}, "radius_mm");
  EXPECT_THROW(split_setting("radius_mm"), InputError);
  EXPECT_THROW(parse_baffle_preset("cone"), InputError);
}

TEST(BaffleBuilder, KeysListedWithUnitsAndDefaults) {
  std::set<std::string> listed;
  for (const auto& k : baffle_keys()) {
    listed.insert(k.name);
    EXPECT_FALSE(k.default_value.empty()) << k.name;
    EXPECT_FALSE(k.help.empty()) << k.name;
    if (k.name.ends_with("_mm")) {
      EXPECT_EQ(k.unit, "mm");
    }
    if (k.name.ends_with("_deg")) {
      EXPECT_EQ(k.unit, "deg");
    }
  }
  for (const char* key : {"radius_mm", "length_mm", "wall_mm", "vanes", "vane_aperture_mm", "exit_radius_mm",
                          "field_half_angle_deg", "exclusion_angle_deg", "segments"})
    EXPECT_TRUE(listed.count(key)) << key;
}

}  // namespace
}  // namespace stray::geometry

// baffle_key_value reads back what --set wrote, in the key's unit, for every numeric key of
// every preset (a key added without a reader fails here); `auto` keys have no value.
namespace stray::geometry {
namespace {
TEST(BaffleBuilder, EveryKeyReadsBackWhatWasSet) {
  for (BafflePreset preset : {BafflePreset::tube, BafflePreset::vaned, BafflePreset::two_stage}) {
    const BaffleSpec defaults = baffle_spec(preset, {});
    EXPECT_FALSE(baffle_key_value(defaults, "vanes").has_value());  // auto
    EXPECT_FALSE(baffle_key_value(defaults, "vane_aperture_mm").has_value());
    for (const auto& key : baffle_keys()) {
      if ((" " + key.presets + " ").find(std::string(" ") + preset_name(preset) + " ") == std::string::npos) continue;
      const std::optional<double> before = baffle_key_value(defaults, key.name);
      const double target = key.name == "vanes" ? 5.0 : before ? *before * 1.01 + (baffle_key_is_integer(key.name) ? 1 : 0) : 40.0;
      const std::string text = baffle_key_is_integer(key.name) ? fmt::format("{}", std::lround(target)) : fmt::format("{}", target);
      const BaffleSpec set = baffle_spec(preset, {{key.name, text}});
      const std::optional<double> after = baffle_key_value(set, key.name);
      ASSERT_TRUE(after.has_value()) << key.name;
      EXPECT_NEAR(*after, std::stod(text), 1e-9 * std::abs(std::stod(text))) << preset_name(preset) << " " << key.name;
    }
  }
  EXPECT_FALSE(baffle_key_value(baffle_spec(BafflePreset::vaned, {}), "no_such_key").has_value());
}
}  // namespace
}  // namespace stray::geometry
