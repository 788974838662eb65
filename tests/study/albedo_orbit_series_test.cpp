// The outputs of an orbit sweep (study/albedo_orbit_series.h): the summary is the mean of the
// entrance irradiance over the samples, the maxima of the per-sample maxima, and the fraction of
// eclipsed samples; the CSV has a header naming the Sun column for the attitude and the receiver
// columns only for the PST curves given, then one row per sample.
#include "study/albedo_orbit_series.h"

#include <gtest/gtest.h>

#include <sstream>
#include <string>
#include <vector>

#include "core/units.h"

namespace stray::study {
namespace {

std::vector<albedo::OrbitSample> two_samples() {
  albedo::OrbitSample a, b;
  a.time_s = 0;
  a.entrance_w_m2 = 2.0, a.entrance_max_w_m2 = 3.0, a.exit_max_w_m2 = 1e-8, a.focal_max_w_m2 = 4e-9;
  b.time_s = 60;
  b.arg_latitude_rad = deg_to_rad(90);
  b.eclipse = true;
  b.entrance_w_m2 = 4.0, b.entrance_max_w_m2 = 5.0, b.exit_max_w_m2 = 2e-8, b.focal_max_w_m2 = 1e-9;
  return {a, b};
}

TEST(AlbedoOrbitSeries, SummaryMeanMaximaAndEclipseFraction) {
  const OrbitSummary s = summarize_orbit(two_samples());
  EXPECT_DOUBLE_EQ(s.entrance_mean_w_m2, 3.0);
  EXPECT_DOUBLE_EQ(s.entrance_max_w_m2, 5.0);
  EXPECT_DOUBLE_EQ(s.exit_max_w_m2, 2e-8);
  EXPECT_DOUBLE_EQ(s.focal_max_w_m2, 4e-9);
  EXPECT_EQ(s.eclipsed_samples, 1);
  EXPECT_DOUBLE_EQ(s.eclipse_fraction, 0.5);
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

TEST(AlbedoOrbitSeries, CsvColumnsFollowAttitudeAndReceivers) {
  std::ostringstream plain, spin_exit;
  write_orbit_series_csv(plain, two_samples(), {});
  write_orbit_series_csv(spin_exit, two_samples(), {true, true, false});
  const auto p = lines_of(plain.str()), s = lines_of(spin_exit.str());
  ASSERT_EQ(p.size(), 3u);
  ASSERT_EQ(s.size(), 3u);
  EXPECT_EQ(p[0],
            "time_s,arg_latitude_deg,subsat_lat_deg,subsat_lon_deg,sun_off_axis_deg,eclipse,"
            "entrance_irradiance_w_m2,entrance_irradiance_max_w_m2");
  EXPECT_EQ(p[2], "60.000,90.0000,0.0000,0.0000,0.0000,1,4,5");
  EXPECT_NE(s[0].find(",spin_cone_deg,"), std::string::npos);
  EXPECT_NE(s[0].find(",exit_irradiance_w_m2,"), std::string::npos);
  EXPECT_EQ(s[0].find("focal"), std::string::npos);
  EXPECT_EQ(s[1], "0.000,0.0000,0.0000,0.0000,0.0000,0,2,3,0,1e-08,0,0");
}

}  // namespace
}  // namespace stray::study
