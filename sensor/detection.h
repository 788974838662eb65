#pragma once
// Detection verdict against stray light (docs/model.md §4): focal stray irradiance → stray power
// through the slit's transmitting area → cathode current → S/N of the design star against a
// configurable threshold; limiting magnitude; high-voltage cut flag.
//
// Default threshold S/N = 6: for Gaussian noise of flat spectrum up to Δf, upward crossings of
// the level kσ occur at the Rice rate ν = (Δf/√3)·exp(−k²/2); at Δf = 10 Hz, k = 6 gives one false
// pulse in ~130 days (k = 5: one in ~13 h, i.e. several false pulses a week). The rate is reported.
// Default HV cut: cathode stray current 1e-10 A, i.e. 100 µA anode current at a gain of 1e6, the
// usual maximum average anode current rating of a photomultiplier.
#include "sensor/pmt_budget.h"

namespace stray::sensor {

struct DetectionSettings {
  double snr_threshold = 6.0;
  double hv_cut_cathode_current_a = 1e-10;
};

struct PmtDetection {
  PmtBudget budget;
  double stray_irradiance_w_m2 = 0, slit_area_m2 = 0, stray_power_w = 0;
  double snr = 0, threshold = 0;
  double margin = 0;              // snr / threshold (detected when ≥ 1)
  double limiting_magnitude = 0;  // magnitude whose S/N equals the threshold
  double margin_mag = 0;          // limiting magnitude − star magnitude
  double false_pulse_rate_hz = 0;
  bool detected = false;  // S/N ≥ threshold and the high voltage not cut
  bool hv_cut = false;    // stray cathode current above DetectionSettings::hv_cut_cathode_current_a
};

// Signal current whose S/N equals k with the other currents `other_a` (background+dark+stray):
// I² = k² c (I + I_n), c = 2 e Δf F  ⇒  I = (k²c + sqrt(k⁴c² + 4k²c I_n)) / 2.
double threshold_signal_current_a(const StarmapperInputs& in, double snr_threshold, double other_a);
double rice_false_pulse_rate_hz(double bandwidth_hz, double snr_threshold);
PmtDetection detect_pmt(const StarmapperInputs& in, const DetectionSettings& settings, double stray_irradiance_w_m2);

}  // namespace stray::sensor
