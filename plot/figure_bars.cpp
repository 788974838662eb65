#include "plot/figure_bars.h"

#include <algorithm>
#include <cmath>
#include <string>

#include <opencv2/imgproc.hpp>

#include "plot/draw.h"
#include "plot/text.h"

namespace stray::plot::figure_detail {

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

}  // namespace stray::plot::figure_detail
