#pragma once
// The detection verdict of one stray irradiance as `stray detect --json` writes it, for either
// detector model, with the numbers it was computed from (the CLI also prints them as text).
// One writer for app/cmd_detect.cpp and the Python module's stray.detect.
#include <nlohmann/json.hpp>

#include "sensor/detection.h"
#include "sensor/imaging_array.h"
#include "sensor/pmt_budget.h"

namespace stray::study {

struct PmtDetectionReport {
  sensor::PmtDetection detection;
  nlohmann::json json;  // detector, detected, snr, threshold, margin, …, hv_cut, hv_cut_current_a
};
PmtDetectionReport pmt_detection_report(const sensor::StarmapperInputs& in, const sensor::DetectionSettings& settings,
                                        double stray_irradiance_w_m2);

struct ArrayDetectionReport {
  sensor::ArrayBudget budget;
  bool detected = false;
  double limiting_magnitude = 0;
  nlohmann::json json;  // detector, detected, snr, threshold, margin, …, noise_electrons
};
ArrayDetectionReport array_detection_report(const sensor::ArrayInputs& in, double snr_threshold,
                                            double stray_irradiance_w_m2);

}  // namespace stray::study
