// PST curves (the CSV of stray pst) and the convolution E = Σ E_n(θ,ψ)·PST(θ,ψ) (docs/model.md §2):
// log-linear interpolation in θ (exact for an exponential curve), linear in ψ, error propagation
// σ_E² = Σ_k (∂E/∂PST_k)² σ_k², and the Sun's share E_s·PST(θ_sun).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>

#include "albedo/pst_table.h"
#include "core/error.h"
#include "core/units.h"
#include "test_files.h"

namespace stray::albedo {
namespace {
using namespace stray::albedo::testing;

PstTable curve(const std::vector<std::array<double, 4>>& rows) {
  std::vector<PstSample> s;
  for (const auto& r : rows) s.push_back({deg_to_rad(r[0]), deg_to_rad(r[1]), r[2], r[3]});
  return PstTable(s);
}

// PST = 10^(−θ/10°) is a straight line in log PST: log-linear interpolation reproduces it.
TEST(PstTable, LogLinearInThetaIsExactForAnExponential) {
  const PstTable c = curve({{10, 0, 1e-1, 0}, {20, 0, 1e-2, 0}, {40, 0, 1e-4, 0}});
  EXPECT_NEAR(c.at(deg_to_rad(15), 0) / std::sqrt(1e-3), 1.0, 1e-12);
  EXPECT_NEAR(c.at(deg_to_rad(33), 0) / std::pow(10.0, -3.3), 1.0, 1e-12);
  EXPECT_DOUBLE_EQ(c.at(deg_to_rad(5), 0), 1e-1);   // held below the range
  EXPECT_DOUBLE_EQ(c.at(deg_to_rad(60), 0), 1e-4);  // held above the range
  const PstTable z = curve({{10, 0, 0.0, 0}, {20, 0, 1e-2, 0}});
  EXPECT_NEAR(z.at(deg_to_rad(15), 0), 0.5e-2, 1e-15);  // linear where a value is 0
}

TEST(PstTable, LinearInPsiPeriodic) {
  const PstTable c = curve({{10, 0, 1.0, 0}, {20, 0, 1.0, 0}, {10, 90, 3.0, 0}, {20, 90, 3.0, 0}});
  EXPECT_FALSE(c.axially_symmetric());
  EXPECT_NEAR(c.at(deg_to_rad(15), deg_to_rad(45)), 2.0, 1e-12);
  EXPECT_NEAR(c.at(deg_to_rad(15), deg_to_rad(225)), 2.0, 1e-12);  // between 90° and 360°
  // ψ = −45° = 315°: between 90° (3.0) and 360° (1.0), 225° of 270° along: 3 − 2·225/270.
  EXPECT_NEAR(c.at(deg_to_rad(15), deg_to_rad(-45)), 3.0 - 2.0 * 225.0 / 270.0, 1e-12);
}

// A constant PST c gives E = c Σ E_n; with one sample carrying σ, the error is σ Σ E_n.
TEST(PstTable, ConvolutionOfConstantCurveAndItsError) {
  AlbedoSpectrum sp;
  sp.theta_bin_rad = deg_to_rad(1.0);
  sp.theta_bins = 180;
  sp.psi_bins = 1;
  sp.normal_w_m2.assign(180, 0.0);
  sp.entrance_w_m2.assign(180, 0.0);
  sp.normal_w_m2[50] = 2.0;
  sp.normal_w_m2[70] = 3.0;
  const PstConvolution a = convolve(sp, curve({{0, 0, 1e-6, 1e-7}}));
  EXPECT_NEAR(a.irradiance_w_m2, 5e-6, 1e-18);
  EXPECT_NEAR(a.error_w_m2, 5e-7, 1e-18);
  // Two samples at the bin centres, independent errors: σ² = (2σ1)² + (3σ2)².
  const PstConvolution b = convolve(sp, curve({{50.5, 0, 1e-6, 1e-7}, {70.5, 0, 1e-8, 2e-9}}));
  EXPECT_NEAR(b.irradiance_w_m2, 2e-6 + 3e-8, 1e-18);
  EXPECT_NEAR(b.error_w_m2, std::hypot(2e-7, 6e-9), 1e-18);
  EXPECT_DOUBLE_EQ(b.normal_outside_range_w_m2, 0.0);
}

// The Sun: E_s·PST(θ_sun) when in front and unobstructed; zero when the Earth blocks it.
TEST(PstTable, SunShare) {
  const PstTable c = curve({{0, 0, 1e-3, 1e-5}, {90, 0, 1e-3, 1e-5}});
  const AlbedoScene ref = orbit_frame_scene(kEarthRadiusM, 500e3, deg_to_rad(22.5), 0.0, deg_to_rad(20.0), {});
  const PstConvolution s = sun_through_pst(ref, c);
  EXPECT_NEAR(s.irradiance_w_m2, ref.solar_irradiance_w_m2 * 1e-3, 1e-12);
  const AlbedoScene night = vector_scene(Eigen::Vector3d(7000e3, 0, 0), Eigen::Vector3d(-1, 0, 0), Eigen::Vector3d(0, 0, 1));
  EXPECT_EQ(sun_through_pst(night, c).irradiance_w_m2, 0.0);
}

TEST(PstTable, ReadsTheStrayPstCsvAndRefusesBadOnes) {
  const auto dir = scratch_dir();
  write_text(dir / "p.csv",
             "theta_deg,psi_deg,pst,pst_err,direct,scattered,order1,order2,order3plus\n"
             "10,0,1e-3,1e-5,0,1e-3,1e-3,0,0\n20,0,1e-5,1e-7,0,1e-5,1e-5,0,0\n");
  const PstTable c = PstTable::read_csv((dir / "p.csv").string());
  EXPECT_EQ(c.samples().size(), 2u);
  EXPECT_NEAR(c.at(deg_to_rad(15), 0), 1e-4, 1e-16);
  const std::vector<std::pair<std::string, std::string>> bad = {
      {"theta,psi,pst,pst_err\n10,0,1,0\n", "line 1"},
      {"theta_deg,psi_deg,pst,pst_err\n10,0,nan,0\n", "line 2"},
      {"theta_deg,psi_deg,pst,pst_err\n10,0,-1,0\n", "line 2"},
      {"theta_deg,psi_deg,pst,pst_err\n10,0,1\n", "line 2"},
      {"theta_deg,psi_deg,pst,pst_err\n10,0,1,0\n200,0,1,0\n", "line 3"},
      {"theta_deg,psi_deg,pst,pst_err\n", "no samples"},
  };
  for (const auto& [text, where] : bad) {
    write_text(dir / "b.csv", text);
    try {
      PstTable::read_csv((dir / "b.csv").string());
      ADD_FAILURE() << text;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(where), std::string::npos) << e.what();
    }
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace stray::albedo
