#include "plot/maps.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>
#include <opencv2/core.hpp>

#include "core/error.h"
#include "core/units.h"
#include "plot/mask_outline.h"

namespace stray::plot {

Figure focal_map_figure(const FocalRaster& raster, const FocalMapStyle& style) {
  STRAY_CHECK(!raster.irradiance_w_m2.empty());
  Figure fig(style.title);
  Axes& ax = fig.axes();
  ax.x = {"x (scan direction) [mm]"};
  ax.y = {"y (spin axis) [mm]"};
  ax.equal_aspect = true;
  ax.grid = false;
  ax.legend = LegendPlace::upper_right;

  ColorScale scale = data_colour_scale(raster.irradiance_w_m2, true, style.range_w_m2, style.colormap);
  const ColorScale data = data_colour_scale(raster.irradiance_w_m2, true);
  if (style.dynamic_range_decades && !scale.empty) {
    if (!(*style.dynamic_range_decades > 0))
      throw_input_error("focal map: dynamic range must be a positive number of decades (got {})",
                        *style.dynamic_range_decades);
    scale.min = std::max(scale.min, scale.max / std::pow(10.0, *style.dynamic_range_decades));
  }
  ImageLayer layer;
  layer.bgr = colourize(raster.irradiance_w_m2, scale);
  layer.x_min = raster.x_min_m * kMToMm;
  layer.x_max = raster.x_max_m * kMToMm;
  layer.y_min = raster.y_min_m * kMToMm;
  layer.y_max = raster.y_max_m * kMToMm;
  ax.image = layer;
  ax.x.min = layer.x_min;
  ax.x.max = layer.x_max;
  ax.y.min = layer.y_min;
  ax.y.max = layer.y_max;
  bool any_floor = false;
  for (int r = 0; r < raster.rows() && !any_floor; ++r)
    for (int c = 0; c < raster.cols(); ++c)
      if (!(raster.irradiance_w_m2(r, c) > 0)) {
        any_floor = true;
        break;
      }
  ax.colour_bar = ColourBar{scale, style.quantity + " [W/m²]", any_floor, !data.empty && data.min < scale.min,
                            !data.empty && data.max > scale.max};

  // Scale bar: a 1-2-5 length near a fifth of the width, and the angle it subtends.
  const double width_mm = layer.x_max - layer.x_min;
  const double len_mm = nice_step(width_mm, 5);
  std::string label = fmt::format("{} mm", format_value(len_mm));
  if (style.focal_length_m > 0)
    label += fmt::format(" = {}°", format_value(rad_to_deg(std::atan(len_mm * kMmToM / style.focal_length_m))));
  ax.scale_bar = ScaleBar{len_mm, label};

  if (style.mask) {
    bool first = true;
    for (const auto& poly : mask_outline_m(*style.mask)) {
      Polyline pl;
      pl.label = first ? (style.mask->kind() == geometry::FocalMask::Kind::nslit ? "N-slit outline" : "mask outline")
                       : "";
      first = false;
      pl.colour = cv::Scalar(255, 255, 0);
      pl.closed = true;
      pl.line_width_px = 1.2;
      for (const auto& p : poly) pl.points.emplace_back(p.x * kMToMm, p.y * kMToMm);
      ax.polylines.push_back(std::move(pl));
    }
  }
  for (const auto& pl : style.overlays_mm) ax.polylines.push_back(pl);
  for (const auto& pm : style.points_mm) ax.points.push_back(pm);
  return fig;
}

Figure equirect_map_figure(const EquirectMap& map, const EquirectStyle& style) {
  STRAY_CHECK(!map.values.empty());
  STRAY_CHECK(map.lat_max_deg > map.lat_min_deg && map.lon_max_deg > map.lon_min_deg);
  Figure fig(style.title);
  Axes& ax = fig.axes();
  ax.x = {style.x_label};
  ax.y = {style.y_label};
  ax.x.min = map.lon_min_deg;
  ax.x.max = map.lon_max_deg;
  ax.y.min = map.lat_min_deg;
  ax.y.max = map.lat_max_deg;
  const double lon_span = map.lon_max_deg - map.lon_min_deg, lat_span = map.lat_max_deg - map.lat_min_deg;
  ax.x.major_step = lon_span >= 180 ? 60.0 : (lon_span >= 60 ? 30.0 : nice_step(lon_span, 6));
  ax.y.major_step = lat_span >= 90 ? 30.0 : nice_step(lat_span, 6);
  ax.equal_aspect = true;
  ax.grid = false;

  const ColorScale scale = data_colour_scale(map.values, false, style.range, style.colormap);
  cv::Mat flipped;
  cv::flip(map.values, flipped, 0);  // row 0 south → bottom of the picture
  ax.image = ImageLayer{colourize(flipped, scale), map.lon_min_deg, map.lon_max_deg, map.lat_min_deg,
                        map.lat_max_deg};
  ax.colour_bar = ColourBar{scale, style.value_label, false};
  for (Polyline pl : style.overlays_deg) {
    if (pl.break_jump_x <= 0) pl.break_jump_x = lon_span / 2;  // a jump across the date line
    ax.polylines.push_back(std::move(pl));
  }
  for (const auto& pm : style.points_deg) ax.points.push_back(pm);
  return fig;
}

}  // namespace stray::plot
