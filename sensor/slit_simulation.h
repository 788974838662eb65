#pragma once
// Simulation of a star crossing the N-slit (docs/model.md §4): the spot moves along its small circle
// of band latitude R at spin rate ω, the mask transmits part of it (SpotTransmission), the
// photomultiplier turns it into a current sampled every 1/fs; photoelectron shot noise (Poisson,
// Gaussian above 30 e per sample, variance × the excess-noise factor) is added to the star, sky
// background, dark and stray currents; an optional zero-phase boxcar of length 1/(2Δf) (noise-
// equivalent bandwidth Δf) stands for the electronics. The baseline is estimated from the
// pre-roll, the three pulses are found, each is timed where its leading edge crosses the fraction
// p of its own peak (or a fixed current), linearly interpolated between samples, and moved to the
// slit's centre line by the known half-width (w/2 for the straight slits, w/(2 cos ξ) across the
// diagonal). t1, t2 → ω, R are then recovered and compared with the truth.
//
// Timing at p ≠ 1/2 biases t1: the leading edge is reached when the spot centre is u_p inside the
// slit edge, which takes u_p/v on a straight slit and u_p/(v cos ξ) across the diagonal, so
//     ΔR = (η/a) · u_p · (1/cos ξ − 1),  u_p = r·s(p),  s(p) ≈ (π/4)(2p − 1) for a uniform disk
// (zero at p = 1/2). That law holds for the optical pulse; a filter comparable to the pulse
// length changes the edge shape and is reported separately.
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "sensor/spot_transmission.h"
#include "sensor/starmapper.h"

namespace stray::sensor {

struct SlitSimulationConfig {
  NSlitDesign design;
  double spin_rate_rad_s = 0.0;
  double latitude_rad = 0.0;
  SpotProfile spot_profile = SpotProfile::uniform;
  double spot_radius_rad = 0.0;
  SpotIntegration integration = SpotIntegration::exact;
  double star_current_a = 0.0;      // cathode current of the star with the whole spot transmitted
  double constant_current_a = 0.0;  // background + dark + stray cathode current
  double excess_noise_factor = 1.0;
  double sample_rate_hz = 1000.0;
  double bandwidth_hz = 0.0;        // 0: no filter
  bool noise = true;
  double threshold_fraction = 0.5;  // p
  double fixed_threshold_a = 0.0;   // > 0: fixed current threshold instead of p·peak
  double pre_roll_s = 0.5;
};

struct SlitMeasurement {
  bool ok = false;              // three pulses found and timed
  double t1_s = 0.0, t2_s = 0.0;
  double omega_rad_s = 0.0;
  double latitude_first_order_rad = 0.0;
  double latitude_exact_rad = 0.0;       // docs/model.md tan R formula
  double latitude_mask_inverse_rad = 0.0;
  double threshold_fraction_used[3] = {0, 0, 0};  // level / peak of each pulse
};

struct SlitTruth {
  double t1_s = 0.0, t2_s = 0.0;
};

class SlitSimulation {
 public:
  explicit SlitSimulation(const SlitSimulationConfig& config);
  SlitTruth truth() const { return truth_; }
  // Mean cathode current of each sample (no noise) [A] and the sample times [s].
  const std::vector<double>& mean_current_a() const { return mean_current_a_; }
  double sample_time_s(std::size_t k) const { return (static_cast<double>(k) + 0.5) / config_.sample_rate_hz; }
  // One realisation (trial) of the noisy pulse train, then timed and recovered.
  SlitMeasurement measure(std::uint64_t seed, std::uint64_t trial) const;
  // Predicted R bias of the p-threshold timing [rad] for an effective fraction p.
  double predicted_bias_rad(double p) const;
  double latitude_true_rad() const { return config_.latitude_rad; }
  const SlitSimulationConfig& config() const { return config_; }
  // The spot is not narrower than the slit: pulses never reach the full star current.
  bool spot_wider_than_slit() const { return wide_spot_; }
  // Where the spot centre is at sample time t [s] (the clock of sample_time_s), in the mask's
  // focal-plane coordinates [m]: X = f tan ψ(t), Y = f tan R / cos ψ(t), ψ(t) = ψ_start + ω t.
  Eigen::Vector2d spot_centre_m(double t_s) const;
  // Sample-clock time [s] at which the spot centre crosses the first straight slit's centre line
  // (the true crossings are then at it + truth().t1_s and + truth().t2_s).
  double first_crossing_time_s() const { return t_first_s_; }

 private:
  bool wide_spot_ = false;
  SlitSimulationConfig config_;
  SlitTruth truth_;
  double t_first_s_ = 0.0;  // absolute time of the first straight-slit centre crossing
  double psi_start_rad_ = 0.0;  // spot azimuth at t = 0
  std::vector<double> mean_current_a_;
};

// Statistics of many trials.
struct SlitStatistics {
  int trials = 0, failed = 0;
  double t1_mean_s = 0, t1_std_s = 0, t2_mean_s = 0, t2_std_s = 0, omega_mean_rad_s = 0;
  double first_order_mean_rad = 0, exact_mean_rad = 0, mask_inverse_mean_rad = 0;
  double exact_std_rad = 0;        // scatter of R
  double bias_rad = 0, bias_err_rad = 0;  // mean(R_mask_inverse) − R_true and its 1σ error
  double omega_std_rad_s = 0;
};
SlitStatistics run_slit_trials(const SlitSimulation& sim, int trials, std::uint64_t seed);

}  // namespace stray::sensor
