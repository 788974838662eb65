// Numerical edge cases of the Earth-albedo integral (docs/model.md §2), against closed forms.
//  - Altitudes from 200 km to GEO (35 786 km), constant albedo ρ, Sun at the sub-satellite point,
//    nadir plate: E = 2ρE_sR² ∫_{R/D}^{1} u (Du − R)(D − Ru)/(R² + D² − 2RDu)² du (u = cos c, the
//    derivation in entrance_irradiance_test.cpp), by composite Simpson (error ≪ 1e-8); and the
//    uniform-radiance sphere E = πL(R/D)² (projected solid angle of the Earth's disk). The visible
//    cap shrinks to 14° half-angle at 200 km and grows to 81° at GEO: both ends must hold to 1e-4.
//  - The Sun behind the Earth (anti-solar point at nadir): the visible cap (half-angle
//    acos(R/D) < 90°) lies wholly in the night hemisphere, so E_G = E_n = 0 exactly, no cell
//    contributes, and nothing is NaN (spectrum included). A zero-albedo map gives 0 exactly too.
#include <cmath>

#include <gtest/gtest.h>

#include "albedo/albedo_scene.h"
#include "albedo/entrance_irradiance.h"
#include "core/units.h"

namespace stray::albedo {
namespace {

constexpr double kR = kEarthRadiusM;
const double kAltitudesM[] = {200e3, 1000e3, 5000e3, 20000e3, 35786e3};

AlbedoScene nadir_scene(double altitude_m, const Eigen::Vector3d& sun) {
  return vector_scene(Eigen::Vector3d(kR + altitude_m, 0, 0), sun, Eigen::Vector3d(-1, 0, 0));
}

double sunlit_nadir_closed_form(double rho, double altitude_m) {
  const double D = kR + altitude_m;
  auto f = [&](double u) {
    const double r2 = kR * kR + D * D - 2 * kR * D * u;
    return u * (D * u - kR) * (D - kR * u) / (r2 * r2);
  };
  const int n = 200000;
  const double a = kR / D, step = (1.0 - a) / n;
  double s = f(a) + f(1.0);
  for (int i = 1; i < n; ++i) s += (i % 2 ? 4.0 : 2.0) * f(a + i * step);
  return 2 * rho * kBandSolarIrradianceW_m2 * kR * kR * s * step / 3.0;
}

TEST(AlbedoEdgeCases, ConstantAlbedoFrom200KmToGeo) {
  for (double h : kAltitudesM) {
    const AlbedoResult r = entrance_irradiance(nadir_scene(h, {1, 0, 0}), ReflectanceGrid::constant(0.3));
    const double exact = sunlit_nadir_closed_form(0.3, h);
    ASSERT_GT(exact, 0.0);
    EXPECT_NEAR(r.entrance_irradiance_w_m2 / exact, 1.0, 1e-4) << "H = " << h / 1e3 << " km";
    EXPECT_NEAR(r.cap_area_m2 / visible_cap_area_m2(kR, kR + h), 1.0, 1e-9) << "H = " << h / 1e3 << " km";
  }
}

TEST(AlbedoEdgeCases, UniformRadianceSphereFrom200KmToGeo) {
  for (double h : kAltitudesM) {
    IntegrationOptions o;
    o.uniform_radiance_w_m2_sr = 50.0;
    const AlbedoResult r = entrance_irradiance(nadir_scene(h, {1, 0, 0}), ReflectanceGrid::constant(0.3), o);
    const double exact = kPi * 50.0 * std::pow(kR / (kR + h), 2);
    EXPECT_NEAR(r.entrance_irradiance_w_m2 / exact, 1.0, 1e-4) << "H = " << h / 1e3 << " km";
  }
}

TEST(AlbedoEdgeCases, SunBehindTheEarthGivesExactZeroWithoutNan) {
  for (double h : kAltitudesM) {
    IntegrationOptions o;
    o.spectrum = true;
    o.psi_bins = 4;
    const AlbedoResult r = entrance_irradiance(nadir_scene(h, {-1, 0, 0}), ReflectanceGrid::constant(0.3), o);
    EXPECT_EQ(r.entrance_irradiance_w_m2, 0.0) << h;
    EXPECT_EQ(r.normal_irradiance_w_m2, 0.0) << h;
    EXPECT_EQ(r.contributing_cells, 0u) << h;
    EXPECT_TRUE(std::isfinite(r.min_off_axis_rad)) << h;
    EXPECT_GT(r.cells, 0u);
    for (double e : r.spectrum.entrance_w_m2) EXPECT_EQ(e, 0.0);
    for (double e : r.spectrum.normal_w_m2) EXPECT_EQ(e, 0.0);
    EXPECT_TRUE(sunlit_visible_cells(nadir_scene(h, {-1, 0, 0}), ReflectanceGrid::constant(0.3)).empty());
  }
}

TEST(AlbedoEdgeCases, ZeroAlbedoGivesExactZero) {
  const AlbedoResult r = entrance_irradiance(nadir_scene(500e3, {1, 0, 0}), ReflectanceGrid::constant(0.0));
  EXPECT_EQ(r.entrance_irradiance_w_m2, 0.0);
  EXPECT_EQ(r.normal_irradiance_w_m2, 0.0);
  EXPECT_TRUE(std::isfinite(r.min_off_axis_rad));
}

}  // namespace
}  // namespace stray::albedo
