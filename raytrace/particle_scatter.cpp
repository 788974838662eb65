#include "raytrace/particle_scatter.h"

#include <cmath>
#include <vector>

#include "core/error.h"
#include "core/units.h"

namespace stray::raytrace {
namespace {

constexpr double kSlope = 0.926;
constexpr double kMinSizeUm = 1.0;
constexpr double kMaxSizeUm = 1e5;   // N·x² is below 1e-13 of its peak beyond this
constexpr int kSizeSteps = 4000;     // in ln x

// −dN/d ln x per 0.1 m² at CL = 1 (the shape; any level multiplies it by 10^(0.926 log10² CL)).
double size_density_ln(double x_um) {
  const double l = std::log10(x_um);
  return std::pow(10.0, -kSlope * l * l) * 2 * kSlope * l;
}

double airy(double v) {
  if (v < 1e-8) return 1.0;
  if (v > 30.0) return 4.0 / (kPi * v * v * v);
  const double j = 2 * std::cyl_bessel_j(1.0, v) / v;
  return j * j;
}

}  // namespace

double cc1246_count_per_m2(double x_um, double level) {
  const double l = std::log10(x_um), c = std::log10(level);
  return std::pow(10.0, -kSlope * (l * l - c * c)) / 0.1;
}

double covered_fraction(double level) {
  STRAY_CHECK(level >= 1.0);
  const double c = std::log10(level);
  const double a = std::log(kMinSizeUm), b = std::log(kMaxSizeUm);
  const double h = (b - a) / kSizeSteps;
  double sum = 0.0;  // midpoint rule in ln x (the integrand is smooth and vanishes at the top)
  for (int i = 0; i < kSizeSteps; ++i) {
    const double x = std::exp(a + (i + 0.5) * h);
    const double d_um = x * 1e-6;
    sum += size_density_ln(x) * kPi * d_um * d_um / 4 * h;
  }
  return sum * std::pow(10.0, kSlope * c * c) / 0.1;
}

RadialLobe particle_diffraction_lobe(double wavelength_m) {
  STRAY_CHECK(wavelength_m > 0);
  const double k = 2 * kPi / wavelength_m;
  const double a = std::log(kMinSizeUm), b = std::log(kMaxSizeUm);
  constexpr int kSteps = 600;
  const double h = (b - a) / kSteps;
  std::vector<double> radius_m(kSteps), weight(kSteps);  // weight: (πa²)²/λ² · density
  double area = 0.0;
  for (int i = 0; i < kSteps; ++i) {
    const double x = std::exp(a + (i + 0.5) * h);
    const double ra = 0.5 * x * 1e-6;
    const double dens = size_density_ln(x) * h;
    radius_m[static_cast<std::size_t>(i)] = ra;
    weight[static_cast<std::size_t>(i)] = dens * (kPi * ra * ra) * (kPi * ra * ra) / (wavelength_m * wavelength_m);
    area += dens * kPi * ra * ra;
  }
  // The largest particles that matter (weight ~1e-6 of the area's peak) set the narrowest lobe.
  const double r_min = 0.01 / (k * 0.5 * 3000e-6);
  return RadialLobe::from_function(
      [&](double r) {
        double g = 0.0;
        for (int i = 0; i < kSteps; ++i) g += weight[static_cast<std::size_t>(i)] * airy(k * radius_m[static_cast<std::size_t>(i)] * r);
        return g / area;
      },
      r_min, 100);
}

}  // namespace stray::raytrace
