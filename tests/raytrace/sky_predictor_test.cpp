// The adjoint's shadow-ray shortcuts (issue 16, docs/model.md §1.7):
//  - SkyPredictor finds every stop of the generated default baffle as an opaque ring at the
//    stop's height, starting within two scan steps of its aperture radius;
//  - on that baffle no ray it calls blocked reaches the sky (so the roulette costs no variance
//    there), and it calls at least 90 % of the blocked rays through the entrance cap blocked;
//  - DirectionFans visits every direction whose ray crosses the cap (several azimuths, and θ
//    outside [0°, 90°)), and few others;
//  - a vane with a window between the scan's azimuths is called opaque, wrongly: the adjoint
//    still agrees with the forward method there (the roulette keeps it unbiased).
#include <cmath>
#include <cstdio>
#include <set>

#include <gtest/gtest.h>

#include "core/random.h"
#include "core/units.h"
#include "geometry/baffle_builder.h"
#include "raytrace/adjoint_estimator.h"
#include "raytrace/direction_fans.h"
#include "raytrace/forward_estimator.h"
#include "raytrace/sky_predictor.h"
#include "raytrace/test_meshes.h"
#include "raytrace/test_problem.h"

namespace stray::raytrace {
namespace {

const geometry::BaffleDesign& default_baffle() {
  static const geometry::BaffleDesign d =
      geometry::build_baffle(geometry::baffle_spec(geometry::BafflePreset::vaned, {}));
  return d;
}

double max_vertex_radius(const Scene& scene) {
  double bound = 0;
  for (const Eigen::Vector3d& v : scene.vertices_m()) bound = std::max(bound, std::hypot(v.x(), v.y()));
  return bound;
}

TEST(SkyPredictor, FindsEveryStopOfTheDefaultBaffle) {
  const Scene scene(default_baffle().mesh);
  const SkyPredictor sky = SkyPredictor::scan(scene, find_entrance_cap(scene));
  const double step = max_vertex_radius(scene) / 400;
  for (const geometry::Stop& stop : default_baffle().stops) {
    bool found = false;
    for (const OpaqueRing& ring : sky.rings())
      if (std::abs(ring.z_m - stop.z_m) < 1e-6 && ring.r0_m >= stop.radius_m && ring.r0_m - stop.radius_m <= 2 * step)
        found = true;
    EXPECT_TRUE(found) << stop.name << " z " << stop.z_m << " r " << stop.radius_m;
  }
  for (std::size_t k = 1; k < sky.rings().size(); ++k) EXPECT_GE(sky.rings()[k - 1].z_m, sky.rings()[k].z_m);
}

TEST(SkyPredictor, NoRayItCallsBlockedReachesTheSkyOfTheDefaultBaffle) {
  const Scene scene(default_baffle().mesh);
  const EntranceCap cap = find_entrance_cap(scene);
  const SkyPredictor sky = SkyPredictor::scan(scene, cap);
  const double R = default_baffle().spec.radius_m, L = default_baffle().spec.length_m;
  Rng rng(7, 1, 2);
  int through_cap = 0, blocked = 0, called_blocked = 0, wrong = 0;
  for (int i = 0; i < 200'000; ++i) {
    // A point inside the tube and a direction of the upper hemisphere.
    const double r = 0.999 * R * std::sqrt(rng.uniform()), phi = 2 * kPi * rng.uniform();
    const Eigen::Vector3d x(r * std::cos(phi), r * std::sin(phi), L * rng.uniform());
    const double cz = rng.uniform(), sz = std::sqrt(1 - cz * cz), a = 2 * kPi * rng.uniform();
    const Eigen::Vector3d s(sz * std::cos(a), sz * std::sin(a), cz);
    if (!cap.crossed_by(x, s)) continue;
    ++through_cap;
    const bool occluded = scene.occluded(Ray{x, s});
    blocked += occluded;
    if (sky.predicts_sky(x, s)) continue;
    ++called_blocked;
    wrong += !occluded;
  }
  std::printf("through the cap %d, blocked %d, called blocked %d, of which reach the sky %d\n", through_cap, blocked,
              called_blocked, wrong);
  EXPECT_EQ(wrong, 0);
  EXPECT_GT(called_blocked, 0.9 * blocked);  // it finds most of the blocked rays
}

TEST(DirectionFans, VisitsEveryDirectionThroughTheCapAndFewOthers) {
  std::vector<SourceDirection> dirs;
  for (double psi : {0.0, 37.0, 200.0})
    for (int k = 0; k <= 180; ++k) dirs.push_back({deg_to_rad(0.5 * k), deg_to_rad(psi)});
  dirs.push_back({deg_to_rad(120.0), 0.0});
  dirs.push_back({deg_to_rad(-10.0), deg_to_rad(15.0)});
  const DirectionFans fans(dirs);
  const EntranceCap cap{0.25, 0.045};
  Rng rng(3, 4, 5);
  std::size_t visited_total = 0;
  const int n = 5000;
  for (int i = 0; i < n; ++i) {
    const double r = 0.055 * std::sqrt(rng.uniform()), phi = 2 * kPi * rng.uniform();
    const Eigen::Vector3d x(r * std::cos(phi), r * std::sin(phi), 0.25 * rng.uniform());
    std::set<std::size_t> visited;
    fans.for_each(x, cap, false, [&](std::size_t j) { visited.insert(j); });
    for (std::size_t j = 0; j < dirs.size(); ++j)
      if (cap.crossed_by(x, dirs[j].towards_source())) {
        ASSERT_TRUE(visited.count(j)) << "direction " << j << " from (" << x.transpose() << ")";
      }
    EXPECT_TRUE(visited.count(dirs.size() - 1) && visited.count(dirs.size() - 2));  // always visited
    visited_total += visited.size();
    std::size_t all = 0;
    fans.for_each(x, cap, true, [&](std::size_t) { ++all; });
    ASSERT_EQ(all, dirs.size());
  }
  const double share = static_cast<double>(visited_total) / (static_cast<double>(n) * static_cast<double>(dirs.size()));
  std::printf("directions visited: %.1f %% of the grid\n", 100 * share);
  EXPECT_LT(share, 0.4);
}

TEST(SkyPredictor, AWindowBetweenTheScanAzimuthsIsStillSampled) {
  // A vane at mid-height whose first of 64 facets (azimuths 0°–5.6°) is cut out: the scan's 16
  // azimuths (from 11.25°) all meet the vane, so it is called an opaque ring, but light at 30°
  // from ψ = 182.8° (opposite the window) passes the window onto the lower tube, which the exit
  // sees.
  constexpr double R = 0.03, L = 0.12;
  geometry::Part vane = test::annulus_part("vane", 0.012, R, 0.06, 64, true);
  vane.triangles.erase(vane.triangles.begin(), vane.triangles.begin() + 2);
  const Scene scene(test::mesh_of({test::tube_part("tube", R, 0.0, L, 64), vane}));
  const SkyPredictor sky = SkyPredictor::scan(scene, find_entrance_cap(scene));
  bool vane_ring = false;
  for (const OpaqueRing& ring : sky.rings()) vane_ring = vane_ring || std::abs(ring.z_m - 0.06) < 1e-6;
  ASSERT_TRUE(vane_ring);
  // A lit point of the lower tube: its ray to the source passes the window, called blocked.
  const std::vector<SourceDirection> dirs = {{deg_to_rad(30.0), deg_to_rad(182.8)}};
  const Eigen::Vector3d lit(0.0295, 0.0015, 0.04), s = dirs[0].towards_source();
  ASSERT_FALSE(sky.predicts_sky(lit, s));
  ASSERT_FALSE(scene.occluded(Ray{lit, s}));
  const PstProblem problem = test::problem_for(scene, "lambertian:0.5", Receiver::exit_aperture(0.011));
  PstOptions options;
  options.paths_per_angle = 400'000;
  options.max_order = 3;
  const PstCurve fwd = compute_pst(problem, dirs, PstMethod::forward, options);
  const PstCurve adj = compute_pst(problem, dirs, PstMethod::adjoint, options);
  const Estimate& a = fwd.points[0].scattered;
  const Estimate& b = adj.points[0].scattered;
  std::printf("window: forward %.4e ± %.1e   adjoint %.4e ± %.1e\n", a.mean, a.std_error, b.mean, b.std_error);
  EXPECT_GT(a.mean, 0.0);
  EXPECT_LT(b.rel_error(), 0.2);
  EXPECT_NEAR(a.mean, b.mean, 3 * std::hypot(a.std_error, b.std_error));
}

}  // namespace
}  // namespace stray::raytrace
