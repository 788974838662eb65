#include "raytrace/pst_tally.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"

namespace stray::raytrace {

void EnergyLedger::merge(const EnergyLedger& o) {
  injected += o.injected;
  absorbed += o.absorbed;
  escaped += o.escaped;
  received += o.received;
  truncated += o.truncated;
  roulette += o.roulette;
}

void Tally::add_path(const PathScore& s) {
  const double x = s.direct + s.scattered;
  ++paths;
  sum += x;
  sum_sq += x * x;
  direct_sum += s.direct;
  direct_sum_sq += s.direct * s.direct;
  scattered_sum += s.scattered;
  scattered_sum_sq += s.scattered * s.scattered;
}

void Tally::merge(const Tally& o) {
  STRAY_CHECK(by_order.size() == o.by_order.size() && by_part.size() == o.by_part.size());
  paths += o.paths;
  sum += o.sum;
  sum_sq += o.sum_sq;
  direct_sum += o.direct_sum;
  direct_sum_sq += o.direct_sum_sq;
  scattered_sum += o.scattered_sum;
  scattered_sum_sq += o.scattered_sum_sq;
  for (std::size_t k = 0; k < by_order.size(); ++k) by_order[k] += o.by_order[k];
  for (std::size_t k = 0; k < by_part.size(); ++k) by_part[k] += o.by_part[k];
  for (std::size_t k = 0; k < by_mechanism.size(); ++k) by_mechanism[k] += o.by_mechanism[k];
  energy.merge(o.energy);
}

Estimate estimate_from_sums(double sum, double sum_sq, std::uint64_t n) {
  Estimate e;
  if (n == 0) return e;
  const double nd = static_cast<double>(n);
  e.mean = sum / nd;
  if (n > 1) {
    const double var = std::max(0.0, (sum_sq - sum * e.mean) / (nd - 1.0));  // sample variance of X
    e.std_error = std::sqrt(var / nd);
  }
  return e;
}

PstPoint finalize(const Tally& t, double theta_deg, double psi_deg, const std::vector<std::string>& part_names) {
  PstPoint p;
  p.theta_deg = theta_deg;
  p.psi_deg = psi_deg;
  p.paths = t.paths;
  p.pst = estimate_from_sums(t.sum, t.sum_sq, t.paths);
  p.direct = estimate_from_sums(t.direct_sum, t.direct_sum_sq, t.paths);
  p.scattered = estimate_from_sums(t.scattered_sum, t.scattered_sum_sq, t.paths);
  const double n = t.paths > 0 ? static_cast<double>(t.paths) : 1.0;
  for (double v : t.by_order) p.by_order.push_back(v / n);
  for (std::size_t k = 0; k < t.by_part.size() && k < part_names.size(); ++k)
    p.by_part.emplace_back(part_names[k], t.by_part[k] / n);
  for (std::size_t k = 0; k < t.by_mechanism.size(); ++k) p.by_mechanism[k] = t.by_mechanism[k] / n;
  p.truncated_fraction = t.energy.injected > 0 ? t.energy.truncated / t.energy.injected : 0.0;
  p.energy = t.energy;
  return p;
}

}  // namespace stray::raytrace
