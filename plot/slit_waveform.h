#pragma once
// The waveform of a star crossing the N-slit (`stray starmap slit --plot`): the noise-free
// photocurrent of the crossing (SlitSimulation::mean_current_a, plus the boxcar filter when one is
// set), the timing threshold above the baseline, the leading-edge threshold crossings found on that
// waveform and the true slit centre-line crossings.
#include <string>

#include "plot/figure.h"
#include "sensor/slit_simulation.h"

namespace stray::plot {

// What the title and legend say about the simulated star.
struct SlitWaveformLabels {
  double magnitude = 0, latitude_deg = 0, spot_radius_deg = 0;
  std::string spot_profile;  // "uniform" | "gaussian"
};

// p_eff: the threshold as a fraction of the peak (the fixed threshold's equivalent when one is set).
Figure slit_waveform_figure(const sensor::SlitSimulation& clean, const sensor::SlitMeasurement& measured, double p_eff,
                            const SlitWaveformLabels& labels);

}  // namespace stray::plot
