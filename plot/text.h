#pragma once
// Text for plots, drawn with OpenCV's built-in Hershey font (no font file needed, so images are
// the same on every machine), anti-aliased, with a little markup:
//   "10^{-7}"  superscript,  "E_{G}"  subscript,
//   UTF-8 "°" is drawn as a ring, "²" "³" as superscripts, "×" "·" "−" "±" "≤" "≥" as ASCII
//   look-alikes, and Greek letters (θ ψ φ Φ η σ ξ ω Δ µ ...) spelled out ("theta"), since the
//   Hershey font has no Greek glyphs.
// Positions are in pixels (sub-pixel doubles).
#include <string>
#include <string_view>

#include <opencv2/core.hpp>

namespace stray::plot {

struct TextStyle {
  double scale = 0.6;                // Hershey font scale (0.6 ≈ 13 px cap height)
  int thickness = 1;                 // stroke width in pixels
  cv::Scalar colour{30, 30, 30};     // BGR
};

enum class HAlign { left, centre, right };
enum class VAlign { top, middle, baseline, bottom };

// Extent of laid-out text: width, ascent above the baseline and descent below it, in pixels.
struct TextExtent {
  double width = 0, ascent = 0, descent = 0;
  double height() const { return ascent + descent; }
};

TextExtent measure_text(std::string_view text, const TextStyle& style);

// Draw `text` with its anchor point at `at` (alignment picks which point of the box that is).
// Returns the bounding box actually covered.
cv::Rect draw_text(cv::Mat& image, std::string_view text, cv::Point2d at, const TextStyle& style,
                   HAlign h = HAlign::left, VAlign v = VAlign::baseline);

// Draw text rotated 90° counter-clockwise (reading bottom to top), centred on `centre`.
cv::Rect draw_text_vertical(cv::Mat& image, std::string_view text, cv::Point2d centre, const TextStyle& style);

// Blend a filled rectangle of `colour` with opacity `alpha` (0..1) into the image (label backgrounds).
void blend_rect(cv::Mat& image, const cv::Rect& rect, const cv::Scalar& colour, double alpha);

}  // namespace stray::plot
