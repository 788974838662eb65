#include "sensor/detection.h"

#include <cmath>

#include "core/error.h"
#include "sensor/photometry.h"

namespace stray::sensor {

double threshold_signal_current_a(const StarmapperInputs& in, double k, double other_a) {
  const double c = 2 * kElementaryCharge_C * in.bandwidth_hz * in.excess_noise_factor;
  return 0.5 * (k * k * c + std::sqrt(k * k * k * k * c * c + 4 * k * k * c * other_a));
}

double rice_false_pulse_rate_hz(double bandwidth_hz, double k) {
  return bandwidth_hz / std::sqrt(3.0) * std::exp(-0.5 * k * k);
}

PmtDetection detect_pmt(const StarmapperInputs& in, const DetectionSettings& s, double e_focal) {
  if (!(e_focal >= 0 && std::isfinite(e_focal)))
    throw_input_error("--stray-w-m2: focal irradiance must be finite and >= 0 (got {})", e_focal);
  if (!(s.snr_threshold > 0)) throw_input_error("--threshold: S/N threshold must be positive (got {})", s.snr_threshold);
  PmtDetection d;
  d.stray_irradiance_w_m2 = e_focal;
  d.slit_area_m2 = slit_area_m2(in);
  d.stray_power_w = e_focal * d.slit_area_m2;
  d.budget = pmt_budget(in, d.stray_power_w);
  d.snr = d.budget.snr;
  d.threshold = s.snr_threshold;
  d.margin = d.snr / d.threshold;
  const double other = d.budget.background_a + d.budget.dark_a + d.budget.stray_a;
  const double i_lim = threshold_signal_current_a(in, s.snr_threshold, other);
  // Star current scales as 10^(−0.4 m): m_lim = m_r − 2.5 log10(I_lim / I(m_r)).
  d.limiting_magnitude = in.star_magnitude - 2.5 * std::log10(i_lim / d.budget.signal_a);
  d.margin_mag = d.limiting_magnitude - in.star_magnitude;
  d.false_pulse_rate_hz = rice_false_pulse_rate_hz(in.bandwidth_hz, s.snr_threshold);
  d.hv_cut = d.budget.stray_a > s.hv_cut_cathode_current_a;
  d.detected = d.snr >= d.threshold && !d.hv_cut;  // a cut high voltage detects nothing
  return d;
}

}  // namespace stray::sensor
