#include "plot/figure.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <opencv2/imgproc.hpp>

#include "core/error.h"
#include "plot/figure_bars.h"
#include "plot/figure_layout.h"
#include "plot/figure_legend.h"
#include "plot/text.h"

namespace stray::plot {

using namespace figure_detail;

namespace {

const cv::Scalar kGridMajor(222, 222, 222);
const cv::Scalar kGridMinor(240, 240, 240);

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

  draw_legend(img, ax, L, F, entries, samples, taken);
  draw_annotation_labels(img, ax, L, F, taken);
  if (ax.colour_bar) draw_colour_bar(img, *ax.colour_bar, L, F);
  if (ax.scale_bar) draw_scale_bar(img, *ax.scale_bar, L, F);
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
