// The block schedule (raytrace/block_runner.h) and the relative-error trigger.
//  - run_blocks merges the blocks in block order whatever the thread count: its totals are
//    bit-identical to a plain in-order merge of the same block tallies, with 1 and 2 threads, and
//    with a block count that is not a multiple of the chunk.
//  - `enough` is asked after each chunk only, and stops the run there.
//  - PstOptions::target_rel_err on the forward and the adjoint estimators: the run stops at a
//    whole number of chunks, every point then has 1σ ≤ target × PST, and the curve is
//    bit-identical to a run of exactly that many paths without the trigger (so it is as
//    reproducible as any run), for 1 and 2 threads.
#include "raytrace/block_runner.h"
#include "raytrace/fake_block.h"

#include <cmath>

#include <gtest/gtest.h>
#include <oneapi/tbb/task_arena.h>

#include "core/units.h"
#include "raytrace/forward_estimator.h"
#include "raytrace/material_map.h"
#include "raytrace/test_meshes.h"

namespace stray::raytrace {
namespace {

std::vector<Tally> run_fake(std::uint64_t n_blocks, std::size_t slots, bool per_slot, int threads,
                            std::uint64_t* done = nullptr, std::uint64_t stop_after = 0) {
  std::vector<Tally> totals(slots, Tally(2, 1));
  BlockRun run;
  run.n_blocks = n_blocks;
  run.slots = slots;
  run.task_per_slot = per_slot;
  run.trace = [&](std::uint64_t block, std::size_t slot, std::span<Tally> t) {
    for (std::size_t k = 0; k < t.size(); ++k) fake_block(block, slot + k, t[k]);
  };
  if (stop_after)
    run.enough = [&](std::span<const Tally>, std::uint64_t blocks_done) { return blocks_done >= stop_after; };
  tbb::task_arena arena(threads);
  std::uint64_t blocks = 0;
  arena.execute([&] { blocks = run_blocks(run, totals); });
  if (done) *done = blocks;
  return totals;
}

TEST(BlockRunner, TotalsAreTheInOrderMergeForAnyThreadCount) {
  const std::uint64_t n = 2 * kBlocksPerChunk + 37;
  const std::size_t slots = 3;
  std::vector<Tally> expected(slots, Tally(2, 1));
  for (std::uint64_t b = 0; b < n; ++b)
    for (std::size_t s = 0; s < slots; ++s) {
      Tally t(2, 1);
      fake_block(b, s, t);
      expected[s].merge(t);
    }
  for (bool per_slot : {false, true})
    for (int threads : {1, 2}) {
      std::uint64_t done = 0;
      const auto totals = run_fake(n, slots, per_slot, threads, &done);
      EXPECT_EQ(done, n);
      for (std::size_t s = 0; s < slots; ++s) {
        EXPECT_EQ(totals[s].paths, expected[s].paths);
        EXPECT_EQ(totals[s].sum, expected[s].sum) << per_slot << threads;
        EXPECT_EQ(totals[s].sum_sq, expected[s].sum_sq);
        EXPECT_EQ(totals[s].by_order, expected[s].by_order);
      }
    }
}

TEST(BlockRunner, StopsAfterTheChunkAtWhichEnoughHolds) {
  std::uint64_t done = 0;
  run_fake(5 * kBlocksPerChunk, 1, false, 2, &done, kBlocksPerChunk + 1);  // true after the second chunk
  EXPECT_EQ(done, 2 * kBlocksPerChunk);
}

constexpr double kR = 0.028, kL = 0.1;

PstProblem tube_problem(const Scene& scene) {
  PstProblem p;
  p.scene = &scene;
  p.materials = assign_materials({parse_material_rule("*=lambertian:0.3", "test")}, scene.part_names());
  p.receiver = Receiver::exit_aperture(kR);
  return p;
}

void expect_same(const PstCurve& a, const PstCurve& b) {
  ASSERT_EQ(a.points.size(), b.points.size());
  for (std::size_t i = 0; i < a.points.size(); ++i) {
    EXPECT_EQ(a.points[i].pst.mean, b.points[i].pst.mean) << i;
    EXPECT_EQ(a.points[i].pst.std_error, b.points[i].pst.std_error) << i;
    EXPECT_EQ(a.points[i].by_order, b.points[i].by_order) << i;
  }
}

TEST(TargetRelativeError, StopsAtWholeChunksAndEqualsARunOfThatLength) {
  const Scene scene(test::mesh_of({test::tube_part("tube", kR, 0.0, kL, 64)}));
  const PstProblem problem = tube_problem(scene);
  const std::vector<SourceDirection> dirs = {{deg_to_rad(20.0), 0.0}, {deg_to_rad(40.0), 0.0}};
  const std::uint64_t chunk = kBlocksPerChunk * kPathsPerBlock;
  for (PstMethod method : {PstMethod::forward, PstMethod::adjoint}) {
    PstOptions o;
    o.paths_per_angle = 40 * chunk;
    o.target_rel_err = 0.005;
    auto run_with = [&](const PstOptions& options, int threads) {
      tbb::task_arena arena(threads);
      PstCurve c;
      arena.execute([&] { c = compute_pst(problem, dirs, method, options); });
      return c;
    };
    const PstCurve one = run_with(o, 1), two = run_with(o, 2);
    ASSERT_TRUE(two.target_reached) << method_name(method);
    EXPECT_EQ(two.paths_per_angle % chunk, 0u);
    EXPECT_LT(two.paths_per_angle, o.paths_per_angle);
    EXPECT_GT(two.paths_per_angle, chunk) << method_name(method);  // 0.5 % needs more than one chunk here
    for (const auto& p : two.points) EXPECT_LE(p.pst.std_error, o.target_rel_err * p.pst.mean);
    // A chunk earlier the target was not reached at some point (else the run would have stopped).
    PstOptions shorter = o;
    shorter.target_rel_err = 0;
    shorter.paths_per_angle = two.paths_per_angle - chunk;
    const PstCurve before = run_with(shorter, 2);
    EXPECT_FALSE(relative_error_reached(before.points, o.target_rel_err));
    EXPECT_EQ(one.paths_per_angle, two.paths_per_angle);
    expect_same(one, two);
    PstOptions fixed = o;
    fixed.target_rel_err = 0;
    fixed.paths_per_angle = two.paths_per_angle;
    expect_same(run_with(fixed, 2), two);
  }
}

}  // namespace
}  // namespace stray::raytrace
