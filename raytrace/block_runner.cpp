// The block schedule (raytrace/block_runner.h).
#include "raytrace/block_runner.h"

#include <algorithm>
#include <atomic>
#include <vector>

#include <oneapi/tbb/blocked_range.h>
#include <oneapi/tbb/parallel_for.h>

#include "core/checkpoint.h"
#include "core/error.h"
#include "core/interrupt.h"
#include "core/log.h"
#include "core/work_share.h"
#include "raytrace/tally_reduce.h"

namespace stray::raytrace {

std::uint64_t run_blocks(const BlockRun& run, std::span<Tally> totals) {
  STRAY_CHECK(totals.size() == run.slots && run.slots > 0);
  const WorkShare& share = work_share();
  const std::size_t per_block = run.task_per_slot ? run.slots : 1;
  const std::size_t owned_all = share.owned_count(static_cast<std::size_t>(run.n_blocks) * per_block);
  std::atomic<std::size_t> done{0};
  std::vector<Tally> chunk;
  std::uint64_t first = 0;
  // Checkpoints (core/checkpoint.h): a resumed run restores its totals after the last chunk the
  // checkpoint holds and goes on from there (its chunks, and so its sums, are those of an
  // uninterrupted run); a finished one is not traced again.
  const CheckpointedRun checkpoint = run.checkpoint ? CheckpointedRun() : CheckpointedRun::none();
  if (const CheckpointEntry* saved = checkpoint.resumed()) {
    const bool fits = saved->counts.size() == 2 && saved->counts[0] == run.slots &&
                      saved->counts[1] == flat_size(totals.front()) && saved->blocks_done <= run.n_blocks &&
                      (saved->complete || saved->blocks_done % kBlocksPerChunk == 0) &&
                      unflatten_tallies(saved->values, totals);
    if (!fits)
      throw_input_error("{} does not fit this run ({} slots of {} values, {} blocks): the inputs differ",
                        checkpoint.where(), run.slots, flat_size(totals.front()), run.n_blocks);
    first = saved->blocks_done;
    log_info("checkpoint: {}: {} of {} blocks restored{}", checkpoint.where(), first, run.n_blocks,
             saved->complete ? " (finished)" : "");
    done = static_cast<std::size_t>(share.owned_count(static_cast<std::size_t>(first) * per_block));
    if (saved->complete) return first;
  }
  while (first < run.n_blocks) {
    const std::uint64_t last = std::min(run.n_blocks, first + kBlocksPerChunk);
    const std::size_t blocks = static_cast<std::size_t>(last - first);
    chunk.clear();
    for (std::size_t b = 0; b < blocks; ++b)
      for (std::size_t s = 0; s < run.slots; ++s) chunk.push_back(totals[s].zeroed());
    const std::size_t tasks = blocks * per_block;
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, tasks, 1), [&](const tbb::blocked_range<std::size_t>& range) {
      for (std::size_t t = range.begin(); t != range.end(); ++t) {
        const std::uint64_t block = first + t / per_block;
        const std::size_t slot = run.task_per_slot ? t % per_block : 0;
        // The global task id (block-major) decides which rank traces it.
        if (!share.owns(static_cast<std::size_t>(block) * per_block + slot)) continue;
        throw_if_stopped();
        const std::size_t at = (t / per_block) * run.slots + slot;
        run.trace(block, slot, std::span<Tally>(chunk.data() + at, run.task_per_slot ? 1 : run.slots));
        const std::size_t finished = ++done;
        if (run.progress) run.progress(static_cast<double>(finished) / static_cast<double>(std::max<std::size_t>(owned_all, 1)));
      }
    });
    sum_tallies_across_ranks(chunk);
    for (std::size_t b = 0; b < blocks; ++b)
      for (std::size_t s = 0; s < run.slots; ++s) totals[s].merge(chunk[b * run.slots + s]);
    first = last;
    const bool stop = run.enough && first < run.n_blocks && run.enough(totals, first);
    if (checkpoint.active())
      checkpoint.save({first, stop || first >= run.n_blocks, {run.slots, flat_size(totals.front())}, flatten_tallies(totals)});
    if (stop) break;
  }
  return first;
}

}  // namespace stray::raytrace
