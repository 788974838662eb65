#pragma once
// A traced focal map as the plot layer draws it (`stray render`): the raster of a
// raytrace::FocalMapResult, and a colour range for a map whose light sits in pixels of one value.
#include "plot/maps.h"
#include "raytrace/focal_map.h"

namespace stray::study {

plot::FocalRaster raster_of(const raytrace::FocalMapResult& map);

// A log colour scale needs two distinct positive values; a map whose light all sits in pixels of
// one value (e.g. the direct spot of a bare tube in one pixel) gets three decades below it.
void fit_single_valued_range(const plot::FocalRaster& raster, double f_m, plot::FocalMapStyle& style);

}  // namespace stray::study
