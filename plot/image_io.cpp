#include "plot/image_io.h"

#include <filesystem>

#include <opencv2/imgcodecs.hpp>

#include "core/error.h"

namespace stray::plot {
namespace {

std::string extension_of(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

void write_image(const cv::Mat& image, const std::string& path, const std::vector<int>& params) {
  bool ok = false;
  try {
    ok = cv::imwrite(path, image, params);
  } catch (const cv::Exception& e) {
    throw_input_error("{}: cannot write image: {}", path, e.what());
  }
  if (!ok) throw_input_error("{}: cannot write image", path);
}

}  // namespace

void write_png(const cv::Mat& image, const std::string& path) {
  if (extension_of(path) != ".png") throw_input_error("{}: a plot image must be a .png file", path);
  STRAY_CHECK(!image.empty() && image.depth() == CV_8U);
  write_image(image, path, {cv::IMWRITE_PNG_COMPRESSION, 6});
}

void write_float_tiff(const cv::Mat1f& raster, const std::string& path) {
  const std::string ext = extension_of(path);
  if (ext != ".tif" && ext != ".tiff")
    throw_input_error("{}: a calibrated raster must be a .tif or .tiff file", path);
  STRAY_CHECK(!raster.empty());
  write_image(raster, path, {});
}

}  // namespace stray::plot
