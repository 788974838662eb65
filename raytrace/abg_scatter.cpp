#include "raytrace/abg_scatter.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "core/units.h"
#include "raytrace/quadrature.h"

namespace stray::raytrace {
namespace {

constexpr int kMaxProposals = 1'000'000;  // acceptance ≥ ~1/8, so never reached in practice

}  // namespace

AbgScatter::AbgScatter(const AbgParameters& params, const std::string& label) : p_(params) {
  if (!(std::isfinite(p_.a) && p_.a > 0)) throw_input_error("{}: ABg A must be positive (got {})", label, p_.a);
  if (!(std::isfinite(p_.b) && p_.b > 0)) throw_input_error("{}: ABg B must be positive (got {})", label, p_.b);
  if (!(std::isfinite(p_.g) && p_.g > 0 && p_.g <= 4))
    throw_input_error("{}: ABg g must be in (0, 4] (got {})", label, p_.g);
  if (!(std::isfinite(p_.lambert) && p_.lambert >= 0 && p_.lambert <= 1))
    throw_input_error("{}: Lambertian floor must be in [0, 1] (got {})", label, p_.lambert);
  b_prime_ = std::exp(2.0 * std::log(p_.b) / p_.g);
  if (!(b_prime_ > 1e-280 && std::isfinite(b_prime_)))
    throw_input_error("{}: ABg B^(2/g) = {} is out of floating-point range; choose a larger B or g", label, b_prime_);
  envelope_c_ = std::max(1.0, std::pow(2.0, p_.g / 2 - 1));
  p_exp_ = 1.0 - p_.g / 2;
  z_table_ = IncidenceTable([&](double theta) { return lobe_reflectance_exact(theta); });
  constexpr int kNodes = IncidenceTable::kNodes;
  for (int i = 0; i < kNodes; ++i) {
    const double z = z_table_.nodes()[static_cast<std::size_t>(i)];
    if (z + p_.lambert > 1.0)
      throw_input_error("{}: hemispherical reflectance {:.6g} > 1 at incidence {:.3g}° (the surface would "
                        "return more power than it receives); lower A or the Lambertian floor",
                        label, z + p_.lambert, 90.0 * i / (kNodes - 1));
  }
}

double AbgScatter::lobe(double r) const { return p_.a / (p_.b + std::pow(r, p_.g)); }

double AbgScatter::lobe_reflectance_exact(double theta_i_rad) const {
  // Polar coordinates about β0 (|β0| = b0 = sin θi): Z = ∫ lobe(r) · r · Φ(r) dr, Φ(r) the angle
  // of the circle |β − β0| = r inside the unit disk: 2π for r ≤ 1 − b0, 2·acos(−c) up to 1 + b0,
  // c = (1 − b0² − r²)/(2 b0 r).
  const double b0 = std::min(1.0, std::sin(theta_i_rad));
  const double inner = 1.0 - b0;
  double z = 0.0;
  // Inner disk r ∈ [0, 1−b0] in t = ln r (resolves the peak at r ~ B^{1/g}); below r_lo the lobe
  // is flat (A/B) to 1e-10, so that piece is A/B·π r_lo².
  const double r_lo = 1e-10 * std::pow(p_.b, 1.0 / p_.g);
  if (inner > r_lo) {
    z += p_.a / p_.b * kPi * r_lo * r_lo;
    z += integrate([&](double t) { const double r = std::exp(t); return 2 * kPi * lobe(r) * r * r; },
                   std::log(r_lo), std::log(inner), 1e-11);
  }
  // Annulus r ∈ [1−b0, 1+b0]; the peak near r = 0 at grazing incidence is resolved adaptively.
  if (b0 > 0) z += annulus_integral([this](double r) { return lobe(r); }, b0, 1e-11);
  return z;
}

double AbgScatter::lobe_reflectance(double theta_i_rad) const { return z_table_(theta_i_rad); }

double AbgScatter::max_albedo() const { return z_table_.max() + p_.lambert; }

double AbgScatter::albedo(const Eigen::Vector3d& wi) const {
  if (wi.z() <= 0) return 0.0;
  return lobe_reflectance(std::acos(std::min(1.0, wi.z()))) + p_.lambert;
}

double AbgScatter::eval(const Eigen::Vector3d& wi, const Eigen::Vector3d& wo) const {
  if (wi.z() <= 0 || wo.z() <= 0) return 0.0;
  const double r = std::hypot(wo.x() + wi.x(), wo.y() + wi.y());
  return lobe(r) + p_.lambert / kPi;
}

double AbgScatter::pdf(const Eigen::Vector3d& wi, const Eigen::Vector3d& wo) const {
  if (wi.z() <= 0 || wo.z() <= 0) return 0.0;
  return eval(wi, wo) * wo.z() / albedo(wi);
}

ScatterSample AbgScatter::sample(const Eigen::Vector3d& wi, Rng& rng) const {
  ScatterSample s;
  if (wi.z() <= 0) return s;
  const double z = lobe_reflectance(std::acos(std::min(1.0, wi.z())));
  const double total = z + p_.lambert;
  if (rng.uniform() * total >= z) {
    // Lambertian floor.
    const double u1 = rng.uniform(), u2 = rng.uniform();
    const double rr = std::sqrt(u1), phi = 2 * kPi * u2;
    s.wo = Eigen::Vector3d(rr * std::cos(phi), rr * std::sin(phi), std::sqrt(std::max(0.0, 1 - u1)));
  } else {
    const double bx = -wi.x(), by = -wi.y();
    const double r_max = 1.0 + std::hypot(bx, by);
    // G(r) = expm1(p·ln(1 + r²/B'))/p (→ ln(1 + r²/B') for p = 0): the radial CDF of the envelope
    // up to the factor B'^p/2.
    const double p = p_exp_;
    auto big_g = [&](double l) { return std::abs(p) < 1e-12 ? l : std::expm1(p * l) / p; };
    const double g_max = big_g(std::log1p(r_max * r_max / b_prime_));
    bool accepted = false;
    for (int k = 0; k < kMaxProposals && !accepted; ++k) {
      const double t = rng.uniform() * g_max;
      const double l = std::abs(p) < 1e-12 ? t : std::log1p(p * t) / p;
      const double r = std::sqrt(b_prime_ * std::expm1(l));
      const double phi = 2 * kPi * rng.uniform();
      const double x = bx + r * std::cos(phi), y = by + r * std::sin(phi);
      const double rho2 = x * x + y * y;
      const double u = rng.uniform();
      if (rho2 > 1.0) continue;
      const double envelope = envelope_c_ * p_.a / std::pow(b_prime_ + r * r, p_.g / 2);
      if (u * envelope > lobe(r)) continue;
      s.wo = Eigen::Vector3d(x, y, std::sqrt(1.0 - rho2));
      accepted = true;
    }
    if (!accepted) return s;  // probability < (7/8)^1e6: never
  }
  if (s.wo.z() <= 0) return s;
  s.weight = total;
  s.pdf_sr = eval(wi, s.wo) * s.wo.z() / total;
  s.valid = true;
  return s;
}

}  // namespace stray::raytrace
