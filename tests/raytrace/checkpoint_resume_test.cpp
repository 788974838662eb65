// Resume of the block schedule from a checkpoint (raytrace/block_runner.h, core/checkpoint.h).
//  - A run stopped inside a chunk (stray::Interrupted from the trace, as SIGINT does) and resumed
//    from the checkpoint written on the stop ends with totals bit-identical to an uninterrupted
//    run, resumed with 1 or 2 threads, and traces only the blocks after the last saved chunk.
//  - A finished run in the checkpoint is not traced again; its totals and block count come back.
//  - A checkpoint whose tallies do not fit the run (another slot count) is refused, naming the
//    block run and the checkpoint.
//  - The relative-error stop of a resumed run falls at the same chunk as without the stop.
#include <atomic>

#include <gtest/gtest.h>
#include <oneapi/tbb/task_arena.h>

#include "core/checkpoint.h"
#include "core/error.h"
#include "core/interrupt.h"
#include "raytrace/block_runner.h"
#include "raytrace/fake_block.h"
#include "test_scratch.h"

namespace stray::raytrace {
namespace {

namespace fs = std::filesystem;

struct FakeRun {
  std::uint64_t n_blocks = 3 * kBlocksPerChunk + 41;
  std::size_t slots = 3;
  std::uint64_t throw_at = ~std::uint64_t{0};  // the trace of this block throws Interrupted
  std::uint64_t stop_after = 0;                // `enough` once this many blocks are merged
  std::atomic<std::uint64_t> traced{0};

  std::vector<Tally> run(int threads, std::uint64_t* done = nullptr) {
    std::vector<Tally> totals(slots, Tally(2, 1));
    BlockRun r;
    r.n_blocks = n_blocks;
    r.slots = slots;
    r.task_per_slot = true;
    r.trace = [&](std::uint64_t block, std::size_t slot, std::span<Tally> t) {
      if (block == throw_at) throw Interrupted();
      ++traced;
      fake_block(block, slot, t[0]);
    };
    if (stop_after)
      r.enough = [&](std::span<const Tally>, std::uint64_t blocks_done) { return blocks_done >= stop_after; };
    tbb::task_arena arena(threads);
    std::uint64_t blocks = 0;
    arena.execute([&] { blocks = run_blocks(r, totals); });
    if (done) *done = blocks;
    return totals;
  }
};

void expect_equal(const std::vector<Tally>& a, const std::vector<Tally>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t s = 0; s < a.size(); ++s) {
    EXPECT_EQ(a[s].paths, b[s].paths) << s;
    EXPECT_EQ(a[s].sum, b[s].sum) << s;
    EXPECT_EQ(a[s].sum_sq, b[s].sum_sq) << s;
    EXPECT_EQ(a[s].direct_sum, b[s].direct_sum) << s;
    EXPECT_EQ(a[s].scattered_sum_sq, b[s].scattered_sum_sq) << s;
    EXPECT_EQ(a[s].by_order, b[s].by_order) << s;
    EXPECT_EQ(a[s].energy.injected, b[s].energy.injected) << s;
  }
}

CheckpointSettings settings(const fs::path& file, bool resume) {
  CheckpointSettings s;
  s.write_path = file;
  if (resume) s.resume_path = file;
  s.every_seconds = 0;
  s.command = "test";
  s.version = "test";
  return s;
}

struct CloseSession {
  ~CloseSession() {
    abandon_checkpoints();
    clear_stop_request();
  }
};

TEST(CheckpointResume, AStoppedRunResumesToTheUninterruptedTotals) {
  const CloseSession close;
  const fs::path file = stray::testing::scratch_dir("checkpoint_resume") / "run.ckpt";
  FakeRun plain;
  const std::vector<Tally> expected = plain.run(2);
  for (int threads : {1, 2}) {
    FakeRun stopped;
    stopped.throw_at = 2 * kBlocksPerChunk + 5;  // inside the third chunk
    begin_checkpoints(settings(file, false));
    EXPECT_THROW(stopped.run(2), Interrupted);
    ASSERT_TRUE(write_checkpoint_on_stop());
    abandon_checkpoints();

    FakeRun resumed;
    begin_checkpoints(settings(file, true));
    std::uint64_t done = 0;
    const std::vector<Tally> totals = resumed.run(threads, &done);
    end_checkpoints();
    EXPECT_EQ(done, resumed.n_blocks);
    // Only the blocks after the two saved chunks were traced again.
    EXPECT_EQ(resumed.traced.load(), (resumed.n_blocks - 2 * kBlocksPerChunk) * resumed.slots);
    expect_equal(totals, expected);
  }
}

TEST(CheckpointResume, AFinishedRunIsNotTracedAgain) {
  const CloseSession close;
  const fs::path file = stray::testing::scratch_dir("checkpoint_resume") / "run.ckpt";
  FakeRun first;
  begin_checkpoints(settings(file, false));
  const std::vector<Tally> expected = first.run(2);
  end_checkpoints();

  FakeRun again;
  begin_checkpoints(settings(file, true));
  std::uint64_t done = 0;
  const std::vector<Tally> totals = again.run(2, &done);
  end_checkpoints();
  EXPECT_EQ(again.traced.load(), 0u);
  EXPECT_EQ(done, again.n_blocks);
  expect_equal(totals, expected);
}

TEST(CheckpointResume, TheStoppingRuleFallsAtTheSameChunk) {
  const CloseSession close;
  const fs::path file = stray::testing::scratch_dir("checkpoint_resume") / "run.ckpt";
  FakeRun plain;
  plain.n_blocks = 6 * kBlocksPerChunk;
  plain.stop_after = 3 * kBlocksPerChunk + 1;  // true after the fourth chunk
  std::uint64_t expected_done = 0;
  const std::vector<Tally> expected = plain.run(2, &expected_done);
  ASSERT_EQ(expected_done, 4 * kBlocksPerChunk);

  FakeRun stopped;
  stopped.n_blocks = plain.n_blocks;
  stopped.stop_after = plain.stop_after;
  stopped.throw_at = kBlocksPerChunk + 3;
  begin_checkpoints(settings(file, false));
  EXPECT_THROW(stopped.run(2), Interrupted);
  ASSERT_TRUE(write_checkpoint_on_stop());
  abandon_checkpoints();

  FakeRun resumed;
  resumed.n_blocks = plain.n_blocks;
  resumed.stop_after = plain.stop_after;
  begin_checkpoints(settings(file, true));
  std::uint64_t done = 0;
  const std::vector<Tally> totals = resumed.run(1, &done);
  end_checkpoints();
  EXPECT_EQ(done, expected_done);
  expect_equal(totals, expected);
}

TEST(CheckpointResume, TalliesOfAnotherShapeAreRefused) {
  const CloseSession close;
  const fs::path file = stray::testing::scratch_dir("checkpoint_resume") / "run.ckpt";
  FakeRun first;
  begin_checkpoints(settings(file, false));
  first.run(2);
  end_checkpoints();

  FakeRun other;
  other.slots = 4;
  begin_checkpoints(settings(file, true));
  try {
    other.run(2);
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("block run 0 of checkpoint " + file.string()), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("does not fit"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace stray::raytrace
