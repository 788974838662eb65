#pragma once
// The star image crossing the N-slit, drawn from a SlitSimulation (sensor/slit_simulation.h): one
// composite picture with, on the left, the whole mask with the star's track and the spot centre
// at each requested time (numbered crosses), and on the right a zoomed frame per time (up to four,
// 2 × 2) showing the spot's focal-plane irradiance (its own profile and radius, W/m² on a log
// scale) over the slit outline, titled with the time and the fraction of the spot the mask
// transmits there (SpotTransmission, as the simulated photocurrent uses). Positions come from
// SlitSimulation::spot_centre_m, the same geometry that makes the photocurrent.
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "plot/figure.h"
#include "sensor/slit_simulation.h"

namespace stray::plot {

struct SlitCrossingFrame {
  double time_s = 0;           // sample clock of the simulation
  cv::Point2d centre_m;        // spot centre on the focal plane
  double transmitted = 0;      // fraction of the spot's light through the mask
};

struct SlitCrossingComposite {
  cv::Mat image;                     // CV_8UC3 of the requested size
  std::vector<SlitCrossingFrame> frames;
  AxesFrame overview;                // where the overview panel sits in `image` (data in mm)
  std::vector<AxesFrame> zooms;      // one per frame, in `image` pixels (data in mm)
  cv::Scalar marker_colour;          // of the overview's spot crosses (BGR)
};

// `times_s`: 1 to 4 times; `spot_power_w`: the star's power on the focal plane (W), so the frames
// are in W/m². Size at least 700 × 450.
SlitCrossingComposite slit_crossing_composite(const sensor::SlitSimulation& sim, const std::vector<double>& times_s,
                                              double spot_power_w, const std::string& title,
                                              cv::Size size = cv::Size(1200, 760));

}  // namespace stray::plot
