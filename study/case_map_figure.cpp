#include "study/case_map_figure.h"

#include <algorithm>
#include <filesystem>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "albedo/albedo_scene.h"
#include "core/units.h"
#include "plot/maps.h"

namespace stray::study {
namespace {

// (lon°, lat°) points of an equirectangular overlay.
std::vector<cv::Point2d> lon_lat_points(const std::vector<albedo::LatLonDeg>& circle) {
  std::vector<cv::Point2d> pts;
  for (const albedo::LatLonDeg& p : circle) pts.emplace_back(p.lon, p.lat);
  return pts;
}

}  // namespace

plot::Figure case_map_figure(const albedo::ReflectanceGrid& grid, const albedo::CaseGeometry& geo,
                             const CaseMapSpec& spec) {
  // The reflectance resampled on a regular grid (rows south → north), night side darkened.
  const int cols = spec.columns, rows = spec.columns / 2;
  plot::EquirectMap m;
  m.values = cv::Mat1f(rows, cols);
  cv::Mat1b night(rows, cols);  // north-up, as drawn
  for (int i = 0; i < rows; ++i)
    for (int j = 0; j < cols; ++j) {
      const double lat = deg_to_rad(-90 + (i + 0.5) * 180.0 / rows), lon = deg_to_rad(-180 + (j + 0.5) * 360.0 / cols);
      m.values(i, j) = static_cast<float>(grid.at(lat, lon));
      night(rows - 1 - i, j) = albedo::direction_of_lat_lon(lat, lon).dot(geo.subsolar) <= 0 ? 1 : 0;
    }
  plot::EquirectStyle st;
  st.title = fmt::format("{}: H = {:g} km, φ = {:g}°, Sun ({:g}°, {:g}°), E_G = {:.4g} W/m²",
                         std::filesystem::path(grid.source()).filename().string(), spec.altitude_km,
                         spec.elevation_deg, spec.sun_theta_deg, spec.sun_phi_deg, spec.entrance_irradiance_w_m2);
  st.value_label = "reflectance [1] (night side darkened)";
  if (grid.is_constant()) st.range = std::pair{0.0, std::max(1e-3, 2 * grid.value(0, 0))};
  plot::Polyline cap;
  cap.label = fmt::format("visible cap ({:.2f}° about the sub-satellite point)", rad_to_deg(geo.cap_half_angle_rad));
  cap.points = lon_lat_points(albedo::circle_on_sphere(geo.subsatellite, geo.cap_half_angle_rad));
  cap.colour = cv::Scalar(255, 255, 255);
  cap.line_width_px = 2;
  plot::Polyline term;
  term.label = "terminator (sunlit side bright)";
  term.points = lon_lat_points(albedo::circle_on_sphere(geo.subsolar, kPi / 2));
  term.colour = cv::Scalar(0, 200, 255);
  term.line = plot::LineStyle::dashed;
  term.line_width_px = 2;
  st.overlays_deg = {cap, term};
  if (geo.plane_meets_earth) {
    plot::Polyline plane;
    plane.label = "entrance plane on the ground (front side: towards the boresight)";
    plane.points = lon_lat_points(albedo::circle_on_sphere(geo.plane_centre, geo.plane_radius_rad));
    plane.colour = cv::Scalar(255, 120, 255);
    plane.line = plot::LineStyle::dotted;
    plane.line_width_px = 2;
    st.overlays_deg.push_back(plane);
  }
  const albedo::LatLonDeg& ss = geo.subsatellite_deg;
  const albedo::LatLonDeg& sol = geo.subsolar_deg;
  st.points_deg = {plot::PointMark{"sub-satellite point", {ss.lon, ss.lat}, cv::Scalar(0, 0, 255)},
                   plot::PointMark{"sub-solar point", {sol.lon, sol.lat}, cv::Scalar(0, 220, 255),
                                   plot::Marker::circle}};
  plot::Figure fig = plot::equirect_map_figure(m, st);
  cv::Mat& bgr = fig.axes().image->bgr;
  for (int i = 0; i < rows; ++i)
    for (int j = 0; j < cols; ++j)
      if (night(i, j)) bgr.at<cv::Vec3b>(i, j) *= 0.4;
  return fig;
}

}  // namespace stray::study
