// Plot axes: tick positions, labels, the data→pixel map and error-bar clipping (plot/axis.h).
// Expected: log-axis major ticks are exact decades 10^k (bit-equal to the literals 1e-7 ...), with
// minor ticks at m·10^k, m = 2..9; linear ticks step by 1, 2 or 5 × 10^k; an error bar whose lower
// end falls below the axis minimum (or ≤ 0 on a log axis) is cut at the axis edge and loses its cap.
#include <gtest/gtest.h>

#include <cmath>

#include "plot/axis.h"

namespace stray::plot {
namespace {

TEST(PlotAxis, DecadesAreExactDoubles) {
  // decade(k) must equal the correctly rounded literal, so ticks can be compared with ==.
  EXPECT_EQ(decade(0), 1.0);
  EXPECT_EQ(decade(3), 1e3);
  EXPECT_EQ(decade(-7), 1e-7);
  EXPECT_EQ(decade(-10), 1e-10);
  EXPECT_EQ(decade(22), 1e22);
}

TEST(PlotAxis, LogMajorTicksAreExactDecades) {
  // From 3e-10 to 2e-3: every decade 1e-9 … 1e-3 is a labelled major tick, nothing else is major.
  const TickSet set = log_ticks(3e-10, 2e-3);
  std::vector<double> majors;
  for (const Tick& t : set.ticks)
    if (t.major) majors.push_back(t.value);
  const std::vector<double> expected{1e-9, 1e-8, 1e-7, 1e-6, 1e-5, 1e-4, 1e-3};
  ASSERT_EQ(majors, expected);
  for (const Tick& t : set.ticks) {
    if (t.major) {
      EXPECT_EQ(t.label, "10^{" + std::to_string(static_cast<int>(std::lround(std::log10(t.value)))) + "}");
    } else {
      // Minor ticks: m × 10^k with integer m in 2..9, inside the range, unlabelled.
      const double k = std::floor(std::log10(t.value) + 1e-12);
      const double m = t.value / std::pow(10.0, k);
      EXPECT_NEAR(m, std::round(m), 1e-9);
      EXPECT_GE(std::round(m), 2);
      EXPECT_LE(std::round(m), 9);
      EXPECT_GE(t.value, 3e-10);
      EXPECT_LE(t.value, 2e-3);
      EXPECT_TRUE(t.label.empty());
    }
  }
}

TEST(PlotAxis, WideLogRangeLabelsEveryNthDecade) {
  // 1e-20 … 1e0 is 20 decades: labels every ceil(20/8) = 3rd decade, on multiples of 3.
  const TickSet set = log_ticks(1e-20, 1.0);
  int majors = 0;
  for (const Tick& t : set.ticks) {
    const int k = static_cast<int>(std::lround(std::log10(t.value)));
    EXPECT_EQ(t.value, decade(k));  // only decades on such a wide axis
    EXPECT_EQ(t.major, k % 3 == 0);
    majors += t.major;
  }
  EXPECT_EQ(majors, 7);  // -18 -15 -12 -9 -6 -3 0
}

TEST(PlotAxis, NarrowLogRangeStillHasLabels) {
  // Within one decade (2e-7 … 9e-7) there is no decade tick: 2, 5 × 1e-7 and linear steps label it.
  const TickSet set = log_ticks(2e-7, 9e-7);
  int labelled = 0;
  for (const Tick& t : set.ticks) labelled += !t.label.empty();
  EXPECT_GE(labelled, 2);
}

TEST(PlotAxis, LinearTicksUseOneTwoFiveSteps) {
  // 0 … 90 in about 6 intervals: step 20 (90/10 = 9 > 6, 90/20 = 4.5 ≤ 6), ticks 0, 20, … 80.
  EXPECT_EQ(nice_step(90, 6), 20);
  EXPECT_EQ(nice_step(1.0, 5), 0.2);
  EXPECT_EQ(nice_step(0.03, 6), 0.005);
  const TickSet set = linear_ticks(0, 90, 6);
  std::vector<double> majors;
  std::vector<std::string> labels;
  for (const Tick& t : set.ticks)
    if (t.major) {
      majors.push_back(t.value);
      labels.push_back(t.label);
    }
  EXPECT_EQ(majors, (std::vector<double>{0, 20, 40, 60, 80}));
  EXPECT_EQ(labels, (std::vector<std::string>{"0", "20", "40", "60", "80"}));
  EXPECT_EQ(set.label_exponent, 0);
}

TEST(PlotAxis, TinyLinearValuesShareAnExponent) {
  // Photocurrents around 1e-9 A: labels "0", "1", … with label_exponent −9 written on the axis.
  const TickSet set = linear_ticks(0, 4e-9, 4);
  EXPECT_EQ(set.label_exponent, -9);
  std::vector<std::string> labels;
  for (const Tick& t : set.ticks)
    if (t.major) labels.push_back(t.label);
  EXPECT_EQ(labels, (std::vector<std::string>{"0", "1", "2", "3", "4"}));
}

TEST(PlotAxis, AutoscaleEnclosesTheData) {
  const Range log = autoscale(AxisScale::log10, 3.2e-9, 0.7);
  EXPECT_EQ(log.lo, 1e-9);
  EXPECT_EQ(log.hi, 1.0);
  const Range lin = autoscale(AxisScale::linear, 0.3, 88.0, 6);
  EXPECT_EQ(lin.lo, 0.0);
  EXPECT_EQ(lin.hi, 100.0);
  const Range flat = autoscale(AxisScale::linear, 5.0, 5.0);
  EXPECT_LT(flat.lo, 5.0);
  EXPECT_GT(flat.hi, 5.0);
}

TEST(PlotAxis, FormatValue) {
  EXPECT_EQ(format_value(0.0246), "0.0246");
  EXPECT_EQ(format_value(1e-7), "10^{-7}");
  EXPECT_EQ(format_value(8.34e-9), "8.34x10^{-9}");
  EXPECT_EQ(format_value(9.9996e-9), "10^{-8}");  // rounding carries into the exponent
  EXPECT_EQ(format_value(2.0), "2");
  EXPECT_EQ(format_value(1.91), "1.91");
  EXPECT_EQ(format_value(-3e6), "-3x10^{6}");
}

TEST(PlotAxis, MapsDataToPixels) {
  // Log y axis 1e-8 … 1e0 on rows 500 (bottom) … 100 (top): each decade takes 50 rows.
  const AxisMap y(AxisScale::log10, 1e-8, 1.0, 500, 100);
  EXPECT_DOUBLE_EQ(y.to_pixel(1e-8), 500);
  EXPECT_DOUBLE_EQ(y.to_pixel(1.0), 100);
  EXPECT_NEAR(y.to_pixel(1e-4), 300, 1e-9);
  EXPECT_NEAR(y.from_pixel(350), 1e-5, 1e-18);
  EXPECT_TRUE(std::isinf(y.to_pixel(0.0)));  // non-positive: off the axis
  const AxisMap x(AxisScale::linear, 0, 90, 80, 980);
  EXPECT_DOUBLE_EQ(x.to_pixel(45), 530);
}

TEST(PlotAxis, ErrorBarsInsideTheAxisKeepBothCaps) {
  // y = 1e-4 ± 5e-5 on a log axis: ends at the pixels of 5e-5 and 1.5e-4, both capped.
  const AxisMap x(AxisScale::linear, 0, 10, 0, 100), y(AxisScale::log10, 1e-8, 1.0, 500, 100);
  const ErrorBarPixels b = error_bar_pixels(x, y, 5, 1e-4, 5e-5, 5e-5);
  ASSERT_TRUE(b.visible);
  EXPECT_NEAR(b.y_low, y.to_pixel(5e-5), 1e-9);
  EXPECT_NEAR(b.y_high, y.to_pixel(1.5e-4), 1e-9);
  EXPECT_TRUE(b.cap_low);
  EXPECT_TRUE(b.cap_high);
  EXPECT_GT(b.y_low, b.y);  // lower value = larger row
}

TEST(PlotAxis, LogErrorBarReachingZeroIsClippedAtTheAxisMinimum) {
  // y = 1e-7 with σ = 2e-7: y − σ < 0 cannot be drawn on a log axis, so the bar runs to the axis
  // minimum (row 500) without a cap; the upper end 3e-7 is inside and keeps its cap.
  const AxisMap x(AxisScale::linear, 0, 10, 0, 100), y(AxisScale::log10, 1e-8, 1.0, 500, 100);
  const ErrorBarPixels b = error_bar_pixels(x, y, 5, 1e-7, 2e-7, 2e-7);
  ASSERT_TRUE(b.visible);
  EXPECT_DOUBLE_EQ(b.y_low, 500);
  EXPECT_FALSE(b.cap_low);
  EXPECT_NEAR(b.y_high, y.to_pixel(3e-7), 1e-9);
  EXPECT_TRUE(b.cap_high);
  // Positive but below the axis minimum: clipped the same way.
  const ErrorBarPixels c = error_bar_pixels(x, y, 5, 2e-8, 1.5e-8, 0);
  EXPECT_DOUBLE_EQ(c.y_low, 500);
  EXPECT_FALSE(c.cap_low);
}

TEST(PlotAxis, AsymmetricAndOutOfRangeErrorBars) {
  const AxisMap x(AxisScale::linear, 0, 10, 0, 100), y(AxisScale::linear, 0, 10, 200, 0);
  // 5 (−1, +8): upper end 13 beyond the axis maximum → clipped at row 0, no cap.
  const ErrorBarPixels b = error_bar_pixels(x, y, 5, 5, 1, 8);
  EXPECT_DOUBLE_EQ(b.y_low, 120);
  EXPECT_TRUE(b.cap_low);
  EXPECT_DOUBLE_EQ(b.y_high, 0);
  EXPECT_FALSE(b.cap_high);
  // A point whose whole bar lies above the axis is not drawn; nor a y ≤ 0 on a log axis.
  EXPECT_FALSE(error_bar_pixels(x, y, 5, 20, 1, 1).visible);
  const AxisMap ylog(AxisScale::log10, 1e-3, 1, 200, 0);
  EXPECT_FALSE(error_bar_pixels(x, ylog, 5, 0.0, 0.1, 0.1).visible);
}

}  // namespace
}  // namespace stray::plot
