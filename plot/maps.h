#pragma once
// Calibrated image maps drawn as Figures (so a caller can still add overlays before rendering):
//  - focal_map_figure: a focal-plane irradiance raster in false colour on a log scale (zeros in a
//    stated floor colour), colour bar with unit and data range, axes in mm, a scale bar in mm and
//    degrees, an optional mask (N-slit) outline and extra overlays in mm;
//  - equirect_map_figure: a latitude/longitude raster (reflectance) on a linear scale with
//    overlays drawn from polylines and points given in degrees (visible cap, terminator,
//    sub-satellite point).
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "geometry/focal_mask.h"
#include "plot/figure.h"
#include "plot/raster.h"

namespace stray::plot {

struct FocalMapStyle {
  std::string title;                                   // e.g. "Earth albedo, H = 700 km, φ = 30°"
  std::string quantity = "focal irradiance";           // colour bar label (unit added: [W/m²])
  double focal_length_m = 0;                           // > 0: scale bar also in degrees
  std::optional<geometry::FocalMask> mask;             // outline drawn over the map
  std::optional<std::pair<double, double>> range_w_m2; // colour range; default: the positive pixels
  std::optional<double> dynamic_range_decades;         // lower end raised to max / 10^d (e.g. 4 for
                                                       // a star image whose Gaussian tail is tiny)
  std::vector<Polyline> overlays_mm;                   // e.g. a star track, in mm
  std::vector<PointMark> points_mm;
  int colormap = cv::COLORMAP_INFERNO;
};

Figure focal_map_figure(const FocalRaster& raster, const FocalMapStyle& style);

// Latitude/longitude raster: row 0 is the southernmost row, columns run west → east (the TOMS
// order of docs/model.md §3); cells are equal steps over [lat_min, lat_max] × [lon_min, lon_max].
struct EquirectMap {
  cv::Mat1f values;
  double lat_min_deg = -90, lat_max_deg = 90, lon_min_deg = -180, lon_max_deg = 180;
};

struct EquirectStyle {
  std::string title;
  std::string value_label = "reflectance";             // colour bar label with unit ([1] if none)
  std::optional<std::pair<double, double>> range;      // default: data range
  std::vector<Polyline> overlays_deg;                  // points as (lon°, lat°); wrap breaks added
  std::vector<PointMark> points_deg;
  int colormap = cv::COLORMAP_VIRIDIS;
  std::string x_label = "longitude [°]", y_label = "latitude [°]";
};

Figure equirect_map_figure(const EquirectMap& map, const EquirectStyle& style);

}  // namespace stray::plot
