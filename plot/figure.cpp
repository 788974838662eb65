#include "plot/figure.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>
#include <opencv2/imgproc.hpp>

#include "core/error.h"
#include "plot/text.h"

namespace stray::plot {
namespace {

const cv::Scalar kInk(30, 30, 30);
const cv::Scalar kGridMajor(222, 222, 222);
const cv::Scalar kGridMinor(240, 240, 240);

struct Fonts {
  double f = 1;  // size factor, 1 at 1000×650
  TextStyle tick, label, title, panel_title, legend;
  double pad() const { return 10 * f; }
};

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

// "max 4.4x10^{-4}" / "min ..." (">= " / "<= " when data are clipped) at the colour bar's ends.
std::string colour_bar_end_label(const ColourBar& cb, bool top) {
  const ColorScale& s = cb.scale;
  if (s.empty) return top ? "no positive pixels" : "";
  return top ? (cb.clipped_high ? ">= " : "max ") + format_value(s.max)
             : (cb.clipped_low ? "<= " : "min ") + format_value(s.min);
}

std::string with_exponent(const std::string& label, int e) {
  return e == 0 ? label : fmt::format("{}  (x10^{{{}}})", label, e);
}

struct Layout {
  cv::Rect plot;
  AxisMap xmap, ymap;
  TickSet xticks, yticks, cticks;
  std::string xlabel, ylabel;
  cv::Rect colour_bar;  // empty without one
  cv::Point2d title_at;
};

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

cv::Point2d to_px(const Layout& L, cv::Point2d p) { return {L.xmap.to_pixel(p.x), L.ymap.to_pixel(p.y)}; }

cv::Rect2d clip_of(const cv::Rect& r) { return cv::Rect2d(r.x - 0.5, r.y - 0.5, r.width + 1.0, r.height + 1.0); }

bool inside(const cv::Rect& r, cv::Point2d p) {
  return p.x >= r.x - 0.5 && p.x <= r.x + r.width + 0.5 && p.y >= r.y - 0.5 && p.y <= r.y + r.height + 0.5;
}

void draw_image_layer(cv::Mat& img, const ImageLayer& layer, const Layout& L) {
  if (layer.bgr.empty()) return;
  STRAY_CHECK(layer.bgr.type() == CV_8UC3);
  const double x0 = L.xmap.to_pixel(layer.x_min), x1 = L.xmap.to_pixel(layer.x_max);
  const double y0 = L.ymap.to_pixel(layer.y_max), y1 = L.ymap.to_pixel(layer.y_min);
  const cv::Rect target(cvRound(x0), cvRound(y0), cvRound(x1) - cvRound(x0), cvRound(y1) - cvRound(y0));
  if (target.width <= 0 || target.height <= 0) return;
  cv::Mat scaled;
  const bool enlarge = target.width >= layer.bgr.cols && target.height >= layer.bgr.rows;
  cv::resize(layer.bgr, scaled, target.size(), 0, 0, enlarge ? cv::INTER_NEAREST : cv::INTER_AREA);
  const cv::Rect visible = target & L.plot;
  if (visible.empty()) return;
  scaled(visible - target.tl()).copyTo(img(visible));
}

void draw_grid(cv::Mat& img, const Layout& L) {
  const cv::Rect& p = L.plot;
  for (const Tick& t : L.xticks.ticks) {
    if (!t.major && L.xmap.scale() != AxisScale::log10) continue;
    const double x = L.xmap.to_pixel(t.value);
    cv::line(img, {cvRound(x), p.y}, {cvRound(x), p.y + p.height}, t.major ? kGridMajor : kGridMinor, 1);
  }
  for (const Tick& t : L.yticks.ticks) {
    if (!t.major && L.ymap.scale() != AxisScale::log10) continue;
    const double y = L.ymap.to_pixel(t.value);
    cv::line(img, {p.x, cvRound(y)}, {p.x + p.width, cvRound(y)}, t.major ? kGridMajor : kGridMinor, 1);
  }
}

std::vector<cv::Point2d> series_pixels(const Series& s, const Layout& L) {
  STRAY_CHECK(s.x.size() == s.y.size());
  std::vector<cv::Point2d> pts;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (std::size_t i = 0; i < s.x.size(); ++i) {
    cv::Point2d p = to_px(L, {s.x[i], s.y[i]});
    if (!std::isfinite(p.x) || !std::isfinite(p.y)) p = {nan, nan};
    pts.push_back(p);
  }
  return pts;
}

void draw_series(cv::Mat& img, const Series& s, const cv::Scalar& colour, const Layout& L, double f) {
  if (!s.err_low.empty()) {
    STRAY_CHECK(s.err_low.size() == s.y.size() && (s.err_high.empty() || s.err_high.size() == s.y.size()));
    const auto& hi = s.err_high.empty() ? s.err_low : s.err_high;
    const double cap = 4 * f;
    for (std::size_t i = 0; i < s.y.size(); ++i) {
      const ErrorBarPixels b = error_bar_pixels(L.xmap, L.ymap, s.x[i], s.y[i], s.err_low[i], hi[i]);
      if (!b.visible) continue;
      draw_segment(img, {b.x, b.y_low}, {b.x, b.y_high}, colour, 1.5 * f);
      if (b.cap_low) draw_segment(img, {b.x - cap, b.y_low}, {b.x + cap, b.y_low}, colour, 1.5 * f);
      if (b.cap_high) draw_segment(img, {b.x - cap, b.y_high}, {b.x + cap, b.y_high}, colour, 1.5 * f);
    }
  }
  const auto pts = series_pixels(s, L);
  draw_polyline(img, pts, colour, s.line_width_px * f, s.line, clip_of(L.plot));
  for (const auto& p : pts)
    if (inside(L.plot, p)) draw_marker(img, p, s.marker, s.marker_size_px * f, colour);
}

std::vector<cv::Point2d> polyline_pixels(const Polyline& pl, const Layout& L) {
  std::vector<cv::Point2d> pts;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  auto pts_in = pl.points;
  if (pl.closed && !pts_in.empty()) pts_in.push_back(pts_in.front());
  for (std::size_t i = 0; i < pts_in.size(); ++i) {
    if (i > 0 && pl.break_jump_x > 0 && std::abs(pts_in[i].x - pts_in[i - 1].x) > pl.break_jump_x)
      pts.push_back({nan, nan});
    pts.push_back(to_px(L, pts_in[i]));
  }
  return pts;
}

// Legend: pick the corner whose box covers the fewest drawn points.
struct LegendEntry {
  std::string label;
  cv::Scalar colour;
  LineStyle line;
  Marker marker;
  double width;
};

cv::Rect place_legend(const Axes& ax, const Layout& L, const cv::Size& box, std::vector<cv::Point2d>& samples) {
  const cv::Rect& p = L.plot;
  const int m = 8;
  const cv::Rect ur(p.x + p.width - box.width - m, p.y + m, box.width, box.height);
  const cv::Rect ul(p.x + m, p.y + m, box.width, box.height);
  const cv::Rect lr(p.x + p.width - box.width - m, p.y + p.height - box.height - m, box.width, box.height);
  const cv::Rect ll(p.x + m, p.y + p.height - box.height - m, box.width, box.height);
  switch (ax.legend) {
    case LegendPlace::upper_right: return ur;
    case LegendPlace::upper_left: return ul;
    case LegendPlace::lower_right: return lr;
    case LegendPlace::lower_left: return ll;
    default: break;
  }
  const int cx = p.x + (p.width - box.width) / 2, cy = p.y + (p.height - box.height) / 2;
  const cv::Rect uc(cx, ur.y, box.width, box.height), lc(cx, lr.y, box.width, box.height);
  const cv::Rect ml(ul.x, cy, box.width, box.height), mr(ur.x, cy, box.width, box.height);
  cv::Rect best = ur;
  long best_score = std::numeric_limits<long>::max();
  for (const cv::Rect& r : {ur, ul, lr, ll, uc, lc, mr, ml}) {
    long score = 0;
    for (const auto& s : samples)
      if (inside(r, s)) ++score;
    if (score < best_score) {
      best_score = score;
      best = r;
    }
  }
  return best;
}

// Points along the drawn lines (every few pixels), for legend and label placement.
void sample_line(const std::vector<cv::Point2d>& pts, std::vector<cv::Point2d>& out) {
  for (std::size_t i = 0; i + 1 < pts.size(); ++i) {
    const cv::Point2d a = pts[i], b = pts[i + 1];
    if (!std::isfinite(a.x + a.y + b.x + b.y)) continue;
    const double len = std::hypot(b.x - a.x, b.y - a.y);
    const int n = std::clamp(static_cast<int>(len / 4), 1, 2000);
    for (int k = 0; k <= n; ++k) out.push_back(a + (b - a) * (double(k) / n));
  }
  for (const auto& p : pts)
    if (std::isfinite(p.x + p.y)) out.push_back(p);
}

bool overlaps_any(const cv::Rect& r, const std::vector<cv::Rect>& taken) {
  return std::any_of(taken.begin(), taken.end(), [&](const cv::Rect& t) { return (r & t).area() > 0; });
}

cv::Rect text_box(const std::string& text, cv::Point2d at, const TextStyle& st, HAlign h, VAlign v, int margin) {
  const TextExtent e = measure_text(text, st);
  double x = at.x, y = at.y;  // top-left of the text box
  if (h == HAlign::centre) x -= e.width / 2;
  if (h == HAlign::right) x -= e.width;
  if (v == VAlign::baseline) y -= e.ascent;
  if (v == VAlign::bottom) y -= e.height();
  if (v == VAlign::middle) y -= e.height() / 2;
  return cv::Rect(cvFloor(x) - margin, cvFloor(y) - margin, cvCeil(e.width) + 2 * margin,
                  cvCeil(e.height()) + 2 * margin);
}

// A label on a light box, placed at the first of `candidates` (top-left corners) not overlapping
// `taken`; shifted down/up stepwise when every candidate collides.
void draw_boxed_label(cv::Mat& img, const std::string& text, const std::vector<cv::Point2d>& candidates,
                      const TextStyle& st, const cv::Rect& bounds, std::vector<cv::Rect>& taken, int step_dir) {
  const int m = 2;
  const TextExtent e = measure_text(text, st);
  cv::Rect chosen;
  bool found = false;
  for (int shift = 0; shift < 12 && !found; ++shift)
    for (const auto& c : candidates) {
      const cv::Point2d at(c.x, c.y + step_dir * shift * (e.height() + 2 * m + 2));
      const cv::Rect r = text_box(text, at, st, HAlign::left, VAlign::top, m);
      if ((r & bounds) != r) continue;
      if (!overlaps_any(r, taken)) {
        chosen = r;
        found = true;
        break;
      }
    }
  if (!found) chosen = text_box(text, candidates.front(), st, HAlign::left, VAlign::top, m);
  blend_rect(img, chosen, cv::Scalar(255, 255, 255), 0.82);
  draw_text(img, text, {chosen.x + double(m), chosen.y + double(m)}, st, HAlign::left, VAlign::top);
  taken.push_back(chosen);
}

void draw_ticks_and_labels(cv::Mat& img, const Axes& ax, const Layout& L, const Fonts& F) {
  const cv::Rect& p = L.plot;
  const double major = 7 * F.f, minor = 4 * F.f, gap = 5 * F.f;
  double last_right = -1e9;
  for (const Tick& t : L.xticks.ticks) {
    const double x = L.xmap.to_pixel(t.value);
    const double len = t.major ? major : minor;
    draw_segment(img, {x, double(p.y + p.height)}, {x, p.y + p.height - len}, kInk, 1);
    draw_segment(img, {x, double(p.y)}, {x, p.y + len}, kInk, 1);
    if (t.label.empty()) continue;
    const TextExtent e = measure_text(t.label, F.tick);
    if (x - e.width / 2 < last_right + 8 * F.f) continue;  // would overlap its neighbour
    draw_text(img, t.label, {x, p.y + p.height + gap}, F.tick, HAlign::centre, VAlign::top);
    last_right = x + e.width / 2;
  }
  double last_top = 1e9;
  for (const Tick& t : L.yticks.ticks) {
    const double y = L.ymap.to_pixel(t.value);
    const double len = t.major ? major : minor;
    draw_segment(img, {double(p.x), y}, {p.x + len, y}, kInk, 1);
    draw_segment(img, {double(p.x + p.width), y}, {p.x + p.width - len, y}, kInk, 1);
    if (t.label.empty()) continue;
    const TextExtent e = measure_text(t.label, F.tick);
    if (y + e.height() / 2 > last_top - 2 * F.f) continue;
    // A label at the lower corner would run into the first x label: sit it on the axis line.
    const bool corner = y + e.height() / 2 > p.y + p.height;
    draw_text(img, t.label, {p.x - gap, corner ? double(p.y + p.height) : y}, F.tick, HAlign::right,
              corner ? VAlign::bottom : VAlign::middle);
    last_top = corner ? p.y + p.height - e.height() : y - e.height() / 2;
  }
  cv::rectangle(img, p, kInk, 1);
  const double label_h = measure_text("Ag", F.label).height();
  double xtick_h = 0, ytick_w = 0;
  for (const Tick& t : L.xticks.ticks)
    if (!t.label.empty()) xtick_h = std::max(xtick_h, measure_text(t.label, F.tick).height());
  for (const Tick& t : L.yticks.ticks)
    if (!t.label.empty()) ytick_w = std::max(ytick_w, measure_text(t.label, F.tick).width);
  if (!L.xlabel.empty())
    draw_text(img, L.xlabel, {p.x + p.width / 2.0, p.y + p.height + gap + xtick_h + F.pad()}, F.label,
              HAlign::centre, VAlign::top);
  if (!L.ylabel.empty())
    draw_text_vertical(img, L.ylabel, {p.x - gap - ytick_w - F.pad() - label_h / 2, p.y + p.height / 2.0},
                       F.label);
  if (!ax.title.empty()) draw_text(img, ax.title, L.title_at, F.panel_title, HAlign::centre, VAlign::top);
}

void draw_colour_bar(cv::Mat& img, const ColourBar& cb, const Layout& L, const Fonts& F) {
  const cv::Rect& r = L.colour_bar;
  const ColorScale& s = cb.scale;
  const AxisMap map(s.log ? AxisScale::log10 : AxisScale::linear, s.min, s.max, r.y + r.height, r.y);
  cv::Mat1f ramp(r.height, 1);
  for (int i = 0; i < r.height; ++i) ramp(i, 0) = static_cast<float>(map.from_pixel(r.y + i + 0.5));
  cv::Mat column = colourize(ramp, s);
  cv::Mat bar;
  cv::resize(column, bar, r.size(), 0, 0, cv::INTER_NEAREST);
  bar.copyTo(img(r));
  cv::rectangle(img, r, kInk, 1);
  const double gap = 5 * F.f;
  double label_right = r.x + r.width;
  double last_top = 1e9;
  for (const Tick& t : L.cticks.ticks) {
    const double y = map.to_pixel(t.value);
    if (y < r.y - 0.5 || y > r.y + r.height + 0.5) continue;
    draw_segment(img, {double(r.x + r.width), y}, {r.x + r.width + (t.major ? 6 : 3) * F.f, y}, kInk, 1);
    if (t.label.empty()) continue;
    const TextExtent e = measure_text(t.label, F.tick);
    if (y + e.height() / 2 > last_top - 2) continue;
    // Clear of the max/min labels written just above and below the bar (they carry the values).
    if (y - e.height() / 2 < r.y - gap + 1 || y + e.height() / 2 > r.y + r.height + gap - 1) continue;
    draw_text(img, t.label, {r.x + r.width + 6 * F.f + gap, y}, F.tick, HAlign::left, VAlign::middle);
    label_right = std::max(label_right, r.x + r.width + 6 * F.f + gap + e.width);
    last_top = y - e.height() / 2;
  }
  // The range, computed from the data (or as given), at the ends of the bar.
  const std::string top = colour_bar_end_label(cb, true), bottom = colour_bar_end_label(cb, false);
  label_right = std::max({label_right, r.x + measure_text(top, F.tick).width, r.x + measure_text(bottom, F.tick).width});
  draw_text(img, top, {double(r.x), r.y - gap}, F.tick, HAlign::left, VAlign::bottom);
  double below = r.y + r.height + gap;
  if (!bottom.empty()) {
    draw_text(img, bottom, {double(r.x), below}, F.tick, HAlign::left, VAlign::top);
    below += measure_text(bottom, F.tick).height() + gap;
  }
  if (cb.show_floor && s.log) {
    const int sw = cvRound(10 * F.f);
    const cv::Rect swatch(r.x, cvRound(below), sw, sw);
    cv::rectangle(img, swatch, s.floor_colour, cv::FILLED);
    cv::rectangle(img, swatch, kInk, 1);
    draw_text(img, "= 0", {double(r.x + sw + gap), swatch.y + sw / 2.0}, F.tick, HAlign::left, VAlign::middle);
  }
  if (!cb.label.empty())
    draw_text_vertical(img, cb.label,
                       {label_right + 10 * F.f + measure_text("Ag", F.label).height() / 2, r.y + r.height / 2.0},
                       F.label);
}

void draw_scale_bar(cv::Mat& img, const ScaleBar& sb, const Layout& L, const Fonts& F) {
  const cv::Rect& p = L.plot;
  const double x0 = p.x + 16 * F.f, y = p.y + p.height - 16 * F.f;
  const double len = std::abs(L.xmap.to_pixel(L.xmap.lo() + sb.length) - L.xmap.to_pixel(L.xmap.lo()));
  const TextExtent e = measure_text(sb.label, F.tick);
  const cv::Rect back(cvRound(x0 - 6 * F.f), cvRound(y - 12 * F.f - e.height()),
                      cvRound(std::max(len, e.width) + 12 * F.f), cvRound(e.height() + 20 * F.f));
  blend_rect(img, back, cv::Scalar(0, 0, 0), 0.55);
  cv::rectangle(img, cv::Rect(cvRound(x0), cvRound(y - 2 * F.f), cvRound(len), cvRound(4 * F.f)),
                cv::Scalar(255, 255, 255), cv::FILLED);
  TextStyle white = F.tick;
  white.colour = cv::Scalar(255, 255, 255);
  draw_text(img, sb.label, {x0, y - 6 * F.f}, white, HAlign::left, VAlign::bottom);
}

void render_axes(cv::Mat& img, const Axes& ax, const Layout& L, const Fonts& F) {
  const cv::Rect& p = L.plot;
  if (ax.image) draw_image_layer(img, *ax.image, L);
  if (ax.grid && !ax.image) draw_grid(img, L);

  std::vector<cv::Point2d> samples;  // where ink is, for placing the legend
  std::vector<LegendEntry> entries;
  for (std::size_t i = 0; i < ax.series.size(); ++i) {
    const Series& s = ax.series[i];
    const cv::Scalar colour = s.colour.value_or(palette_colour(static_cast<int>(i)));
    draw_series(img, s, colour, L, F.f);
    sample_line(series_pixels(s, L), samples);
    if (!s.label.empty()) entries.push_back({s.label, colour, s.line, s.marker, s.line_width_px});
  }
  for (const Polyline& pl : ax.polylines) {
    const auto pts = polyline_pixels(pl, L);
    draw_polyline(img, pts, pl.colour, pl.line_width_px * F.f, pl.line, clip_of(p));
    sample_line(pts, samples);
    if (!pl.label.empty()) entries.push_back({pl.label, pl.colour, pl.line, Marker::none, pl.line_width_px});
  }
  for (const MarkerLine& m : ax.marker_lines) {
    const double v = m.vertical ? L.xmap.to_pixel(m.value) : L.ymap.to_pixel(m.value);
    if (!std::isfinite(v)) continue;
    const std::vector<cv::Point2d> pts =
        m.vertical ? std::vector<cv::Point2d>{{v, double(p.y + p.height)}, {v, double(p.y)}}
                   : std::vector<cv::Point2d>{{double(p.x), v}, {double(p.x + p.width), v}};
    draw_polyline(img, pts, m.colour, m.line_width_px * F.f, m.line, clip_of(p));
    sample_line(pts, samples);
  }
  std::vector<cv::Rect> taken;
  for (const PointMark& pm : ax.points) {
    const cv::Point2d at = to_px(L, pm.at);
    if (!inside(p, at)) continue;
    draw_marker(img, at, pm.marker, pm.size_px * F.f, pm.colour);
    samples.push_back(at);
    taken.push_back(cv::Rect(cvRound(at.x - pm.size_px * F.f), cvRound(at.y - pm.size_px * F.f),
                             cvRound(2 * pm.size_px * F.f), cvRound(2 * pm.size_px * F.f)));
  }
  draw_ticks_and_labels(img, ax, L, F);

  // Legend.
  if (!entries.empty() && ax.legend != LegendPlace::none) {
    const double line_len = 30 * F.f, gap = 8 * F.f, row_h = measure_text("Ag", F.legend).height() + 6 * F.f;
    double text_w = 0;
    for (const auto& e : entries) text_w = std::max(text_w, measure_text(e.label, F.legend).width);
    const cv::Size box(cvRound(gap * 3 + line_len + text_w), cvRound(row_h * entries.size() + gap));
    const cv::Rect r = place_legend(ax, L, box, samples);
    blend_rect(img, r, cv::Scalar(255, 255, 255), 0.88);
    cv::rectangle(img, r, cv::Scalar(160, 160, 160), 1);
    for (std::size_t i = 0; i < entries.size(); ++i) {
      const auto& e = entries[i];
      const double y = r.y + gap / 2 + row_h * (i + 0.5);
      const cv::Point2d a(r.x + gap, y), b(r.x + gap + line_len, y);
      const cv::Rect2d clip(r.x, r.y, r.width, r.height);
      if (e.colour[0] + e.colour[1] + e.colour[2] > 600)  // white on white: give it a dark edge
        draw_polyline(img, {a, b}, cv::Scalar(90, 90, 90), e.width * F.f + 2, e.line, clip);
      draw_polyline(img, {a, b}, e.colour, e.width * F.f, e.line, clip);
      draw_marker(img, (a + b) / 2, e.marker, 4.5 * F.f, e.colour);
      draw_text(img, e.label, {b.x + gap, y}, F.legend, HAlign::left, VAlign::middle);
    }
    taken.push_back(r);
  }

  // Labels of the marker lines and points, placed clear of the legend and of each other.
  const cv::Rect bounds = p;
  for (const MarkerLine& m : ax.marker_lines) {
    if (m.label.empty()) continue;
    TextStyle st = F.legend;
    st.colour = m.colour;
    const TextExtent e = measure_text(m.label, st);
    if (m.vertical) {
      const double x = L.xmap.to_pixel(m.value);
      if (!std::isfinite(x)) continue;
      const double y = p.y + 6 * F.f;
      draw_boxed_label(img, m.label, {{x + 5 * F.f, y}, {x - 5 * F.f - e.width - 4, y}}, st, bounds, taken, 1);
    } else {
      const double y = L.ymap.to_pixel(m.value);
      if (!std::isfinite(y)) continue;
      const double above = y - 5 * F.f - e.height() - 4, below = y + 5 * F.f;
      const double xr = p.x + p.width - 8 * F.f - e.width - 4, xl = p.x + 8 * F.f;
      draw_boxed_label(img, m.label, {{xr, above}, {xl, above}, {xr, below}, {xl, below}}, st, bounds, taken, -1);
    }
  }
  for (const PointMark& pm : ax.points) {
    if (pm.label.empty()) continue;
    const cv::Point2d at = to_px(L, pm.at);
    if (!inside(p, at)) continue;
    TextStyle st = F.legend;
    const double d = pm.size_px * F.f + 4;
    const TextExtent e = measure_text(pm.label, st);
    draw_boxed_label(img, pm.label,
                     {{at.x + d, at.y - e.height() - d / 2}, {at.x + d, at.y + d / 2},
                      {at.x - d - e.width - 4, at.y - e.height() - d / 2}, {at.x - d - e.width - 4, at.y + d / 2}},
                     st, bounds, taken, 1);
  }
  if (ax.colour_bar) draw_colour_bar(img, *ax.colour_bar, L, F);
  if (ax.scale_bar) draw_scale_bar(img, *ax.scale_bar, L, F);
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

}  // namespace

Series& Axes::add_series(std::string label, std::vector<double> xs, std::vector<double> ys) {
  STRAY_CHECK(xs.size() == ys.size());
  Series s;
  s.label = std::move(label);
  s.x = std::move(xs);
  s.y = std::move(ys);
  series.push_back(std::move(s));
  return series.back();
}

MarkerLine& Axes::add_vline(double value, std::string label) {
  marker_lines.push_back({true, value, std::move(label)});
  return marker_lines.back();
}

MarkerLine& Axes::add_hline(double value, std::string label) {
  marker_lines.push_back({false, value, std::move(label)});
  return marker_lines.back();
}

Figure::Figure(std::string title, int rows, int cols) : title_(std::move(title)), rows_(rows), cols_(cols) {
  STRAY_CHECK(rows >= 1 && cols >= 1);
  axes_.resize(static_cast<std::size_t>(rows * cols));
}

Axes& Figure::axes(int index) {
  STRAY_CHECK(index >= 0 && index < axes_count());
  return axes_[static_cast<std::size_t>(index)];
}

const Axes& Figure::axes(int index) const {
  STRAY_CHECK(index >= 0 && index < axes_count());
  return axes_[static_cast<std::size_t>(index)];
}

std::vector<AxesFrame> Figure::frames(cv::Size size) const {
  const Fonts F = fonts_for(size, font_scale_);
  const auto cs = cells(size, rows_, cols_, figure_title_height(title_, F));
  std::vector<AxesFrame> out;
  for (std::size_t i = 0; i < axes_.size(); ++i) {
    const Layout L = layout_axes(axes_[i], cs[i], F);
    out.push_back({L.plot, L.xmap, L.ymap});
  }
  return out;
}

cv::Mat Figure::render(cv::Size size) const {
  STRAY_CHECK(size.width >= 100 && size.height >= 80);
  cv::Mat img(size, CV_8UC3, cv::Scalar(255, 255, 255));
  const Fonts F = fonts_for(size, font_scale_);
  const double top = figure_title_height(title_, F);
  if (!title_.empty()) draw_text(img, title_, {size.width / 2.0, F.pad()}, F.title, HAlign::centre, VAlign::top);
  const auto cs = cells(size, rows_, cols_, top);
  for (std::size_t i = 0; i < axes_.size(); ++i) render_axes(img, axes_[i], layout_axes(axes_[i], cs[i], F), F);
  return img;
}

}  // namespace stray::plot
