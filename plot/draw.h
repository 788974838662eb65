#pragma once
// Drawing primitives for plots, in pixel coordinates (doubles, drawn anti-aliased with sub-pixel
// precision): clipped and dashed polylines, markers. Used by plot/figure; no axes here.
#include <vector>

#include <opencv2/core.hpp>

namespace stray::plot {

enum class LineStyle { solid, dashed, dotted, none };
enum class Marker { none, circle, square, triangle, diamond, cross, plus };

// Clip the segment a-b to `rect` (Liang-Barsky); false when nothing of it is inside.
bool clip_segment(cv::Point2d& a, cv::Point2d& b, const cv::Rect2d& rect);

// A polyline in pixels; non-finite points lift the pen. Segments are clipped to `clip`; the dash
// pattern runs on along the whole line.
void draw_polyline(cv::Mat& image, const std::vector<cv::Point2d>& points, const cv::Scalar& colour,
                   double width_px, LineStyle style, const cv::Rect2d& clip);

void draw_segment(cv::Mat& image, cv::Point2d a, cv::Point2d b, const cv::Scalar& colour, double width_px);

// A marker of `size_px` (half-width) centred on `at`; filled shapes get a thin white edge so that
// overlapping series stay distinct.
void draw_marker(cv::Mat& image, cv::Point2d at, Marker marker, double size_px, const cv::Scalar& colour);

}  // namespace stray::plot
