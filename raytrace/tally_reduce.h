#pragma once
// Sum block tallies over the ranks of an MPI job (core/work_share.h): each rank has filled
// only the blocks it owns and left the others zero; afterwards every rank holds every block's
// tally exactly as a single process computes it (every element is non-zero on at most one rank,
// x + 0 = x; path counts round-trip exactly through double below 2^53). All of a Tally is
// flattened: counts, sums, sums of squares, by_order, by_part, the energy ledger.
// A no-op for a single process.
#include <span>

#include "raytrace/pst_tally.h"

namespace stray::raytrace {

// Doubles of one tally in the flattened form (same layout for every tally of a run).
std::size_t flat_size(const Tally& t);

void sum_tallies_across_ranks(std::span<Tally> tallies);

}  // namespace stray::raytrace
