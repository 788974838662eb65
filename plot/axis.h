#pragma once
// Plot axes: linear or log10 scales, "nice" tick positions and their labels, and the map from
// data values to pixels. Pure arithmetic, no drawing (tested on its own in tests/plot/axis_test).
//  - linear: major ticks on a 1-2-5 × 10^k step giving about `target` intervals; labels share
//    one power of ten (label_exponent) when the values are very large or small;
//  - log10: major ticks on exact decades 10^k (every n-th decade on very wide ranges), minor
//    ticks at 2..9 × 10^k; a range narrower than about a decade also labels 2 and 5 × 10^k.
#include <optional>
#include <string>
#include <vector>

namespace stray::plot {

enum class AxisScale { linear, log10 };

struct Tick {
  double value = 0;
  bool major = true;
  std::string label;  // empty: no label (minor ticks); may use plot/text.h markup ("10^{-7}")
};

struct TickSet {
  std::vector<Tick> ticks;
  int label_exponent = 0;  // linear labels show value / 10^label_exponent ("×10^{e}" on the axis)
};

// 10^k, exact to the last bit (10^k for k ≥ 0 is an exact double up to k = 22; negative k is
// one correctly rounded division), so decade ticks compare equal to the literal 1e-7.
double decade(int k);

// The smallest 1-2-5 × 10^k step with span / step ≤ target_intervals.
double nice_step(double span, int target_intervals);

TickSet linear_ticks(double lo, double hi, int target_intervals = 6, std::optional<double> step = {});
TickSet log_ticks(double lo, double hi);  // 0 < lo < hi
TickSet axis_ticks(AxisScale scale, double lo, double hi, int target_intervals = 6,
                   std::optional<double> step = {});

// Axis limits that enclose [lo, hi] (data extremes): linear widens to the tick step (after a small
// margin), log10 to whole decades. A degenerate range (lo == hi) is widened around its value.
struct Range {
  double lo = 0, hi = 1;
};
Range autoscale(AxisScale scale, double lo, double hi, int target_intervals = 6);

// Format a number compactly for labels (3 significant digits, "2.5x10^{-7}" markup if tiny/huge).
std::string format_value(double v, int significant = 3);

// Data value → pixel along one axis: `lo` maps to pixel p_lo and `hi` to p_hi (for a y axis p_lo is
// the bottom row, so p_lo > p_hi). On a log axis non-positive values map to -∞ (below the axis).
class AxisMap {
 public:
  AxisMap() = default;
  AxisMap(AxisScale scale, double lo, double hi, double p_lo, double p_hi);
  double to_pixel(double value) const;
  double from_pixel(double pixel) const;
  bool contains(double value) const;  // lo ≤ value ≤ hi (with a relative tolerance)
  AxisScale scale() const { return scale_; }
  double lo() const { return lo_; }
  double hi() const { return hi_; }
  double pixel_lo() const { return p_lo_; }
  double pixel_hi() const { return p_hi_; }

 private:
  double transform(double v) const;
  AxisScale scale_ = AxisScale::linear;
  double lo_ = 0, hi_ = 1, p_lo_ = 0, p_hi_ = 1;
};

// An error bar in pixels at data point (x, y) with lower/upper errors err_lo, err_hi ≥ 0.
// The bar is clipped to the axis range: an end beyond the axis (on a log axis: y - err_lo ≤ 0 or
// below the axis minimum) is drawn to the axis edge and loses its cap, so a clipped bar is never
// mistaken for a measured bound. `visible` is false when y itself cannot be drawn (y ≤ 0 on log).
struct ErrorBarPixels {
  double x = 0, y = 0;          // pixel of the data point
  double y_low = 0, y_high = 0;  // pixel rows of the bar ends (y_low: the smaller data value)
  bool cap_low = true, cap_high = true;
  bool visible = true;
};
ErrorBarPixels error_bar_pixels(const AxisMap& xmap, const AxisMap& ymap, double x, double y, double err_lo,
                                double err_hi);

}  // namespace stray::plot
