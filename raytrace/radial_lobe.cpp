#include "raytrace/radial_lobe.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "core/units.h"
#include "raytrace/quadrature.h"

namespace stray::raytrace {
namespace {

constexpr double kMaxR = 2.0;
constexpr int kMaxProposals = 1'000'000;

// (x^q − 1)/q, continuous at q = 0 (ln x).
double pow_minus_one_over(double x, double q) {
  const double l = std::log(x);
  return std::abs(q * l) < 1e-12 ? l * (1 + 0.5 * q * l) : std::expm1(q * l) / q;
}

}  // namespace

RadialLobe RadialLobe::from_points(std::vector<double> r, std::vector<double> h) {
  STRAY_CHECK(r.size() == h.size() && r.size() >= 2);
  for (std::size_t k = 0; k < r.size(); ++k) {
    STRAY_CHECK(std::isfinite(r[k]) && r[k] > 0 && std::isfinite(h[k]) && h[k] > 0);
    STRAY_CHECK(k == 0 || r[k] > r[k - 1]);
  }
  RadialLobe lobe;
  const std::size_t n = r.size();
  if (r.back() < kMaxR) {
    const double p = std::log(h[n - 1] / h[n - 2]) / std::log(r[n - 1] / r[n - 2]);
    h.push_back(h.back() * std::pow(kMaxR / r.back(), p));
    r.push_back(kMaxR);
  }
  lobe.r_ = std::move(r);
  lobe.h_ = std::move(h);
  const std::size_t m = lobe.r_.size();
  lobe.power_.assign(m, 0.0);
  for (std::size_t k = 0; k + 1 < m; ++k)
    lobe.power_[k] = std::log(lobe.h_[k + 1] / lobe.h_[k]) / std::log(lobe.r_[k + 1] / lobe.r_[k]);
  lobe.power_[m - 1] = m >= 2 ? lobe.power_[m - 2] : 0.0;
  lobe.log_r_.resize(m);
  for (std::size_t k = 0; k < m; ++k) lobe.log_r_[k] = std::log(lobe.r_[k]);
  lobe.cumulative_.assign(m, 0.0);
  lobe.cumulative_[0] = 0.5 * lobe.h_[0] * lobe.r_[0] * lobe.r_[0];
  for (std::size_t k = 1; k < m; ++k)
    lobe.cumulative_[k] = lobe.cumulative_[k - 1] + lobe.segment_integral(k - 1, lobe.r_[k - 1], lobe.r_[k]);
  return lobe;
}

RadialLobe RadialLobe::from_function(const std::function<double(double)>& h, double r_min, int per_decade) {
  STRAY_CHECK(r_min > 0 && r_min < kMaxR && per_decade > 0);
  const int n = std::max(2, static_cast<int>(std::ceil(std::log10(kMaxR / r_min) * per_decade)) + 1);
  std::vector<double> r(static_cast<std::size_t>(n)), v(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    r[static_cast<std::size_t>(i)] = i == n - 1 ? kMaxR : r_min * std::pow(kMaxR / r_min, static_cast<double>(i) / (n - 1));
    v[static_cast<std::size_t>(i)] = h(r[static_cast<std::size_t>(i)]);
  }
  RadialLobe lobe = from_points(std::move(r), std::move(v));
  lobe.log_uniform_ = true;
  lobe.inv_log_step_ = (n - 1) / std::log(kMaxR / r_min);
  return lobe;
}

std::size_t RadialLobe::segment(double r, double log_r) const {
  const std::size_t last = r_.size() - 1;
  if (log_uniform_) {
    const double x = (log_r - log_r_[0]) * inv_log_step_;
    std::size_t k = x >= static_cast<double>(last) ? last : static_cast<std::size_t>(std::max(0.0, x));
    // Rounding can put r a hair on the other side of a knot: step to the right segment.
    while (k > 0 && r < r_[k]) --k;
    while (k < last && r >= r_[k + 1]) ++k;
    return k;
  }
  return std::min<std::size_t>(static_cast<std::size_t>(std::upper_bound(r_.begin(), r_.end(), r) - r_.begin()) - 1, last);
}

double RadialLobe::segment_integral(std::size_t k, double a, double b) const {
  // ∫_a^b h_k (ρ/r_k)^p ρ dρ = h_k r_k² a'^q (b'^q/a'^q − 1)/q, q = p + 2, a' = a/r_k.
  const double q = power_[k] + 2;
  const double rk = r_[k];
  const double ap = a / rk;
  return h_[k] * rk * rk * std::pow(ap, q) * pow_minus_one_over(b / a, q);
}

double RadialLobe::eval(double r) const {
  if (r <= r_[0]) return h_[0];
  const double lr = std::log(r);
  const std::size_t k = segment(r, lr);
  return h_[k] * std::exp(power_[k] * (lr - log_r_[k]));
}

double RadialLobe::radial_integral(double r) const {
  if (r <= 0) return 0.0;
  if (r <= r_[0]) return 0.5 * h_[0] * r * r;
  const std::size_t k = segment(r, std::log(r));
  return cumulative_[k] + segment_integral(k, r_[k], r);
}

double RadialLobe::sample_radius(double u, double r_max) const {
  const double target = u * radial_integral(r_max);
  if (target <= cumulative_[0]) return std::sqrt(2 * target / h_[0]);
  const std::size_t k = std::min<std::size_t>(
      static_cast<std::size_t>(std::upper_bound(cumulative_.begin(), cumulative_.end(), target) - cumulative_.begin()) - 1,
      r_.size() - 1);
  // Invert h_k r_k² ((ρ/r_k)^q − 1)/q = c  →  ρ = r_k (1 + q c')^{1/q}, c' = c/(h_k r_k²).
  const double c = (target - cumulative_[k]) / (h_[k] * r_[k] * r_[k]);
  const double q = power_[k] + 2;
  const double rho = std::abs(q * c) < 1e-12 ? r_[k] * std::exp(c * (1 - 0.5 * q * c)) : r_[k] * std::exp(std::log1p(q * c) / q);
  return std::min(rho, r_max);
}

double RadialLobe::disk_integral(double s) const {
  s = std::clamp(s, 0.0, 1.0);
  const double inner = 1.0 - s;
  double z = 2 * kPi * radial_integral(inner);
  if (s > 0) z += annulus_integral([this](double r) { return eval(r); }, s, 1e-8);
  return z;
}

bool RadialLobe::sample(const Eigen::Vector2d& beta0, Rng& rng, Eigen::Vector2d& beta) const {
  const double r_max = std::min(kMaxR, 1.0 + beta0.norm());
  for (int k = 0; k < kMaxProposals; ++k) {
    const double r = sample_radius(rng.uniform(), r_max);
    const double phi = 2 * kPi * rng.uniform();
    const Eigen::Vector2d b = beta0 + r * Eigen::Vector2d(std::cos(phi), std::sin(phi));
    if (b.squaredNorm() <= 1.0) {
      beta = b;
      return true;
    }
  }
  return false;
}

}  // namespace stray::raytrace
