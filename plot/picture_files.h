#pragma once
// Writing pictures from commands: the atomic wrappers around plot/image_io.h, and the
// calibrated focal-plane map triple (false-colour PNG + 32-bit float TIFF + JSON sidecar).
//
//   write_figure_png(opts.plot, plot::pst_figure(plot));                 // `--plot pst.png`
//   write_focal_map("focal.png", raster, style);   // focal.png, focal.tiff, focal.json
//
// Everything is rendered in memory before the first file is written; each file goes through
// commit_file_atomically, so a failure never leaves a half-written file under its name.
#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include "plot/figure.h"
#include "plot/maps.h"
#include "plot/raster.h"

namespace stray::plot {

void write_png_atomically(const std::filesystem::path& path, const cv::Mat& image);
void write_figure_png(const std::filesystem::path& path, const plot::Figure& figure,
                      cv::Size size = plot::kDefaultFigureSize);

// "WxH" in pixels (e.g. "1000x650") for a --plot-size flag; InputError naming `flag` otherwise.
cv::Size parse_plot_size(const std::string& text, const std::string& flag);

// The sidecar: units, orientation, pixel size and extent in mm, focal length, integral in W, and
// (with a `source` description, e.g. "a collimated source at theta = 2 deg, psi = 30 deg with
// E_in = 1 W/m2 on a plane normal to it") the keys "source" and "calibration", the sentence stating
// what a pixel value is: "pixel value = irradiance on the focal plane in W/m2 for <source>;
// sum(value x pixel_area_m2) = integral_w = power landing on the map in W".
nlohmann::json calibration_json(const plot::FocalRasterCalibration& calibration, const std::string& source = "");
std::string calibration_sentence(const std::string& source);
// Read a sidecar back (for `stray render --map`); InputError naming the file and key.
plot::FocalRaster raster_from_files(const std::filesystem::path& tiff_path, const std::filesystem::path& json_path,
                                      double* focal_length_m);

// PNG at `png_path`, and <stem>.tiff and <stem>.json beside it. Returns the calibration written.
plot::FocalRasterCalibration write_focal_map(const std::filesystem::path& png_path,
                                               const plot::FocalRaster& raster,
                                               const plot::FocalMapStyle& style,
                                               cv::Size size = cv::Size(900, 760),
                                               const std::string& source = "");

}  // namespace stray::plot
