// Sharing an estimate between MPI ranks gives bit-identical numbers to one process: each rank
// traces only the path blocks it owns (round-robin) and leaves the others zero; summing the
// flattened block tallies element-wise over the ranks restores every block exactly (each element
// is non-zero on at most one rank and x + 0 = x in IEEE arithmetic), so the in-order merge that
// follows is the single-process one. Simulated here without MPI: ranks R-1 … 1 run one after the
// other and record what they contribute to each collective; rank 0 then adds those records in its
// own collectives, exactly as MPI_Allreduce(MPI_SUM) would on it.
#include "raytrace/tally_reduce.h"

#include <cmath>
#include <functional>
#include <map>
#include <vector>

#include <gtest/gtest.h>

#include "core/units.h"
#include "core/work_share.h"
#include "raytrace/adjoint_estimator.h"
#include "raytrace/forward_estimator.h"
#include "raytrace/material_map.h"
#include "raytrace/test_meshes.h"

namespace stray::raytrace {
namespace {

constexpr double kR = 0.028, kL = 0.1;

struct Fixture {
  Scene scene{test::mesh_of({test::tube_part("tube", kR, 0.0, kL, 32),
                             test::annulus_part("vane_1", 0.02, kR, 0.05, 32, true),
                             test::annulus_part("lip", 0.024, 0.04, kL, 32, true)})};
  PstProblem problem;
  std::vector<SourceDirection> dirs;
  PstOptions options;
  Fixture() {
    problem.scene = &scene;
    problem.materials = assign_materials({parse_material_rule("vane_*=abg:0.01,0.05,1.8,0.02", "test"),
                                          parse_material_rule("*=lambertian:0.3", "test")},
                                         scene.part_names());
    problem.receiver = Receiver::exit_aperture(kR);
    for (double t : {5.0, 30.0, 60.0}) dirs.push_back({deg_to_rad(t), deg_to_rad(20.0)});
    options.paths_per_angle = 5 * kPathsPerBlock + 100;  // 6 blocks, the last one short
    options.max_order = 3;
  }
};

// Run `estimate` as rank 0 of `ranks`, after simulating ranks 1..ranks-1 (see the first comment).
// Returns rank 0's result; `partial` receives rank 1's own (unsummed) result.
template <typename Result>
Result as_rank0_of(int ranks, const std::function<Result()>& estimate, Result* partial = nullptr) {
  std::map<int, std::vector<std::vector<double>>> sent;  // rank → contribution to each collective
  for (int r = ranks - 1; r >= 1; --r) {
    set_work_share({r, ranks, [&sent, r](std::span<double> v) { sent[r].emplace_back(v.begin(), v.end()); }});
    Result mine = estimate();
    if (r == 1 && partial) *partial = mine;
  }
  std::size_t call = 0;
  set_work_share({0, ranks, [&](std::span<double> v) {
                    for (int r = 1; r < ranks; ++r) {
                      ASSERT_LT(call, sent[r].size());
                      ASSERT_EQ(sent[r][call].size(), v.size());
                      for (std::size_t i = 0; i < v.size(); ++i) {
                        // Disjoint ownership: no element is filled on two ranks.
                        if (sent[r][call][i] != 0.0) {
                          EXPECT_EQ(v[i], 0.0) << "element " << i;
                        }
                        v[i] += sent[r][call][i];
                      }
                    }
                    ++call;
                  }});
  Result result = estimate();
  set_work_share(WorkShare{});
  for (int r = 1; r < ranks; ++r) EXPECT_EQ(call, sent[r].size());
  return result;
}

void expect_identical(const PstPoint& a, const PstPoint& b) {
  EXPECT_EQ(a.paths, b.paths);
  EXPECT_EQ(a.pst.mean, b.pst.mean);
  EXPECT_EQ(a.pst.std_error, b.pst.std_error);
  EXPECT_EQ(a.direct.mean, b.direct.mean);
  EXPECT_EQ(a.scattered.mean, b.scattered.mean);
  EXPECT_EQ(a.scattered.std_error, b.scattered.std_error);
  EXPECT_EQ(a.by_order, b.by_order);
  EXPECT_EQ(a.by_part, b.by_part);
  EXPECT_EQ(a.energy.injected, b.energy.injected);
  EXPECT_EQ(a.energy.absorbed, b.energy.absorbed);
  EXPECT_EQ(a.energy.roulette, b.energy.roulette);
}

void expect_identical(const PstCurve& a, const PstCurve& b) {
  ASSERT_EQ(a.points.size(), b.points.size());
  for (std::size_t i = 0; i < a.points.size(); ++i) expect_identical(a.points[i], b.points[i]);
}

TEST(TallyReduce, ForwardOnTwoAndThreeRanksEqualsOneProcess) {
  Fixture f;
  const auto run = [&] { return estimate_forward(f.problem, f.dirs, f.options, true); };
  const PstCurve single = run();
  ASSERT_GT(single.points[1].scattered.mean, 0.0);
  PstCurve partial;
  expect_identical(as_rank0_of<PstCurve>(2, run, &partial), single);
  expect_identical(as_rank0_of<PstCurve>(3, run), single);
  // The ranks really shared the work: rank 1 alone traced only some of the blocks.
  EXPECT_LT(partial.points[0].paths + partial.points[1].paths + partial.points[2].paths,
            single.points[0].paths + single.points[1].paths + single.points[2].paths);
}

TEST(TallyReduce, AdjointOnTwoRanksEqualsOneProcess) {
  Fixture f;
  const auto run = [&] { return estimate_adjoint(f.problem, f.dirs, f.options); };
  const PstCurve single = run();
  ASSERT_GT(single.points[1].scattered.mean, 0.0);
  PstCurve partial;
  expect_identical(as_rank0_of<PstCurve>(2, run, &partial), single);
  EXPECT_LT(partial.points[0].paths, single.points[0].paths);
}

TEST(TallyReduce, MixtureOnTwoRanksEqualsOneProcess) {
  Fixture f;
  const std::vector<double> weights{0.5, 2.0, 1.0};
  const auto run = [&] { return estimate_forward_mixture(f.problem, f.dirs, weights, f.options); };
  const PstPoint single = run();
  ASSERT_GT(single.scattered.mean, 0.0);
  PstPoint partial;
  expect_identical(as_rank0_of<PstPoint>(2, run, &partial), single);
  EXPECT_LT(partial.paths, single.paths);
}

TEST(TallyReduce, FlattenedTalliesRoundTripExactly) {
  // Summing with all other ranks contributing zero must return every field unchanged,
  // including path counts (integers below 2^53 are exact doubles).
  Tally t(3, 2);
  t.add_path({0.25, 1.0 / 3.0});
  t.add_path({0.0, 1e-300});
  t.by_order = {1.0, 2.0, 3.0, 4.0};
  t.by_part = {5.0, -0.5};
  t.energy.roulette = -1.0 / 7.0;
  t.paths = (std::uint64_t{1} << 52) + 3;
  std::vector<Tally> tallies{t, Tally(3, 2)};
  std::size_t calls = 0;
  set_work_share({0, 2, [&](std::span<double> v) {
                    ++calls;
                    EXPECT_EQ(v.size(), 2 * flat_size(t));
                  }});
  sum_tallies_across_ranks(tallies);
  set_work_share(WorkShare{});
  EXPECT_EQ(calls, 1u);
  EXPECT_EQ(tallies[0].paths, t.paths);
  EXPECT_EQ(tallies[0].sum_sq, t.sum_sq);
  EXPECT_EQ(tallies[0].scattered_sum, t.scattered_sum);
  EXPECT_EQ(tallies[0].by_order, t.by_order);
  EXPECT_EQ(tallies[0].by_part, t.by_part);
  EXPECT_EQ(tallies[0].energy.roulette, t.energy.roulette);
  EXPECT_EQ(tallies[1].paths, 0u);
}

TEST(WorkShare, RoundRobinOwnershipCoversEveryTaskOnce) {
  // Task t belongs to rank t mod R: every task has exactly one owner.
  for (int ranks : {1, 2, 3, 7})
    for (std::size_t task = 0; task < 50; ++task) {
      int owners = 0;
      for (int r = 0; r < ranks; ++r) owners += WorkShare{r, ranks, {}}.owns(task) ? 1 : 0;
      EXPECT_EQ(owners, 1);
    }
}

}  // namespace
}  // namespace stray::raytrace
