// End-to-end runs of `stray detect` (docs/cli.md): JSON keys and types; more stray light lowers the
// S/N and the limiting magnitude; a very bright focal irradiance trips the HV-cut flag; the
// margin is S/N over the threshold; bad values exit 2 naming the flag.
// With --scenario the verdict is the scenario detector's at the scenario's worst focal stray
// irradiance E = max over the albedo cases and orbit samples of (albedo + Sun) at the focal plane:
// E is the sum of its albedo and Sun parts, the worst albedo case is at least every case of
// `stray run` on the same scenario and seed (one chain computes both), the verdict is a function
// of E alone (the same S/N as `--scenario --stray-w-m2 E`), and the smallest margin of that run is
// the margin at E (S/N falls as the stray light grows). --stray-w-m2 with --scenario takes the
// scenario's detector; --detector and --threshold given explicitly override it.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "cli/cli_run.h"

namespace {
namespace fs = std::filesystem;


using Outcome = stray::test::CliRun;
Outcome detect(const std::string& args) { return stray::test::run_stray("detect " + args); }
std::string fmt_e(const std::string& prefix, double e) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", e);
  return prefix + buf;
}

TEST(DetectCli, PmtVerdict) {
  const Outcome a = detect("--stray-w-m2 1e-9 --json"), b = detect("--stray-w-m2 1e-4 --json --threshold 4");
  ASSERT_EQ(a.code, 0) << a.err;
  ASSERT_EQ(b.code, 0) << b.err;
  const auto ja = nlohmann::json::parse(a.out), jb = nlohmann::json::parse(b.out);
  ASSERT_TRUE(ja["detected"].is_boolean());
  for (const char* k : {"snr", "threshold", "margin", "limiting_magnitude", "stray_power_w", "stray_current_a"})
    ASSERT_TRUE(ja[k].is_number()) << k;
  EXPECT_GT(ja["snr"].get<double>(), jb["snr"].get<double>());
  EXPECT_GT(ja["limiting_magnitude"].get<double>(), jb["limiting_magnitude"].get<double>());
  EXPECT_DOUBLE_EQ(jb["threshold"].get<double>(), 4.0);
  EXPECT_NEAR(jb["margin"].get<double>(), jb["snr"].get<double>() / 4.0, 1e-12);
  EXPECT_EQ(jb["detected"].get<bool>(), jb["snr"].get<double>() >= 4.0);
  EXPECT_FALSE(ja["hv_cut"].get<bool>());
  const Outcome c = detect("--stray-w-m2 100 --json");
  ASSERT_EQ(c.code, 0);
  EXPECT_TRUE(nlohmann::json::parse(c.out)["hv_cut"].get<bool>());
  EXPECT_FALSE(nlohmann::json::parse(c.out)["detected"].get<bool>());  // a cut high voltage detects nothing
}

TEST(DetectCli, ArrayVerdict) {
  const Outcome a = detect("--stray-w-m2 1e-6 --detector array --set exposure_s=0.2 --json");
  ASSERT_EQ(a.code, 0) << a.err;
  const auto j = nlohmann::json::parse(a.out);
  EXPECT_EQ(j["detector"], "array");
  EXPECT_TRUE(j["detected"].is_boolean());
  EXPECT_GT(j["star_electrons"].get<double>(), 0);
}

TEST(DetectCli, BadInput) {
  Outcome r = detect("--scenario some.toml --json");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("some.toml"), std::string::npos) << r.err;
  r = detect("--json");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--stray-w-m2"), std::string::npos) << r.err;
  r = detect("--stray-w-m2 -3");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--stray-w-m2"), std::string::npos) << r.err;
  EXPECT_EQ(detect("--stray-w-m2 1e-8 --detector camera").code, 2);
  r = detect("--stray-w-m2 1e-8 --set bogus=1");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("bogus"), std::string::npos);
  EXPECT_EQ(detect("--stray-w-m2 1e-8 --threshold 0").code, 2);
}

const fs::path kScenarios = fs::path(STRAY_SOURCE_DIR) / "tests" / "cli" / "scenarios";

TEST(DetectCli, ScenarioWorstFocalStray) {
  const fs::path scenario = kScenarios / "fast_starmapper.toml";
  const Outcome a = detect("--scenario " + scenario.string() + " --json");
  ASSERT_EQ(a.code, 0) << a.err;
  const auto j = nlohmann::json::parse(a.out);
  for (const char* k : {"snr", "threshold", "margin", "limiting_magnitude", "stray_power_w", "stray_irradiance_w_m2",
                        "stray_albedo_w_m2", "stray_sun_w_m2"})
    ASSERT_TRUE(j[k].is_number()) << k;
  ASSERT_TRUE(j["detected"].is_boolean());
  EXPECT_EQ(j["detector"], "pmt");
  EXPECT_EQ(j["scenario"], scenario.string());
  ASSERT_TRUE(j["worst_case"].is_string());
  const double e = j["stray_irradiance_w_m2"].get<double>();
  EXPECT_GT(e, 0.0);
  EXPECT_NEAR(e, j["stray_albedo_w_m2"].get<double>() + j["stray_sun_w_m2"].get<double>(), 1e-12 * e);

  // The verdict depends on E only: the same detector at --stray-w-m2 E gives the same S/N.
  const Outcome b = detect(fmt_e("--scenario " + scenario.string() + " --json --stray-w-m2 ", e));
  ASSERT_EQ(b.code, 0) << b.err;
  const auto jb = nlohmann::json::parse(b.out);
  EXPECT_EQ(jb["worst_case"], "--stray-w-m2");
  EXPECT_NEAR(jb["snr"].get<double>(), j["snr"].get<double>(), 1e-9 * j["snr"].get<double>());

  // `stray run` of the same scenario: every albedo case's focal stray ≤ E, and its smallest
  // margin is the margin at E.
  const fs::path out = fs::temp_directory_path() / ("stray_detect_cli_run_" + std::to_string(getpid()));
  fs::remove_all(out);
  const Outcome r = stray::test::run_stray("run " + scenario.string() + " --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.err;
  const auto summary = nlohmann::json::parse(stray::test::slurp(out / "summary.json"));
  const std::string text = summary.dump();
  EXPECT_LE(summary["headline"]["worst_orbit_focal_w_m2"].get<double>(), e * (1 + 1e-12)) << text.substr(0, 400);
  EXPECT_NEAR(summary["headline"]["min_margin"].get<double>(), j["margin"].get<double>(),
              1e-9 * j["margin"].get<double>());
  fs::remove_all(out);
}

TEST(DetectCli, ScenarioDetectorAndOverrides) {
  const fs::path scenario = kScenarios / "fast_array.toml";
  // --stray-w-m2 with --scenario: no trace, the scenario's array detector and threshold 5.
  const Outcome a = detect("--scenario " + scenario.string() + " --stray-w-m2 1e-8 --json");
  ASSERT_EQ(a.code, 0) << a.err;
  const auto ja = nlohmann::json::parse(a.out);
  EXPECT_EQ(ja["detector"], "array");
  EXPECT_DOUBLE_EQ(ja["threshold"].get<double>(), 5.0);
  EXPECT_DOUBLE_EQ(ja["stray_irradiance_w_m2"].get<double>(), 1e-8);
  // Explicit flags win.
  const Outcome b = detect("--scenario " + scenario.string() + " --stray-w-m2 1e-8 --threshold 3 --detector pmt --json");
  ASSERT_EQ(b.code, 0) << b.err;
  const auto jb = nlohmann::json::parse(b.out);
  EXPECT_EQ(jb["detector"], "pmt");
  EXPECT_DOUBLE_EQ(jb["threshold"].get<double>(), 3.0);
  // A bad scenario exits 2 naming the file and line of the key.
  const fs::path bad = fs::temp_directory_path() / ("stray_detect_bad_" + std::to_string(getpid()) + ".toml");
  std::ofstream(bad) << "[detector]\ntype = \"camera\"\n";
  const Outcome c = detect("--scenario " + bad.string() + " --json");
  EXPECT_EQ(c.code, 2);
  EXPECT_NE(c.err.find(bad.filename().string() + ":2"), std::string::npos) << c.err;
  EXPECT_TRUE(c.out.empty());
  fs::remove(bad);
  EXPECT_EQ(detect("--stray-w-m2 1e-8 --quick").code, 2);
}

}  // namespace
