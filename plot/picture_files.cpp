#include "plot/picture_files.h"

#include <cmath>
#include <fstream>
#include <regex>

#include <opencv2/imgcodecs.hpp>

#include "core/error.h"
#include "core/output_file.h"
#include "core/units.h"
#include "plot/image_io.h"

namespace stray::plot {
namespace fs = std::filesystem;

void write_png_atomically(const fs::path& path, const cv::Mat& image) {
  if (path.extension() != ".png") throw_input_error("{}: a plot image must be a .png file", path.string());
  commit_file_atomically(path, [&](const std::string& tmp) { plot::write_png(image, tmp); });
}

void write_figure_png(const fs::path& path, const plot::Figure& figure, cv::Size size) {
  write_png_atomically(path, figure.render(size));
}

cv::Size parse_plot_size(const std::string& text, const std::string& flag) {
  static const std::regex form(R"((\d{2,5})x(\d{2,5}))");
  std::smatch m;
  if (!std::regex_match(text, m, form))
    throw_input_error("{} {}: expected WIDTHxHEIGHT in pixels, e.g. 1000x650", flag, text);
  const int w = std::stoi(m[1]), h = std::stoi(m[2]);
  if (w < 200 || h < 150 || w > 8000 || h > 8000)
    throw_input_error("{} {}: size must be between 200x150 and 8000x8000 pixels", flag, text);
  return {w, h};
}

std::string calibration_sentence(const std::string& source) {
  return "pixel value = irradiance on the focal plane in W/m2 for " + source +
         "; sum(value x pixel_area_m2) = integral_w = power landing on the map in W";
}

nlohmann::json calibration_json(const plot::FocalRasterCalibration& k, const std::string& source) {
  nlohmann::json j = {
      {"units", k.units},
      {"orientation", k.orientation},
      {"cols", k.cols},
      {"rows", k.rows},
      {"pixel_width_mm", k.pixel_width_m * kMToMm},
      {"pixel_height_mm", k.pixel_height_m * kMToMm},
      {"pixel_area_m2", k.pixel_area_m2},
      {"extent_mm", {k.x_min_m * kMToMm, k.x_max_m * kMToMm, k.y_min_m * kMToMm, k.y_max_m * kMToMm}},
      {"focal_length_mm", k.focal_length_m * kMToMm},
      {"integral_w", k.integral_w},
      {"min_positive_w_m2", k.min_positive_w_m2},
      {"max_w_m2", k.max_w_m2},
      {"zero_pixels", k.zero_pixels},
  };
  if (!source.empty()) {
    j["source"] = source;
    j["calibration"] = calibration_sentence(source);
  }
  return j;
}

plot::FocalRaster raster_from_files(const fs::path& tiff_path, const fs::path& json_path, double* focal_length_m) {
  std::ifstream in(json_path);
  if (!in) throw_input_error("{}: cannot open the map's sidecar JSON", json_path.string());
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw_input_error("{}: not valid JSON: {}", json_path.string(), e.what());
  }
  auto number = [&](const nlohmann::json& v, const std::string& key) {
    if (!v.is_number() || !std::isfinite(v.get<double>()))
      throw_input_error("{}: key '{}' must be a finite number", json_path.string(), key);
    return v.get<double>();
  };
  if (!j.contains("extent_mm") || !j["extent_mm"].is_array() || j["extent_mm"].size() != 4)
    throw_input_error("{}: key 'extent_mm' must be [xmin, xmax, ymin, ymax]", json_path.string());
  if (j.value("units", "") != "W/m^2")
    throw_input_error("{}: key 'units' must be \"W/m^2\"", json_path.string());
  plot::FocalRaster r;
  r.x_min_m = number(j["extent_mm"][0], "extent_mm") * kMmToM;
  r.x_max_m = number(j["extent_mm"][1], "extent_mm") * kMmToM;
  r.y_min_m = number(j["extent_mm"][2], "extent_mm") * kMmToM;
  r.y_max_m = number(j["extent_mm"][3], "extent_mm") * kMmToM;
  if (!(r.x_max_m > r.x_min_m && r.y_max_m > r.y_min_m))
    throw_input_error("{}: key 'extent_mm' must be increasing in x and y", json_path.string());
  *focal_length_m = j.contains("focal_length_mm") ? number(j["focal_length_mm"], "focal_length_mm") * kMmToM : 0.0;
  const cv::Mat m = cv::imread(tiff_path.string(), cv::IMREAD_UNCHANGED);
  if (m.empty()) throw_input_error("{}: cannot read the map (a 32-bit float TIFF)", tiff_path.string());
  if (m.type() != CV_32FC1) throw_input_error("{}: the map must be one channel of 32-bit floats", tiff_path.string());
  for (const char* key : {"cols", "rows"})
    if (j.contains(key)) {
      const double n = number(j[key], key);
      if (n != (key[0] == 'c' ? m.cols : m.rows))
        throw_input_error("{}: key '{}' is {} but {} has {} {}", json_path.string(), key, n, tiff_path.string(),
                          key[0] == 'c' ? m.cols : m.rows, key);
    }
  r.irradiance_w_m2 = m;
  for (int row = 0; row < m.rows; ++row)
    for (int col = 0; col < m.cols; ++col)
      if (!std::isfinite(r.irradiance_w_m2(row, col)))
        throw_input_error("{}: pixel (row {}, column {}) is not a finite number", tiff_path.string(), row, col);
  return r;
}

plot::FocalRasterCalibration write_focal_map(const fs::path& png_path, const plot::FocalRaster& raster,
                                               const plot::FocalMapStyle& style, cv::Size size,
                                               const std::string& source) {
  if (png_path.extension() != ".png") throw_input_error("{}: a focal map image must be a .png file", png_path.string());
  // Render and serialise everything first.
  const cv::Mat image = plot::focal_map_figure(raster, style).render(size);
  const plot::FocalRasterCalibration k = plot::calibration_of(raster, style.focal_length_m);
  const std::string sidecar = calibration_json(k, source).dump(2) + "\n";
  fs::path tiff = png_path, json = png_path;
  tiff.replace_extension(".tiff");
  json.replace_extension(".json");
  write_png_atomically(png_path, image);
  commit_file_atomically(tiff, [&](const std::string& tmp) { plot::write_float_tiff(raster.irradiance_w_m2, tmp); });
  write_file_atomically(json, [&](std::ostream& out) { out << sidecar; });
  return k;
}

}  // namespace stray::plot
