#include "plot/figure_legend.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "plot/text.h"

namespace stray::plot::figure_detail {
namespace {

// Legend: pick the corner whose box covers the fewest drawn points.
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

}  // namespace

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

void draw_legend(cv::Mat& img, const Axes& ax, const Layout& L, const Fonts& F, const std::vector<LegendEntry>& entries,
                 std::vector<cv::Point2d>& samples, std::vector<cv::Rect>& taken) {
  if (entries.empty() || ax.legend == LegendPlace::none) return;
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
void draw_annotation_labels(cv::Mat& img, const Axes& ax, const Layout& L, const Fonts& F,
                            std::vector<cv::Rect>& taken) {
  const cv::Rect& p = L.plot;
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
}

}  // namespace stray::plot::figure_detail
