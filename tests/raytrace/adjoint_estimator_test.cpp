// The adjoint estimator computes the same PST as the forward one (reciprocity: a path from the
// receiver connected to the source direction carries the same throughput as the forward path
// from the source): forward and adjoint scattered parts agree within combined 3σ on a Lambertian
// / ABg vaned tube at several angles, for the exit and the focal receiver; on a bare absorbing
// tube the adjoint finds no scattered light and its direct part is the closed form
// cos θ·A(R, R, L tan θ)/(πR²).
#include "raytrace/adjoint_estimator.h"
#include "raytrace/bare_tube_check.h"

#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "core/units.h"
#include "raytrace/material_map.h"
#include "raytrace/test_meshes.h"
#include "raytrace/test_problem.h"

namespace stray::raytrace {
namespace {

constexpr double kR = 0.028, kL = 0.1;

std::vector<SourceDirection> directions_deg(std::initializer_list<double> thetas) {
  std::vector<SourceDirection> d;
  for (double t : thetas) d.push_back({deg_to_rad(t), deg_to_rad(20.0)});
  return d;
}

void expect_agreement(const PstProblem& problem, const std::vector<SourceDirection>& dirs, std::uint64_t paths) {
  PstOptions options;
  options.paths_per_angle = paths;
  options.max_order = 4;
  const PstCurve fwd = compute_pst(problem, dirs, PstMethod::forward, options);
  const PstCurve adj = compute_pst(problem, dirs, PstMethod::adjoint, options);
  ASSERT_EQ(adj.method, "adjoint");
  for (std::size_t i = 0; i < dirs.size(); ++i) {
    const auto& a = fwd.points[i].scattered;
    const auto& b = adj.points[i].scattered;
    EXPECT_GT(b.mean, 0.0);
    EXPECT_NEAR(a.mean, b.mean, 3 * std::hypot(a.std_error, b.std_error))
        << problem.receiver.name() << " θ " << fwd.points[i].theta_deg << " fwd " << a.mean << "±" << a.std_error
        << " adj " << b.mean << "±" << b.std_error;
    EXPECT_LT(b.rel_error(), 0.1);  // a meaningful comparison, not two noisy zeros
    EXPECT_EQ(adj.points[i].direct.mean, adj.points[i].by_order[0]);
    std::printf("%s θ=%4.1f forward %.4e ± %.1e   adjoint %.4e ± %.1e\n", problem.receiver.name(), fwd.points[i].theta_deg,
                a.mean, a.std_error, b.mean, b.std_error);
  }
}

TEST(AdjointEstimator, AgreesWithForwardOnVanedTube) {
  const Scene scene(test::mesh_of({test::tube_part("tube", kR, 0.0, kL, 64),
                                   test::annulus_part("vane_1", 0.02, kR, 0.05, 64, true),
                                   test::annulus_part("lip", 0.024, 0.04, kL, 64, true)}));
  PstProblem problem;
  problem.scene = &scene;
  problem.materials = assign_materials({parse_material_rule("vane_*=abg:0.01,0.05,1.8,0.02", "test"),
                                        parse_material_rule("*=lambertian:0.3", "test")},
                                       scene.part_names());
  problem.receiver = Receiver::exit_aperture(kR);
  expect_agreement(problem, directions_deg({10, 30, 50, 70}), 60'000);
  const double f = 0.1;
  problem.receiver = Receiver::focal_plane(
      kR, f, geometry::FocalMask::rectangle(f * std::tan(deg_to_rad(1.5)), f * std::tan(deg_to_rad(3.0))));
  expect_agreement(problem, directions_deg({20, 45}), 60000);
}

TEST(AdjointEstimator, BareTubeHasOnlyTheClosedFormDirectPart) {
  // 2048 facets: the circumscribed polygon's opening is wider than the circle, which near the
  // cut-off raises the lens area (by 0.2 % at 29° with 256 facets, 64× less with these).
  const Scene scene(test::mesh_of({test::tube_part("tube", kR, 0.0, kL, 2048)}));
  const PstProblem problem = test::problem_for(scene, "absorber", Receiver::exit_aperture(kR));
  PstOptions options;
  options.paths_per_angle = 200'000;
  // The direct part comes from the exit side, each direction from every 8th path: still within
  // 1 % up to the cut-off atan(2R/L) = 29.25° (at 29° under 0.2 % of the exit sees the sky), and 0
  // beyond it.
  const auto dirs = directions_deg({5, 15, 25, 29, 35});
  const PstCurve adj = compute_pst(problem, dirs, PstMethod::adjoint, options);
  test::expect_bare_tube_direct_closed_form(adj, dirs, kR, kL, "adjoint");
}

}  // namespace
}  // namespace stray::raytrace
