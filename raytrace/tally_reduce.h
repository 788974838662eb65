#pragma once
// Sum block tallies over the ranks of an MPI job (core/work_share.h): each rank has filled
// only the blocks it owns and left the others zero; afterwards every rank holds every block's
// tally exactly as a single process computes it (every element is non-zero on at most one rank,
// x + 0 = x; path counts round-trip exactly through double below 2^53). All of a Tally is
// flattened: counts, sums, sums of squares, by_order, by_part, the energy ledger.
// A no-op for a single process.
#include <span>
#include <vector>

#include "raytrace/pst_tally.h"

namespace stray::raytrace {

// Doubles of one tally in the flattened form (same layout for every tally of a run).
std::size_t flat_size(const Tally& t);

void sum_tallies_across_ranks(std::span<Tally> tallies);

// The flattened form of a run's tallies, for checkpoints (core/checkpoint.h): flat_size doubles
// per tally, in order. unflatten_tallies refills tallies of the run's shape and returns false
// (touching nothing) when `flat` does not fit them: wrong length, or a path count that is not an
// integer in [0, 2^53).
std::vector<double> flatten_tallies(std::span<const Tally> tallies);
bool unflatten_tallies(std::span<const double> flat, std::span<Tally> tallies);

}  // namespace stray::raytrace
