#include "plot/presets.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "core/error.h"
#include "plot/axis.h"

namespace stray::plot {

Figure pst_figure(const PstPlot& plot) {
  Figure fig(plot.title);
  Axes& ax = fig.axes();
  ax.x = {plot.x_label};
  ax.y = {plot.y_label, AxisScale::log10};
  for (const PstPlotCurve& c : plot.curves) {
    STRAY_CHECK(c.theta_deg.size() == c.pst.size());
    Series& s = ax.add_series(c.label, c.theta_deg, c.pst);
    if (!c.pst_err.empty()) {
      STRAY_CHECK(c.pst_err.size() == c.pst.size());
      s.err_low = c.pst_err;
    }
    s.line = c.line;
    s.marker = c.marker;
    s.colour = c.colour;
  }
  if (plot.field_edge_deg)
    ax.add_vline(*plot.field_edge_deg, fmt::format("field edge {}°", format_value(*plot.field_edge_deg)));
  if (plot.exclusion_deg)
    ax.add_vline(*plot.exclusion_deg, fmt::format("exclusion angle {}°", format_value(*plot.exclusion_deg)))
        .colour = cv::Scalar(40, 39, 214);
  if (plot.requirement)
    ax.add_hline(*plot.requirement, fmt::format("{} {}", plot.requirement_label, format_value(*plot.requirement)))
        .colour = cv::Scalar(40, 120, 40);
  return fig;
}

Figure waveform_figure(const WaveformPlot& plot) {
  STRAY_CHECK(plot.time_s.size() == plot.signal.size());
  double t_lo = 0, t_hi = 0;
  if (!plot.time_s.empty()) {
    t_lo = *std::min_element(plot.time_s.begin(), plot.time_s.end());
    t_hi = *std::max_element(plot.time_s.begin(), plot.time_s.end());
  }
  const bool ms = t_hi - t_lo < 0.5;
  const double k = ms ? 1e3 : 1.0;
  Figure fig(plot.title);
  Axes& ax = fig.axes();
  ax.x = {ms ? "time [ms]" : "time [s]"};
  ax.y = {plot.signal_label};
  if (!plot.time_s.empty()) {
    ax.x.min = t_lo * k;
    ax.x.max = t_hi * k;
  }
  std::vector<double> t;
  for (double v : plot.time_s) t.push_back(v * k);
  ax.add_series(plot.series_label, t, plot.signal).line_width_px = 1.6;
  if (plot.threshold) ax.add_hline(*plot.threshold, plot.threshold_label).colour = cv::Scalar(40, 120, 40);
  for (const TimeMark& m : plot.truth) {
    MarkerLine& l = ax.add_vline(m.time_s * k, m.label);
    l.colour = cv::Scalar(130, 130, 130);
    l.line = LineStyle::dotted;
  }
  for (const TimeMark& m : plot.detected) ax.add_vline(m.time_s * k, m.label).colour = cv::Scalar(40, 39, 214);
  return fig;
}

}  // namespace stray::plot
