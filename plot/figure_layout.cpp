#include "plot/figure_layout.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "core/error.h"

namespace stray::plot::figure_detail {
namespace {

struct Extent {
  double lo = std::numeric_limits<double>::infinity(), hi = -std::numeric_limits<double>::infinity();
  void add(double v, bool log) {
    if (!std::isfinite(v) || (log && v <= 0)) return;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  bool any() const { return hi >= lo; }
};

double err_at(const std::vector<double>& e, std::size_t i) { return i < e.size() ? e[i] : 0.0; }

Extent data_extent(const Axes& ax, bool x_axis) {
  const bool log = (x_axis ? ax.x.scale : ax.y.scale) == AxisScale::log10;
  Extent e;
  for (const Series& s : ax.series) {
    const auto& v = x_axis ? s.x : s.y;
    Extent own;
    for (double d : v) own.add(d, log);
    for (double d : v) e.add(d, log);
    if (!x_axis && !s.err_low.empty()) {
      const auto& hi = s.err_high.empty() ? s.err_low : s.err_high;
      for (std::size_t i = 0; i < s.y.size(); ++i) {
        e.add(s.y[i] + err_at(hi, i), log);
        const double low = s.y[i] - err_at(s.err_low, i);
        // A lower bar reaching far below the data (or ≤ 0 on log) is clipped, not fitted.
        if (!log || (own.any() && low >= own.lo / 10)) e.add(low, log);
      }
    }
  }
  for (const MarkerLine& m : ax.marker_lines)
    if (m.vertical == x_axis) e.add(m.value, log);
  for (const Polyline& p : ax.polylines)
    for (const auto& pt : p.points) e.add(x_axis ? pt.x : pt.y, log);
  for (const PointMark& p : ax.points) e.add(x_axis ? p.at.x : p.at.y, log);
  if (ax.image) {
    e.add(x_axis ? ax.image->x_min : ax.image->y_min, log);
    e.add(x_axis ? ax.image->x_max : ax.image->y_max, log);
  }
  return e;
}

Range resolve_range(const AxisSpec& spec, Extent e, bool tight, int target) {
  const bool log = spec.scale == AxisScale::log10;
  if (spec.min) e.add(*spec.min, log);
  if (spec.max) e.add(*spec.max, log);
  if (!e.any()) e = log ? Extent{1, 10} : Extent{0, 1};
  Range r = (tight && e.hi > e.lo) ? Range{e.lo, e.hi} : autoscale(spec.scale, e.lo, e.hi, target);
  if (spec.min) r.lo = *spec.min;
  if (spec.max) r.hi = *spec.max;
  if (!(r.hi > r.lo) || (log && r.lo <= 0))
    throw_input_error("plot axis '{}': limits [{}, {}] must be increasing{}", spec.label, r.lo, r.hi,
                      log ? " and positive on a log axis" : "");
  return r;
}

std::string with_exponent(const std::string& label, int e) {
  return e == 0 ? label : fmt::format("{}  (x10^{{{}}})", label, e);
}

}  // namespace

Fonts fonts_for(cv::Size size, std::optional<double> scale) {
  Fonts F;
  F.f = scale ? *scale : std::clamp(std::min(size.width / 1000.0, size.height / 650.0), 0.45, 3.0);
  F.tick = {0.55 * F.f, 1, kInk};
  F.label = {0.65 * F.f, 1, kInk};
  F.title = {0.75 * F.f, F.f >= 0.8 ? 2 : 1, kInk};
  F.legend = {0.52 * F.f, 1, kInk};
  F.panel_title = {0.68 * F.f, 1, kInk};
  return F;
}

std::string colour_bar_end_label(const ColourBar& cb, bool top) {
  const ColorScale& s = cb.scale;
  if (s.empty) return top ? "no positive pixels" : "";
  return top ? (cb.clipped_high ? ">= " : "max ") + format_value(s.max)
             : (cb.clipped_low ? "<= " : "min ") + format_value(s.min);
}

Layout layout_axes(const Axes& ax, const cv::Rect& cell, const Fonts& F) {
  Layout L;
  const double pad = F.pad();
  const int tx = std::clamp(cell.width / 120, 3, 9), ty = std::clamp(cell.height / 90, 3, 8);
  const bool tight = ax.image.has_value();
  const Range xr = resolve_range(ax.x, data_extent(ax, true), tight, tx);
  const Range yr = resolve_range(ax.y, data_extent(ax, false), tight, ty);
  L.xticks = axis_ticks(ax.x.scale, xr.lo, xr.hi, tx, ax.x.major_step);
  L.yticks = axis_ticks(ax.y.scale, yr.lo, yr.hi, ty, ax.y.major_step);
  L.xlabel = with_exponent(ax.x.label, L.xticks.label_exponent);
  L.ylabel = with_exponent(ax.y.label, L.yticks.label_exponent);

  double ytick_w = 0, xtick_h = 0, last_x_w = 0;
  for (const Tick& t : L.yticks.ticks)
    if (!t.label.empty()) ytick_w = std::max(ytick_w, measure_text(t.label, F.tick).width);
  for (const Tick& t : L.xticks.ticks)
    if (!t.label.empty()) {
      const TextExtent e = measure_text(t.label, F.tick);
      xtick_h = std::max(xtick_h, e.height());
      if (std::abs(t.value - xr.hi) < 1e-9 * std::max(1.0, std::abs(xr.hi))) last_x_w = e.width;
    }
  const double label_h = measure_text("Ag", F.label).height();
  const double title_h = ax.title.empty() ? 0 : measure_text(ax.title, F.panel_title).height() + pad;
  const double tick_gap = 8 * F.f;

  double cb_w = 0;
  if (ax.colour_bar) {
    const ColorScale& cs = ax.colour_bar->scale;
    L.cticks = axis_ticks(cs.log ? AxisScale::log10 : AxisScale::linear, cs.min, cs.max, 5);
    double w = 0;
    for (const Tick& t : L.cticks.ticks)
      if (!t.label.empty()) w = std::max(w, measure_text(t.label, F.tick).width);
    // The range labels at the bar's ends start at its left edge and may be wider than the ticks.
    const double ends_w = std::max(measure_text(colour_bar_end_label(*ax.colour_bar, true), F.tick).width,
                                   measure_text(colour_bar_end_label(*ax.colour_bar, false), F.tick).width);
    cb_w = 22 * F.f + std::max(20 * F.f + 11 * F.f + w, ends_w) + 10 * F.f + label_h + pad;
  }

  double left = cell.x + pad + (L.ylabel.empty() ? 0 : label_h + pad) + ytick_w + tick_gap;
  double right = cell.x + cell.width - pad - std::max(last_x_w / 2, 4.0) - cb_w;
  double top = cell.y + pad + title_h + xtick_h / 2;
  double bottom = cell.y + cell.height - pad - (L.xlabel.empty() ? 0 : label_h + pad) - xtick_h - tick_gap;
  L.title_at = {(left + right) / 2, cell.y + pad};
  if (ax.equal_aspect && ax.x.scale == AxisScale::linear && ax.y.scale == AxisScale::linear) {
    const double w = right - left, h = bottom - top, aspect = (xr.hi - xr.lo) / (yr.hi - yr.lo);
    if (w / h > aspect) {
      const double nw = h * aspect;
      left += (w - nw) / 2;
      right = left + nw;
    } else {
      const double nh = w / aspect;
      top += (h - nh) / 2;
      bottom = top + nh;
    }
    L.title_at = {(left + right) / 2, top - xtick_h / 2 - title_h};
  }
  L.plot = cv::Rect(cvRound(left), cvRound(top), std::max(10, cvRound(right - left)),
                    std::max(10, cvRound(bottom - top)));
  L.xmap = AxisMap(ax.x.scale, xr.lo, xr.hi, L.plot.x, L.plot.x + L.plot.width);
  L.ymap = AxisMap(ax.y.scale, yr.lo, yr.hi, L.plot.y + L.plot.height, L.plot.y);
  if (ax.colour_bar) {
    const int bar_h = L.plot.height - cvRound(4 * measure_text("8", F.tick).height());
    L.colour_bar = cv::Rect(L.plot.x + L.plot.width + cvRound(22 * F.f), L.plot.y + (L.plot.height - bar_h) / 2,
                            cvRound(20 * F.f), std::max(10, bar_h));
  }
  return L;
}

std::vector<cv::Rect> cells(cv::Size size, int rows, int cols, double top) {
  std::vector<cv::Rect> out;
  const double h = (size.height - top) / rows, w = double(size.width) / cols;
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c)
      out.emplace_back(cvRound(c * w), cvRound(top + r * h), cvRound(w), cvRound(h));
  return out;
}

double figure_title_height(const std::string& title, const Fonts& F) {
  return title.empty() ? 0.0 : measure_text(title, F.title).height() + 1.5 * F.pad();
}

}  // namespace stray::plot::figure_detail
