#include "plot/text.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <utility>
#include <vector>

#include <opencv2/imgproc.hpp>

namespace stray::plot {
namespace {

constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;
constexpr double kScriptScale = 0.68;  // superscript/subscript size relative to the text

// A piece of text on one baseline level: 0 normal, +1 superscript, -1 subscript.
struct Run {
  std::string text;
  int level = 0;
  bool ring = false;  // a degree sign
};

// UTF-8 sequences the Hershey font cannot draw, mapped to ASCII (or to a ring / superscript).
struct Translation {
  std::string_view utf8;
  std::string_view ascii;
  int level;
  bool ring;
};
constexpr std::array<Translation, 30> kTranslations{{
    {"°", "", 1, true},        {"²", "2", 1, false},     {"³", "3", 1, false},
    {"×", "x", 0, false},      {"·", ".", 0, false},     {"−", "-", 0, false},
    {"±", "+/-", 0, false},    {"≤", "<=", 0, false},    {"≥", ">=", 0, false},
    {"µ", "u", 0, false},      {"μ", "u", 0, false},     {"θ", "theta", 0, false},
    {"ψ", "psi", 0, false},    {"φ", "phi", 0, false},   {"Φ", "Phi", 0, false},
    {"η", "eta", 0, false},    {"σ", "sigma", 0, false}, {"ξ", "xi", 0, false},
    {"ω", "omega", 0, false},  {"Δ", "D", 0, false},     {"α", "alpha", 0, false},
    {"β", "beta", 0, false},   {"λ", "lambda", 0, false}, {"ρ", "rho", 0, false},
    {"Ω", "Omega", 0, false},  {"δ", "delta", 0, false}, {"π", "pi", 0, false},
    {"′", "'", 0, false},      {"–", "-", 0, false},     {"—", "-", 0, false},
}};

void append(std::vector<Run>& runs, std::string_view text, int level, bool ring = false) {
  if (ring) {
    runs.push_back({"", level, true});
    return;
  }
  if (text.empty()) return;
  if (!runs.empty() && runs.back().level == level && !runs.back().ring)
    runs.back().text.append(text);
  else
    runs.push_back({std::string(text), level, false});
}

std::vector<Run> parse(std::string_view s) {
  std::vector<Run> runs;
  int level = 0;
  std::vector<int> stack;  // levels to return to at each closing brace
  for (std::size_t i = 0; i < s.size();) {
    const char c = s[i];
    if ((c == '^' || c == '_') && i + 1 < s.size() && s[i + 1] == '{') {
      stack.push_back(level);
      level = c == '^' ? 1 : -1;
      i += 2;
      continue;
    }
    if (c == '}' && !stack.empty()) {
      level = stack.back();
      stack.pop_back();
      ++i;
      continue;
    }
    if (static_cast<unsigned char>(c) < 0x80) {
      append(runs, s.substr(i, 1), level);
      ++i;
      continue;
    }
    bool matched = false;
    for (const auto& t : kTranslations) {
      if (s.substr(i, t.utf8.size()) == t.utf8) {
        append(runs, t.ascii, std::max(level, t.level == 1 ? 1 : level), t.ring);
        i += t.utf8.size();
        matched = true;
        break;
      }
    }
    if (!matched) {  // skip the whole unknown code point, show '?'
      std::size_t n = 1;
      while (i + n < s.size() && (static_cast<unsigned char>(s[i + n]) & 0xC0) == 0x80) ++n;
      append(runs, "?", level);
      i += n;
    }
  }
  return runs;
}

double run_scale(const Run& r, const TextStyle& style) {
  return r.level == 0 ? style.scale : style.scale * kScriptScale;
}

// Cap height of the normal-size font, which sets the script raise/lower offsets.
double cap_height(const TextStyle& style) {
  int base = 0;
  return cv::getTextSize("H", kFont, style.scale, style.thickness, &base).height;
}

double run_raise(const Run& r, const TextStyle& style) {
  if (r.level > 0) return 0.55 * cap_height(style);
  if (r.level < 0) return -0.3 * cap_height(style);
  return 0.0;
}

struct PlacedRun {
  Run run;
  double x = 0, width = 0, ascent = 0, descent = 0;
};

std::vector<PlacedRun> layout(std::string_view text, const TextStyle& style, TextExtent& extent) {
  std::vector<PlacedRun> placed;
  double x = 0;
  extent = {};
  const double cap = cap_height(style);
  for (const Run& r : parse(text)) {
    PlacedRun p{r, x};
    const double raise = run_raise(r, style);
    if (r.ring) {
      const double d = 0.42 * cap;
      p.width = d + 0.25 * cap;
      p.ascent = 0.55 * cap + d;  // ring sits near the cap line whatever the level
      p.descent = 0;
    } else {
      int base = 0;
      const cv::Size sz = cv::getTextSize(r.text, kFont, run_scale(r, style), style.thickness, &base);
      p.width = sz.width;
      p.ascent = sz.height + raise;
      p.descent = std::max(0.0, base - raise);
    }
    x += p.width;
    extent.ascent = std::max(extent.ascent, p.ascent);
    extent.descent = std::max(extent.descent, p.descent);
    placed.push_back(std::move(p));
  }
  extent.width = x;
  return placed;
}

cv::Point2d origin_for(const TextExtent& e, cv::Point2d at, HAlign h, VAlign v) {
  double x = at.x, y = at.y;
  if (h == HAlign::centre) x -= e.width / 2;
  if (h == HAlign::right) x -= e.width;
  switch (v) {
    case VAlign::top: y += e.ascent; break;
    case VAlign::middle: y += (e.ascent - e.descent) / 2; break;
    case VAlign::baseline: break;
    case VAlign::bottom: y -= e.descent; break;
  }
  return {x, y};
}

// Draw the runs with their baseline starting at `origin` into `image` in `colour`.
void draw_runs(cv::Mat& image, const std::vector<PlacedRun>& runs, cv::Point2d origin,
               const TextStyle& style, const cv::Scalar& colour) {
  const double cap = cap_height(style);
  for (const PlacedRun& p : runs) {
    if (p.run.ring) {
      const double d = 0.42 * cap;
      const cv::Point2d c(origin.x + p.x + 0.1 * cap + d / 2, origin.y - 0.55 * cap - d / 2);
      constexpr int kShift = 4;
      cv::circle(image, cv::Point(cvRound(c.x * 16), cvRound(c.y * 16)), cvRound(d / 2 * 16), colour,
                 std::max(1, style.thickness), cv::LINE_AA, kShift);
      continue;
    }
    const cv::Point org(cvRound(origin.x + p.x), cvRound(origin.y - run_raise(p.run, style)));
    cv::putText(image, p.run.text, org, kFont, run_scale(p.run, style), colour, style.thickness, cv::LINE_AA);
  }
}

}  // namespace

TextExtent measure_text(std::string_view text, const TextStyle& style) {
  TextExtent e;
  layout(text, style, e);
  return e;
}

cv::Rect draw_text(cv::Mat& image, std::string_view text, cv::Point2d at, const TextStyle& style, HAlign h,
                   VAlign v) {
  TextExtent e;
  const auto runs = layout(text, style, e);
  const cv::Point2d o = origin_for(e, at, h, v);
  draw_runs(image, runs, o, style, style.colour);
  return cv::Rect(cvFloor(o.x), cvFloor(o.y - e.ascent), cvCeil(e.width) + 1, cvCeil(e.height()) + 1);
}

cv::Rect draw_text_vertical(cv::Mat& image, std::string_view text, cv::Point2d centre, const TextStyle& style) {
  TextExtent e;
  const auto runs = layout(text, style, e);
  const int pad = 2;
  cv::Mat mask = cv::Mat::zeros(cvCeil(e.height()) + 2 * pad, cvCeil(e.width) + 2 * pad, CV_8UC1);
  draw_runs(mask, runs, {double(pad), pad + e.ascent}, style, cv::Scalar(255));
  cv::Mat rotated;
  cv::rotate(mask, rotated, cv::ROTATE_90_COUNTERCLOCKWISE);
  const cv::Rect target(cvRound(centre.x - rotated.cols / 2.0), cvRound(centre.y - rotated.rows / 2.0),
                        rotated.cols, rotated.rows);
  const cv::Rect clipped = target & cv::Rect(0, 0, image.cols, image.rows);
  if (clipped.empty()) return clipped;
  cv::Mat alpha;
  rotated(clipped - target.tl()).convertTo(alpha, CV_32F, 1.0 / 255);
  cv::Mat roi = image(clipped), roi_f;
  roi.convertTo(roi_f, CV_32FC3);
  cv::Mat colour_f(roi.size(), CV_32FC3, style.colour);
  cv::Mat alpha3;
  cv::merge(std::vector<cv::Mat>{alpha, alpha, alpha}, alpha3);
  cv::Mat blended = roi_f.mul(cv::Scalar::all(1.0) - alpha3) + colour_f.mul(alpha3);
  blended.convertTo(roi, CV_8UC3);
  return clipped;
}

void blend_rect(cv::Mat& image, const cv::Rect& rect, const cv::Scalar& colour, double alpha) {
  const cv::Rect r = rect & cv::Rect(0, 0, image.cols, image.rows);
  if (r.empty()) return;
  cv::Mat roi = image(r);
  cv::Mat fill(roi.size(), roi.type(), colour);
  cv::addWeighted(fill, alpha, roi, 1.0 - alpha, 0.0, roi);
}

}  // namespace stray::plot
