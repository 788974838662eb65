#include "sensor/band_scan.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/error.h"
#include "core/units.h"

namespace stray::sensor {

BandScanResult band_scan(const std::vector<Star>& catalog, const BandScanSettings& s) {
  if (!(s.band_width_rad > 0 && s.band_width_rad < kPi))
    throw_input_error("--band-deg: band width must be in (0, 180) deg (got {})", rad_to_deg(s.band_width_rad));
  if (!(s.step_rad > 0 && s.step_rad <= 2 * kPi))
    throw_input_error("--step-deg: step must be in (0, 360] deg (got {})", rad_to_deg(s.step_rad));
  if (!std::isfinite(s.v_max)) throw_input_error("--vmax: must be a finite magnitude");
  if (s.earth_altitude_m && !(*s.earth_altitude_m > 0))
    throw_input_error("--earth-altitude-km: altitude must be positive (got {} km)", *s.earth_altitude_m / 1e3);
  std::vector<Eigen::Vector3d> dirs;
  for (const auto& st : catalog)
    if (st.v_mag <= s.v_max)
      dirs.emplace_back(std::cos(st.dec_rad) * std::cos(st.ra_rad), std::cos(st.dec_rad) * std::sin(st.ra_rad), std::sin(st.dec_rad));
  BandScanResult r;
  r.stars_brighter = static_cast<int>(dirs.size());
  r.expected = r.stars_brighter * std::sin(s.band_width_rad / 2);
  const double sin_half = std::sin(s.band_width_rad / 2);
  const double ce = std::cos(kObliquityRad), se = std::sin(kObliquityRad);
  const Eigen::Vector3d ecliptic_north(0, -se, ce);
  double cos_earth = 2.0;  // cos of the Earth's angular radius; > 1: no blocking
  if (s.earth_altitude_m) {
    r.earth_radius_angle_rad = std::asin(s.earth_radius_m / (s.earth_radius_m + *s.earth_altitude_m));
    cos_earth = std::cos(r.earth_radius_angle_rad);
  }
  const int n = std::max(1, static_cast<int>(std::floor(2 * kPi / s.step_rad + 1e-9)));
  double sum = 0, sum2 = 0, vsum = 0;
  r.min = r.visible_min = 1 << 30;
  for (int i = 0; i < n; ++i) {
    const double lam = i * s.step_rad;
    const Eigen::Vector3d sun(std::cos(lam), std::sin(lam) * ce, std::sin(lam) * se);
    const Eigen::Vector3d earth = Eigen::AngleAxisd(s.earth_azimuth_rad, sun) * ecliptic_north;
    BandScanSample smp{lam, 0, 0};
    for (const auto& d : dirs) {
      if (std::abs(sun.dot(d)) > sin_half) continue;
      ++smp.stars;
      if (!(earth.dot(d) > cos_earth)) ++smp.visible;
    }
    r.samples.push_back(smp);
    r.histogram[smp.stars] += 1;
    r.min = std::min(r.min, smp.stars), r.max = std::max(r.max, smp.stars);
    r.visible_min = std::min(r.visible_min, smp.visible), r.visible_max = std::max(r.visible_max, smp.visible);
    sum += smp.stars, sum2 += double(smp.stars) * smp.stars, vsum += smp.visible;
  }
  r.mean = sum / n;
  r.stddev = n > 1 ? std::sqrt(std::max(0.0, (sum2 - n * r.mean * r.mean) / (n - 1))) : 0.0;
  r.visible_mean = vsum / n;
  return r;
}

}  // namespace stray::sensor
