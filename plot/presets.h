#pragma once
// Ready-made figures for the analyses, so a command draws its result in one line:
//   write_png(pst_figure(plot).render(), tmp);
// Each returns a Figure the caller may still adjust (titles, extra lines) before rendering.
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "plot/figure.h"

namespace stray::plot {

// One PST curve against off-axis angle; pst_err (1σ, optional) draws symmetric error bars.
struct PstPlotCurve {
  std::string label;
  std::vector<double> theta_deg, pst, pst_err;
  LineStyle line = LineStyle::solid;
  Marker marker = Marker::circle;
  std::optional<cv::Scalar> colour;
};

struct PstPlot {
  std::string title;
  std::vector<PstPlotCurve> curves;              // e.g. total, direct, scattered, order 1..3, other baffles
  std::optional<double> field_edge_deg;      // vertical marker "field edge"
  std::optional<double> exclusion_deg;       // vertical marker "exclusion angle"
  std::optional<double> requirement;         // horizontal marker at this PST / irradiance value
  std::string requirement_label = "requirement";
  std::string y_label = "PST";
  std::string x_label = "off-axis angle θ [°]";
};

Figure pst_figure(const PstPlot& plot);

// A detector waveform against time, with the detection threshold and detected (and, optionally,
// true) crossing times marked. Times shorter than half a second are drawn in ms.
struct TimeMark {
  double time_s = 0;
  std::string label;
};

struct WaveformPlot {
  std::string title;
  std::vector<double> time_s, signal;
  std::string signal_label = "photocurrent [A]";
  std::string series_label = "signal";
  std::optional<double> threshold;           // in the signal's unit
  std::string threshold_label = "threshold";
  std::vector<TimeMark> detected;            // drawn as dashed red lines
  std::vector<TimeMark> truth;               // drawn as dotted grey lines
};

Figure waveform_figure(const WaveformPlot& plot);

}  // namespace stray::plot
