// The vane-placement property, tested on the meshes themselves by sampling straight rays with a
// brute-force double-precision ray/triangle test (no Embree).
// Expected (the classic construction's two promises):
//  1. no wall point lit directly by a collimated source beyond the exclusion angle θ_x has an
//     unobstructed straight line to any point of the exit aperture (z = 0, r ≤ a): we trace
//     sources at θ ∈ (θ_x, 89°], ψ ∈ [0, 2π) into the entrance, keep the first hits on a wall, and
//     check the segment from each to 16 exit points (always including the rim point on the far
//     side of the axis, which sees deepest into each cavity) hits the mesh;
//  2. no field ray (a ray reaching the exit aperture within the field half-angle α) touches the
//     baffle: rays from random exit points, directions within α (a third of them exactly at α),
//     traced upwards through the entrance, hit nothing.
// Both properties are checked to be able to fail: with one vane (evenly placed) lit wall is seen,
// and rays 1° beyond the field on the rim hit a vane tip.
#include <cmath>

#include <gtest/gtest.h>

#include "core/random.h"
#include "core/units.h"
#include "geometry/baffle_builder.h"
#include "geometry/mesh_raycast.h"

namespace stray::geometry {
namespace {

struct LitWallResult {
  int lit_points = 0;  // wall points hit directly by the sampled sources
  int seen = 0;        // of those, points with an unobstructed line to the exit aperture
};

bool is_wall(const std::string& name) { return name == "tube" || name == "front_tube" || name == "stage_step"; }

LitWallResult sample_lit_wall(const BaffleDesign& d, int sources, std::uint64_t seed) {
  const MeshRaycaster rc(d.mesh);
  const double a = d.spec.exit_radius_m;
  const double top = d.spec.length_m;
  const double disk = d.spec.preset == BafflePreset::two_stage ? d.spec.front_radius_m + 0.01 : d.spec.radius_m + 0.01;
  LitWallResult out;
  for (int i = 0; i < sources; ++i) {
    Rng rng(seed, 1, static_cast<std::uint64_t>(i));
    const double theta = d.spec.exclusion_angle_rad + 1e-4 + rng.uniform() * (deg_to_rad(89.0) - d.spec.exclusion_angle_rad);
    const double psi = 2 * kPi * rng.uniform();
    const double r = disk * std::sqrt(rng.uniform()), phi = 2 * kPi * rng.uniform();
    const Eigen::Vector3d dir(std::sin(theta) * std::cos(psi), std::sin(theta) * std::sin(psi), -std::cos(theta));
    // Start above the entrance plane, back along the beam far enough to clear the lip.
    const Eigen::Vector3d on_plane(r * std::cos(phi), r * std::sin(phi), top + 1e-3);
    const Eigen::Vector3d origin = on_plane - 0.2 * dir;
    const auto hit = rc.closest_hit(origin, dir, 0.0, 10.0);
    if (!hit || !is_wall(d.mesh.parts[hit->part].name)) continue;
    const Eigen::Vector3d p = origin + hit->t * dir;
    const Eigen::Vector2d radial = p.head<2>().normalized();
    if (hit->normal.head<2>().dot(radial) > -0.5 || p.z() >= top) continue;  // only inner wall faces
    ++out.lit_points;
    bool seen = false;
    for (int k = 0; k < 16 && !seen; ++k) {
      Eigen::Vector3d e;
      if (k == 0) {
        e << -0.9999 * a * radial.x(), -0.9999 * a * radial.y(), 1e-9;
      } else {
        const double er = a * 0.9999 * std::sqrt(rng.uniform()), ephi = 2 * kPi * rng.uniform();
        e << er * std::cos(ephi), er * std::sin(ephi), 1e-9;
      }
      seen = !rc.segment_blocked(p, e, 1e-7);
    }
    out.seen += seen ? 1 : 0;
  }
  return out;
}

// Field rays: how many of `rays` touch the mesh, for directions at up to `half_angle` from +z.
int vignetted_field_rays(const BaffleDesign& d, double half_angle_rad, int rays, bool rim_only, std::uint64_t seed) {
  const MeshRaycaster rc(d.mesh);
  const double a = d.spec.exit_radius_m;
  int touched = 0;
  for (int i = 0; i < rays; ++i) {
    Rng rng(seed, 2, static_cast<std::uint64_t>(i));
    const double r = rim_only ? 0.9999 * a : 0.9999 * a * std::sqrt(rng.uniform());
    const double phi = 2 * kPi * rng.uniform();
    const Eigen::Vector3d start(r * std::cos(phi), r * std::sin(phi), 1e-9);
    // A third exactly on the envelope cone, pointing outwards over the start point (the worst case).
    double theta, psi;
    if (rim_only || i % 3 == 0) {
      theta = half_angle_rad;
      psi = phi;
    } else {
      theta = std::acos(1.0 - rng.uniform() * (1.0 - std::cos(half_angle_rad)));
      psi = 2 * kPi * rng.uniform();
    }
    const Eigen::Vector3d dir(std::sin(theta) * std::cos(psi), std::sin(theta) * std::sin(psi), std::cos(theta));
    const double t_top = (d.spec.length_m + 0.01) / dir.z();
    if (rc.closest_hit(start, dir, 0.0, t_top)) ++touched;
  }
  return touched;
}

TEST(VanePlacement, DefaultVanedHidesLitWall) {
  const BaffleDesign d = build_baffle(baffle_spec(BafflePreset::vaned, {}));
  const LitWallResult r = sample_lit_wall(d, 6000, 11);
  EXPECT_GT(r.lit_points, 300);  // the test samples real lit wall
  EXPECT_EQ(r.seen, 0);
}

TEST(VanePlacement, TwoStageHidesLitWall) {
  const BaffleDesign d = build_baffle(baffle_spec(BafflePreset::two_stage, {{"segments", "64"}}));
  const LitWallResult r = sample_lit_wall(d, 4000, 12);
  EXPECT_GT(r.lit_points, 200);
  EXPECT_EQ(r.seen, 0);
}

TEST(VanePlacement, CoarsePolygonsStillHideLitWall) {
  // With 16 facets the N-gon differs from the circle by 2 %: the construction's conservative
  // treatment (apertures at the circumscribed radius) must still close every line of sight.
  const BaffleDesign d = build_baffle(baffle_spec(BafflePreset::vaned, {{"segments", "16"}, {"exclusion_angle_deg", "30"}}));
  const LitWallResult r = sample_lit_wall(d, 4000, 13);
  EXPECT_GT(r.lit_points, 200);
  EXPECT_EQ(r.seen, 0);
}

TEST(VanePlacement, TooFewVanesShowLitWall) {
  const BaffleDesign d = build_baffle(baffle_spec(BafflePreset::vaned, {{"vanes", "1"}}));
  const LitWallResult r = sample_lit_wall(d, 3000, 14);
  EXPECT_GT(r.seen, 10);
}

TEST(VanePlacement, FieldRaysAreNotVignetted) {
  for (BafflePreset preset : {BafflePreset::vaned, BafflePreset::two_stage}) {
    const BaffleDesign d = build_baffle(baffle_spec(preset, {}));
    EXPECT_EQ(vignetted_field_rays(d, d.spec.field_half_angle_rad, 3000, false, 21), 0) << preset_name(preset);
    // Control: 1° beyond the field, rays from the rim hit the vane tips.
    EXPECT_GT(vignetted_field_rays(d, d.spec.field_half_angle_rad + deg_to_rad(1.0), 200, true, 22), 100)
        << preset_name(preset);
  }
}

TEST(VanePlacement, ConstructionPredicatesAgreeWithGeometry) {
  // In the finished design no wall point is both lit and visible, and the highest exposed point
  // of the design without its last vane is exactly what that vane hides.
  const BaffleDesign d = build_baffle(baffle_spec(BafflePreset::vaned, {}));
  EXPECT_FALSE(highest_exposed_wall_point(d.rules, d.walls, d.stops).has_value());
  std::vector<Stop> fewer = d.stops;
  fewer.pop_back();  // the lowest vane
  const auto z = highest_exposed_wall_point(d.rules, d.walls, fewer);
  ASSERT_TRUE(z.has_value());
  const Stop& last = d.stops.back();
  EXPECT_GT(*z, last.z_m);
  // The line from the far exit edge (−a, 0) to (R, z) passes the vane plane at its aperture edge.
  const double a = d.rules.exit_radius_m, R = d.spec.radius_m;
  EXPECT_NEAR(-a + (R + a) * last.z_m / *z, last.radius_m * d.rules.polygon_factor, 1e-5);
}

}  // namespace
}  // namespace stray::geometry
