#include "study/focal_raster.h"

namespace stray::study {

void fit_single_valued_range(const plot::FocalRaster& raster, double f_m, plot::FocalMapStyle& style) {
  const plot::FocalRasterCalibration pre = plot::calibration_of(raster, f_m);
  if (!style.range_w_m2 && pre.max_w_m2 > 0 && !(pre.max_w_m2 > pre.min_positive_w_m2))
    style.range_w_m2 = std::pair{pre.max_w_m2 * 1e-3, pre.max_w_m2};
}

plot::FocalRaster raster_of(const raytrace::FocalMapResult& map) {
  const raytrace::FocalMapSpec& spec = map.spec;
  plot::FocalRaster raster = plot::FocalRaster::zeros(spec.cols, spec.rows, spec.width_m, spec.height_m);
  if (map.irradiance_w_m2.empty()) return raster;
  for (int row = 0; row < spec.rows; ++row)
    for (int col = 0; col < spec.cols; ++col) raster.irradiance_w_m2(row, col) = static_cast<float>(map.at(row, col));
  return raster;
}

}  // namespace stray::study
