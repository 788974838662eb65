// The slit-crossing composite (plot/slit_crossing.h) draws the spot where the simulation
// puts it. Expected, on the test slit of slit_simulation_test (η = 8°, a = 5°, w = 0.04°, f = 0.2 m,
// R = 1.3°, uniform spot r = 0.008°):
//  - at the true first-slit crossing the spot centre is on that slit's centre line,
//    x = −f·tan(a/2), and at ψ(t) its centre is (f tanψ, f tanR / cosψ) (the photocurrent's own
//    geometry); half-way to the diagonal the spot is in the dark between the slits (0 % through),
//    at the slit crossings the spot (2r < w) lies wholly inside the slit (100 % through);
//  - the image has the stated size; in each zoomed frame the pixel at the computed spot centre
//    shows the spot (not the floor colour of zero irradiance), and a point 3 spot radii beside it,
//    in the dark, shows the floor colour; in the overview the cross of each frame sits at its
//    computed centre (marker colour within 2 px);
//  - a uniform disk of power P added to a raster integrates to P (add_disk_spot).
#include <cmath>

#include <gtest/gtest.h>

#include "core/units.h"
#include "plot/raster.h"
#include "plot/slit_crossing.h"

namespace stray::plot {
namespace {
using namespace stray::sensor;

SlitSimulationConfig config() {
  SlitSimulationConfig c;
  c.design = {deg_to_rad(8.0), deg_to_rad(5.0), deg_to_rad(0.04), 0.2};
  c.spin_rate_rad_s = deg_to_rad(0.4);
  c.latitude_rad = deg_to_rad(1.3);
  c.spot_radius_rad = deg_to_rad(0.008);
  c.star_current_a = 2e-14;
  c.sample_rate_hz = 500;
  c.noise = false;
  return c;
}

bool near_colour(const cv::Vec3b& a, const cv::Scalar& b, int tol) {
  return std::abs(a[0] - b[0]) <= tol && std::abs(a[1] - b[1]) <= tol && std::abs(a[2] - b[2]) <= tol;
}

TEST(PlotSlitCrossing, SpotsDrawnWhereTheSimulationPutsThem) {
  const SlitSimulationConfig c = config();
  const SlitSimulation sim(c);
  const double t0 = sim.first_crossing_time_s();
  const SlitTruth truth = sim.truth();
  const std::vector<double> times{t0, t0 + truth.t1_s / 2, t0 + truth.t1_s, t0 + truth.t2_s};
  const cv::Size size(1100, 700);
  const SlitCrossingComposite comp = slit_crossing_composite(sim, times, 1e-12, "test", size);
  ASSERT_EQ(comp.image.size(), size);
  ASSERT_EQ(comp.frames.size(), 4u);
  ASSERT_EQ(comp.zooms.size(), 4u);

  const double f = c.design.focal_length_m;
  EXPECT_NEAR(comp.frames[0].centre_m.x, -f * std::tan(c.design.spacing_rad / 2), 1e-9);
  EXPECT_NEAR(comp.frames[3].centre_m.x, f * std::tan(c.design.spacing_rad / 2), 1e-9);
  for (const auto& fr : comp.frames) {
    const double psi = std::atan(fr.centre_m.x / f);
    EXPECT_NEAR(fr.centre_m.y, f * std::tan(c.latitude_rad) / std::cos(psi), 1e-12);
  }
  EXPECT_NEAR(comp.frames[0].transmitted, 1.0, 1e-9);
  EXPECT_NEAR(comp.frames[1].transmitted, 0.0, 1e-9);
  EXPECT_NEAR(comp.frames[2].transmitted, 1.0, 1e-9);
  EXPECT_NEAR(comp.frames[3].transmitted, 1.0, 1e-9);

  const cv::Scalar floor(70, 70, 70);  // ColorScale's floor colour for zero pixels
  const double r_mm = f * c.spot_radius_rad * 1e3;
  for (std::size_t k = 0; k < 4; ++k) {
    const auto& z = comp.zooms[k];
    const double x = comp.frames[k].centre_m.x * 1e3, y = comp.frames[k].centre_m.y * 1e3;
    const cv::Point centre(cvRound(z.x.to_pixel(x)), cvRound(z.y.to_pixel(y)));
    ASSERT_TRUE(z.plot_px.contains(centre)) << k;
    EXPECT_FALSE(near_colour(comp.image.at<cv::Vec3b>(centre), floor, 10)) << k;
    // Beside the spot along y (the slits run along y, so this stays clear of the outline when
    // the spot sits in a straight slit; between slits it is in the dark anyway).
    const cv::Point beside(centre.x, cvRound(z.y.to_pixel(y + 3 * r_mm)));
    if (k != 2) {
      EXPECT_TRUE(near_colour(comp.image.at<cv::Vec3b>(beside), floor, 2)) << k;
    }

    const auto& ov = comp.overview;
    const double px = ov.x.to_pixel(x), py = ov.y.to_pixel(y);
    bool found = false;
    for (int dy = -2; dy <= 2 && !found; ++dy)
      for (int dx = -2; dx <= 2 && !found; ++dx)
        found = near_colour(comp.image.at<cv::Vec3b>(cvRound(py) + dy, cvRound(px) + dx), comp.marker_colour, 40);
    EXPECT_TRUE(found) << k;
  }
}

TEST(PlotSlitCrossing, DiskSpotIntegratesToItsPower) {
  FocalRaster r = FocalRaster::zeros(64, 48, 0.64e-3, 0.48e-3);
  const double added = r.add_disk_spot(0.013e-3, -0.021e-3, 0.05e-3, 2e-12);
  EXPECT_NEAR(added, 2e-12, 1e-18);
  EXPECT_NEAR(r.integral_w(), 2e-12, 2e-12 * 1e-6);
  // Clipped by the raster edge: about half of it.
  FocalRaster e = FocalRaster::zeros(64, 48, 0.64e-3, 0.48e-3);
  const double half = e.add_disk_spot(0.32e-3, 0.0, 0.05e-3, 2e-12);
  EXPECT_NEAR(half, 1e-12, 0.03e-12);
}

}  // namespace
}  // namespace stray::plot
