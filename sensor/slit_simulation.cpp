#include "sensor/slit_simulation.h"

#include <algorithm>
#include <cmath>

#include <oneapi/tbb/parallel_for.h>

#include "core/error.h"
#include "core/random.h"
#include "core/units.h"

namespace stray::sensor {
namespace {

constexpr double kElectronC = 1.602176634e-19;

double normal(Rng& rng) {
  const double u1 = 1.0 - rng.uniform(), u2 = rng.uniform();
  return std::sqrt(-2 * std::log(u1)) * std::cos(2 * kPi * u2);
}

double poisson_like(Rng& rng, double mean, double excess) {
  if (mean <= 0) return 0.0;
  double n;
  if (mean >= 30) {
    n = mean + std::sqrt(mean) * normal(rng);
  } else {  // Knuth's product of uniforms
    const double limit = std::exp(-mean);
    double prod = rng.uniform();
    int k = 0;
    while (prod > limit) prod *= rng.uniform(), ++k;
    n = k;
  }
  return mean + std::sqrt(excess) * (n - mean);
}

}  // namespace

SlitSimulation::SlitSimulation(const SlitSimulationConfig& c) : config_(c) {
  if (!(c.spin_rate_rad_s > 0)) throw_input_error("slit simulation: spin rate must be positive");
  if (!(c.sample_rate_hz > 0)) throw_input_error("slit simulation: sample rate must be positive");
  if (!(c.threshold_fraction > 0 && c.threshold_fraction < 1))
    throw_input_error("--threshold: fraction must be in (0, 1) (got {})", c.threshold_fraction);
  if (!(c.star_current_a > 0)) throw_input_error("slit simulation: star current must be positive");
  const geometry::FocalMask mask = c.design.mask();
  const double f = c.design.focal_length_m;
  const SpotTransmission spot(mask, {c.spot_profile, f * c.spot_radius_rad}, c.integration);
  if (2 * spot.extent_m() >= mask.slit_width_m())
    wide_spot_ = true;
  const CrossingAzimuths az = crossing_azimuths(c.design, c.latitude_rad);
  // Start with the spot clear of the first slit by the pre-roll.
  const double clear_rad = (mask.slit_width_m() / 2 + spot.extent_m()) / f;
  const double psi_start = az.first_rad - clear_rad - c.pre_roll_s * c.spin_rate_rad_s;
  const double psi_end = az.second_rad + clear_rad + c.pre_roll_s * c.spin_rate_rad_s;
  t_first_s_ = (az.first_rad - psi_start) / c.spin_rate_rad_s;
  psi_start_rad_ = psi_start;
  truth_ = {(az.diagonal_rad - az.first_rad) / c.spin_rate_rad_s, (az.second_rad - az.first_rad) / c.spin_rate_rad_s};
  const auto samples = static_cast<std::size_t>(std::ceil((psi_end - psi_start) / c.spin_rate_rad_s * c.sample_rate_hz));
  mean_current_a_.resize(samples);
  const double tan_r = std::tan(c.latitude_rad);
  tbb::parallel_for(std::size_t{0}, samples, [&](std::size_t k) {
    const double psi = psi_start + c.spin_rate_rad_s * sample_time_s(k);
    const double x = f * std::tan(psi), y = f * tan_r / std::cos(psi);
    mean_current_a_[k] = c.star_current_a * spot.fraction(x, y) + c.constant_current_a;
  });
}

Eigen::Vector2d SlitSimulation::spot_centre_m(double t_s) const {
  const double psi = psi_start_rad_ + config_.spin_rate_rad_s * t_s, f = config_.design.focal_length_m;
  return {f * std::tan(psi), f * std::tan(config_.latitude_rad) / std::cos(psi)};
}

double SlitSimulation::predicted_bias_rad(double p) const {
  if (!(p > 0 && p < 1)) return std::nan("");
  const double xi = config_.design.mask().diagonal_angle_rad();
  const Spot spot{config_.spot_profile, config_.spot_radius_rad};  // angular units
  const double u = spot_edge_offset_m(spot, p);
  return config_.design.length_rad / config_.design.spacing_rad * u * (1 / std::cos(xi) - 1);
}

SlitMeasurement SlitSimulation::measure(std::uint64_t seed, std::uint64_t trial) const {
  const auto& c = config_;
  const std::size_t n = mean_current_a_.size();
  const double dt = 1.0 / c.sample_rate_hz;
  std::vector<double> s(n);
  Rng rng(seed, 0x51175ULL, trial);
  for (std::size_t k = 0; k < n; ++k) {
    const double mean_e = mean_current_a_[k] * dt / kElectronC;
    const double e = c.noise ? poisson_like(rng, mean_e, c.excess_noise_factor) : mean_e;
    s[k] = e * kElectronC / dt;
  }
  // Zero-phase boxcar of odd length ≈ fs/(2Δf).
  if (c.bandwidth_hz > 0) {
    const int half = std::max(0, static_cast<int>(std::lround(c.sample_rate_hz / (2 * c.bandwidth_hz))) / 2);
    std::vector<double> prefix(n + 1, 0.0);
    for (std::size_t k = 0; k < n; ++k) prefix[k + 1] = prefix[k] + s[k];
    std::vector<double> out(n);
    for (std::size_t k = 0; k < n; ++k) {
      const std::size_t lo = k >= static_cast<std::size_t>(half) ? k - half : 0;
      const std::size_t hi = std::min(n, k + half + 1);
      out[k] = (prefix[hi] - prefix[lo]) / static_cast<double>(hi - lo);
    }
    s.swap(out);
  }
  // Baseline from the first 80 % of the pre-roll.
  const auto nb = std::max<std::size_t>(1, static_cast<std::size_t>(0.8 * c.pre_roll_s * c.sample_rate_hz));
  double base = 0.0;
  for (std::size_t k = 0; k < nb; ++k) base += s[k];
  base /= static_cast<double>(nb);
  for (double& v : s) v -= base;

  // Pulses: regions above half the global maximum; gaps shorter than 20 ms are merged.
  SlitMeasurement m;
  const double smax = *std::max_element(s.begin(), s.end());
  if (!(smax > 0)) return m;
  std::vector<std::pair<std::size_t, std::size_t>> regions;
  const auto gap = static_cast<std::size_t>(0.02 * c.sample_rate_hz) + 1;
  for (std::size_t k = 0; k < n; ++k) {
    if (s[k] <= 0.5 * smax) continue;
    if (!regions.empty() && k - regions.back().second <= gap)
      regions.back().second = k;
    else
      regions.emplace_back(k, k);
  }
  if (regions.size() != 3) return m;
  double edge_s[3];
  for (int i = 0; i < 3; ++i) {
    std::size_t kp = regions[i].first;
    for (std::size_t k = regions[i].first; k <= regions[i].second; ++k)
      if (s[k] > s[kp]) kp = k;
    const double level = c.fixed_threshold_a > 0 ? c.fixed_threshold_a : c.threshold_fraction * s[kp];
    m.threshold_fraction_used[i] = level / s[kp];
    if (level >= s[kp]) return m;
    std::size_t k = kp;
    while (k > 0 && s[k - 1] >= level) --k;
    if (k == 0) return m;
    // s[k-1] < level ≤ s[k]
    const double frac = (level - s[k - 1]) / (s[k] - s[k - 1]);
    edge_s[i] = sample_time_s(k - 1) + frac * dt;
  }
  // Move the edges to the slits' centre lines.
  const geometry::FocalMask mask = c.design.mask();
  const double f = c.design.focal_length_m, half_a = c.design.spacing_rad / 2;
  const double t2_edges = edge_s[2] - edge_s[0];
  const double omega = spin_rate_from_t2(c.design, t2_edges);
  const double v_straight = f * omega / (std::cos(half_a) * std::cos(half_a));
  const double hw = mask.slit_width_m() / 2, xi = mask.diagonal_angle_rad();
  const double t0 = edge_s[0] + hw / v_straight;
  const double t1 = edge_s[1] + hw / std::cos(xi) / (f * omega);
  const double t2 = edge_s[2] + hw / v_straight;
  m.ok = true;
  m.t1_s = t1 - t0;
  m.t2_s = t2 - t0;
  m.omega_rad_s = spin_rate_from_t2(c.design, m.t2_s);
  m.latitude_first_order_rad = latitude_first_order_rad(c.design, m.t1_s, m.t2_s);
  m.latitude_exact_rad = latitude_exact_rad(c.design, m.t1_s, m.t2_s);
  m.latitude_mask_inverse_rad = latitude_mask_inverse_rad(c.design, m.t1_s, m.t2_s);
  return m;
}

SlitStatistics run_slit_trials(const SlitSimulation& sim, int trials, std::uint64_t seed) {
  std::vector<SlitMeasurement> ms(static_cast<std::size_t>(std::max(trials, 0)));
  tbb::parallel_for(0, trials, [&](int i) { ms[static_cast<std::size_t>(i)] = sim.measure(seed, static_cast<std::uint64_t>(i)); });
  SlitStatistics st;
  st.trials = trials;
  std::vector<const SlitMeasurement*> good;
  for (const auto& m : ms) (m.ok ? good.push_back(&m) : void(++st.failed));
  const double n = static_cast<double>(good.size());
  if (good.empty()) return st;
  auto mean = [&](auto get) { double s = 0; for (auto* m : good) s += get(*m); return s / n; };
  auto stdev = [&](auto get, double mu) {
    if (good.size() < 2) return 0.0;
    double s = 0;
    for (auto* m : good) s += (get(*m) - mu) * (get(*m) - mu);
    return std::sqrt(s / (n - 1));
  };
  st.t1_mean_s = mean([](const SlitMeasurement& m) { return m.t1_s; });
  st.t2_mean_s = mean([](const SlitMeasurement& m) { return m.t2_s; });
  st.omega_mean_rad_s = mean([](const SlitMeasurement& m) { return m.omega_rad_s; });
  st.first_order_mean_rad = mean([](const SlitMeasurement& m) { return m.latitude_first_order_rad; });
  st.exact_mean_rad = mean([](const SlitMeasurement& m) { return m.latitude_exact_rad; });
  st.mask_inverse_mean_rad = mean([](const SlitMeasurement& m) { return m.latitude_mask_inverse_rad; });
  st.t1_std_s = stdev([](const SlitMeasurement& m) { return m.t1_s; }, st.t1_mean_s);
  st.t2_std_s = stdev([](const SlitMeasurement& m) { return m.t2_s; }, st.t2_mean_s);
  st.omega_std_rad_s = stdev([](const SlitMeasurement& m) { return m.omega_rad_s; }, st.omega_mean_rad_s);
  st.exact_std_rad = stdev([](const SlitMeasurement& m) { return m.latitude_mask_inverse_rad; }, st.mask_inverse_mean_rad);
  st.bias_rad = st.mask_inverse_mean_rad - sim.latitude_true_rad();
  st.bias_err_rad = st.exact_std_rad / std::sqrt(n);
  return st;
}

}  // namespace stray::sensor
