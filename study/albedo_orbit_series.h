#pragma once
// `stray albedo orbit`, the outputs of one orbit sweep (albedo/orbit.h): the time series as a CSV
// table and its summary (mean and maximum irradiance, eclipse fraction).
#include <ostream>
#include <vector>

#include "albedo/orbit.h"

namespace stray::study {

struct OrbitSeriesColumns {
  bool spin = false;   // the Sun column holds the spin cone angle
  bool exit = false;   // exit-receiver columns (a PST curve for the exit)
  bool focal = false;  // focal-receiver columns
};

// One CSV row per sample, with a header.
void write_orbit_series_csv(std::ostream& out, const std::vector<albedo::OrbitSample>& series,
                            const OrbitSeriesColumns& columns);

struct OrbitSummary {
  double entrance_mean_w_m2 = 0, entrance_max_w_m2 = 0;
  double exit_max_w_m2 = 0, focal_max_w_m2 = 0;
  int eclipsed_samples = 0;
  double eclipse_fraction = 0;  // eclipsed / samples
};

OrbitSummary summarize_orbit(const std::vector<albedo::OrbitSample>& series);

}  // namespace stray::study
