// The recorded top paths of `stray paths` (raytrace/top_paths.h, docs/model.md §1.12):
//  - the run is estimate_forward's: the same PST, bit for bit;
//  - keeping every score, the recorded paths' shares add up to the PST (one Lambertian disk: each
//    path is source → disk → exit, order 1), and every path starts on the source disk, scatters on
//    the named part and ends on the exit disk;
//  - on a vaned tube the K kept are the K largest in a strict order, the same for 1 and 2
//    threads, with order + 2 vertices each.
#include "raytrace/top_paths.h"

#include <cmath>

#include <gtest/gtest.h>
#include <oneapi/tbb/task_arena.h>

#include "core/units.h"
#include "raytrace/forward_estimator.h"
#include "raytrace/test_meshes.h"
#include "raytrace/test_problem.h"

namespace stray::raytrace {
namespace {

constexpr double kR = 0.028;

TEST(TopPaths, KeepingEveryScoreTheSharesAddUpToTheForwardPst) {
  const Scene scene(test::mesh_of({test::annulus_part("disk", 0.0, 0.02, 0.05, 64, false)}));
  const PstProblem problem = test::problem_for(scene, "lambertian:0.5", Receiver::exit_aperture(kR));
  PstOptions options;
  options.paths_per_angle = 5000;
  const SourceDirection dir{deg_to_rad(180.0), 0.0};
  const TopPaths top = trace_top_paths(problem, dir, options, 1'000'000);
  const PstPoint forward = compute_pst(problem, std::vector<SourceDirection>{dir}, PstMethod::forward, options).points[0];
  EXPECT_EQ(top.pst, forward.pst.mean);  // the same paths and scores
  EXPECT_EQ(top.pst_err, forward.pst.std_error);
  EXPECT_EQ(top.paths_traced, 5000u);
  ASSERT_GT(top.paths.size(), 100u);
  double sum = 0;
  for (const RecordedPath& p : top.paths) {
    sum += p.pst;
    ASSERT_EQ(p.order, 1);
    ASSERT_EQ(p.vertices.size(), 3u);
    EXPECT_EQ(p.vertices[0].part, -1);
    EXPECT_LT(p.vertices[0].point_m.z(), 0.0);  // the source disk, below (light from θ = 180°)
    EXPECT_EQ(p.vertices[1].part, 0);
    EXPECT_NEAR(p.vertices[1].point_m.z(), 0.05, 1e-9);
    EXPECT_EQ(p.vertices[2].part, -1);
    EXPECT_NEAR(p.vertices[2].point_m.z(), 0.0, 1e-12);
    EXPECT_LE(p.vertices[2].point_m.head<2>().norm(), kR * (1 + 1e-9));
  }
  EXPECT_NEAR(sum, top.pst, 1e-12 * top.pst);
  EXPECT_NEAR(top.top_share(), 1.0, 1e-12);
}

TEST(TopPaths, TheLargestInAStrictOrderForAnyThreadCount) {
  const Scene scene(test::mesh_of({test::tube_part("tube", 0.03, 0.0, 0.12, 64),
                                   test::annulus_part("vane", 0.018, 0.03, 0.06, 64, true),
                                   test::annulus_part("lip", 0.022, 0.03, 0.12, 64, true)}));
  const PstProblem problem = test::problem_for(scene, "lambertian:0.5", Receiver::exit_aperture(0.015));
  PstOptions options;
  options.paths_per_angle = 20'000;
  options.max_order = 4;
  const SourceDirection dir{deg_to_rad(30.0), deg_to_rad(40.0)};
  auto run = [&](int threads, std::size_t k) {
    tbb::task_arena arena(threads);
    TopPaths t;
    arena.execute([&] { t = trace_top_paths(problem, dir, options, k); });
    return t;
  };
  const TopPaths one = run(1, 50), two = run(2, 50), all = run(2, 10'000'000);
  ASSERT_EQ(one.paths.size(), 50u);
  ASSERT_EQ(two.paths.size(), 50u);
  EXPECT_EQ(one.pst, two.pst);
  bool orders_above_one = false;
  for (std::size_t i = 0; i < 50; ++i) {
    EXPECT_EQ(one.paths[i].path, two.paths[i].path);
    EXPECT_EQ(one.paths[i].branch, two.paths[i].branch);
    EXPECT_EQ(one.paths[i].pst, two.paths[i].pst);
    // The 50 kept are the 50 first of all scores.
    EXPECT_EQ(one.paths[i].path, all.paths[i].path);
    EXPECT_EQ(one.paths[i].branch, all.paths[i].branch);
    EXPECT_EQ(one.paths[i].vertices.size(), static_cast<std::size_t>(one.paths[i].order) + 2);
    if (i > 0) EXPECT_GE(one.paths[i - 1].pst, one.paths[i].pst);
    orders_above_one = orders_above_one || one.paths[i].order > 1;
  }
  EXPECT_TRUE(orders_above_one);
  EXPECT_GT(all.paths.size(), 50u);
  EXPECT_LT(one.top_share(), 1.0);
  EXPECT_GT(one.top_share(), 0.0);
  EXPECT_GE(all.paths[49].pst, all.paths[50].pst);
}

}  // namespace
}  // namespace stray::raytrace
