// End-to-end runs of `stray albedo` (docs/cli.md): the reference table of docs/model.md §2 as JSON (24 cases;
// E_G falls as the baffle tilts away from the Earth and as the satellite climbs, since the Earth's
// disk then sits farther off axis and subtends less), the shared TOMS and CERES files, --pst and
// --spectrum outputs, the orbit sweep, and exit status 2 with a message naming the flag/file on bad
// input without leaving an output file behind.
// `stray albedo map`: the drawn geometry against closed forms. Cap half-angle = acos(R/(R+H));
// with the default placement (sub-satellite point 0°N 0°E, orbit-frame Z towards north) the Sun at
// (θ_sun, Φ_sun) in the orbit frame is the sub-solar point (lat Φ_sun, lon θ_sun); with the
// sub-satellite point at (lat0, lon0) and heading 0 the frame is (X up, Y east, Z north) there, so
// sin(lat_sun) = sin lat0 cosΦ cosθ + cos lat0 sinΦ and the longitude offset is
// atan2(cosΦ sinθ, cos lat0 cosΦ cosθ − sin lat0 sinΦ); the entrance plane n1·(P − G) = 0 meets the
// sphere in a circle of angular radius acos((R+H) sin φ / R) about n1.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "cli/cli_run.h"

namespace {
using stray::test::CliRun;
namespace fs = std::filesystem;


CliRun run(const std::string& args) { return stray::test::run_stray(args); }

fs::path scratch() { return stray::test::scratch_dir("stray_albedo_cli"); }

TEST(AlbedoCli, ReferenceTableAsJson) {
  const CliRun r = run("albedo --uniform 0.30 --altitude-km 500:800:100 --elevation-deg 22.5:35:2.5 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["cases"].size(), 24u);
  double previous = 1e9;
  for (std::size_t k = 0; k < 24; ++k) {
    const auto& c = j["cases"][k];
    EXPECT_NEAR(c["altitude_km"].get<double>(), 500.0 + 100.0 * (k / 6), 1e-6);
    EXPECT_NEAR(c["elevation_deg"].get<double>(), 22.5 + 2.5 * (k % 6), 1e-9);
    const double e = c["entrance_irradiance_w_m2"].get<double>();
    EXPECT_GT(e, 0.0);
    if (k % 6) {
      EXPECT_LT(e, previous);  // falls with φ
    }
    if (k >= 6) {
      EXPECT_LT(e, j["cases"][k - 6]["entrance_irradiance_w_m2"].get<double>());  // falls with H
    }
    previous = e;
    EXPECT_FALSE(c.contains("exit_irradiance_w_m2"));
  }
  EXPECT_EQ(j["grid"]["missing_cells_filled"], 0);
}

TEST(AlbedoCli, TextTableHasUnits) {
  const CliRun r = run("albedo --uniform 0.3 --altitude-km 500 --elevation-deg 22.5");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("H [km]"), std::string::npos);
  EXPECT_NE(r.out.find("E_G [W/m²]"), std::string::npos);
}

TEST(AlbedoCli, SharedGridsTomsDailyGapsAndCeres) {
  const fs::path daily = fs::path(STRAY_SHARED_DATA_DIR) / "toms/toms_2005-01-01_daily_L3.txt";
  const fs::path ceres = fs::path(STRAY_SHARED_DATA_DIR) / "ceres/ceres2018_all_sky_1x1.csv";
  ASSERT_TRUE(fs::exists(daily) && fs::exists(ceres)) << "reference data missing from assets/data";
  CliRun r = run("albedo --grid " + daily.string() + " --altitude-km 600 --elevation-deg 25 --subsat-deg -60,30 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  auto j = nlohmann::json::parse(r.out);
  EXPECT_GT(j["grid"]["missing_cells_filled"].get<int>(), 0);
  EXPECT_GT(j["cases"][0]["entrance_irradiance_w_m2"].get<double>(), 0.0);
  r = run("albedo --grid " + ceres.string() + " --sat-km 7000,0,0 --sun-dir 1,0,0 --boresight=-1,0,0 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["grid"]["columns"], 360);
  EXPECT_GT(j["cases"][0]["entrance_irradiance_w_m2"].get<double>(), 10.0);
}

TEST(AlbedoCli, PstAndSpectrumOutputs) {
  const fs::path d = scratch();
  {
    std::ofstream p(d / "pst.csv");
    p << "theta_deg,psi_deg,pst,pst_err,direct,scattered,order1,order2,order3plus\n"
         "30,0,1e-4,1e-6,0,1e-4,1e-4,0,0\n60,0,1e-6,1e-8,0,1e-6,1e-6,0,0\n90,0,1e-8,1e-10,0,1e-8,1e-8,0,0\n";
  }
  const CliRun r = run("albedo --uniform 0.3 --altitude-km 600 --elevation-deg 22.5 --pst " + (d / "pst.csv").string() +
                    " --spectrum " + (d / "spec.csv").string() + " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  const auto& c = j["cases"][0];
  EXPECT_GT(c["exit_irradiance_w_m2"].get<double>(), 0.0);
  EXPECT_GT(c["exit_irradiance_err_w_m2"].get<double>(), 0.0);
  EXPECT_TRUE(c["focal_irradiance_w_m2"].is_null());
  EXPECT_TRUE(j.contains("pst_convention"));
  // Exit irradiance lies between the extreme PST values times E_n.
  EXPECT_LT(c["exit_irradiance_w_m2"].get<double>(), 1e-4 * c["normal_irradiance_w_m2"].get<double>());
  std::ifstream s(d / "spec.csv");
  std::string header;
  std::getline(s, header);
  EXPECT_EQ(header.rfind("altitude_km,elevation_deg,theta_min_deg,theta_max_deg", 0), 0u) << header;
  fs::remove_all(d);
}

// --write-grid writes the map in the TOMS layout; reading it back gives the same E_G to the 1 %
// quantisation of the format (the synthetic bands are whole percent, so exactly the same here).
TEST(AlbedoCli, WrittenGridReadsBack) {
  const fs::path d = scratch();
  const std::string geo = " --altitude-km 600 --elevation-deg 25 --subsat-deg 40,10 --json";
  CliRun a = run("albedo --synthetic --write-grid " + (d / "g.txt").string() + geo);
  ASSERT_EQ(a.code, 0) << a.err;
  CliRun b = run("albedo --grid " + (d / "g.txt").string() + geo);
  ASSERT_EQ(b.code, 0) << b.err;
  const auto ja = nlohmann::json::parse(a.out), jb = nlohmann::json::parse(b.out);
  EXPECT_DOUBLE_EQ(ja["cases"][0]["entrance_irradiance_w_m2"].get<double>(),
                   jb["cases"][0]["entrance_irradiance_w_m2"].get<double>());
  EXPECT_EQ(jb["grid"]["rows"], 180);
  fs::remove_all(d);
}

TEST(AlbedoCli, OrbitSweepWritesSeries) {
  const fs::path d = scratch();
  const CliRun r = run("albedo orbit --uniform 0.3 --altitude-km 700 --inclination-deg 98 --date 2005-06-21T00:00 "
                    "--samples 12 --step-deg 0.5 --out " + (d / "series.csv").string() + " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["samples"], 12);
  std::ifstream s(d / "series.csv");
  std::string line;
  int lines = 0;
  while (std::getline(s, line)) ++lines;
  EXPECT_EQ(lines, 13);
  fs::remove_all(d);
}

TEST(AlbedoCli, BadInputExitsTwoNamingTheCauseAndLeavesNoFile) {
  const fs::path d = scratch();
  CliRun r = run("albedo --uniform 1.5 --altitude-km 500 --elevation-deg 20 --json");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--uniform"), std::string::npos) << r.err;
  {
    std::ofstream g(d / "bad.csv");
    g << "0.1,0.2\n0.3,nan\n";
  }
  r = run("albedo --grid " + (d / "bad.csv").string() + " --altitude-km 500 --elevation-deg 20 --spectrum " +
          (d / "spec.csv").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("bad.csv: line 2"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(d / "spec.csv"));
  r = run("albedo --uniform 0.3 --altitude-km 500:400:100 --elevation-deg 20");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--altitude-km"), std::string::npos) << r.err;
  r = run("albedo --uniform 0.3 --altitude-km 500 --elevation-deg 20 --sat-km 7000,0,0");
  EXPECT_EQ(r.code, 2);
  r = run("albedo --uniform 0.3 --sat-km 6000,0,0 --sun-dir 1,0,0 --boresight=-1,0,0");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--sat-km"), std::string::npos) << r.err;
  r = run("albedo --altitude-km 500 --elevation-deg 20");
  EXPECT_EQ(r.code, 2);
  r = run("albedo orbit --uniform 0.3 --date 2005-02-30x --out " + (d / "s.csv").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--date"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(d / "s.csv"));
  fs::remove_all(d);
}

TEST(AlbedoCli, MapGeometryMatchesClosedFormsAndPlotIsWritten) {
  const double pi = 3.14159265358979323846, deg = pi / 180, R = 6378.3;
  const fs::path dir = scratch(), png = dir / "map.png";
  const CliRun r = run("albedo map --synthetic --altitude-km 700 --elevation-deg 30 --sun-deg 40,15 --step-deg 0.5 "
                       "--plot " + png.string() + " --size 900x500 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_NEAR(j["cap_half_angle_deg"].get<double>(), std::acos(R / (R + 700)) / deg, 1e-9);
  EXPECT_NEAR(j["subsatellite_lat_deg"].get<double>(), 0.0, 1e-9);
  EXPECT_NEAR(j["subsatellite_lon_deg"].get<double>(), 0.0, 1e-9);
  EXPECT_NEAR(j["subsolar_lat_deg"].get<double>(), 15.0, 1e-9);
  EXPECT_NEAR(j["subsolar_lon_deg"].get<double>(), 40.0, 1e-9);
  EXPECT_NEAR(j["entrance_plane_radius_deg"].get<double>(), std::acos((R + 700) * std::sin(30 * deg) / R) / deg, 1e-9);
  EXPECT_GT(j["entrance_irradiance_w_m2"].get<double>(), 0.0);
  EXPECT_LT(j["contributing_area_km2"].get<double>(), j["visible_cap_area_km2"].get<double>());
  const cv::Mat image = cv::imread(png.string(), cv::IMREAD_COLOR);
  ASSERT_FALSE(image.empty());
  EXPECT_EQ(image.cols, 900);
  EXPECT_EQ(image.rows, 500);

  const double lat0 = 35, lon0 = -60, th = 40, ph = 15;
  const CliRun moved = run("albedo map --uniform 0.3 --altitude-km 500 --elevation-deg 22.5 --sun-deg 40,15 "
                           "--subsat-deg 35,-60 --json");
  ASSERT_EQ(moved.code, 0) << moved.err;
  const auto m = nlohmann::json::parse(moved.out);
  const double sin_lat = std::sin(lat0 * deg) * std::cos(ph * deg) * std::cos(th * deg) + std::cos(lat0 * deg) * std::sin(ph * deg);
  const double dlon = std::atan2(std::cos(ph * deg) * std::sin(th * deg),
                                 std::cos(lat0 * deg) * std::cos(ph * deg) * std::cos(th * deg) -
                                     std::sin(lat0 * deg) * std::sin(ph * deg));
  EXPECT_NEAR(m["subsatellite_lat_deg"].get<double>(), lat0, 1e-9);
  EXPECT_NEAR(m["subsatellite_lon_deg"].get<double>(), lon0, 1e-9);
  EXPECT_NEAR(m["subsolar_lat_deg"].get<double>(), std::asin(sin_lat) / deg, 1e-9);
  EXPECT_NEAR(m["subsolar_lon_deg"].get<double>(), lon0 + dlon / deg, 1e-9);
  EXPECT_NEAR(m["cap_half_angle_deg"].get<double>(), std::acos(R / (R + 500)) / deg, 1e-9);
}

TEST(AlbedoCli, MapBadInputExitsTwoWithNoFile) {
  const fs::path dir = scratch(), png = dir / "bad.png";
  for (const std::string args : {"--uniform 0.3 --altitude-km -5 --elevation-deg 30",
                                 "--uniform 0.3 --altitude-km 500 --elevation-deg 95",
                                 "--uniform 0.3 --synthetic --altitude-km 500 --elevation-deg 30"}) {
    const CliRun r = run("albedo map " + args + " --plot " + png.string());
    EXPECT_EQ(r.code, 2) << args;
    EXPECT_FALSE(r.err.empty()) << args;
    EXPECT_FALSE(fs::exists(png)) << args;
  }
  const CliRun r = run("albedo map --uniform 0.3 --altitude-km 500 --elevation-deg 30 --plot " + (dir / "x.jpg").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--plot"), std::string::npos) << r.err;
}

}  // namespace
