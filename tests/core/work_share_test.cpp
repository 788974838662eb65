// Work sharing across ranks: rank r of N owns the tasks t with t mod N = r, so every task has
// exactly one owner and owned_count(n) — the denominator of a rank's progress — equals the number
// of tasks below n that owns() accepts (n/N, plus one for the first n mod N ranks).
#include <gtest/gtest.h>

#include <cstddef>

#include "core/work_share.h"

namespace stray {
namespace {

TEST(WorkShare, OwnedCountEqualsTheTasksOwned) {
  for (int ranks = 1; ranks <= 7; ++ranks)
    for (int rank = 0; rank < ranks; ++rank)
      for (std::size_t n = 0; n <= 50; ++n) {
        const WorkShare share{rank, ranks, {}};
        std::size_t owned = 0;
        for (std::size_t t = 0; t < n; ++t) owned += share.owns(t) ? 1 : 0;
        EXPECT_EQ(share.owned_count(n), owned) << "rank " << rank << " of " << ranks << ", " << n << " tasks";
      }
}

TEST(WorkShare, EveryTaskHasExactlyOneOwner) {
  const int ranks = 5;
  std::size_t total = 0;
  for (int rank = 0; rank < ranks; ++rank) total += WorkShare{rank, ranks, {}}.owned_count(1003);
  EXPECT_EQ(total, 1003u);
  EXPECT_EQ((WorkShare{0, 1, {}}.owned_count(1003)), 1003u);  // one process owns everything
}

}  // namespace
}  // namespace stray
