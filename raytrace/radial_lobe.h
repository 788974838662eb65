#pragma once
// A rotationally symmetric scatter lobe in direction-cosine space (Harvey's shift-invariant form):
// h(r) [1/sr] with r = |β − β0|, β the direction cosines (d_x, d_y) of the scattered light and β0
// those of the specular direction. Every lumped lens scatter model of raytrace/lens_scatter.h is
// one of these: a measured table as given, ABg, Harvey and the particle diffraction law tabulated.
//
// Storage: knots r_0 < … < r_n with values h_k > 0; between knots h is the power law through both
// (linear in log-log), below r_0 it is flat at h_0, and the last segment's power continues up to
// r = 2 (the largest |β − β0| with both on the unit disk). Because each piece is a power law the
// radial integral C(r) = ∫_0^r h(ρ) ρ dρ and its inverse are closed forms: sampling is exact.
//
// Sampling β on the unit disk with density h(|β − β0|)/Z(|β0|): r from the radial law h(r)·r on
// [0, 1 + |β0|], φ uniform, rejected when |β| > 1 (kept samples have exactly that density), with
//     Z(s) = ∫_{|β|≤1} h(|β − β0|) d²β = 2π C(1 − s) + ∫_{1−s}^{1+s} h(r) r Φ(r, s) dr,
// Φ(r, s) = 2 acos(−(1 − s² − r²)/(2 s r)) the angle of the circle |β − β0| = r inside the disk.
#include <functional>
#include <vector>

#include <Eigen/Core>

#include "core/random.h"

namespace stray::raytrace {

class RadialLobe {
 public:
  RadialLobe() = default;
  // Knots as given (strictly increasing r > 0, h > 0, at least two; checked by the caller, CHECKed
  // here); the end at r = 2 is added by extrapolation when r_n < 2.
  static RadialLobe from_points(std::vector<double> r, std::vector<double> h);
  // h sampled on log-spaced knots from r_min to 2, `per_decade` per decade.
  static RadialLobe from_function(const std::function<double(double)>& h, double r_min, int per_decade = 400);

  double eval(double r) const;
  double radial_integral(double r) const;  // C(r)
  // The r ∈ [0, r_max] with C(r) = u·C(r_max), u ∈ [0, 1).
  double sample_radius(double u, double r_max) const;
  double disk_integral(double s) const;  // Z(s), s = |β0| ∈ [0, 1]
  // β on the unit disk with density h(|β − β0|)/Z(|β0|); false only after 1e6 rejected proposals.
  bool sample(const Eigen::Vector2d& beta0, Rng& rng, Eigen::Vector2d& beta) const;
  const std::vector<double>& knots_r() const { return r_; }
  const std::vector<double>& knots_h() const { return h_; }

 private:
  double segment_integral(std::size_t k, double a, double b) const;  // ∫_a^b of piece k (h ρ dρ)
  std::size_t segment(double r, double log_r) const;  // k with r_k ≤ r < r_{k+1} (r > r_0)
  std::vector<double> r_, h_, power_, cumulative_;  // cumulative_[k] = C(r_k)
  std::vector<double> log_r_;
  // Knots equally spaced in ln r (from_function): the segment by arithmetic, not by search.
  bool log_uniform_ = false;
  double inv_log_step_ = 0.0;
};

}  // namespace stray::raytrace
