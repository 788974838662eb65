#include "core/work_share.h"

#include <utility>

#include "core/error.h"

namespace stray {
namespace {
WorkShare& share_storage() {
  static WorkShare share;
  return share;
}
}  // namespace

const WorkShare& work_share() { return share_storage(); }

void set_work_share(WorkShare share) {
  STRAY_CHECK(share.ranks >= 1 && share.rank >= 0 && share.rank < share.ranks);
  STRAY_CHECK(share.ranks == 1 || static_cast<bool>(share.sum_across_ranks));
  share_storage() = std::move(share);
}

}  // namespace stray
