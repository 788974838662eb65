#pragma once
// Writing plot images. These write to exactly the path given; the app layer wraps them in
// core/output_file.h commit_file_atomically (temp name + rename), e.g.
//   commit_file_atomically(path, [&](const std::string& tmp) { plot::write_png(image, tmp); });
// Failures throw stray::InputError naming the path.
#include <string>

#include <opencv2/core.hpp>

namespace stray::plot {

// An 8-bit image (CV_8UC1/3/4) as PNG; the path must end in .png.
void write_png(const cv::Mat& image, const std::string& path);

// A CV_32FC1 raster as a 32-bit float TIFF (lossless, values unchanged); the path must end in
// .tif or .tiff.
void write_float_tiff(const cv::Mat1f& raster, const std::string& path);

}  // namespace stray::plot
