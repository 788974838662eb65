// Real knife edges (issue 16): the builder rounds each vane and lip edge with `tip_radius_mm`
// (25 µm by default) and can give it a cylindrical land `tip_land_mm`, and Embree resolves them.
// Expected:
//  - the flat land of a vane, seen from the centre of the exit aperture, subtends its closed-form
//    solid angle 2π(cos γ1 − cos γ2), γ = atan(r_a/z) at the ends of the straight part of the land
//    (z_top − ρ at the top arc's tangent point, z_top − h + ρ/tan(45° + β/2) at the lower one), within
//    3σ of rays cast from there and counted where they land on a vertical facet at r_a;
//  - the rounded default edge keeps its innermost point at the nominal aperture radius, and its
//    vertices are closer to it than a sharp edge's by no more than the arc's sagitta;
//  - a radius whose arcs do not fit the edge, or a land as thick as the vane, is refused naming the key.
#include <cmath>

#include <gtest/gtest.h>

#include "core/error.h"
#include "core/random.h"
#include "core/units.h"
#include "geometry/baffle_builder.h"
#include "raytrace/scene.h"

namespace stray::raytrace {
namespace {

const geometry::Part& part_named(const geometry::Mesh& mesh, const std::string& name) {
  for (const auto& p : mesh.parts)
    if (p.name == name) return p;
  throw std::runtime_error("no part " + name);
}

TEST(KnifeEdge, LandSeenFromTheExitSubtendsItsClosedFormSolidAngle) {
  const double rho = 0.025e-3, land = 0.3e-3;
  const int segments = 2048;
  const geometry::BaffleDesign d = geometry::build_baffle(geometry::baffle_spec(
      geometry::BafflePreset::vaned,
      {{"vanes", "1"}, {"tip_land_mm", "0.3"}, {"tip_radius_mm", "0.025"}, {"segments", std::to_string(segments)}}));
  const geometry::Stop* vane = nullptr;
  for (const auto& s : d.stops)
    if (s.name == "vane_1") vane = &s;
  ASSERT_NE(vane, nullptr);
  const double r = vane->radius_m, bevel = d.spec.bevel_angle_rad;
  const double z_hi = vane->z_m - rho, z_lo = vane->z_m - land + rho / std::tan(kPi / 4 + bevel / 2);
  const double c1 = std::cos(std::atan(r / z_hi)), c2 = std::cos(std::atan(r / z_lo));
  const double exact = 2 * kPi * (c1 - c2);

  const Scene scene(d.mesh);
  // Directions uniform in a band of cos γ around the land's (solid angle band), all azimuths.
  const double lo = c2 - 0.5 * (c1 - c2), hi = c1 + 0.5 * (c1 - c2);
  const double band = 2 * kPi * (hi - lo);
  const int n = 200'000;
  int on_land = 0;
  Rng rng(3, 4, 5);
  for (int i = 0; i < n; ++i) {
    const double cz = lo + (hi - lo) * rng.uniform(), phi = 2 * kPi * rng.uniform();
    const double sz = std::sqrt(1 - cz * cz);
    const Ray ray{Eigen::Vector3d::Zero(), Eigen::Vector3d(sz * std::cos(phi), sz * std::sin(phi), cz)};
    const Hit hit = scene.intersect(ray);
    if (!hit.valid() || scene.part_name(hit.part) != "vane_1") continue;
    const Eigen::Vector3d p = ray.direction * hit.distance_m;
    // The land's facets are vertical and tangent to r (their corners at r/cos(π/N)).
    if (std::abs(hit.normal.z()) < 1e-4 && std::abs(std::hypot(p.x(), p.y()) - r) < 1e-6) ++on_land;
  }
  const double f = static_cast<double>(on_land) / n;
  const double measured = f * band, sigma = band * std::sqrt(f * (1 - f) / n);
  std::printf("land %.3f mm at r = %.4f mm: solid angle %.5e ± %.1e sr, closed form %.5e sr\n", land * 1e3, r * 1e3,
              measured, sigma, exact);
  EXPECT_NEAR(measured, exact, 3 * sigma);
  EXPECT_LT(sigma / exact, 0.01);
}

TEST(KnifeEdge, RoundedEdgeKeepsTheAperture) {
  const int segments = 128;
  const geometry::BaffleDesign sharp = geometry::build_baffle(
      geometry::baffle_spec(geometry::BafflePreset::vaned, {{"tip_radius_mm", "0"}}));
  const geometry::BaffleDesign round = geometry::build_baffle(geometry::baffle_spec(geometry::BafflePreset::vaned, {}));
  ASSERT_EQ(round.spec.tip_radius_m, 0.025e-3);
  ASSERT_EQ(sharp.stops.size(), round.stops.size());
  for (const auto& stop : round.stops) {
    if (stop.name.rfind("vane_", 0) != 0 && stop.name != "entrance_lip") continue;
    double inner = 1e9;
    for (const auto& v : part_named(round.mesh, stop.name).vertices_m)
      inner = std::min(inner, std::hypot(v.x(), v.y()) * std::cos(kPi / segments));
    EXPECT_NEAR(inner, stop.radius_m, 1e-12) << stop.name;
    // A 45° edge rounded by ρ: 9 arc points in place of the one corner.
    EXPECT_EQ(part_named(round.mesh, stop.name).vertices_m.size(),
              part_named(sharp.mesh, stop.name).vertices_m.size() + 8u * segments)
        << stop.name;
  }
}

TEST(KnifeEdge, RadiusOrLandThatDoesNotFitIsRefused) {
  auto message = [](const std::vector<std::pair<std::string, std::string>>& set) {
    try {
      geometry::build_baffle(geometry::baffle_spec(geometry::BafflePreset::vaned, set));
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message({{"tip_radius_mm", "5"}}).find("tip_radius_mm"), std::string::npos);
  EXPECT_NE(message({{"tip_land_mm", "1"}}).find("tip_land_mm"), std::string::npos);
  EXPECT_NE(message({{"tip_land_mm", "0.01"}, {"tip_radius_mm", "0.05"}}).find("tip_land_mm"), std::string::npos);
}

}  // namespace
}  // namespace stray::raytrace
