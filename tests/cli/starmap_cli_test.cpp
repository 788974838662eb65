// End-to-end runs of `stray starmap` (docs/cli.md): the JSON keys of snr/scan/slit/filter, the S/N
// recomputed from the printed components (S/N = I / sqrt(Σ i_x²)), a scan of a catalogue the
// test writes (two stars on the ecliptic pole axis are in the band all year), α = 1 with the
// ideal filter, and exit status 2 with a message naming the flag/key on bad input.
// `slit --composite`: a PNG of the stated size; its four frames sit at the true crossings of the
// first straight slit (x = −f tan(a/2) = −2.6186 mm for f = 100 mm, a = 3°), half-way to the
// diagonal (in the dark: 0 % transmitted), on the diagonal and on the second slit (x = +2.6186 mm),
// the spot (r = 0.005° < w/2) wholly transmitted at the three crossings.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "cli/cli_run.h"

namespace {
namespace fs = std::filesystem;


using Result = ::stray::test::CliRun;
Result stray(const std::string& args) { return ::stray::test::run_stray(args); }

TEST(StarmapCli, SnrComponentsAddUp) {
  const Result r = stray("starmap snr --json --stray-w-m2 1e-7 --set excess_noise_factor=2");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  for (const char* k : {"signal_a", "noise_a", "snr", "shot_signal_a", "shot_background_a", "shot_dark_a", "shot_stray_a", "stray_a"})
    ASSERT_TRUE(j.contains(k)) << k;
  const double sum2 = std::pow(j["shot_signal_a"].get<double>(), 2) + std::pow(j["shot_background_a"].get<double>(), 2) +
                      std::pow(j["shot_dark_a"].get<double>(), 2) + std::pow(j["shot_stray_a"].get<double>(), 2);
  EXPECT_NEAR(j["noise_a"].get<double>(), std::sqrt(sum2), 1e-6 * j["noise_a"].get<double>());
  EXPECT_NEAR(j["snr"].get<double>(), j["signal_a"].get<double>() / j["noise_a"].get<double>(), 1e-9);
  // Shot noise with F = 2: i_dark² = 2e·I_t·Δf·F.
  const double e = 1.602176634e-19;
  EXPECT_NEAR(std::pow(j["shot_dark_a"].get<double>(), 2), 2 * e * 1.28e-14 * 10 * 2, 1e-40);
  EXPECT_NEAR(j["stray_power_w"].get<double>(), 1e-7 * j["slit_area_m2"].get<double>(), 1e-25);
}

TEST(StarmapCli, SnrRejectsBadKeys) {
  Result r = stray("starmap snr --set no_such_key=1 --json");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("no_such_key"), std::string::npos) << r.err;
  r = stray("starmap snr --set aperture_mm=abc");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("aperture_mm"), std::string::npos) << r.err;
  r = stray("starmap snr --stray-w-m2 -1");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--stray-w-m2"), std::string::npos) << r.err;
  r = stray("starmap snr --help");
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("cathode_sensitivity_ua_lm"), std::string::npos);
}

TEST(StarmapCli, ScanOfAWrittenCatalogue) {
  const fs::path cat = fs::temp_directory_path() / ("stray_starmap_cli_" + std::to_string(getpid()) + ".csv");
  // Ecliptic poles (RA 270°, Dec 66.5607°) and (RA 90°, Dec −66.5607°): always in the band.
  std::ofstream(cat) << "ra_deg,dec_deg,vmag\n270,66.5607,2.0\n90,-66.5607,3.0\n10,10,5.0\n";
  Result r = stray("starmap scan --catalog " + cat.string() + " --vmax 3.5 --step-deg 10 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["min"].get<int>(), 2);
  EXPECT_EQ(j["max"].get<int>(), 2);
  EXPECT_EQ(j["samples"].get<int>(), 36);
  EXPECT_EQ(j["stars_brighter"].get<int>(), 2);
  EXPECT_NEAR(j["expected"].get<double>(), 2 * std::sin(3.0 * M_PI / 180), 1e-12);
  std::ofstream(cat) << "ra_deg,dec_deg,vmag\n270,66.5607,2.0\n90,oops,3.0\n";
  r = stray("starmap scan --catalog " + cat.string() + " --json");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find(cat.string() + ": line 3"), std::string::npos) << r.err;
  fs::remove(cat);
  EXPECT_EQ(stray("starmap scan --vmax abc --json").code, 2);
  EXPECT_EQ(stray("starmap scan --catalog /nonexistent.csv").code, 2);
  EXPECT_EQ(stray("starmap scan --band-deg 0 --catalog /nonexistent.csv").code, 2);
}

TEST(StarmapCli, ScanRealCatalogue) {
  if (!fs::exists("/usr/share/xplanet/stars/BSC")) GTEST_SKIP() << "xplanet not installed";
  const Result r = stray("starmap scan --earth-altitude-km 700 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_LE(j["min"].get<int>(), j["mean"].get<double>());
  EXPECT_LE(j["mean"].get<double>(), j["max"].get<int>());
  EXPECT_LE(j["visible_mean"].get<double>(), j["mean"].get<double>());
  int total = 0;
  for (const auto& h : j["histogram"]) total += h["samples"].get<int>();
  EXPECT_EQ(total, j["samples"].get<int>());
}

TEST(StarmapCli, SlitAndFilter) {
  Result r = stray("starmap slit --latitude-deg 1.5 --threshold 0.5 --trials 20 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  auto j = nlohmann::json::parse(r.out);
  for (const char* k : {"t1_s", "t2_s", "omega_rad_s", "latitude_first_order_deg", "latitude_exact_deg", "latitude_true_deg"})
    ASSERT_TRUE(j.contains(k)) << k;
  EXPECT_NEAR(j["latitude_mask_inverse_deg"].get<double>(), 1.5, 1e-4);
  EXPECT_NEAR(j["omega_rad_s"].get<double>() / j["true_omega_rad_s"].get<double>(), 1.0, 1e-5);
  EXPECT_EQ(j["noise"]["trials"].get<int>(), 20);
  EXPECT_EQ(stray("starmap slit --latitude-deg 1 --threshold 1.5").code, 2);
  r = stray("starmap slit --latitude-deg 9");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--latitude-deg"), std::string::npos) << r.err;
  EXPECT_EQ(stray("starmap slit").code, 2);

  r = stray("starmap filter --json");
  ASSERT_EQ(r.code, 0) << r.err;
  j = nlohmann::json::parse(r.out);
  EXPECT_NEAR(j["alpha_with_filter"].get<double>(), 1.0, 1e-12);
  EXPECT_LT(j["alpha_without_filter"].get<double>(), 1.0);
  r = stray("starmap filter --star-i Q7");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("Q7"), std::string::npos);
}

TEST(StarmapCli, SlitCompositeFramesAtTheCrossings) {
  const fs::path dir = fs::temp_directory_path() / ("stray_starmap_composite_" + std::to_string(getpid()));
  fs::create_directories(dir);
  const fs::path png = dir / "crossing.png";
  Result r = stray("starmap slit --latitude-deg 1 --no-noise --composite " + png.string() +
                   " --composite-size 1000x640 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const cv::Mat image = cv::imread(png.string(), cv::IMREAD_COLOR);
  ASSERT_FALSE(image.empty());
  EXPECT_EQ(image.cols, 1000);
  EXPECT_EQ(image.rows, 640);
  const auto j = nlohmann::json::parse(r.out);
  const auto& frames = j["composite"]["frames"];
  ASSERT_EQ(frames.size(), 4u);
  const double offset_mm = 100 * std::tan(1.5 * 3.14159265358979323846 / 180);
  EXPECT_NEAR(frames[0]["x_mm"].get<double>(), -offset_mm, 1e-6);
  EXPECT_NEAR(frames[3]["x_mm"].get<double>(), offset_mm, 1e-6);
  EXPECT_NEAR(frames[0]["transmitted_fraction"].get<double>(), 1.0, 1e-9);
  EXPECT_NEAR(frames[1]["transmitted_fraction"].get<double>(), 0.0, 1e-9);
  EXPECT_NEAR(frames[2]["transmitted_fraction"].get<double>(), 1.0, 1e-9);
  EXPECT_NEAR(frames[3]["transmitted_fraction"].get<double>(), 1.0, 1e-9);
  EXPECT_GT(j["composite"]["spot_power_w"].get<double>(), 0.0);

  const fs::path bad = dir / "bad.jpg";
  r = stray("starmap slit --latitude-deg 1 --no-noise --composite " + bad.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--composite"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(bad));
  fs::remove_all(dir);
}

}  // namespace
