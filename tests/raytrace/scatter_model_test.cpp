// Scatter models against their definitions. The directional-hemispherical reflectance
// ∫ f(wi, wo) cos θo dωo equals ρ for lambertian:ρ, and for ABg equals the numerical integral of
// A/(B + |β−β0|^g) over the unit β-disk (dω cos θo = d²β), computed here by an independent
// brute-force polar quadrature; it never exceeds 1 (configurations that would are refused).
// Every sampler's histogram passes a chi-square test against the cells' probabilities integrated
// from its pdf, the pdf integrates to 1 over the hemisphere, and each sample's weight equals
// f·cos θo/pdf (so the estimator is unbiased, with no clipped weights).
#include "raytrace/scatter_model.h"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "core/error.h"
#include "core/units.h"

namespace stray::raytrace {
namespace {

Eigen::Vector3d incidence(double theta_deg) {
  const double t = deg_to_rad(theta_deg);
  return {std::sin(t) * std::cos(0.3), std::sin(t) * std::sin(0.3), std::cos(t)};
}

// ∫ f cos dω over the hemisphere, as ∫ f d²β over the unit disk in polar coordinates about
// the specular point β0 (fine midpoint grid, r = r_max·u² to resolve the peak).
double brute_reflectance(const ScatterModel& m, const Eigen::Vector3d& wi) {
  const double bx = -wi.x(), by = -wi.y();
  const double r_max = 1.0 + std::hypot(bx, by);
  const int nr = 3000, nphi = 720;
  double sum = 0.0;
  for (int i = 0; i < nr; ++i) {
    const double u = (i + 0.5) / nr;
    const double r = r_max * u * u, drdu = 2 * r_max * u;
    for (int j = 0; j < nphi; ++j) {
      const double phi = 2 * kPi * (j + 0.5) / nphi;
      const double x = bx + r * std::cos(phi), y = by + r * std::sin(phi);
      const double rho2 = x * x + y * y;
      if (rho2 >= 1.0) continue;
      sum += m.eval(wi, Eigen::Vector3d(x, y, std::sqrt(1 - rho2))) * r * drdu;
    }
  }
  return sum * (1.0 / nr) * (2 * kPi / nphi);
}

TEST(ScatterModel, LambertianReflectanceIsRho) {
  const ScatterModel m = ScatterModel::parse("lambertian:0.3", "test");
  for (double t : {0.0, 45.0, 85.0}) EXPECT_NEAR(brute_reflectance(m, incidence(t)), 0.3, 2e-4) << t;
  EXPECT_DOUBLE_EQ(m.albedo(incidence(30)), 0.3);
}

TEST(ScatterModel, AbgReflectanceMatchesIndependentQuadratureAndStaysBelowOne) {
  for (const char* text : {"abg:0.002,0.01,2", "abg:0.05,0.3,2.5,0.02", "abg:0.0005,0.001,1.5"}) {
    const ScatterModel m = ScatterModel::parse(text, "test");
    const auto& abg = std::get<AbgScatter>(m.model());
    for (double t : {0.0, 20.0, 60.0, 85.0}) {
      const Eigen::Vector3d wi = incidence(t);
      const double brute = brute_reflectance(m, wi);
      EXPECT_NEAR(m.albedo(wi), brute, 2e-3 * brute) << text << " at " << t;
      EXPECT_LE(m.albedo(wi), 1.0);
      // Tabulated vs direct integral of Z(θi).
      const double th = deg_to_rad(t) + 0.0007;
      EXPECT_NEAR(abg.lobe_reflectance(th), abg.lobe_reflectance_exact(th), 1e-6 * abg.lobe_reflectance_exact(th));
    }
    EXPECT_LE(abg.max_albedo(), 1.0);
  }
  EXPECT_THROW(ScatterModel::parse("abg:5,0.01,2", "test"), InputError);  // TIS > 1
}

// Chi-square of the sampler against its pdf on cells of equal projected solid angle:
// |β|² in nu bins × azimuth in nphi bins (each of area π/(nu·nphi) in β-space).
void chi_square_test(const ScatterModel& m, const Eigen::Vector3d& wi, std::uint64_t seed) {
  const int nu = 16, nphi = 24, n_samples = 200000;
  std::vector<double> observed(nu * nphi, 0.0), expected(nu * nphi, 0.0);
  Rng rng(seed);
  for (int i = 0; i < n_samples; ++i) {
    const ScatterSample s = m.sample(wi, rng);
    ASSERT_TRUE(s.valid);
    ASSERT_GT(s.wo.z(), 0.0);
    EXPECT_NEAR(s.weight, m.eval(wi, s.wo) * s.wo.z() / s.pdf_sr, 1e-9 * s.weight);
    EXPECT_NEAR(s.pdf_sr, m.pdf(wi, s.wo), 1e-12 * s.pdf_sr);
    const double u = s.wo.x() * s.wo.x() + s.wo.y() * s.wo.y();
    double phi = std::atan2(s.wo.y(), s.wo.x());
    if (phi < 0) phi += 2 * kPi;
    const int iu = std::min(nu - 1, static_cast<int>(u * nu));
    const int ip = std::min(nphi - 1, static_cast<int>(phi / (2 * kPi) * nphi));
    observed[iu * nphi + ip] += 1;
  }
  // Cell probabilities: ∫ pdf_ω/cos θo d²β with d²β = du dφ / 2, midpoint sub-grid.
  const int sub = 24;
  double total = 0.0;
  for (int iu = 0; iu < nu; ++iu)
    for (int ip = 0; ip < nphi; ++ip) {
      double p = 0.0;
      for (int a = 0; a < sub; ++a)
        for (int b = 0; b < sub; ++b) {
          const double u = (iu + (a + 0.5) / sub) / nu;
          const double phi = 2 * kPi * (ip + (b + 0.5) / sub) / nphi;
          const double rr = std::sqrt(u);
          const Eigen::Vector3d wo(rr * std::cos(phi), rr * std::sin(phi), std::sqrt(1 - u));
          p += m.pdf(wi, wo) / wo.z();
        }
      p *= 0.5 * (1.0 / (nu * sub)) * (2 * kPi / (nphi * sub));
      expected[iu * nphi + ip] = p * n_samples;
      total += p;
    }
  EXPECT_NEAR(total, 1.0, 2e-3) << m.description();
  // Pool cells with expected < 5.
  double chi2 = 0.0, pooled_o = 0.0, pooled_e = 0.0;
  int dof = -1;
  for (std::size_t k = 0; k < expected.size(); ++k) {
    if (expected[k] < 5) {
      pooled_o += observed[k];
      pooled_e += expected[k];
      continue;
    }
    chi2 += (observed[k] - expected[k]) * (observed[k] - expected[k]) / expected[k];
    ++dof;
  }
  if (pooled_e > 5) {
    chi2 += (pooled_o - pooled_e) * (pooled_o - pooled_e) / pooled_e;
    ++dof;
  }
  // Wilson–Hilferty critical value at p = 1e-4 (z = 3.719).
  const double z = 3.719, k = dof;
  const double critical = k * std::pow(1 - 2 / (9 * k) + z * std::sqrt(2 / (9 * k)), 3);
  EXPECT_LT(chi2, critical) << m.description() << " dof " << dof;
}

TEST(ScatterModel, SamplersPassChiSquareAgainstTheirPdf) {
  chi_square_test(ScatterModel::parse("lambertian:0.5", "test"), incidence(30), 1);
  chi_square_test(ScatterModel::parse("abg:0.01,0.05,1.5", "test"), incidence(0), 2);
  chi_square_test(ScatterModel::parse("abg:0.01,0.05,1.5", "test"), incidence(50), 3);
  chi_square_test(ScatterModel::parse("abg:0.02,0.3,2.5,0.01", "test"), incidence(75), 4);
  chi_square_test(ScatterModel::parse("abg:0.003,0.02,2,0.03", "test"), incidence(20), 5);
}

TEST(ScatterModel, MirrorAndAbsorber) {
  const ScatterModel mirror = ScatterModel::parse("mirror:0.9", "test");
  Rng rng(1);
  const Eigen::Vector3d wi = incidence(40);
  const ScatterSample s = mirror.sample(wi, rng);
  ASSERT_TRUE(s.valid);
  EXPECT_TRUE(s.specular);
  EXPECT_DOUBLE_EQ(s.weight, 0.9);
  EXPECT_NEAR((s.wo - Eigen::Vector3d(-wi.x(), -wi.y(), wi.z())).norm(), 0.0, 1e-15);
  EXPECT_TRUE(mirror.is_specular());
  const ScatterModel absorber = ScatterModel::parse("absorber", "test");
  EXPECT_TRUE(absorber.is_absorber());
  EXPECT_FALSE(absorber.sample(wi, rng).valid);
}

TEST(ScatterModel, BadModelTextIsInputError) {
  for (const char* bad : {"lambertian", "lambertian:1.5", "lambertian:-0.1", "lambertian:x", "mirror:0.5,0.2",
                          "abg:1,2", "abg:0.1,0,2", "abg:0.1,0.1,-1", "absorber:1", "velvet:0.1", "lambertian:nan"}) {
    try {
      ScatterModel::parse(bad, "--material 'x'");
      ADD_FAILURE() << "accepted " << bad;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("--material"), std::string::npos);
    }
  }
}

}  // namespace
}  // namespace stray::raytrace
