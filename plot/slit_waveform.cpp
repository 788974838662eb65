#include "plot/slit_waveform.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <fmt/format.h>

#include "plot/presets.h"
#include "sensor/spot_transmission.h"

namespace stray::plot {

// The noise-free photocurrent of the crossing (SlitSimulation::mean_current_a, plus the
// boxcar filter when one is set), the timing threshold above the baseline, the leading-edge
// threshold crossings found on that waveform and the true slit centre-line crossings.
Figure slit_waveform_figure(const sensor::SlitSimulation& clean, const sensor::SlitMeasurement& m, double p_eff,
                              const SlitWaveformLabels& labels) {
  const sensor::SlitSimulationConfig& c = clean.config();
  const auto& mean = clean.mean_current_a();
  WaveformPlot plot;
  plot.title = fmt::format("N-slit crossing, m {:g}, R {:g}°: t1 {:.4f} s, t2 {:.4f} s (true {:.4f}, {:.4f})",
                           labels.magnitude, labels.latitude_deg, m.t1_s, m.t2_s, clean.truth().t1_s, clean.truth().t2_s);
  plot.series_label = fmt::format("mean photocurrent, {} spot r = {:g}° (no noise)", labels.spot_profile, labels.spot_radius_deg);
  plot.signal_label = "cathode current [A]";
  std::vector<double> s(mean.begin(), mean.end());
  if (c.bandwidth_hz > 0) {  // the same zero-phase boxcar the timing sees
    plot.series_label += fmt::format(", {:g} Hz boxcar", c.bandwidth_hz);
    const auto half = static_cast<std::size_t>(std::max(0L, std::lround(c.sample_rate_hz / (2 * c.bandwidth_hz)) / 2));
    std::vector<double> prefix(mean.size() + 1, 0.0);
    for (std::size_t k = 0; k < mean.size(); ++k) prefix[k + 1] = prefix[k] + mean[k];
    for (std::size_t k = 0; k < mean.size(); ++k) {
      const std::size_t lo = k >= half ? k - half : 0, hi = std::min(mean.size(), k + half + 1);
      s[k] = (prefix[hi] - prefix[lo]) / static_cast<double>(hi - lo);
    }
  }
  for (std::size_t k = 0; k < s.size(); ++k) plot.time_s.push_back(clean.sample_time_s(k));
  plot.signal = s;
  const double base = c.constant_current_a;
  const double peak = *std::max_element(s.begin(), s.end());
  const double level = base + (c.fixed_threshold_a > 0 ? c.fixed_threshold_a : c.threshold_fraction * (peak - base));
  plot.threshold = level;
  plot.threshold_label = c.fixed_threshold_a > 0 ? fmt::format("fixed threshold (p = {:.3g} of the peak)", p_eff)
                                                 : fmt::format("threshold p = {:g} of the peak above baseline", p_eff);
  // Leading-edge crossings of the drawn level, linearly interpolated (the pulse edges the timing uses).
  int pulse = 0;
  for (std::size_t k = 1; k < s.size() && pulse < 3; ++k)
    if (s[k - 1] < level && s[k] >= level) {
      const double t = plot.time_s[k - 1] + (level - s[k - 1]) / (s[k] - s[k - 1]) / c.sample_rate_hz;
      plot.detected.push_back({t, fmt::format("edge {}", pulse + 1)});
      ++pulse;
    }
  // True centre-line crossings: the first slit is met after the pre-roll plus the clearance of the spot.
  const geometry::FocalMask mask = c.design.mask();
  const double f = c.design.focal_length_m;
  const sensor::SpotTransmission spot(mask, {c.spot_profile, f * c.spot_radius_rad}, c.integration);
  const double t0 = (mask.slit_width_m() / 2 + spot.extent_m()) / f / c.spin_rate_rad_s + c.pre_roll_s;
  const sensor::SlitTruth truth = clean.truth();
  plot.truth = {{t0, "true t0"}, {t0 + truth.t1_s, "true t0+t1"}, {t0 + truth.t2_s, "true t0+t2"}};
  return waveform_figure(plot);
}

}  // namespace stray::plot
