// Focal-plane masks. Expected: (1) the N-slit width that gives the design solid angle
// B = 0.54 deg² for η = 6°, a = 3° is w = B / (2η + √(η²+a²)) ≈ 0.0289° (docs/model.md §4);
// (2) each mask's analytic area equals the Monte Carlo estimate of its indicator over its bounds
// (within 3σ of the binomial error); (3) uniform samples always fall inside the mask and fill
// it evenly (equal counts in the two straight slits); (4) the exact N-slit area
// 2wL + (s − w)·w/sin ξ agrees with docs/model.md's B·f² to first order in w and the angles.
#include "geometry/focal_mask.h"

#include <cmath>

#include <gtest/gtest.h>

#include "core/error.h"
#include "core/random.h"
#include "core/units.h"

namespace stray::geometry {
namespace {

constexpr double kDeg2 = kDegToRad * kDegToRad;

NSlitShape design_slit() {
  NSlitShape s;
  s.length_rad = deg_to_rad(6.0);
  s.spacing_rad = deg_to_rad(3.0);
  s.width_rad = nslit_width_from_solid_angle(0.54 * kDeg2, s.length_rad, s.spacing_rad);
  return s;
}

TEST(FocalMask, DesignSlitWidthFromSolidAngle) {
  EXPECT_NEAR(rad_to_deg(design_slit().width_rad), 0.0289, 0.00005);
}

double monte_carlo_area(const FocalMask& m, int n, double* sigma) {
  const auto b = m.bounds_m();
  const double box = (b[2] - b[0]) * (b[3] - b[1]);
  Rng rng(7);
  int hits = 0;
  for (int i = 0; i < n; ++i) {
    const double x = b[0] + (b[2] - b[0]) * rng.uniform();
    const double y = b[1] + (b[3] - b[1]) * rng.uniform();
    hits += m.transmits(x, y);
  }
  const double p = static_cast<double>(hits) / n;
  *sigma = box * std::sqrt(p * (1 - p) / n);
  return box * p;
}

TEST(FocalMask, AnalyticAreaMatchesMonteCarlo) {
  NSlitShape wide = design_slit();
  wide.width_rad = deg_to_rad(0.4);  // wide enough for a precise Monte Carlo estimate
  for (const FocalMask& m : {FocalMask::rectangle(0.003, 0.002), FocalMask::disk(0.004),
                             FocalMask::nslit(wide, 0.1), FocalMask::nslit(design_slit(), 0.1)}) {
    double sigma = 0;
    const double mc = monte_carlo_area(m, 2'000'000, &sigma);
    EXPECT_NEAR(mc, m.area_m2(), 3 * sigma) << m.describe();
  }
}

TEST(FocalMask, SamplesFallInsideAndFillEvenly) {
  NSlitShape s = design_slit();
  s.width_rad = deg_to_rad(0.3);
  const FocalMask m = FocalMask::nslit(s, 0.05);
  Rng rng(3);
  int left = 0, right = 0, diagonal = 0;
  const int n = 200'000;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector2d p = m.sample_uniform(rng.uniform(), rng.uniform());
    ASSERT_TRUE(m.transmits(p.x(), p.y())) << p.transpose();
    if (p.x() < -m.slit_offset_m() + m.slit_width_m() / 2) ++left;
    else if (p.x() > m.slit_offset_m() - m.slit_width_m() / 2) ++right;
    else ++diagonal;
  }
  // Expected fraction in each straight slit: its area over the total.
  const double p_slit = m.slit_width_m() * 2 * m.slit_half_length_m() / m.area_m2();
  const double sigma = std::sqrt(n * p_slit * (1 - p_slit));
  EXPECT_NEAR(left, n * p_slit, 4 * sigma);
  EXPECT_NEAR(right, n * p_slit, 4 * sigma);
  EXPECT_EQ(left + right + diagonal, n);
}

TEST(FocalMask, NSlitAreaAgreesWithModelFormulaToFirstOrder) {
  const NSlitShape s = design_slit();
  const double f = 0.1;
  const FocalMask m = FocalMask::nslit(s, f);
  const double model = f * f * s.width_rad * (2 * s.length_rad + std::hypot(s.length_rad, s.spacing_rad));
  // Differences are O(w/a) ≈ 1 % from the clipped diagonal and O(angle²) from tan vs angle.
  EXPECT_NEAR(m.area_m2() / model, 1.0, 0.015);
  // tan ξ = tan(a/2)/tan(η/2) on the focal plane vs a/η on the sky: 26.549° vs 26.565°.
  EXPECT_NEAR(rad_to_deg(m.diagonal_angle_rad()), rad_to_deg(std::atan(3.0 / 6.0)), 0.03);
  EXPECT_NEAR(std::tan(m.diagonal_angle_rad()), std::tan(deg_to_rad(1.5)) / std::tan(deg_to_rad(3.0)), 1e-12);
}

TEST(FocalMask, RefusesImpossibleShapes) {
  NSlitShape s = design_slit();
  s.width_rad = s.spacing_rad * 1.5;
  EXPECT_THROW(FocalMask::nslit(s, 0.1), InputError);
  EXPECT_THROW(FocalMask::nslit(design_slit(), -1.0), InputError);
  EXPECT_THROW(FocalMask::disk(std::nan("")), InputError);
  EXPECT_THROW(FocalMask::rectangle(0.0, 1.0), InputError);
}

}  // namespace
}  // namespace stray::geometry
