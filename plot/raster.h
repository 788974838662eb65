#pragma once
// A calibrated focal-plane raster: irradiance in W/m² per pixel over a physical rectangle of the
// focal plane (metres; origin on the boresight image point, +x the scan direction, +y the spin
// axis as in geometry/focal_mask.h). Row 0 is the top (y_max), column 0 the left (x_min), so the
// array reads like the picture. A pixel's power is E·A_pixel; the map's integral is Σ E·A_pixel.
//
// Tallies: add_power(x, y, P) for a ray landing with power P (adds P/A_pixel to its pixel), and
// add_gaussian_spot(x, y, σ, P) for a star image (exact per-pixel integrals of the 2-D Gaussian,
// so the integral equals P when the spot lies inside the raster).
#include <optional>
#include <string>

#include <opencv2/core.hpp>

namespace stray::plot {

struct FocalRaster {
  cv::Mat1f irradiance_w_m2;
  double x_min_m = 0, x_max_m = 0, y_min_m = 0, y_max_m = 0;

  // A zero raster of cols × rows pixels covering width × height, centred on the origin.
  static FocalRaster zeros(int cols, int rows, double width_m, double height_m);

  int cols() const { return irradiance_w_m2.cols; }
  int rows() const { return irradiance_w_m2.rows; }
  double pixel_width_m() const { return (x_max_m - x_min_m) / cols(); }
  double pixel_height_m() const { return (y_max_m - y_min_m) / rows(); }
  double pixel_area_m2() const { return pixel_width_m() * pixel_height_m(); }
  cv::Point2d pixel_centre_m(int col, int row) const;
  std::optional<cv::Point> pixel_at(double x_m, double y_m) const;  // (col, row); none outside

  // Returns false (and adds nothing) when the point is outside the raster.
  bool add_power(double x_m, double y_m, double power_w);
  // Power that falls outside the raster is dropped (and pixels beyond 8σ, < 1e-15 of it);
  // returns the power actually added (W).
  double add_gaussian_spot(double x_m, double y_m, double sigma_m, double power_w);
  // A uniform disk of radius r carrying power_w (irradiance P/(πr²) inside): each pixel gets the
  // disk's area inside it, by 16 × 16 sub-samples per pixel (exact to ~1 % per edge pixel, the total
  // renormalised to the disk's power when the disk lies inside the raster); returns the power added.
  double add_disk_spot(double x_m, double y_m, double radius_m, double power_w);

  double integral_w() const;  // Σ E·A_pixel
};

// What the sidecar of a calibrated raster states (the app writes it as JSON beside the TIFF).
struct FocalRasterCalibration {
  std::string units = "W/m^2";  // of each pixel value
  std::string orientation = "row 0 at +y (top), column 0 at -x (left)";
  int cols = 0, rows = 0;
  double pixel_width_m = 0, pixel_height_m = 0, pixel_area_m2 = 0;
  double x_min_m = 0, x_max_m = 0, y_min_m = 0, y_max_m = 0;
  double focal_length_m = 0;   // 0 when unknown
  double integral_w = 0;       // Σ E·A_pixel
  double min_positive_w_m2 = 0, max_w_m2 = 0;
  long zero_pixels = 0;        // pixels ≤ 0 (drawn in the floor colour on a log map)
};
FocalRasterCalibration calibration_of(const FocalRaster& raster, double focal_length_m = 0);

}  // namespace stray::plot
