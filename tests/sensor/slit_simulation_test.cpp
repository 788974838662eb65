// The N-slit crossing simulation (docs/model.md §4) on a non-design slit (η = 8°, a = 5°, w = 0.04°,
// f = 0.2 m, ω = 0.4°/s). Expected physics:
//  - noise-free, threshold at p = 1/2: the leading edge is reached when the spot centre sits on
//    the slit edge, for straight and inclined slits alike, so R and ω come back exactly (up to the
//    sampling interpolation): |ΔR| < 1e-5°.
//  - at p ≠ 1/2 the spot centre is u_p = r·s(p) inside the edge; across the diagonal that takes
//    1/cos ξ longer, so ΔR = (η/a)·u_p·(1/cos ξ − 1), odd in (2p − 1) and linear in r.
//  - a bright star against a fixed current threshold crosses it at p_eff = level/peak and shows
//    that p's bias (no filter: the optical law).
//  - with shot noise, the mean of R over trials is the truth within 3σ/√n (+ the p bias), ω
//    within 3σ/√n, and the R scatter follows from the timing scatter by linear propagation
//    dR = (η/t2)(dt1 − (t1/t2) dt2), which reduces to docs/model.md's dR ≈ 2ω dt1 (η = 2a) when dt2 = 0.
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "core/units.h"
#include "sensor/slit_simulation.h"

namespace stray::sensor {
namespace {

SlitSimulationConfig base_config() {
  SlitSimulationConfig c;
  c.design = {deg_to_rad(8.0), deg_to_rad(5.0), deg_to_rad(0.04), 0.2};
  c.spin_rate_rad_s = deg_to_rad(0.4);
  c.latitude_rad = deg_to_rad(1.3);
  c.spot_radius_rad = deg_to_rad(0.008);
  c.star_current_a = 2e-14;
  c.constant_current_a = 1e-14;
  c.sample_rate_hz = 2000;
  c.bandwidth_hz = 0;
  c.noise = false;
  return c;
}

TEST(SlitSimulation, HalfThresholdIsUnbiased) {
  for (SpotProfile prof : {SpotProfile::uniform, SpotProfile::gaussian}) {
    SlitSimulationConfig c = base_config();
    c.spot_profile = prof;
    const SlitSimulation sim(c);
    const SlitMeasurement m = sim.measure(1, 0);
    ASSERT_TRUE(m.ok);
    EXPECT_NEAR(rad_to_deg(m.latitude_mask_inverse_rad - c.latitude_rad), 0.0, 1e-5);
    EXPECT_NEAR(m.omega_rad_s / c.spin_rate_rad_s, 1.0, 1e-5);
    EXPECT_NEAR(m.t1_s, sim.truth().t1_s, 2e-4);
    EXPECT_NEAR(sim.predicted_bias_rad(0.5), 0.0, 1e-15);
  }
}

TEST(SlitSimulation, ThresholdBiasLaw) {
  for (SpotProfile prof : {SpotProfile::uniform, SpotProfile::gaussian}) {
    for (double p : {0.25, 0.8}) {
      SlitSimulationConfig c = base_config();
      c.spot_profile = prof;
      c.threshold_fraction = p;
      const SlitSimulation sim(c);
      const SlitMeasurement m = sim.measure(1, 0);
      ASSERT_TRUE(m.ok);
      const double bias = m.latitude_mask_inverse_rad - c.latitude_rad, pred = sim.predicted_bias_rad(p);
      EXPECT_GT(std::abs(pred), deg_to_rad(1e-4));
      EXPECT_NEAR(bias / pred, 1.0, 0.05) << "p " << p;
    }
  }
  // Linear in r and odd in (2p − 1).
  SlitSimulationConfig c = base_config();
  c.threshold_fraction = 0.7;
  const double b1 = SlitSimulation(c).measure(1, 0).latitude_mask_inverse_rad - c.latitude_rad;
  c.spot_radius_rad *= 2;
  const double b2 = SlitSimulation(c).measure(1, 0).latitude_mask_inverse_rad - c.latitude_rad;
  c.threshold_fraction = 0.3;
  const double b3 = SlitSimulation(c).measure(1, 0).latitude_mask_inverse_rad - c.latitude_rad;
  EXPECT_NEAR(b2 / b1, 2.0, 0.1);
  EXPECT_NEAR(b3 / b2, -1.0, 0.05);
}

TEST(SlitSimulation, BrightStarAtFixedThreshold) {
  // Threshold fixed at half the peak of a star 25× fainter (3.5 mag): the bright star crosses at
  // p_eff = 0.02 and its R is biased by the law at that p.
  SlitSimulationConfig c = base_config();
  c.fixed_threshold_a = 0.5 * c.star_current_a / std::pow(10.0, 0.4 * 3.5);
  const SlitSimulation sim(c);
  const SlitMeasurement m = sim.measure(1, 0);
  ASSERT_TRUE(m.ok);
  const double p_eff = c.fixed_threshold_a / c.star_current_a;
  EXPECT_NEAR(m.threshold_fraction_used[1], p_eff, 1e-3);
  const double bias = m.latitude_mask_inverse_rad - c.latitude_rad, pred = sim.predicted_bias_rad(p_eff);
  EXPECT_LT(pred, 0);
  EXPECT_NEAR(bias / pred, 1.0, 0.05);
}

TEST(SlitSimulation, NoisyTrialsRecoverRAndOmega) {
  SlitSimulationConfig c = base_config();
  c.noise = true;
  c.bandwidth_hz = 10;
  c.sample_rate_hz = 1000;
  const SlitSimulation sim(c);
  const int n = 300;
  std::vector<double> t1, t2, r;
  for (int i = 0; i < n; ++i) {
    const SlitMeasurement m = sim.measure(11, static_cast<std::uint64_t>(i));
    ASSERT_TRUE(m.ok) << i;
    t1.push_back(m.t1_s), t2.push_back(m.t2_s), r.push_back(m.latitude_mask_inverse_rad);
  }
  auto mean = [](const std::vector<double>& v) { double s = 0; for (double x : v) s += x; return s / v.size(); };
  auto cov = [&](const std::vector<double>& a, const std::vector<double>& b) {
    const double ma = mean(a), mb = mean(b);
    double s = 0;
    for (std::size_t i = 0; i < a.size(); ++i) s += (a[i] - ma) * (b[i] - mb);
    return s / (a.size() - 1);
  };
  const double sr = std::sqrt(cov(r, r)), st1 = std::sqrt(cov(t1, t1)), st2 = std::sqrt(cov(t2, t2));
  EXPECT_GT(sr, 0);
  EXPECT_NEAR(mean(r), c.latitude_rad, 3 * sr / std::sqrt(n));
  const double t2m = mean(t2), u = mean(t1) / t2m;
  EXPECT_NEAR(c.design.spacing_rad / t2m, c.spin_rate_rad_s, 3 * c.spin_rate_rad_s * st2 / t2m / std::sqrt(n));
  // Linear propagation of the timing scatter (including the t1–t2 correlation from the shared t0).
  const double k = c.design.length_rad / t2m;
  const double predicted = k * std::sqrt(cov(t1, t1) - 2 * u * cov(t1, t2) + u * u * cov(t2, t2));
  EXPECT_NEAR(sr / predicted, 1.0, 0.05);
  // docs/model.md's sensitivity: the part of dR due to t1 alone is (η/a) ω dt1.
  EXPECT_NEAR(k, latitude_per_t1_rad(c.design, c.spin_rate_rad_s), 1e-3 * k);
  EXPECT_LT(sr, latitude_per_t1_rad(c.design, c.spin_rate_rad_s) * st1 * 1.05);
}

}  // namespace
}  // namespace stray::sensor
