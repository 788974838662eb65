// Photomultiplier budget of docs/model.md §4 on hand-computed numbers (inputs deliberately unlike the
// design case):  D = 0.1 m → A = π·0.1²/4 = 7.853982e-3 m²; m = 2 with I(0) = 1e-9 W/m² →
// I_m = 1e-9·10^(−0.8) = 1.584893e-10 W/m²; β K F_s ρ_k = 0.5·680·0.5·1e-4 = 0.017 A/W →
// I = A·I_m·0.017 = 2.116113e-14 A. Background 50 stars/deg² × 2 deg² × 2e-13 W/m² each →
// 2.670354e-15 A; dark 1e-13 A; stray 1e-12 W → 1.7e-14 A. Δf = 100 Hz:
// i = sqrt(2e·100·ΣI) = 2.124321e-15 A, S/N = 9.961362.
#include <cmath>

#include <gtest/gtest.h>

#include "core/error.h"
#include "sensor/detection.h"
#include "sensor/pmt_budget.h"

namespace stray::sensor {
namespace {

StarmapperInputs hand_inputs() {
  StarmapperInputs in;
  for (const char* s : {"aperture_mm=100", "optical_efficiency=0.5", "star_magnitude=2", "reference_magnitude=0",
                        "reference_irradiance_w_cm2=1e-13", "luminous_efficacy_lm_w=680", "luminous_factor=0.5",
                        "cathode_sensitivity_ua_lm=100", "bandwidth_hz=100", "background_stars_per_deg2=50",
                        "slit_solid_angle_deg2=2", "background_star_irradiance_w_cm2=2e-17", "dark_current_a=1e-13"})
    set_starmapper_assignment(in, s);
  return in;
}

TEST(PmtBudget, HandComputedNumbers) {
  const PmtBudget b = pmt_budget(hand_inputs(), 1e-12);
  EXPECT_NEAR(b.signal_a, 2.1161127443181312e-14, 1e-24);
  EXPECT_NEAR(b.background_a, 2.670353755551325e-15, 1e-25);
  EXPECT_NEAR(b.stray_a, 1.7e-14, 1e-25);
  EXPECT_NEAR(b.dark_a, 1e-13, 1e-25);
  EXPECT_NEAR(b.noise_a, 2.1243206373248824e-15, 1e-25);
  EXPECT_NEAR(b.snr, 9.961362268658807, 1e-9);
  // Components add in quadrature.
  EXPECT_NEAR(std::hypot(std::hypot(b.shot_signal_a, b.shot_background_a), std::hypot(b.shot_dark_a, b.shot_stray_a)),
              b.noise_a, 1e-27);
}

TEST(PmtBudget, ExcessNoiseFactorScalesNoise) {
  // The excess-noise factor multiplies every shot-noise variance: F = 4 doubles the noise.
  StarmapperInputs in = hand_inputs();
  const double n1 = pmt_budget(in, 0).noise_a;
  set_starmapper_assignment(in, "excess_noise_factor=4");
  EXPECT_NEAR(pmt_budget(in, 0).noise_a, 2 * n1, 1e-12 * n1);
}

TEST(PmtBudget, KeysAreValidated) {
  StarmapperInputs in;
  EXPECT_THROW(set_starmapper_assignment(in, "no_such_key=1"), InputError);
  EXPECT_THROW(set_starmapper_assignment(in, "aperture_mm=abc"), InputError);
  EXPECT_THROW(set_starmapper_assignment(in, "aperture_mm=-3"), InputError);
  EXPECT_THROW(set_starmapper_assignment(in, "optical_efficiency=1.5"), InputError);
  EXPECT_THROW(set_starmapper_assignment(in, "aperture_mm"), InputError);
  EXPECT_THROW(pmt_budget(in, -1.0), InputError);
  // Every key is listed in the help text.
  const std::string help = starmapper_keys_help();
  for (const auto& k : starmapper_keys()) EXPECT_NE(help.find(k.key), std::string::npos) << k.key;
}

TEST(Detection, LimitingMagnitudeHasThresholdSnr) {
  // The limiting magnitude solves I/sqrt(c(I + I_n)) = k; a star of that magnitude has S/N = k.
  StarmapperInputs in = hand_inputs();
  const DetectionSettings s{4.0, 1e-9};
  const PmtDetection d = detect_pmt(in, s, 1e-6);
  in.star_magnitude = d.limiting_magnitude;
  const PmtDetection at_limit = detect_pmt(in, s, 1e-6);
  EXPECT_NEAR(at_limit.snr, 4.0, 1e-9);
  EXPECT_NEAR(d.margin, d.snr / 4.0, 1e-12);
  EXPECT_EQ(d.detected, d.snr >= 4.0);
  // More stray light: lower S/N, brighter limiting magnitude; enough of it cuts the HV.
  const PmtDetection worse = detect_pmt(hand_inputs(), s, 1e-2);
  EXPECT_LT(worse.snr, d.snr);
  EXPECT_LT(worse.limiting_magnitude, d.limiting_magnitude);
  EXPECT_FALSE(d.hv_cut);
  EXPECT_TRUE(detect_pmt(hand_inputs(), s, 1e3).hv_cut);
  // A cut high voltage detects nothing, whatever the S/N would have been: the same mild stray
  // light with a cut level below its cathode current.
  const PmtDetection cut = detect_pmt(hand_inputs(), DetectionSettings{4.0, 1e-30}, 1e-6);
  EXPECT_TRUE(cut.hv_cut);
  EXPECT_EQ(cut.snr, d.snr);
  EXPECT_TRUE(d.detected);
  EXPECT_FALSE(cut.detected);
  // P_stray = E × slit area.
  EXPECT_NEAR(d.stray_power_w, 1e-6 * slit_area_m2(hand_inputs()), 1e-30);
}

TEST(Detection, RiceRate) {
  // ν = Δf/√3 · exp(−k²/2): at k = 0 the rate is Δf/√3.
  EXPECT_NEAR(rice_false_pulse_rate_hz(30, 0), 30 / std::sqrt(3.0), 1e-12);
  EXPECT_NEAR(rice_false_pulse_rate_hz(30, 2) / rice_false_pulse_rate_hz(30, 0), std::exp(-2.0), 1e-12);
}

}  // namespace
}  // namespace stray::sensor
