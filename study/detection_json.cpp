// `stray detect --json`'s verdict object (study/detection_json.h).
#include "study/detection_json.h"

namespace stray::study {

PmtDetectionReport pmt_detection_report(const sensor::StarmapperInputs& in, const sensor::DetectionSettings& settings,
                                        double e) {
  PmtDetectionReport r;
  const sensor::PmtDetection& d = r.detection = sensor::detect_pmt(in, settings, e);
  r.json = {{"detector", "pmt"},
            {"detected", d.detected},
            {"snr", d.snr},
            {"threshold", d.threshold},
            {"margin", d.margin},
            {"margin_mag", d.margin_mag},
            {"limiting_magnitude", d.limiting_magnitude},
            {"star_magnitude", in.star_magnitude},
            {"stray_irradiance_w_m2", e},
            {"slit_area_m2", d.slit_area_m2},
            {"stray_power_w", d.stray_power_w},
            {"stray_current_a", d.budget.stray_a},
            {"signal_a", d.budget.signal_a},
            {"noise_a", d.budget.noise_a},
            {"background_a", d.budget.background_a},
            {"dark_a", d.budget.dark_a},
            {"false_pulse_rate_hz", d.false_pulse_rate_hz},
            {"hv_cut", d.hv_cut},
            {"hv_cut_current_a", settings.hv_cut_cathode_current_a}};
  return r;
}

ArrayDetectionReport array_detection_report(const sensor::ArrayInputs& in, double threshold, double e) {
  ArrayDetectionReport r;
  const sensor::ArrayBudget& b = r.budget = sensor::array_budget(in, e);
  r.detected = b.snr >= threshold;
  r.limiting_magnitude = sensor::array_limiting_magnitude(in, e, threshold);
  r.json = {{"detector", "array"},
            {"detected", r.detected},
            {"snr", b.snr},
            {"threshold", threshold},
            {"margin", b.snr / threshold},
            {"margin_mag", r.limiting_magnitude - in.star_magnitude},
            {"limiting_magnitude", r.limiting_magnitude},
            {"star_magnitude", in.star_magnitude},
            {"stray_irradiance_w_m2", e},
            {"stray_power_w", b.stray_power_per_pixel_w},
            {"stray_power_is_per_pixel", true},
            {"star_electrons", b.star_electrons},
            {"stray_electrons_per_pixel", b.stray_electrons_per_pixel},
            {"dark_electrons_per_pixel", b.dark_electrons_per_pixel},
            {"read_noise_e", b.read_noise_e},
            {"spot_pixels", b.spot_pixels},
            {"noise_electrons", b.noise_electrons}};
  return r;
}

}  // namespace stray::study
