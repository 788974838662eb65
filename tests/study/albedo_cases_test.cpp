// The cases of `stray albedo` (study/albedo_cases.h): each case is the entrance-irradiance integral
// of its scene, and through a PST curve the convolution of its spectrum; the spectrum CSV lists only
// the bins that receive light, and its E_G column sums to the case's E_G (the bins partition the
// integral); the PST columns are PST × E_n.
#include "study/albedo_cases.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include "albedo/synthetic_grid.h"
#include "core/units.h"

namespace stray::study {
namespace {

std::vector<albedo::AlbedoScene> two_scenes() {
  std::vector<albedo::AlbedoScene> s;
  for (double phi : {0.0, 30.0})
    s.push_back(albedo::orbit_frame_scene(albedo::kEarthRadiusM, 700e3, deg_to_rad(phi), 0.0, deg_to_rad(20), {}));
  return s;
}

albedo::IntegrationOptions coarse_spectrum() {
  albedo::IntegrationOptions o;
  o.step_rad = deg_to_rad(1.0);
  o.spectrum = true;
  o.theta_bin_rad = deg_to_rad(5.0);
  return o;
}

TEST(AlbedoCases, EachCaseIsItsIntegralAndPstConvolution) {
  const albedo::ReflectanceGrid grid = albedo::synthetic_grid();
  const albedo::PstTable pst({{0.0, 0.0, 1e-3, 1e-4}, {kPi / 2, 0.0, 1e-6, 1e-7}});
  const auto scenes = two_scenes();
  const auto cases = albedo_cases(scenes, grid, coarse_spectrum(), &pst, nullptr);
  ASSERT_EQ(cases.size(), 2u);
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const albedo::AlbedoResult direct = albedo::entrance_irradiance(scenes[i], grid, coarse_spectrum());
    EXPECT_EQ(cases[i].result.entrance_irradiance_w_m2, direct.entrance_irradiance_w_m2);
    ASSERT_TRUE(cases[i].exit && cases[i].sun_exit);
    EXPECT_FALSE(cases[i].focal || cases[i].sun_focal);
    EXPECT_EQ(cases[i].exit->irradiance_w_m2, albedo::convolve(direct.spectrum, pst).irradiance_w_m2);
  }
}

TEST(AlbedoCases, SpectrumCsvSumsToTheIntegral) {
  const albedo::ReflectanceGrid grid = albedo::ReflectanceGrid::constant(0.3);
  const albedo::PstTable pst({{0.0, 0.0, 1e-3, 1e-4}, {kPi / 2, 0.0, 1e-6, 1e-7}});
  const auto cases = albedo_cases(two_scenes(), grid, coarse_spectrum(), nullptr, &pst);
  std::ostringstream out;
  write_albedo_spectrum_csv(out, cases, nullptr, &pst);
  std::istringstream in(out.str());
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line,
            "altitude_km,elevation_deg,theta_min_deg,theta_max_deg,psi_min_deg,psi_max_deg,"
            "entrance_irradiance_w_m2,normal_irradiance_w_m2,pst_focal,focal_irradiance_w_m2");
  std::vector<double> sum(2, 0.0);
  int rows = 0;
  while (std::getline(in, line)) {
    std::vector<double> v;
    std::istringstream cells(line);
    for (std::string c; std::getline(cells, c, ',');) v.push_back(std::strtod(c.c_str(), nullptr));
    ASSERT_EQ(v.size(), 10u);
    EXPECT_GT(v[7], 0.0);                                  // only lit bins
    EXPECT_NEAR(v[9], v[8] * v[7], 1e-8 * v[9]);            // PST × E_n
    sum[v[1] > 15 ? 1 : 0] += v[6];
    ++rows;
  }
  EXPECT_GT(rows, 4);
  for (int k = 0; k < 2; ++k)
    EXPECT_NEAR(sum[k] / cases[k].result.entrance_irradiance_w_m2, 1.0, 1e-6) << "case " << k;
}

}  // namespace
}  // namespace stray::study
