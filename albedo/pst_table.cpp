#include "albedo/pst_table.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "core/checkpoint.h"
#include "core/error.h"
#include "geometry/input_limits.h"
#include "core/units.h"

namespace stray::albedo {
namespace {

std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string field;
  while (std::getline(ss, field, ',')) out.push_back(field);
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

double number(const std::string& path, int line_no, const std::string& column, const std::string& text) {
  const char* begin = text.c_str();
  char* end = nullptr;
  const double v = std::strtod(begin, &end);
  while (end && *end == ' ') ++end;
  if (end == begin || *end != '\0' || !std::isfinite(v))
    throw_input_error("{}: line {}: {}: '{}' is not a finite number", path, line_no, column, text);
  return v;
}

}  // namespace

PstTable PstTable::read_csv(const std::string& path) {
  note_input_file(path);
  std::ifstream in(path);
  if (!in) throw_input_error("{}: cannot open the PST file", path);
  std::string line;
  int line_no = 0;
  // Bounded (issue 18): a line of at most 64 KiB, at most kMaxPstRows rows (docs/cli.md "Size limits").
  constexpr std::size_t kMaxPstLine = 65536, kMaxPstRows = 10'000'000;
  if (!geometry::read_bounded_line(in, line, kMaxPstLine, path, 1)) throw_input_error("{}: line 1: empty PST file", path);
  ++line_no;
  while (!line.empty() && (line.back() == '\r' || line.back() == ' ')) line.pop_back();
  const auto header = split_csv(line);
  const std::vector<std::string> expected = {"theta_deg", "psi_deg", "pst", "pst_err"};
  if (header.size() < expected.size() || !std::equal(expected.begin(), expected.end(), header.begin()))
    throw_input_error("{}: line 1: the header must start with theta_deg,psi_deg,pst,pst_err (the CSV of stray pst)", path);
  std::vector<PstSample> samples;
  while (geometry::read_bounded_line(in, line, kMaxPstLine, path, static_cast<std::size_t>(line_no) + 1)) {
    ++line_no;
    while (!line.empty() && (line.back() == '\r' || line.back() == ' ')) line.pop_back();
    if (line.empty()) continue;
    if (samples.size() >= kMaxPstRows)
      throw_input_error("{}: line {}: more than {} PST rows (the limit of a PST file)", path, line_no, kMaxPstRows);
    const auto f = split_csv(line);
    if (f.size() != header.size())
      throw_input_error("{}: line {}: {} fields, the header has {}", path, line_no, f.size(), header.size());
    PstSample s;
    const double theta_deg = number(path, line_no, "theta_deg", f[0]);
    const double psi_deg = number(path, line_no, "psi_deg", f[1]);
    s.pst = number(path, line_no, "pst", f[2]);
    s.pst_err = number(path, line_no, "pst_err", f[3]);
    if (theta_deg < 0.0 || theta_deg > 180.0)
      throw_input_error("{}: line {}: theta_deg {} is outside 0..180", path, line_no, theta_deg);
    if (s.pst < 0.0) throw_input_error("{}: line {}: negative pst {}", path, line_no, s.pst);
    if (s.pst_err < 0.0) throw_input_error("{}: line {}: negative pst_err {}", path, line_no, s.pst_err);
    s.theta_rad = deg_to_rad(theta_deg);
    double psi = std::fmod(psi_deg, 360.0);
    if (psi < 0) psi += 360.0;
    s.psi_rad = deg_to_rad(psi);
    samples.push_back(s);
  }
  if (samples.empty()) throw_input_error("{}: line {}: the PST file has no samples", path, line_no);
  return PstTable(std::move(samples), path);
}

PstTable::PstTable(std::vector<PstSample> samples, std::string source)
    : samples_(std::move(samples)), source_(std::move(source)) {
  STRAY_CHECK(!samples_.empty());
  min_theta_ = kPi, max_theta_ = 0;
  for (std::size_t k = 0; k < samples_.size(); ++k) {
    const PstSample& s = samples_[k];
    min_theta_ = std::min(min_theta_, s.theta_rad);
    max_theta_ = std::max(max_theta_, s.theta_rad);
    auto it = std::find_if(groups_.begin(), groups_.end(),
                           [&](const Group& g) { return std::abs(g.psi_rad - s.psi_rad) < 1e-9; });
    if (it == groups_.end()) groups_.push_back({s.psi_rad, {k}});
    else it->index.push_back(k);
  }
  std::sort(groups_.begin(), groups_.end(), [](const Group& a, const Group& b) { return a.psi_rad < b.psi_rad; });
  for (Group& g : groups_) {
    std::sort(g.index.begin(), g.index.end(),
              [&](std::size_t a, std::size_t b) { return samples_[a].theta_rad < samples_[b].theta_rad; });
    for (std::size_t i = 1; i < g.index.size(); ++i)
      if (std::abs(samples_[g.index[i]].theta_rad - samples_[g.index[i - 1]].theta_rad) < 1e-12)
        throw_input_error("{}: two samples at theta_deg {} psi_deg {}", source_,
                          rad_to_deg(samples_[g.index[i]].theta_rad), rad_to_deg(g.psi_rad));
  }
}

double PstTable::at_group(const Group& g, double theta, std::vector<double>* grad, double w) const {
  const auto& idx = g.index;
  auto add = [&](std::size_t k, double d) {
    if (grad) (*grad)[k] += w * d;
  };
  if (theta <= samples_[idx.front()].theta_rad) {
    add(idx.front(), 1.0);
    return samples_[idx.front()].pst;
  }
  if (theta >= samples_[idx.back()].theta_rad) {
    add(idx.back(), 1.0);
    return samples_[idx.back()].pst;
  }
  const auto upper = std::upper_bound(idx.begin(), idx.end(), theta,
                                      [&](double t, std::size_t k) { return t < samples_[k].theta_rad; });
  const std::size_t k1 = *upper, k0 = *(upper - 1);
  const PstSample &a = samples_[k0], &b = samples_[k1];
  const double t = (theta - a.theta_rad) / (b.theta_rad - a.theta_rad);
  if (a.pst > 0.0 && b.pst > 0.0) {
    const double v = std::exp((1.0 - t) * std::log(a.pst) + t * std::log(b.pst));
    add(k0, (1.0 - t) * v / a.pst);
    add(k1, t * v / b.pst);
    return v;
  }
  add(k0, 1.0 - t);
  add(k1, t);
  return (1.0 - t) * a.pst + t * b.pst;
}

double PstTable::at(double theta_rad, double psi_rad, std::vector<double>* gradient, double weight) const {
  if (gradient && gradient->size() != samples_.size()) gradient->assign(samples_.size(), 0.0);
  if (groups_.size() == 1) return at_group(groups_[0], theta_rad, gradient, weight);
  double psi = std::fmod(psi_rad, 2 * kPi);
  if (psi < 0) psi += 2 * kPi;
  // Neighbouring sampled azimuths, periodic.
  std::size_t hi = 0;
  while (hi < groups_.size() && groups_[hi].psi_rad <= psi) ++hi;
  const Group& g1 = groups_[hi % groups_.size()];
  const Group& g0 = groups_[(hi + groups_.size() - 1) % groups_.size()];
  double span = g1.psi_rad - g0.psi_rad;
  double offset = psi - g0.psi_rad;
  if (span <= 0) span += 2 * kPi;
  if (offset < 0) offset += 2 * kPi;
  const double u = span > 0 ? offset / span : 0.0;
  const double v0 = at_group(g0, theta_rad, gradient, weight * (1.0 - u));
  const double v1 = at_group(g1, theta_rad, gradient, weight * u);
  return (1.0 - u) * v0 + u * v1;
}

double PstTable::error_of(const std::vector<double>& gradient) const {
  double var = 0.0;
  for (std::size_t k = 0; k < samples_.size() && k < gradient.size(); ++k)
    var += gradient[k] * gradient[k] * samples_[k].pst_err * samples_[k].pst_err;
  return std::sqrt(var);
}

PstConvolution convolve(const AlbedoSpectrum& spectrum, const PstTable& pst) {
  PstConvolution out;
  std::vector<double> gradient(pst.samples().size(), 0.0);
  for (int t = 0; t < spectrum.theta_bins; ++t) {
    const double theta = spectrum.theta_centre_rad(t);
    for (int p = 0; p < spectrum.psi_bins; ++p) {
      const double en = spectrum.normal_w_m2[spectrum.index(t, p)];
      if (en == 0.0) continue;
      out.irradiance_w_m2 += en * pst.at(theta, spectrum.psi_centre_rad(p), &gradient, en);
      if (theta < pst.min_theta_rad() || theta > pst.max_theta_rad()) out.normal_outside_range_w_m2 += en;
    }
  }
  out.error_w_m2 = pst.error_of(gradient);
  return out;
}

PstConvolution sun_through_pst(const AlbedoScene& scene, const PstTable& pst) {
  PstConvolution out;
  const SunView sun = sun_view(scene);
  if (sun.blocked_by_earth || !sun.in_front) return out;
  std::vector<double> gradient(pst.samples().size(), 0.0);
  out.irradiance_w_m2 = scene.solar_irradiance_w_m2 * pst.at(sun.off_axis_rad, sun.psi_rad, &gradient,
                                                             scene.solar_irradiance_w_m2);
  out.error_w_m2 = pst.error_of(gradient);
  if (sun.off_axis_rad < pst.min_theta_rad() || sun.off_axis_rad > pst.max_theta_rad())
    out.normal_outside_range_w_m2 = scene.solar_irradiance_w_m2;
  return out;
}

}  // namespace stray::albedo
