#pragma once
// A block's tally from its index alone, for the schedule tests (block_runner_test.cpp,
// checkpoint_resume_test.cpp): sums that do not add exactly in another order, so a merge out of
// block order, or a block merged twice or lost, changes the bits.
#include <cstdint>

#include "raytrace/pst_tally.h"

namespace stray::raytrace {

inline void fake_block(std::uint64_t block, std::size_t slot, Tally& t) {
  for (int i = 0; i < 3; ++i) {
    const double v = 1.0 / (1.0 + 0.37 * static_cast<double>(block) + 0.11 * static_cast<double>(slot) + i * 1e-3);
    t.add_path(PathScore{v * 1e-3, v});
    t.by_order[1] += v;
    t.energy.injected += v;
  }
}

}  // namespace stray::raytrace
