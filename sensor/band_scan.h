#pragma once
// Stars per revolution over a year (docs/model.md §4): the spin axis points at the Sun, the optical
// axis is at Φ = 90° to it, so each revolution sweeps the band |asin(ŝ·d)| ≤ η/2 around the great
// circle perpendicular to the Sun direction ŝ. The Sun moves along the ecliptic (obliquity
// ε = 23.4393°): ŝ = (cos λ, sin λ cos ε, sin λ sin ε) in equatorial coordinates, λ sampled in
// steps over a year. For each λ: the number of catalogue stars with V ≤ V_max in the band, and
// optionally the number left visible when the Earth disk (angular radius asin(R/(R+H))) hides
// part of the band, its centre taken in the band plane towards the ecliptic north pole (which is
// always perpendicular to the Sun line) turned by a chosen azimuth about the spin axis.
#include <map>
#include <optional>
#include <vector>

#include "sensor/star_catalog.h"

namespace stray::sensor {

inline constexpr double kObliquityRad = 23.4393 * 3.14159265358979323846 / 180.0;

struct BandScanSettings {
  double v_max = 3.5;
  double band_width_rad = 0.0;    // η
  double step_rad = 0.0;          // ecliptic-longitude step
  std::optional<double> earth_altitude_m;  // Earth blocking when set
  double earth_radius_m = 6378.3e3;
  double earth_azimuth_rad = 0.0;  // about the spin axis, from ecliptic north
};

struct BandScanSample {
  double sun_longitude_rad = 0.0;
  int stars = 0;
  int visible = 0;  // stars not hidden by the Earth (= stars without Earth blocking)
};

struct BandScanResult {
  int stars_brighter = 0;  // m: catalogue stars with V ≤ V_max
  double expected = 0.0;   // m·sin(η/2)
  int min = 0, max = 0;
  double mean = 0.0, stddev = 0.0;
  int visible_min = 0, visible_max = 0;
  double visible_mean = 0.0;
  double earth_radius_angle_rad = 0.0;
  std::map<int, int> histogram;  // stars per revolution → samples
  std::vector<BandScanSample> samples;
};

BandScanResult band_scan(const std::vector<Star>& catalog, const BandScanSettings& settings);

}  // namespace stray::sensor
