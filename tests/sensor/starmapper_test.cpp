// Starmapper geometry (docs/model.md §4), with inputs unlike the design case:
//  - the band |latitude| ≤ η/2 about a great circle tilted by Φ has solid angle 4π sinΦ sin(η/2)
//    when the optical axis is at Φ to the spin axis: the swept band is the zone between the cones
//    of half-angle Φ ∓ η/2 about the spin axis, of area 2π[cos(Φ−η/2) − cos(Φ+η/2)] =
//    4π sinΦ sin(η/2). Checked by Monte Carlo on the sphere within 3σ of the binomial error.
//  - straight focal-plane slits are great circles through the spin axis, so t2 = a/ω exactly; the
//    mask inverse tan R = k sin(ωt1 − a/2) recovers R exactly from the forward model.
//  - the first-order R = η(t1/t2 − 1/2) and the docs/model.md exact form differ by third-order terms:
//    scaling all angles by 1/2 divides the difference by ≈ 8.
//  - the docs/model.md exact form is exact for its own spherical N (diagonal = great circle through the
//    first slit's bottom (0, −η/2) at angle ξ to it), checked against a vector construction.
#include <cmath>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "core/random.h"
#include "core/units.h"
#include "sensor/starmapper.h"

namespace stray::sensor {
namespace {

NSlitDesign test_design(double scale = 1.0) {
  NSlitDesign d;
  d.length_rad = deg_to_rad(8.0) * scale;
  d.spacing_rad = deg_to_rad(5.0) * scale;
  d.width_rad = deg_to_rad(0.05) * scale;
  d.focal_length_m = 1.0;
  return d;
}

TEST(Starmapper, BandSolidAngleMonteCarlo) {
  const double eta = deg_to_rad(10.0), phi = deg_to_rad(70.0);
  const Eigen::Vector3d spin(0, 0, 1);
  const int n = 400000;
  int inside = 0;
  Rng rng(7, 1, 2);
  for (int i = 0; i < n; ++i) {
    const double z = 2 * rng.uniform() - 1, az = 2 * kPi * rng.uniform();
    const Eigen::Vector3d d(std::sqrt(1 - z * z) * std::cos(az), std::sqrt(1 - z * z) * std::sin(az), z);
    const double colat = std::acos(d.dot(spin));
    if (std::abs(colat - phi) <= eta / 2) ++inside;
  }
  const double p = band_solid_angle_sr(eta, phi) / (4 * kPi);
  const double sigma = std::sqrt(p * (1 - p) / n);
  EXPECT_NEAR(static_cast<double>(inside) / n, p, 3 * sigma);
  EXPECT_NEAR(expected_stars_per_revolution(1000, eta, kPi / 2), 1000 * std::sin(eta / 2), 1e-9);
}

TEST(Starmapper, MaskInverseRecoversForwardModel) {
  const NSlitDesign d = test_design();
  const double omega = deg_to_rad(2.0);
  for (double r_deg : {-3.5, -1.0, 0.0, 0.7, 3.9}) {
    const double r = deg_to_rad(r_deg);
    const PulseTimes t = crossing_times(d, r, omega);
    EXPECT_NEAR(t.t2_s, d.spacing_rad / omega, 1e-12);
    EXPECT_NEAR(spin_rate_from_t2(d, t.t2_s), omega, 1e-15);
    EXPECT_NEAR(latitude_mask_inverse_rad(d, t.t1_s, t.t2_s), r, 1e-13);
    // First order is close: third-order error only.
    EXPECT_NEAR(latitude_first_order_rad(d, t.t1_s, t.t2_s), r, 2e-4);
  }
  EXPECT_NEAR(longitude_difference_rad(omega, 3.0), 3 * omega, 1e-15);
}

TEST(Starmapper, ExactAndFirstOrderAgreeToSecondOrder) {
  auto diff = [](double scale) {
    const NSlitDesign d = test_design(scale);
    const double t2 = 1.0, t1 = 0.8;  // u = 0.8 → R ≈ 0.3 η
    return latitude_exact_rad(d, t1, t2) - latitude_first_order_rad(d, t1, t2);
  };
  const double d1 = diff(1.0), d2 = diff(0.5), d4 = diff(0.25);
  ASSERT_GT(std::abs(d1), 1e-9);
  EXPECT_NEAR(d1 / d2, 8.0, 0.4);
  EXPECT_NEAR(d2 / d4, 8.0, 0.2);
}

TEST(Starmapper, ModelExactFormulaOnItsSphericalN) {
  // Diagonal: great circle through P = (az 0, lat −η/2) heading at ξ from the meridian.
  const NSlitDesign d = test_design();
  const double h = d.length_rad / 2, xi = d.xi_rad(), omega = 0.01;
  const Eigen::Vector3d p(0, -std::sin(h), std::cos(h));                // (x: azimuth, y: spin axis, z)
  const Eigen::Vector3d north(0, std::cos(h), std::sin(h)), east(1, 0, 0);
  const Eigen::Vector3d normal = p.cross(std::cos(xi) * north + std::sin(xi) * east);
  for (double r_deg : {-2.0, 0.5, 3.0}) {
    const double r = deg_to_rad(r_deg);
    // Azimuth φ where the latitude-R circle meets the great circle (bisection on φ ∈ [0, a]).
    auto f = [&](double phi) { return normal.dot(Eigen::Vector3d(std::cos(r) * std::sin(phi), std::sin(r), std::cos(r) * std::cos(phi))); };
    double lo = -0.05, hi = d.spacing_rad + 0.05;
    ASSERT_LT(f(lo) * f(hi), 0);
    for (int i = 0; i < 200; ++i) ((f(lo) * f(0.5 * (lo + hi)) <= 0) ? hi : lo) = 0.5 * (lo + hi);
    const double t1 = 0.5 * (lo + hi) / omega, t2 = d.spacing_rad / omega;
    EXPECT_NEAR(latitude_exact_rad(d, t1, t2), r, 1e-12);
  }
}

TEST(Starmapper, LatitudeSensitivityToT1) {
  // dR/dt1 = (η/a) ω; = 2ω for η = 2a. Finite difference of the first-order recovery.
  NSlitDesign d = test_design();
  d.length_rad = 2 * d.spacing_rad;
  const double omega = 0.02, t2 = d.spacing_rad / omega, t1 = 0.55 * t2, dt = 1e-4;
  const double fd = (latitude_first_order_rad(d, t1 + dt, t2) - latitude_first_order_rad(d, t1 - dt, t2)) / (2 * dt);
  EXPECT_NEAR(fd, 2 * omega, 1e-9);
  EXPECT_NEAR(latitude_per_t1_rad(d, omega), 2 * omega, 1e-15);
}

}  // namespace
}  // namespace stray::sensor
