// End-to-end `stray render --scenario S.toml --out map.png` (issue 7): the focal-plane map of the
// Earth source of the scenario's albedo case (uniform ρ = 0.3, H = 500 km, φ = 22.5°, Sun at
// (0°, 20°), cells within 65° of the boresight) through a bare Lambertian tube of radius 28 mm (= the
// lens radius) and length 20 mm, f = 100 mm, on a 450 mm square map (it holds every direct spot,
// f·tan 65° = 214 mm). Expected:
//  - calibration: Σ E·A_pixel of the TIFF = the sidecar's integral_w = the landing power the
//    estimator tallied (float32 pixels), and the sidecar states it in its "calibration" sentence;
//  - the map's mean irradiance equals albedo::trace_earth on a focal receiver of the map's rectangle
//    with the same seed and paths (the same estimator, one mechanism), to rounding of the extent;
//  - direct light: cell k is a collimated beam of normal irradiance E_n,k from θ_k, so the tube
//    passes E_n,k·cosθ_k·A(R, R, L tanθ_k) to the lens (A the overlap of two circles of radius R at
//    distance L tanθ_k), all landing on the map: direct power = Σ_k that, within 3σ + 0.5 % (the
//    tube is a 128-gon about the circle);
//  - `--source sun`: the Sun at (0°, 20°) seen with φ = 22.5° is a collimated source from
//    cos θ = n1·ŝ = cos 20° sin 22.5° + sin 20° cos 22.5° (θ = 47.5°) carrying E_s, so the direct
//    power is E_s·cosθ·A(R, R, L tanθ), within 3σ + 0.5 %;
//  - a bad --elevation-deg exits 2 naming the flag with no file left.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "albedo/albedo_scene.h"
#include "albedo/earth_source.h"
#include "albedo/entrance_irradiance.h"
#include "cli/cli_run.h"
#include "cli/test_obj.h"
#include "core/units.h"
#include "raytrace/material_map.h"
#include "raytrace/scene.h"
#include "study/run_setup.h"
#include "study/scenario.h"

namespace {
using stray::test::CliRun;
namespace fs = std::filesystem;
constexpr double kPi = 3.14159265358979323846;

fs::path write_scenario(const fs::path& dir) {
  {
    std::ofstream f(dir / "tube.obj");
    const int n = 128;
    stray::test::write_obj_tube(f, 28.0 / std::cos(kPi / n), 20, n);
  }
  const fs::path path = dir / "earth.toml";
  std::ofstream f(path);
  f << "[baffle]\nmesh = \"tube.obj\"\nunits = \"mm\"\n"
       "[materials]\nassign = [\"*=lambertian:0.1\"]\n"
       "[optics]\naperture_radius_mm = 28.0\nfocal_length_mm = 100.0\n"
       "[focal_plane]\nmask = \"none\"\n"
       "[pst]\nangles_deg = \"0:90:1\"\nexclusion_angle_deg = 25\n"
       "[earth]\nreflectance = \"uniform\"\nuniform_reflectance = 0.3\nstep_deg = 1.0\n"
       "[albedo]\naltitudes_km = \"500:800:100\"\nelevations_deg = \"22.5\"\nfov_deg = 65.0\n"
       "[detector]\ntype = \"array\"\n";
  return path;
}

double circle_overlap_m2(double r, double d) {
  if (d >= 2 * r) return 0.0;
  return 2 * r * r * std::acos(d / (2 * r)) - 0.5 * d * std::sqrt(4 * r * r - d * d);
}

TEST(RenderScenarioCli, EarthMapIsCalibratedAndMatchesTraceEarthAndDirectClosedForm) {
  const fs::path dir = stray::test::scratch_dir("stray_render_scenario_cli");
  const fs::path toml = write_scenario(dir), png = dir / "earth.png";
  const CliRun r = stray::test::run_stray("render --scenario " + toml.string() + " --out " + png.string() +
                                          " --pixels 90 --size-mm 450 --rays 40000 --size 700x600 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  ASSERT_TRUE(fs::exists(dir / "earth.tiff"));
  ASSERT_TRUE(fs::exists(dir / "earth.json"));
  const cv::Mat image = cv::imread(png.string(), cv::IMREAD_COLOR);
  ASSERT_FALSE(image.empty());
  EXPECT_EQ(image.cols, 700);
  EXPECT_EQ(image.rows, 600);

  std::ifstream sidecar_in(dir / "earth.json");
  const nlohmann::json sidecar = nlohmann::json::parse(sidecar_in);
  const cv::Mat map = cv::imread((dir / "earth.tiff").string(), cv::IMREAD_UNCHANGED);
  ASSERT_EQ(map.type(), CV_32FC1);
  double sum = 0;
  for (int row = 0; row < map.rows; ++row)
    for (int col = 0; col < map.cols; ++col) sum += map.at<float>(row, col);
  const double integral_w = sidecar.at("integral_w").get<double>();
  EXPECT_NEAR(integral_w, sum * sidecar.at("pixel_area_m2").get<double>(), 1e-9 * integral_w);
  const std::string sentence = sidecar.at("calibration").get<std::string>();
  EXPECT_NE(sentence.find("W/m2"), std::string::npos) << sentence;
  EXPECT_NE(sentence.find("integral_w"), std::string::npos) << sentence;
  EXPECT_NE(sentence.find("altitude 500 km"), std::string::npos) << sentence;

  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j.at("altitude_km").get<double>(), 500.0);  // the first of the scenario's altitudes
  EXPECT_EQ(j.at("elevation_deg").get<double>(), 22.5);
  const double landing = j.at("landing_power_w").get<double>();
  EXPECT_GT(j.at("scattered_power_w").get<double>(), 0.0);
  EXPECT_NEAR(integral_w, landing, 1e-6 * landing);  // float32 pixels
  const auto extent = sidecar.at("extent_mm");
  const double hx = 0.5e-3 * (extent[1].get<double>() - extent[0].get<double>());
  const double hy = 0.5e-3 * (extent[3].get<double>() - extent[2].get<double>());
  const double area = 4 * hx * hy;
  EXPECT_NEAR(landing, j.at("map_mean_irradiance_w_m2").get<double>() * area, 1e-9 * landing);

  // The same case in process, through the library.
  using namespace stray;
  const study::RunSetup setup = study::setup_run(study::Scenario::load(toml), false, 1);
  const albedo::AlbedoScene earth = albedo::orbit_frame_scene(setup.earth_radius_m, 500e3, deg_to_rad(22.5),
                                                              setup.sun_theta_rad, setup.sun_phi_rad, {}, setup.solar_w_m2);
  const raytrace::Scene scene(setup.mesh);
  raytrace::PstProblem problem;
  problem.scene = &scene;
  problem.materials = raytrace::assign_materials(setup.rules, scene.part_names());
  problem.receiver = raytrace::Receiver::focal_plane(0.028, 0.1, geometry::FocalMask::rectangle(hx, hy))
                         .with_lens_scatter(setup.lens_scatter);
  raytrace::PstOptions options = setup.pst_options;
  options.paths_per_angle = 40000;
  albedo::IntegrationOptions integration = setup.integration;
  integration.spectrum = false;
  const albedo::EarthTraceResult traced = albedo::trace_earth(earth, setup.grid, integration, problem, options);
  EXPECT_NEAR(j.at("map_mean_irradiance_w_m2").get<double>(), traced.irradiance_w_m2, 1e-9 * traced.irradiance_w_m2);
  EXPECT_EQ(j.at("earth_cells").get<std::size_t>(), traced.cells);

  double direct_exact_w = 0;
  for (const albedo::EarthCell& c : albedo::sunlit_visible_cells(earth, setup.grid, integration)) {
    const double t = c.off_axis_rad;
    ASSERT_LT(0.1 * std::tan(t), hx);  // every direct spot lands on the map
    direct_exact_w += c.normal_irradiance_w_m2 * std::cos(t) * circle_overlap_m2(0.028, 0.02 * std::tan(t));
  }
  const double sigma_w = j.at("map_mean_irradiance_err_w_m2").get<double>() * area;
  EXPECT_GT(direct_exact_w, 0.0);
  EXPECT_NEAR(j.at("direct_power_w").get<double>(), direct_exact_w, 3 * sigma_w + 0.005 * direct_exact_w);
}

TEST(RenderScenarioCli, SunSourceDirectPowerIsTheCollimatedClosedForm) {
  const fs::path dir = stray::test::scratch_dir("stray_render_scenario_cli");
  const fs::path toml = write_scenario(dir), png = dir / "sun.png";
  const CliRun r = stray::test::run_stray("render --scenario " + toml.string() + " --source sun --out " + png.string() +
                                          " --pixels 90 --size-mm 450 --rays 20000 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  const double deg = kPi / 180;
  const double cos_t = std::cos(20 * deg) * std::sin(22.5 * deg) + std::sin(20 * deg) * std::cos(22.5 * deg);
  const double t = std::acos(cos_t);
  EXPECT_NEAR(j.at("sun_off_axis_deg").get<double>(), t / deg, 1e-9);
  const double e_s = 1366.9 * 0.65 / 1.07;
  const double exact_w = e_s * cos_t * circle_overlap_m2(0.028, 0.02 * std::tan(t));
  const double area = 0.45 * 0.45;
  const double sigma_w = j.at("map_mean_irradiance_err_w_m2").get<double>() * area;
  EXPECT_NEAR(j.at("direct_power_w").get<double>(), exact_w, 3 * sigma_w + 0.005 * exact_w);
  EXPECT_NEAR(j.at("map").at("integral_w").get<double>(), j.at("landing_power_w").get<double>(),
              1e-6 * j.at("landing_power_w").get<double>());
}

TEST(RenderScenarioCli, BadElevationExitsTwoWithNoFile) {
  const fs::path dir = stray::test::scratch_dir("stray_render_scenario_cli");
  const fs::path toml = write_scenario(dir), png = dir / "bad.png";
  for (const std::string phi : {"95", "nan"}) {
    const CliRun r = stray::test::run_stray("render --scenario " + toml.string() + " --elevation-deg " + phi +
                                            " --rays 100 --out " + png.string());
    EXPECT_EQ(r.code, 2) << phi;
    EXPECT_NE(r.err.find("--elevation-deg"), std::string::npos) << phi << ": " << r.err;
    EXPECT_FALSE(fs::exists(png)) << phi;
    EXPECT_FALSE(fs::exists(dir / "bad.tiff")) << phi;
  }
}

}  // namespace
