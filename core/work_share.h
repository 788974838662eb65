#pragma once
// How the work of one run is shared between the processes of an MPI job (app/mpi_context.h sets
// it in main; a plain `stray` is rank 0 of 1). The estimators split their work into fixed tasks
// (blocks of raytrace::kPathsPerBlock paths, per angle); rank r computes the tasks t with
// t % ranks == r (round-robin, so costly angles are spread), leaves the others as zero tallies,
// and sum_across_ranks adds the flattened tallies element-wise over all ranks. As every element is
// non-zero on at most one rank and x + 0 = x exactly, every rank then holds exactly the tallies of
// a single process, and the in-order merge gives bit-identical results for any number of ranks.
// Nothing here knows about MPI.
#include <cstddef>
#include <functional>
#include <span>

namespace stray {

struct WorkShare {
  int rank = 0;
  int ranks = 1;
  // Element-wise sum over all ranks, in place (a collective: every rank calls it in the same order
  // with the same length). Empty when ranks == 1.
  std::function<void(std::span<double>)> sum_across_ranks;

  bool owns(std::size_t task) const { return task % static_cast<std::size_t>(ranks) == static_cast<std::size_t>(rank); }
  // How many of the tasks 0..n_tasks-1 this rank owns (the denominator of its progress).
  std::size_t owned_count(std::size_t n_tasks) const {
    const auto r = static_cast<std::size_t>(rank), n = static_cast<std::size_t>(ranks);
    return n_tasks / n + (r < n_tasks % n ? 1 : 0);
  }
  bool distributed() const { return ranks > 1; }
  // Rank 0 writes the output files and prints the results; the other ranks only compute.
  bool writes_outputs() const { return rank == 0; }
};

// The process-wide share (default: rank 0 of 1). Set once by main before any work starts.
const WorkShare& work_share();
void set_work_share(WorkShare share);

}  // namespace stray
