#pragma once
// A Figure panel's legend and annotation labels: the legend box in the corner (or edge) covering
// the fewest drawn points, and the labels of marker lines and points on light boxes placed clear of
// the legend and of each other. Internal to plot/figure*.cpp.
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "plot/draw.h"
#include "plot/figure.h"
#include "plot/figure_layout.h"

namespace stray::plot::figure_detail {

struct LegendEntry {
  std::string label;
  cv::Scalar colour;
  LineStyle line;
  Marker marker;
  double width;
};

// Points along the drawn lines (every few pixels), for legend and label placement.
void sample_line(const std::vector<cv::Point2d>& pts, std::vector<cv::Point2d>& out);

// The legend of `entries`, placed where `samples` (points of drawn ink) are fewest; its box is
// added to `taken`.
void draw_legend(cv::Mat& img, const Axes& ax, const Layout& L, const Fonts& F, const std::vector<LegendEntry>& entries,
                 std::vector<cv::Point2d>& samples, std::vector<cv::Rect>& taken);

// The labels of the marker lines and points, clear of the boxes in `taken` (extended with theirs).
void draw_annotation_labels(cv::Mat& img, const Axes& ax, const Layout& L, const Fonts& F,
                            std::vector<cv::Rect>& taken);

}  // namespace stray::plot::figure_detail
