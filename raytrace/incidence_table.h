#pragma once
// A smooth function of the incidence angle θi ∈ [0, π/2], tabulated on kNodes equally spaced
// angles and read back by a Catmull-Rom cubic (the ends mirrored: the functions tabulated here are
// even about θi = 0). Used for the directional integrals of the scatter models
// (raytrace/abg_scatter.h, raytrace/radial_lobe.h).
#include <functional>
#include <vector>

namespace stray::raytrace {

class IncidenceTable {
 public:
  static constexpr int kNodes = 1025;
  IncidenceTable() = default;
  explicit IncidenceTable(const std::function<double(double)>& f_of_theta_rad);

  double operator()(double theta_i_rad) const;
  double max() const;
  // The node values, at θ = i·(π/2)/(kNodes − 1).
  const std::vector<double>& nodes() const { return nodes_; }

 private:
  std::vector<double> nodes_;
};

}  // namespace stray::raytrace
