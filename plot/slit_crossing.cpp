#include "plot/slit_crossing.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "core/error.h"
#include "core/units.h"
#include "plot/maps.h"
#include "plot/mask_outline.h"
#include "plot/raster.h"
#include "plot/text.h"
#include "sensor/spot_transmission.h"

namespace stray::plot {
namespace {

const cv::Scalar kMarker(30, 30, 220);
const cv::Scalar kOutline(150, 90, 0);

std::string time_label(double t_s) { return t_s < 10 ? fmt::format("{:.3f} s", t_s) : fmt::format("{:.2f} s", t_s); }

void offset(AxesFrame& f, cv::Point by) {
  f.plot_px += by;
  f.x = AxisMap(f.x.scale(), f.x.lo(), f.x.hi(), f.x.pixel_lo() + by.x, f.x.pixel_hi() + by.x);
  f.y = AxisMap(f.y.scale(), f.y.lo(), f.y.hi(), f.y.pixel_lo() + by.y, f.y.pixel_hi() + by.y);
}

}  // namespace

SlitCrossingComposite slit_crossing_composite(const sensor::SlitSimulation& sim, const std::vector<double>& times_s,
                                              double spot_power_w, const std::string& title, cv::Size size) {
  STRAY_CHECK(!times_s.empty() && times_s.size() <= 4);
  STRAY_CHECK(size.width >= 700 && size.height >= 450);
  STRAY_CHECK(spot_power_w > 0);
  const sensor::SlitSimulationConfig& c = sim.config();
  const geometry::FocalMask mask = c.design.mask();
  const double f = c.design.focal_length_m;
  const sensor::Spot spot{c.spot_profile, f * c.spot_radius_rad};
  const sensor::SpotTransmission transmission(mask, spot, c.integration);

  SlitCrossingComposite out;
  out.marker_colour = kMarker;
  for (double t : times_s) {
    const Eigen::Vector2d p = sim.spot_centre_m(t);
    out.frames.push_back({t, {p.x(), p.y()}, transmission.fraction(p.x(), p.y())});
  }

  // Overview: the mask outline, the track over the simulated span, numbered spot centres (mm).
  Figure overview("N-slit, star track and spot centres");
  Axes& ov = overview.axes();
  ov.x = {"x (scan direction) [mm]"};
  ov.y = {"y (spin axis) [mm]"};
  ov.equal_aspect = true;
  ov.legend = LegendPlace::lower_right;
  const auto mb = mask.bounds_m();
  ov.x.major_step = nice_step((mb[2] - mb[0]) * kMToMm, 6);
  bool first = true;
  for (const auto& poly : mask_outline_m(mask)) {
    Polyline pl;
    pl.label = first ? "N-slit outline" : "";
    first = false;
    pl.colour = kOutline;
    pl.closed = true;
    for (const auto& q : poly) pl.points.emplace_back(q.x * kMToMm, q.y * kMToMm);
    ov.polylines.push_back(std::move(pl));
  }
  Polyline track;
  track.label = fmt::format("star track, R = {:g}°", rad_to_deg(c.latitude_rad));
  track.colour = cv::Scalar(120, 120, 120);
  track.line = LineStyle::dashed;
  const double t_end = sim.sample_time_s(sim.mean_current_a().size());
  for (int i = 0; i <= 400; ++i) {
    const Eigen::Vector2d p = sim.spot_centre_m(t_end * i / 400);
    track.points.emplace_back(p.x() * kMToMm, p.y() * kMToMm);
  }
  ov.polylines.push_back(track);
  for (std::size_t k = 0; k < out.frames.size(); ++k) {
    const auto& fr = out.frames[k];
    ov.points.push_back(PointMark{fmt::format("{}: {}", k + 1, time_label(fr.time_s)),
                                  {fr.centre_m.x * kMToMm, fr.centre_m.y * kMToMm}, kMarker, Marker::cross, 6});
  }

  // Zoomed frames: the spot's irradiance on a window a few slit widths wide about its centre.
  const double half_m = std::max(3.0 * mask.slit_width_m(), 4.0 * transmission.extent_m());
  const int n = static_cast<int>(times_s.size()), cols = n == 4 ? 2 : n, rows = n == 4 ? 2 : 1;
  Figure zooms(fmt::format("spot irradiance at {} time{} (zoom)", times_s.size(), times_s.size() > 1 ? "s" : ""), rows,
               cols);
  std::vector<FocalRaster> rasters;
  double hi = 0, lo = 0;
  for (const auto& fr : out.frames) {
    FocalRaster r = FocalRaster::zeros(160, 160, 2 * half_m, 2 * half_m);
    r.x_min_m += fr.centre_m.x, r.x_max_m += fr.centre_m.x, r.y_min_m += fr.centre_m.y, r.y_max_m += fr.centre_m.y;
    if (spot.profile == sensor::SpotProfile::gaussian) r.add_gaussian_spot(fr.centre_m.x, fr.centre_m.y, spot.radius_m / 2, spot_power_w);
    else r.add_disk_spot(fr.centre_m.x, fr.centre_m.y, spot.radius_m, spot_power_w);
    const FocalRasterCalibration k = calibration_of(r, f);
    hi = std::max(hi, k.max_w_m2);
    if (k.min_positive_w_m2 > 0) lo = lo > 0 ? std::min(lo, k.min_positive_w_m2) : k.min_positive_w_m2;
    rasters.push_back(std::move(r));
  }
  // One colour scale for every frame (the bar is drawn on the right-hand column only).
  lo = spot.profile == sensor::SpotProfile::gaussian ? hi * 1e-3 : std::max(lo, hi * 1e-3);
  for (std::size_t k = 0; k < out.frames.size(); ++k) {
    const auto& fr = out.frames[k];
    FocalMapStyle st;
    st.quantity = "spot irradiance";
    st.focal_length_m = f;
    st.mask = mask;
    if (hi > lo && lo > 0) st.range_w_m2 = std::pair{lo, hi};
    Figure one = focal_map_figure(rasters[k], st);
    Axes& ax = zooms.axes(static_cast<int>(k));
    ax = one.axes();
    ax.title = fmt::format("{}: t = {}, {:.0f} % through", k + 1, time_label(fr.time_s), 100 * fr.transmitted);
    ax.legend = LegendPlace::none;
    if (static_cast<int>(k) % cols != cols - 1) ax.colour_bar.reset();
  }

  // Compose: title band, overview on the left, frames on the right.
  const double fs = std::clamp(size.width / 1200.0, 0.6, 2.0);
  const TextStyle title_style{0.72 * fs, fs >= 0.8 ? 2 : 1, cv::Scalar(30, 30, 30)};
  const int band = cvRound(measure_text(title, title_style).height() + 20 * fs);
  overview.set_font_scale(0.7 * fs);
  zooms.set_font_scale(0.7 * fs);
  const int left_w = cvRound(0.36 * size.width), right_w = size.width - left_w, body_h = size.height - band;
  out.image = cv::Mat(size, CV_8UC3, cv::Scalar(255, 255, 255));
  draw_text(out.image, title, {size.width / 2.0, 10 * fs}, title_style, HAlign::centre, VAlign::top);
  overview.render({left_w, body_h}).copyTo(out.image(cv::Rect(0, band, left_w, body_h)));
  zooms.render({right_w, body_h}).copyTo(out.image(cv::Rect(left_w, band, right_w, body_h)));
  out.overview = overview.frames({left_w, body_h}).front();
  offset(out.overview, {0, band});
  const auto zf = zooms.frames({right_w, body_h});
  for (std::size_t k = 0; k < out.frames.size(); ++k) {
    AxesFrame z = zf[k];
    offset(z, {left_w, band});
    out.zooms.push_back(z);
  }
  return out;
}

}  // namespace stray::plot
