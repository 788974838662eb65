#include "plot/draw.h"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

namespace stray::plot {
namespace {

constexpr int kShift = 4;  // sub-pixel bits for OpenCV drawing
constexpr double kScale = 1 << kShift;

cv::Point fixed(cv::Point2d p) { return {cvRound(p.x * kScale), cvRound(p.y * kScale)}; }

int stroke(double width_px) { return std::max(1, static_cast<int>(std::lround(width_px))); }

bool finite(cv::Point2d p) { return std::isfinite(p.x) && std::isfinite(p.y); }

// Keep coordinates in a range OpenCV's fixed-point drawing accepts.
cv::Point2d tame(cv::Point2d p) {
  constexpr double kMax = 1e6;
  return {std::clamp(p.x, -kMax, kMax), std::clamp(p.y, -kMax, kMax)};
}

}  // namespace

bool clip_segment(cv::Point2d& a, cv::Point2d& b, const cv::Rect2d& r) {
  double t0 = 0, t1 = 1;
  const double dx = b.x - a.x, dy = b.y - a.y;
  const double p[4] = {-dx, dx, -dy, dy};
  const double q[4] = {a.x - r.x, r.x + r.width - a.x, a.y - r.y, r.y + r.height - a.y};
  for (int i = 0; i < 4; ++i) {
    if (p[i] == 0) {
      if (q[i] < 0) return false;
      continue;
    }
    const double t = q[i] / p[i];
    if (p[i] < 0)
      t0 = std::max(t0, t);
    else
      t1 = std::min(t1, t);
    if (t0 > t1) return false;
  }
  const cv::Point2d a0 = a;
  a = a0 + t0 * cv::Point2d(dx, dy);
  b = a0 + t1 * cv::Point2d(dx, dy);
  return true;
}

void draw_segment(cv::Mat& image, cv::Point2d a, cv::Point2d b, const cv::Scalar& colour, double width_px) {
  cv::line(image, fixed(tame(a)), fixed(tame(b)), colour, stroke(width_px), cv::LINE_AA, kShift);
}

void draw_polyline(cv::Mat& image, const std::vector<cv::Point2d>& points, const cv::Scalar& colour,
                   double width_px, LineStyle style, const cv::Rect2d& clip) {
  if (style == LineStyle::none || points.size() < 2) return;
  const double w = std::max(1.0, width_px);
  const double on = style == LineStyle::dashed ? 9 * w / 2 + 4 : 1.2 * w;
  const double off = style == LineStyle::dashed ? 3 * w + 2 : 2.4 * w + 1;
  double phase = 0;  // distance already run within the current on+off period
  for (std::size_t i = 0; i + 1 < points.size(); ++i) {
    cv::Point2d a = points[i], b = points[i + 1];
    if (!finite(a) || !finite(b)) continue;
    const double full = std::hypot(b.x - a.x, b.y - a.y);
    if (!clip_segment(a, b, clip)) {
      phase = std::fmod(phase + full, on + off);
      continue;
    }
    if (style == LineStyle::solid) {
      draw_segment(image, a, b, colour, w);
      continue;
    }
    const double len = std::hypot(b.x - a.x, b.y - a.y);
    if (len <= 0) continue;
    const cv::Point2d u = (b - a) / len;
    double s = 0;
    while (s < len) {
      const bool drawing = phase < on;
      const double run = std::min(len - s, drawing ? on - phase : on + off - phase);
      if (drawing) {
        if (style == LineStyle::dotted)
          cv::circle(image, fixed(a + u * (s + run / 2)), cvRound(w * 0.6 * kScale), colour, cv::FILLED,
                     cv::LINE_AA, kShift);
        else
          draw_segment(image, a + u * s, a + u * (s + run), colour, w);
      }
      s += run;
      phase = std::fmod(phase + run, on + off);
    }
  }
}

void draw_marker(cv::Mat& image, cv::Point2d at, Marker marker, double size_px, const cv::Scalar& colour) {
  if (marker == Marker::none || !finite(at)) return;
  const double r = size_px;
  const cv::Scalar edge(255, 255, 255);
  auto polygon = [&](std::vector<cv::Point2d> pts) {
    std::vector<cv::Point> fp;
    for (auto& p : pts) fp.push_back(fixed(at + p));
    cv::fillConvexPoly(image, fp, colour, cv::LINE_AA, kShift);
    cv::polylines(image, std::vector<std::vector<cv::Point>>{fp}, true, edge, 1, cv::LINE_AA, kShift);
  };
  switch (marker) {
    case Marker::none: return;
    case Marker::circle:
      cv::circle(image, fixed(at), cvRound(r * kScale), colour, cv::FILLED, cv::LINE_AA, kShift);
      cv::circle(image, fixed(at), cvRound(r * kScale), edge, 1, cv::LINE_AA, kShift);
      return;
    case Marker::square: polygon({{-r, -r}, {r, -r}, {r, r}, {-r, r}}); return;
    case Marker::triangle: polygon({{0, -1.2 * r}, {1.1 * r, 0.8 * r}, {-1.1 * r, 0.8 * r}}); return;
    case Marker::diamond: polygon({{0, -1.3 * r}, {1.3 * r, 0}, {0, 1.3 * r}, {-1.3 * r, 0}}); return;
    case Marker::cross:
      draw_segment(image, at + cv::Point2d(-r, -r), at + cv::Point2d(r, r), colour, 2);
      draw_segment(image, at + cv::Point2d(-r, r), at + cv::Point2d(r, -r), colour, 2);
      return;
    case Marker::plus:
      draw_segment(image, at + cv::Point2d(-r, 0), at + cv::Point2d(r, 0), colour, 2);
      draw_segment(image, at + cv::Point2d(0, -r), at + cv::Point2d(0, r), colour, 2);
      return;
  }
}

}  // namespace stray::plot
