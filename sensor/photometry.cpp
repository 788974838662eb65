#include "sensor/photometry.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"

namespace stray::sensor {

double irradiance_from_magnitude(double m, double m_ref, double e_ref) { return e_ref * std::pow(10.0, -0.4 * (m - m_ref)); }

double magnitude_from_irradiance(double e, double m_ref, double e_ref) { return m_ref - 2.5 * std::log10(e / e_ref); }

double planck_radiance(double lambda, double t) {
  constexpr double h = 6.62607015e-34, c = 299792458.0, k = 1.380649e-23;
  return 2 * h * c * c / std::pow(lambda, 5) / std::expm1(h * c / (lambda * k * t));
}

const std::vector<SpectralClass>& spectral_classes() {
  static const std::vector<SpectralClass> classes{
      {"B0", 30000}, {"B5", 15200}, {"A0", 9520}, {"A5", 8200}, {"F0", 7200}, {"F5", 6440}, {"G0", 6030},
      {"G5", 5770},  {"K0", 5250},  {"K5", 4350}, {"M0", 3850}, {"M5", 3240}};
  return classes;
}

double spectral_class_temperature_k(const std::string& name) {
  for (const auto& c : spectral_classes())
    if (name == c.name) return c.temperature_k;
  throw_input_error("unknown spectral class '{}' (known: B0 B5 A0 A5 F0 F5 G0 G5 K0 K5 M0 M5)", name);
}

const std::vector<double>& Spectrum::grid_m() {
  static const std::vector<double> grid = [] {
    std::vector<double> g;
    for (int nm = 300; nm <= 900; ++nm) g.push_back(nm * 1e-9);
    return g;
  }();
  return grid;
}

Spectrum Spectrum::from_function(const std::function<double(double)>& f) {
  Spectrum s;
  for (std::size_t i = 0; i < grid_m().size(); ++i) s.values_[i] = f(grid_m()[i]);
  return s;
}

Spectrum Spectrum::from_table_nm(const std::vector<double>& wl, const std::vector<double>& v) {
  STRAY_CHECK(wl.size() == v.size() && wl.size() >= 2);
  return from_function([&](double lambda) {
    const double nm = lambda * 1e9;
    if (nm < wl.front() || nm > wl.back()) return 0.0;
    const auto it = std::upper_bound(wl.begin(), wl.end(), nm);
    if (it == wl.end()) return v.back();
    const auto i = static_cast<std::size_t>(it - wl.begin());
    const double t = (nm - wl[i - 1]) / (wl[i] - wl[i - 1]);
    return v[i - 1] + t * (v[i] - v[i - 1]);
  });
}

Spectrum Spectrum::black_body(double t) {
  return from_function([t](double lambda) { return planck_radiance(lambda, t); });
}

Spectrum Spectrum::constant(double value) {
  return from_function([value](double) { return value; });
}

Spectrum Spectrum::operator*(const Spectrum& o) const {
  Spectrum s;
  for (std::size_t i = 0; i < values_.size(); ++i) s.values_[i] = values_[i] * o.values_[i];
  return s;
}

double Spectrum::integral() const {
  const auto& g = grid_m();
  double sum = 0.0;
  for (std::size_t i = 0; i + 1 < g.size(); ++i) sum += 0.5 * (values_[i] + values_[i + 1]) * (g[i + 1] - g[i]);
  return sum;
}

double Spectrum::max() const { return *std::max_element(values_.begin(), values_.end()); }

Spectrum photopic_v() {
  // CIE 1924 V(λ), 380–780 nm, 5 nm steps.
  static const std::vector<double> v{
      0.000039, 0.000064, 0.000120, 0.000217, 0.000396, 0.000640, 0.001210, 0.002180, 0.004000, 0.007300,
      0.011600, 0.016840, 0.023000, 0.029800, 0.038000, 0.048000, 0.060000, 0.073900, 0.090980, 0.112600,
      0.139020, 0.169300, 0.208020, 0.258600, 0.323000, 0.407300, 0.503000, 0.608200, 0.710000, 0.793200,
      0.862000, 0.914850, 0.954000, 0.980300, 0.994950, 1.000000, 0.995000, 0.978600, 0.952000, 0.915400,
      0.870000, 0.816300, 0.757000, 0.694900, 0.631000, 0.566800, 0.503000, 0.441200, 0.381000, 0.321000,
      0.265000, 0.217000, 0.175000, 0.138200, 0.107000, 0.081600, 0.061000, 0.044580, 0.032000, 0.023200,
      0.017000, 0.011920, 0.008210, 0.005723, 0.004102, 0.002929, 0.002091, 0.001484, 0.001047, 0.000740,
      0.000520, 0.000361, 0.000249, 0.000172, 0.000120, 0.000085, 0.000060, 0.000042, 0.000030, 0.000021,
      0.000015};
  std::vector<double> wl;
  for (int nm = 380; nm <= 780; nm += 5) wl.push_back(nm);
  return Spectrum::from_table_nm(wl, v);
}

Spectrum s20_photocathode() {
  // Typical S-20 relative radiant sensitivity (see the header for the source and its accuracy).
  static const std::vector<double> wl{300, 320, 340, 360, 380, 400, 420, 440, 460, 480, 500, 520, 540, 560, 580,
                                      600, 620, 640, 660, 680, 700, 720, 740, 760, 780, 800, 820, 840, 860};
  static const std::vector<double> v{0.55, 0.70, 0.82, 0.90, 0.96, 0.99, 1.00, 0.98, 0.93, 0.86, 0.78, 0.70, 0.62, 0.55, 0.48,
                                     0.42, 0.35, 0.29, 0.23, 0.18, 0.135, 0.10, 0.07, 0.045, 0.028, 0.015, 0.007, 0.003, 0.0};
  return Spectrum::from_table_nm(wl, v);
}

Spectrum eye_matched_filter(const Spectrum& eye, const Spectrum& optics, const Spectrum& pm) {
  std::vector<double> raw(Spectrum::grid_m().size());
  for (std::size_t i = 0; i < raw.size(); ++i) {
    const double d = optics[i] * pm[i];
    raw[i] = d > 0 ? eye[i] / d : 0.0;
  }
  const double peak = *std::max_element(raw.begin(), raw.end());
  STRAY_CHECK(peak > 0);
  std::size_t i = 0;
  return Spectrum::from_function([&](double) { return raw[i++] / peak; });
}

double colour_ratio(const Spectrum& wi, const Spectrum& wj, const Spectrum& rs, const Spectrum& re) {
  return ((wj * rs).integral() / (wi * rs).integral()) * ((wi * re).integral() / (wj * re).integral());
}

double luminous_factor(const Spectrum& star, double lo, double hi) {
  // Trapezoid over the grid segments inside [lo, hi].
  const auto& g = Spectrum::grid_m();
  const Spectrum v = photopic_v();
  const double eps = 1e-13;
  double num = 0, den = 0;
  for (std::size_t i = 0; i + 1 < g.size(); ++i) {
    if (g[i] < lo - eps || g[i + 1] > hi + eps) continue;
    const double h = g[i + 1] - g[i];
    num += 0.5 * h * (star[i] * v[i] + star[i + 1] * v[i + 1]);
    den += 0.5 * h * (star[i] + star[i + 1]);
  }
  if (!(den > 0)) throw_input_error("luminous factor: empty band [{} nm, {} nm]", lo * 1e9, hi * 1e9);
  return num / den;
}

}  // namespace stray::sensor
