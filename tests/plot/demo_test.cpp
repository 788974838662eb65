// Example pictures of every kind the plot helpers make (PST curves, albedo irradiance against
// altitude and elevation, focal-plane map with the N-slit, slit-crossing composite, photomultiplier
// waveform, equirectangular reflectance map). Expected: each is a readable PNG of the stated size.
// The data are closed-form stand-ins, not results. Set STRAY_PLOT_DEMO_DIR=/some/dir to keep the
// files; the README pictures under assets/doc/ come from real commands instead (scripts/doc_pictures.sh).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <unistd.h>

#include <filesystem>

#include <opencv2/imgcodecs.hpp>

#include "core/units.h"
#include "geometry/focal_mask.h"
#include "plot/image_io.h"
#include "plot/maps.h"
#include "plot/presets.h"

namespace stray::plot {
namespace {
namespace fs = std::filesystem;

fs::path demo_dir() {
  if (const char* d = std::getenv("STRAY_PLOT_DEMO_DIR")) {
    fs::create_directories(d);
    return d;
  }
  const fs::path dir = fs::temp_directory_path() / ("stray_plot_demo_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir;
}

void write_and_check(const Figure& fig, cv::Size size, const std::string& name) {
  const fs::path path = demo_dir() / name;
  write_png(fig.render(size), path.string());
  const cv::Mat back = cv::imread(path.string());
  ASSERT_FALSE(back.empty()) << path;
  EXPECT_EQ(back.size(), size) << path;
  if (!std::getenv("STRAY_PLOT_DEMO_DIR")) {  // a temp dir: leave nothing behind
    std::error_code ec;
    fs::remove(path, ec);
    fs::remove(path.parent_path(), ec);  // only succeeds once empty
  }
}

// Points at angular distance d_deg from (lat0, lon0), all bearings: a small circle on the sphere,
// as (lon, lat) in degrees, longitudes wrapped to [-180, 180].
std::vector<cv::Point2d> small_circle(double lat0_deg, double lon0_deg, double d_deg) {
  std::vector<cv::Point2d> pts;
  const double la = deg_to_rad(lat0_deg), d = deg_to_rad(d_deg);
  for (int i = 0; i <= 360; ++i) {
    const double b = deg_to_rad(i);
    const double lat = std::asin(std::sin(la) * std::cos(d) + std::cos(la) * std::sin(d) * std::cos(b));
    const double lon = deg_to_rad(lon0_deg) +
                       std::atan2(std::sin(b) * std::sin(d) * std::cos(la), std::cos(d) - std::sin(la) * std::sin(lat));
    pts.emplace_back(std::remainder(rad_to_deg(lon), 360.0), rad_to_deg(lat));
  }
  return pts;
}

geometry::FocalMask design_nslit(double focal_length_m) {
  const double eta = deg_to_rad(6), a = deg_to_rad(3);
  return geometry::FocalMask::nslit(
      {eta, a, geometry::nslit_width_from_solid_angle(0.54 * kDegToRad * kDegToRad, eta, a)}, focal_length_m);
}

TEST(PlotDemo, PstCurvesWithErrorBarsAndMarkers) {
  PstPlot p;
  p.title = "PST at the baffle exit: vaned baffle against a plain tube (psi = 0°)";
  PstPlotCurve total, direct, scattered, tube;
  total.label = "vaned: total";
  direct.label = "vaned: direct";
  scattered.label = "vaned: scattered";
  tube.label = "plain tube: total";
  for (double t = 0; t <= 90; t += 2.5) {
    const double d = t < 12 ? std::cos(deg_to_rad(t)) * (1 - t / 12) : 0;
    const double s = 3e-3 * std::exp(-t / 6) + 2e-9 * std::exp(-(t - 60) * (t - 60) / 400);
    total.theta_deg.push_back(t);
    total.pst.push_back(d + s);
    total.pst_err.push_back(t > 70 ? 1.5 * s : 0.25 * s);
    direct.theta_deg.push_back(t);
    direct.pst.push_back(d);
    scattered.theta_deg.push_back(t);
    scattered.pst.push_back(s);
    tube.theta_deg.push_back(t);
    tube.pst.push_back(d + 0.05 * std::exp(-t / 9));
  }
  direct.line = LineStyle::dashed;
  direct.marker = Marker::none;
  scattered.line = LineStyle::dotted;
  scattered.marker = Marker::none;
  tube.marker = Marker::square;
  total.colour = palette_colour(0);
  direct.colour = palette_colour(1);
  scattered.colour = palette_colour(2);
  tube.colour = palette_colour(3);
  p.curves = {tube, total, direct, scattered};  // the tube first, so the vaned curves lie on top
  p.field_edge_deg = 6;
  p.exclusion_deg = 30;
  write_and_check(pst_figure(p), kDefaultFigureSize, "pst.png");
}

TEST(PlotDemo, AlbedoIrradianceAgainstAltitudeAndElevation) {
  Figure fig("Albedo irradiance at the baffle (reference case, rho = 0.30)", 1, 2);
  std::vector<double> h, eg_h, ex_h, phi, eg_p, ex_p;
  for (double v = 500; v <= 800; v += 50) {
    h.push_back(v);
    eg_h.push_back(40 * std::exp(-(v - 500) / 400));
    ex_h.push_back(3e-7 * std::exp(-(v - 500) / 150));
  }
  for (double v = 22.5; v <= 35; v += 2.5) {
    phi.push_back(v);
    eg_p.push_back(30 * std::exp(-(v - 22.5) / 10));
    ex_p.push_back(2e-7 * std::exp(-(v - 22.5) / 4));
  }
  for (int i = 0; i < 2; ++i) {
    Axes& ax = fig.axes(i);
    ax.x = {i == 0 ? "altitude H [km]" : "mounting elevation φ [°]"};
    ax.y = {"irradiance [W/m²]", AxisScale::log10};
    ax.title = i == 0 ? "against altitude (φ = 30°)" : "against elevation (H = 700 km)";
    ax.add_series("entrance E_{G}", i == 0 ? h : phi, i == 0 ? eg_h : eg_p).marker = Marker::circle;
    ax.add_series("exit E_{exit}", i == 0 ? h : phi, i == 0 ? ex_h : ex_p).marker = Marker::square;
    ax.add_hline(1e-7, "requirement 1e-7 W/m²").colour = cv::Scalar(40, 120, 40);
  }
  write_and_check(fig, {1200, 560}, "albedo_irradiance.png");
}

TEST(PlotDemo, FocalPlaneMapWithNSlit) {
  const double f = 0.06;
  const double half = f * std::tan(deg_to_rad(4.5));
  FocalRaster r = FocalRaster::zeros(480, 480, 2 * half, 2 * half);
  for (int i = 0; i < r.rows(); ++i)
    for (int j = 0; j < r.cols(); ++j) {
      const cv::Point2d p = r.pixel_centre_m(j, i);
      if (std::hypot(p.x, p.y) > 0.95 * half) continue;  // outside the field stop: zero
      r.irradiance_w_m2(i, j) = static_cast<float>(2e-7 * std::exp((p.x + p.y) / 0.002));
    }
  r.add_gaussian_spot(0.001, 0.0015, 0.00008, 1e-9);
  FocalMapStyle st;
  st.title = "Stray irradiance at the focal plane (albedo, H = 700 km, φ = 30°)";
  st.focal_length_m = f;
  st.mask = design_nslit(f);
  const Figure fig = focal_map_figure(r, st);
  write_and_check(fig, {900, 760}, "focal_map.png");
}

TEST(PlotDemo, SlitCrossingComposite) {
  // A star image (σ = 0.04 mm) at 9 positions along its track across the N-slit, summed.
  const double f = 0.06;
  const auto mask = design_nslit(f);
  const auto b = mask.bounds_m();
  FocalRaster r = FocalRaster::zeros(420, 560, 2.8 * b[2], 2.2 * b[3]);
  const double y = 0.8e-3;
  FocalMapStyle st;
  st.title = "Star image crossing the N-slit (composite of 9 frames)";
  st.quantity = "irradiance";
  st.focal_length_m = f;
  st.mask = mask;
  st.dynamic_range_decades = 4;
  Polyline track;
  track.label = "star track";
  track.colour = cv::Scalar(255, 255, 255);
  track.line = LineStyle::dashed;
  for (int k = 0; k < 9; ++k) {
    const double x = -1.3 * b[2] + k * 2.6 * b[2] / 8;
    r.add_gaussian_spot(x, y, 0.04e-3, 1e-10);
  }
  track.points = {{-1.4 * b[2] * 1e3, y * 1e3}, {1.4 * b[2] * 1e3, y * 1e3}};
  st.overlays_mm = {track};
  const Figure fig = focal_map_figure(r, st);
  EXPECT_TRUE(fig.axes().colour_bar->clipped_low);  // the tail below max/1e4 is drawn at the floor end
  write_and_check(fig, {760, 820}, "slit_crossing.png");
}

TEST(PlotDemo, PhotomultiplierWaveform) {
  WaveformPlot w;
  w.title = "Photomultiplier current of a 3.5 mag star crossing the N-slit";
  const double t1 = 0.0123, t2 = 0.0241, width = 0.0009;
  for (int i = 0; i < 800; ++i) {
    const double t = -0.004 + i * 0.0328 / 800;
    double s = 4e-10 + 2e-10 * std::sin(i * 12.9898) * std::sin(i * 4.1);  // deterministic "noise"
    for (double tc : {0.0, t1, t2}) s += 3e-9 * std::exp(-std::pow((t - tc) / width, 2));
    w.time_s.push_back(t);
    w.signal.push_back(s);
  }
  w.threshold = 1.9e-9;
  w.detected = {{-0.0002, "t0"}, {t1 - 0.0002, "t1"}, {t2 - 0.0002, "t2"}};
  w.truth = {{0, ""}, {t1, ""}, {t2, "true times"}};
  write_and_check(waveform_figure(w), kDefaultFigureSize, "waveform.png");
}

TEST(PlotDemo, EquirectangularReflectanceMap) {
  EquirectMap m;
  m.values = cv::Mat1f(180, 288);  // TOMS layout: 1° × 1.25°, rows south → north
  for (int i = 0; i < 180; ++i)
    for (int j = 0; j < 288; ++j) {
      const double lat = -89.5 + i, lon = -179.375 + 1.25 * j;
      m.values(i, j) = static_cast<float>(0.08 + 0.25 * std::exp(-std::pow(lat / 8, 2)) + (std::abs(lat) > 65 ? 0.55 : 0) +
                                          0.1 * std::pow(std::sin(lon * 0.05) * std::cos(lat * 0.1), 2));
    }
  EquirectStyle st;
  st.title = "Reflectance, visible cap (H = 700 km) and terminator";
  const double alpha_deg = rad_to_deg(std::asin(6378.3 / (6378.3 + 700)));
  Polyline cap;
  cap.label = "visible cap";
  cap.points = small_circle(10, 170, 90 - alpha_deg);
  cap.line_width_px = 2;
  Polyline term;
  term.label = "terminator";
  term.points = small_circle(20, 120, 90);
  term.colour = cv::Scalar(0, 200, 255);
  term.line = LineStyle::dashed;
  term.line_width_px = 2;
  st.overlays_deg = {cap, term};
  st.points_deg = {PointMark{"sub-satellite point", {170, 10}, cv::Scalar(0, 0, 255)},
                   PointMark{"sub-solar point", {120, 20}, cv::Scalar(0, 220, 255), Marker::circle}};
  write_and_check(equirect_map_figure(m, st), {1000, 540}, "reflectance_map.png");
}

}  // namespace
}  // namespace stray::plot
