#pragma once
// The one schedule of every Monte Carlo estimator: blocks of kPathsPerBlock paths, traced in
// chunks of kBlocksPerChunk blocks. Each chunk's block tallies are filled in parallel (TBB; under
// MPI each rank fills the tasks it owns and the chunk is summed over the ranks, core/work_share.h),
// merged into the running totals in block order, and freed. So:
//  - memory is bounded by one chunk (kBlocksPerChunk × slots tallies), not by the path count;
//  - the totals are bit-identical to merging every block in order at the end, for any thread or
//    rank count;
//  - a run can stop after any chunk (`enough`, the relative-error trigger of PstOptions) and the
//    stop depends only on the totals, never on the thread count;
//  - after each chunk the totals go into the command's checkpoint (core/checkpoint.h), and a
//    resumed run starts from the chunk after the last one saved, ending bit-identical.
#include <cstdint>
#include <functional>
#include <span>

#include "raytrace/pst_problem.h"
#include "raytrace/pst_tally.h"

namespace stray::raytrace {

inline constexpr std::uint64_t kBlocksPerChunk = 256;

struct BlockRun {
  std::uint64_t n_blocks = 0;  // blocks [0, n_blocks) at most
  std::size_t slots = 1;       // tallies per block (one per source direction)
  // true: one task per (block, slot), trace fills one tally; false: one task per block, trace
  // fills the block's `slots` tallies.
  bool task_per_slot = false;
  // Fills zeroed tallies: `tallies` is the block's slots [slot, slot + tallies.size()).
  std::function<void(std::uint64_t block, std::size_t slot, std::span<Tally> tallies)> trace;
  // After each chunk, with the totals so far: true stops the run (may be empty).
  std::function<bool(std::span<const Tally> totals, std::uint64_t blocks_done)> enough;
  std::function<void(double)> progress;  // fraction of the tasks of [0, n_blocks) done (may be empty)
  // Takes part in the command's checkpoints (core/checkpoint.h). false for runs whose trace keeps
  // state beside the tallies (raytrace/top_paths.h's recorder), which are always traced again.
  bool checkpoint = true;
};

// Merges into totals[slot] (zeroed tallies of the run's shape, totals.size() == slots). Returns
// the number of blocks traced (n_blocks unless `enough` stopped the run).
std::uint64_t run_blocks(const BlockRun& run, std::span<Tally> totals);

}  // namespace stray::raytrace
