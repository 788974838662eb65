#include "plot/axis.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "core/error.h"

namespace stray::plot {
namespace {

// Decimals needed to print multiples of `step` exactly (step = 0.25 → 2).
int decimals_for(double step) {
  for (int d = 0; d < 12; ++d) {
    const double s = step * decade(d);
    if (std::abs(s - std::round(s)) < 1e-6 * std::max(1.0, s)) return d;
  }
  return 12;
}

std::string decade_label(int k) { return fmt::format("10^{{{}}}", k); }

// m × 10^k rounded once (a division for negative k), so 5 × 10^-3 == 0.005 exactly.
double times_decade(double m, int k) { return k >= 0 ? m * decade(k) : m / decade(-k); }

}  // namespace

double decade(int k) {
  double p = 1.0;
  for (int i = 0; i < std::abs(k); ++i) p *= 10.0;  // exact for |k| ≤ 22
  return k >= 0 ? p : 1.0 / p;
}

double nice_step(double span, int target_intervals) {
  STRAY_CHECK(span > 0 && std::isfinite(span) && target_intervals > 0);
  const double raw = span / target_intervals;
  const int k = static_cast<int>(std::floor(std::log10(raw)));
  for (int kk = k - 1; kk <= k + 1; ++kk)
    for (double m : {1.0, 2.0, 5.0}) {
      const double step = times_decade(m, kk);
      if (span / step <= target_intervals * (1 + 1e-9)) return step;
    }
  return decade(k + 2);
}

TickSet linear_ticks(double lo, double hi, int target_intervals, std::optional<double> step_opt) {
  STRAY_CHECK(hi > lo);
  const double step = step_opt.value_or(nice_step(hi - lo, target_intervals));
  STRAY_CHECK(step > 0);
  TickSet set;
  const double first = std::ceil(lo / step - 1e-9), last = std::floor(hi / step + 1e-9);
  double max_abs = 0;
  for (double i = first; i <= last; i += 1) max_abs = std::max(max_abs, std::abs(i * step));
  if (max_abs > 0) {
    const int e = static_cast<int>(std::floor(std::log10(max_abs)));
    if (e >= 5 || e <= -4) set.label_exponent = e;
  }
  const double unit = decade(set.label_exponent);
  const int decimals = decimals_for(step / unit);
  // Minor ticks: 5 per interval for 1 and 5 steps, 4 for 2 steps.
  const double mantissa = step / decade(static_cast<int>(std::floor(std::log10(step) + 1e-9)));
  const int minors = std::abs(mantissa - 2.0) < 1e-6 ? 4 : 5;
  for (double i = first - 1; i <= last; i += 1) {
    const double v = std::abs(i * step) < 1e-12 * step ? 0.0 : i * step;
    if (i >= first) set.ticks.push_back({v, true, fmt::format("{:.{}f}", v / unit, decimals)});
    for (int m = 1; m < minors; ++m) {
      const double mv = v + m * step / minors;
      if (mv >= lo - 1e-9 * step && mv <= hi + 1e-9 * step) set.ticks.push_back({mv, false, ""});
    }
  }
  for (auto& t : set.ticks)
    if (t.label == "-0") t.label = "0";
  return set;
}

TickSet log_ticks(double lo, double hi) {
  STRAY_CHECK(lo > 0 && hi > lo);
  TickSet set;
  const int klo = static_cast<int>(std::floor(std::log10(lo) + 1e-9));
  const int khi = static_cast<int>(std::ceil(std::log10(hi) - 1e-9));
  const int decades = khi - klo;
  auto inside = [&](double v) { return v >= lo * (1 - 1e-9) && v <= hi * (1 + 1e-9); };

  if (decades <= 1 || (hi / lo < 30 && decades == 2)) {
    // Less than about a decade: label 1, 2, 5 × 10^k if that gives three labels, else linear steps.
    std::vector<Tick> labelled;
    for (int k = klo; k <= khi; ++k)
      for (double m : {1.0, 2.0, 5.0})
        if (inside(times_decade(m, k)))
          labelled.push_back({times_decade(m, k), true, format_value(times_decade(m, k))});
    if (labelled.size() < 3) {
      labelled.clear();
      for (const Tick& t : linear_ticks(lo, hi, 4).ticks)
        if (t.major && t.value > 0) labelled.push_back({t.value, true, format_value(t.value)});
    }
    set.ticks = labelled;
    for (int k = klo; k <= khi; ++k)
      for (int m = 1; m <= 9; ++m) {
        const double v = times_decade(m, k);
        const bool taken = std::any_of(labelled.begin(), labelled.end(),
                                       [&](const Tick& t) { return std::abs(t.value - v) < 1e-9 * v; });
        if (inside(v) && !taken) set.ticks.push_back({v, false, ""});
      }
    return set;
  }

  const int every = decades > 10 ? static_cast<int>(std::ceil(decades / 8.0)) : 1;
  for (int k = klo; k <= khi; ++k) {
    const double v = decade(k);
    const bool major = (k % every + every) % every == 0;
    if (inside(v)) set.ticks.push_back({v, major, major ? decade_label(k) : ""});
    if (every == 1 && decades <= 7)
      for (int m = 2; m <= 9; ++m)
        if (inside(times_decade(m, k))) set.ticks.push_back({times_decade(m, k), false, ""});
  }
  return set;
}

TickSet axis_ticks(AxisScale scale, double lo, double hi, int target_intervals, std::optional<double> step) {
  return scale == AxisScale::log10 ? log_ticks(lo, hi) : linear_ticks(lo, hi, target_intervals, step);
}

Range autoscale(AxisScale scale, double lo, double hi, int target_intervals) {
  STRAY_CHECK(std::isfinite(lo) && std::isfinite(hi) && hi >= lo);
  if (scale == AxisScale::log10) {
    STRAY_CHECK(lo > 0);
    int klo = static_cast<int>(std::floor(std::log10(lo) + 1e-9));
    int khi = static_cast<int>(std::ceil(std::log10(hi) - 1e-9));
    if (khi <= klo) khi = klo + 1;
    return {decade(klo), decade(khi)};
  }
  if (hi == lo) {
    const double half = lo == 0 ? 1.0 : 0.1 * std::abs(lo);
    lo -= half;
    hi += half;
  }
  const double step = nice_step(hi - lo, target_intervals);
  return {std::floor(lo / step + 1e-9) * step, std::ceil(hi / step - 1e-9) * step};
}

std::string format_value(double v, int significant) {
  if (v == 0) return "0";
  if (!std::isfinite(v)) return fmt::format("{}", v);
  int e = static_cast<int>(std::floor(std::log10(std::abs(v))));
  double mant = v / decade(e);
  const double round_to = decade(significant - 1);
  mant = std::round(mant * round_to) / round_to;
  if (std::abs(mant) >= 10) {
    mant /= 10;
    ++e;
  }
  auto trimmed = [](std::string s) {
    if (s.find('.') != std::string::npos) {
      while (!s.empty() && s.back() == '0') s.pop_back();
      if (!s.empty() && s.back() == '.') s.pop_back();
    }
    return s;
  };
  if (e >= -3 && e < 5) {
    const int decimals = std::max(0, significant - 1 - e);
    return trimmed(fmt::format("{:.{}f}", mant * decade(e), decimals));
  }
  const std::string m = trimmed(fmt::format("{:.{}f}", mant, significant - 1));
  if (m == "1") return decade_label(e);
  if (m == "-1") return fmt::format("-{}", decade_label(e));
  return fmt::format("{}x{}", m, decade_label(e));
}

AxisMap::AxisMap(AxisScale scale, double lo, double hi, double p_lo, double p_hi)
    : scale_(scale), lo_(lo), hi_(hi), p_lo_(p_lo), p_hi_(p_hi) {
  STRAY_CHECK(hi > lo);
  STRAY_CHECK(scale != AxisScale::log10 || lo > 0);
}

double AxisMap::transform(double v) const {
  if (scale_ == AxisScale::linear) return v;
  return v > 0 ? std::log10(v) : -std::numeric_limits<double>::infinity();
}

double AxisMap::to_pixel(double value) const {
  const double t = transform(value), t0 = transform(lo_), t1 = transform(hi_);
  if (std::isinf(t)) return t < 0 ? (p_hi_ > p_lo_ ? -1 : 1) * std::numeric_limits<double>::infinity()
                                  : std::numeric_limits<double>::quiet_NaN();
  return p_lo_ + (t - t0) / (t1 - t0) * (p_hi_ - p_lo_);
}

double AxisMap::from_pixel(double pixel) const {
  const double t0 = transform(lo_), t1 = transform(hi_);
  const double t = t0 + (pixel - p_lo_) / (p_hi_ - p_lo_) * (t1 - t0);
  return scale_ == AxisScale::linear ? t : std::pow(10.0, t);
}

bool AxisMap::contains(double value) const {
  const double tol = 1e-9 * (scale_ == AxisScale::linear ? (hi_ - lo_) : 0.0);
  if (scale_ == AxisScale::log10) return value >= lo_ * (1 - 1e-12) && value <= hi_ * (1 + 1e-12);
  return value >= lo_ - tol && value <= hi_ + tol;
}

ErrorBarPixels error_bar_pixels(const AxisMap& xmap, const AxisMap& ymap, double x, double y, double err_lo,
                                double err_hi) {
  ErrorBarPixels bar;
  bar.x = xmap.to_pixel(x);
  const bool log = ymap.scale() == AxisScale::log10;
  if (!std::isfinite(x) || !std::isfinite(y) || (log && y <= 0) || !xmap.contains(x)) {
    bar.visible = false;
    return bar;
  }
  bar.y = ymap.to_pixel(y);
  const double low = y - std::max(0.0, err_lo), high = y + std::max(0.0, err_hi);
  if (high < ymap.lo() || low > ymap.hi()) {
    bar.visible = false;
    return bar;
  }
  if ((log && low <= 0) || low < ymap.lo()) {
    bar.y_low = ymap.pixel_lo();
    bar.cap_low = false;
  } else {
    bar.y_low = ymap.to_pixel(low);
  }
  if (high > ymap.hi()) {
    bar.y_high = ymap.pixel_hi();
    bar.cap_high = false;
  } else {
    bar.y_high = ymap.to_pixel(high);
  }
  return bar;
}

}  // namespace stray::plot
