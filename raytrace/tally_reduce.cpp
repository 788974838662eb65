#include "raytrace/tally_reduce.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/error.h"
#include "core/work_share.h"

namespace stray::raytrace {
namespace {

constexpr std::size_t kScalars = 7 + 6 + 4;  // paths, 3 × (sum, sum_sq); 6 energy entries; 4 mechanisms
// At most this many doubles per collective (8 MB), so the extra memory stays bounded.
constexpr std::size_t kMaxChunkDoubles = std::size_t{1} << 20;

double* put(const Tally& t, double* out) {
  *out++ = static_cast<double>(t.paths);
  for (double v : {t.sum, t.sum_sq, t.direct_sum, t.direct_sum_sq, t.scattered_sum, t.scattered_sum_sq}) *out++ = v;
  out = std::copy(t.by_order.begin(), t.by_order.end(), out);
  out = std::copy(t.by_part.begin(), t.by_part.end(), out);
  out = std::copy(t.by_mechanism.begin(), t.by_mechanism.end(), out);
  const EnergyLedger& e = t.energy;
  for (double v : {e.injected, e.absorbed, e.escaped, e.received, e.truncated, e.roulette}) *out++ = v;
  return out;
}

const double* get(Tally& t, const double* in) {
  STRAY_CHECK(*in >= 0 && *in < 9007199254740992.0 && std::floor(*in) == *in);  // 2^53
  t.paths = static_cast<std::uint64_t>(*in++);
  for (double* v : {&t.sum, &t.sum_sq, &t.direct_sum, &t.direct_sum_sq, &t.scattered_sum, &t.scattered_sum_sq}) *v = *in++;
  for (double& v : t.by_order) v = *in++;
  for (double& v : t.by_part) v = *in++;
  for (double& v : t.by_mechanism) v = *in++;
  EnergyLedger& e = t.energy;
  for (double* v : {&e.injected, &e.absorbed, &e.escaped, &e.received, &e.truncated, &e.roulette}) *v = *in++;
  return in;
}

}  // namespace

std::size_t flat_size(const Tally& t) { return kScalars + t.by_order.size() + t.by_part.size(); }

std::vector<double> flatten_tallies(std::span<const Tally> tallies) {
  std::size_t n = 0;
  for (const Tally& t : tallies) n += flat_size(t);
  std::vector<double> flat(n);
  double* out = flat.data();
  for (const Tally& t : tallies) out = put(t, out);
  return flat;
}

bool unflatten_tallies(std::span<const double> flat, std::span<Tally> tallies) {
  std::size_t n = 0;
  for (const Tally& t : tallies) n += flat_size(t);
  if (flat.size() != n) return false;
  std::size_t at = 0;
  for (const Tally& t : tallies) {
    const double paths = flat[at];
    if (!(paths >= 0 && paths < 9007199254740992.0 && std::floor(paths) == paths)) return false;
    at += flat_size(t);
  }
  const double* in = flat.data();
  for (Tally& t : tallies) in = get(t, in);
  return true;
}

void sum_tallies_across_ranks(std::span<Tally> tallies) {
  const WorkShare& share = work_share();
  if (!share.distributed() || tallies.empty()) return;
  const std::size_t per = flat_size(tallies.front());
  for (const Tally& t : tallies) STRAY_CHECK(flat_size(t) == per);
  const std::size_t per_chunk = std::max<std::size_t>(1, kMaxChunkDoubles / per);
  std::vector<double> buffer;
  for (std::size_t first = 0; first < tallies.size(); first += per_chunk) {
    const std::size_t last = std::min(tallies.size(), first + per_chunk);
    buffer.resize((last - first) * per);
    double* out = buffer.data();
    for (std::size_t i = first; i < last; ++i) out = put(tallies[i], out);
    share.sum_across_ranks(buffer);
    const double* in = buffer.data();
    for (std::size_t i = first; i < last; ++i) in = get(tallies[i], in);
  }
}

}  // namespace stray::raytrace
