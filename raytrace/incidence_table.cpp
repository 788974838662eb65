#include "raytrace/incidence_table.h"

#include <algorithm>

#include "core/error.h"
#include "core/units.h"

namespace stray::raytrace {

IncidenceTable::IncidenceTable(const std::function<double(double)>& f) : nodes_(kNodes) {
  for (int i = 0; i < kNodes; ++i) nodes_[static_cast<std::size_t>(i)] = f(0.5 * kPi * i / (kNodes - 1));
}

double IncidenceTable::operator()(double theta_i_rad) const {
  STRAY_CHECK(!nodes_.empty());
  const double x = std::clamp(theta_i_rad, 0.0, 0.5 * kPi) / (0.5 * kPi) * (kNodes - 1);
  const int i = std::min(static_cast<int>(x), kNodes - 2);
  const double w = x - i;
  auto node = [&](int k) {
    if (k < 0) return nodes_[static_cast<std::size_t>(-k)];
    if (k >= kNodes) return 2 * nodes_[kNodes - 1] - nodes_[static_cast<std::size_t>(2 * (kNodes - 1) - k)];
    return nodes_[static_cast<std::size_t>(k)];
  };
  const double p0 = node(i - 1), p1 = node(i), p2 = node(i + 1), p3 = node(i + 2);
  return p1 + 0.5 * w * (p2 - p0 + w * (2 * p0 - 5 * p1 + 4 * p2 - p3 + w * (3 * (p1 - p2) + p3 - p0)));
}

double IncidenceTable::max() const { return *std::max_element(nodes_.begin(), nodes_.end()); }

}  // namespace stray::raytrace
