// End-to-end runs of `stray run` (docs/cli.md). Expected: `--print-defaults` prints the scenario
// reference; a bad scenario (unknown key, wrong type, key a module refuses) exits 2 naming the key
// and the file:line and leaves no output folder (nor DIR.tmp) behind, and a failing run leaves the
// previous report intact; a quick run writes report.md, report.html (figures embedded as data
// URIs), summary.json with seed/version/git revision, and the CSVs, and the headline numbers of
// summary.json are the numbers of the CSVs (one computation feeds every file); the same seed
// gives identical numbers with --threads 1 and 2 (per-path seeding, fixed-order reductions).
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli/cli_run.h"

namespace {
namespace fs = std::filesystem;


const fs::path kTmp = fs::temp_directory_path() / ("stray_run_cli_" + std::to_string(getpid()));

using stray::test::CliRun;
CliRun run(const std::string& args) {
  fs::create_directories(kTmp);
  return stray::test::run_stray(args, kTmp);
}

std::string read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

fs::path write_scenario(const std::string& name, const std::string& text) {
  fs::create_directories(kTmp);
  const fs::path p = kTmp / name;
  std::ofstream(p) << text;
  return p;
}

std::vector<std::map<std::string, std::string>> read_csv(const fs::path& p) { return stray::test::read_csv_rows(p); }

bool close(double a, double b) { return std::abs(a - b) <= 1e-7 * std::max(std::abs(a), std::abs(b)) + 1e-300; }

TEST(RunCli, PrintDefaults) {
  const CliRun r = run("run --print-defaults");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("[pst]"), std::string::npos);
  EXPECT_NE(r.out.find("requirement_w_m2 = 1e-7"), std::string::npos);
  // The printed reference is itself a scenario the commands accept (lens-only keys commented out).
  const fs::path reference = write_scenario("reference.toml", r.out);
  const CliRun pst = run("pst --scenario " + reference.string() + " --angles 30 --rays 2000 --json");
  EXPECT_EQ(pst.code, 0) << pst.err;
  EXPECT_NE(r.out.find("# image_plane = \"file\"  (with model = \"lens\" only)"), std::string::npos);
}

TEST(RunCli, BadScenariosExit2NamingKeyAndLineAndWriteNothing) {
  struct Case {
    std::string toml, expect;
  };
  const std::vector<Case> cases = {
      {"[pst]\nrays = 1000\n\n[earth]\nalbedo_typo = 0.3\n", "bad.toml:5: unknown key 'earth.albedo_typo'"},
      {"[orbit]\naltitude_km = \"high\"\n", "bad.toml:2: key 'orbit.altitude_km': expected a number"},
      {"[materials]\nassign = [\"vane*=absorber\"]\n", "bad.toml:2: key 'materials.assign'"},
      {"[detector.pmt]\nno_such = 2\n", "detector.pmt.no_such"},
  };
  for (const auto& c : cases) {
    const fs::path s = write_scenario("bad.toml", c.toml);
    const fs::path out = kTmp / "bad_out";
    fs::remove_all(out);
    const CliRun r = run("run " + s.string() + " --quick --out " + out.string());
    EXPECT_EQ(r.code, 2) << c.toml;
    EXPECT_NE(r.err.find(c.expect), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(out)) << c.toml;
    EXPECT_FALSE(fs::exists(out.string() + ".tmp")) << c.toml;
  }
  EXPECT_EQ(run("run no_such_file.toml --out x").code, 2);
  EXPECT_EQ(run("run --set pst.bogus=1 --out x").code, 2);
  EXPECT_FALSE(fs::exists(kTmp / "x"));
}

class QuickRun : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir1_ = kTmp / "quick1";
    dir2_ = kTmp / "quick2";
    fs::remove_all(dir1_);
    fs::remove_all(dir2_);
    r1_ = run("run --quick --seed 11 --threads 1 --out " + dir1_.string());
    r2_ = run("run --quick --seed 11 --threads 2 --out " + dir2_.string());
  }
  static inline fs::path dir1_, dir2_;
  static inline CliRun r1_, r2_;
};

TEST_F(QuickRun, WritesTheReportAndFiles) {
  ASSERT_EQ(r1_.code, 0) << r1_.err;
  for (const char* f : {"report.md", "report.html", "summary.json", "pst_exit.csv", "pst_focal.csv", "albedo_cases.csv",
                        "detection.csv", "orbit.csv", "pst.png", "paths.png"})
    EXPECT_TRUE(fs::exists(dir1_ / f)) << f;
  EXPECT_FALSE(fs::exists(dir1_.string() + ".tmp"));
  const std::string html = read(dir1_ / "report.html");
  EXPECT_NE(html.find("data:image/png;base64,iVBORw0KGgo"), std::string::npos);  // PNG signature, base64
  EXPECT_EQ(html.find("src=\"pst.png\""), std::string::npos);                      // nothing linked outside
  const auto j = nlohmann::json::parse(read(dir1_ / "summary.json"));
  EXPECT_EQ(j["seed"], 11);
  EXPECT_FALSE(j["version"].get<std::string>().empty());
  EXPECT_FALSE(j["git_revision"].get<std::string>().empty());
  EXPECT_TRUE(j["quick"].get<bool>());
  EXPECT_TRUE(j["scenario"].contains("pst.rays"));
  EXPECT_NE(r1_.err.find("[5/5]"), std::string::npos);  // a progress line per stage
  // The paths at the exclusion angle (`stray paths`): kept, and their share of the forward PST.
  const auto& paths = j["headline"]["paths_at_exclusion"];
  EXPECT_EQ(paths["top"].get<int>(), 30);
  EXPECT_GT(paths["forward_pst"].get<double>(), 0.0);
  EXPECT_GT(paths["top_share"].get<double>(), 0.0);
  EXPECT_LE(paths["top_share"].get<double>(), 1.0 + 1e-12);
  EXPECT_NE(html.find("Where the exit's stray light at the exclusion angle"), std::string::npos);
}

TEST_F(QuickRun, HeadlineNumbersEqualTheCsvs) {
  ASSERT_EQ(r1_.code, 0) << r1_.err;
  const auto j = nlohmann::json::parse(read(dir1_ / "summary.json"));
  const auto& h = j["headline"];
  // Albedo cases: summary vs albedo_cases.csv.
  const auto cases = read_csv(dir1_ / "albedo_cases.csv");
  ASSERT_EQ(cases.size(), j["cases"].size());
  ASSERT_EQ(cases.size(), 24u);
  for (std::size_t i = 0; i < cases.size(); ++i) {
    EXPECT_TRUE(close(std::stod(cases[i].at("exit_irradiance_w_m2")), j["cases"][i]["exit_irradiance_w_m2"]));
    EXPECT_TRUE(close(std::stod(cases[i].at("focal_irradiance_w_m2")), j["cases"][i]["focal_irradiance_w_m2"]));
  }
  // Required elevation: the lowest elevation from which every higher one meets the requirement.
  for (const auto& q : h["required_elevation"]) {
    double lowest = -1;
    std::vector<std::pair<double, bool>> row;
    for (const auto& c : cases)
      if (std::stod(c.at("altitude_km")) == q["altitude_km"].get<double>())
        row.push_back({std::stod(c.at("elevation_deg")), c.at("meets_requirement") == "1"});
    std::sort(row.begin(), row.end());
    for (auto it = row.rbegin(); it != row.rend() && it->second; ++it) lowest = it->first;
    if (lowest < 0) EXPECT_TRUE(q["lowest_elevation_deg"].is_null());
    else EXPECT_DOUBLE_EQ(q["lowest_elevation_deg"].get<double>(), lowest);
  }
  // Detection: min margin and detected-everywhere from detection.csv.
  const auto det = read_csv(dir1_ / "detection.csv");
  double min_margin = 1e308;
  bool all = true;
  for (const auto& d : det) min_margin = std::min(min_margin, std::stod(d.at("margin"))), all = all && d.at("detected") == "1";
  EXPECT_TRUE(close(min_margin, h["min_margin"]));
  EXPECT_EQ(all, h["detected_everywhere"].get<bool>());
  // Worst orbit focal stray irradiance from orbit.csv.
  double worst = 0;
  for (const auto& o : read_csv(dir1_ / "orbit.csv"))
    worst = std::max(worst, std::stod(o.at("focal_irradiance_max_w_m2")) + std::stod(o.at("sun_focal_irradiance_w_m2")));
  EXPECT_TRUE(close(worst, h["worst_orbit_focal_w_m2"])) << worst;
  double worst_exit = 0;
  for (const auto& o : read_csv(dir1_ / "orbit.csv"))
    worst_exit = std::max(worst_exit, std::stod(o.at("exit_irradiance_max_w_m2")) + std::stod(o.at("sun_exit_irradiance_w_m2")));
  EXPECT_TRUE(close(worst_exit, h["worst_orbit_exit_w_m2"])) << worst_exit;
  // PST curve: summary vs pst_exit.csv.
  const auto pst = read_csv(dir1_ / "pst_exit.csv");
  ASSERT_EQ(pst.size(), j["pst_exit"]["points"].size());
  for (std::size_t i = 0; i < pst.size(); ++i)
    EXPECT_TRUE(close(std::stod(pst[i].at("pst")), j["pst_exit"]["points"][i]["pst"]));
  // The report's first screen quotes the same numbers.
  const std::string md = read(dir1_ / "report.md");
  char margin_text[64];
  std::snprintf(margin_text, sizeof margin_text, "%.3g at", h["min_margin"].get<double>());
  EXPECT_NE(md.find(margin_text), std::string::npos) << margin_text;
  EXPECT_LT(md.find("Smallest detection margin"), md.find("## Baffle"));
}

TEST_F(QuickRun, SameSeedSameNumbersForOneAndTwoThreads) {
  ASSERT_EQ(r1_.code, 0) << r1_.err;
  ASSERT_EQ(r2_.code, 0) << r2_.err;
  const auto a = nlohmann::json::parse(read(dir1_ / "summary.json"));
  const auto b = nlohmann::json::parse(read(dir2_ / "summary.json"));
  EXPECT_EQ(a["threads"], 1);
  EXPECT_EQ(b["threads"], 2);
  for (const char* k : {"headline", "cases", "pst_exit", "pst_focal"}) EXPECT_EQ(a[k], b[k]) << k;
  EXPECT_EQ(read(dir1_ / "detection.csv"), read(dir2_ / "detection.csv"));
}

TEST_F(QuickRun, FailingRunLeavesThePreviousReport) {
  ASSERT_EQ(r1_.code, 0) << r1_.err;
  const std::string before = read(dir1_ / "summary.json");
  const fs::path s = write_scenario("bad2.toml", "[pst]\nmethod = \"magic\"\n");
  const CliRun r = run("run " + s.string() + " --out " + dir1_.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(read(dir1_ / "summary.json"), before);
}

}  // namespace

namespace {

// `stray sweep` over two generator keys: every combination is evaluated, the ranked table is
// sorted by the figure (PST at the exclusion angle, lower is better), the best variant's mesh
// is written, and an unknown key exits 2 naming it with nothing written.
TEST(SweepCli, RanksTwoParameterVariantsAndWritesTheBestMesh) {
  const fs::path out = kTmp / "sweep";
  fs::remove_all(out);
  const CliRun r = run("sweep --quick --vary length_mm=200:250:50 --vary radius_mm=50:55:5 --rank pst-exit --out " +
                       out.string());
  ASSERT_EQ(r.code, 0) << r.err;
  const auto rows = read_csv(out / "sweep.csv");
  ASSERT_EQ(rows.size(), 4u);
  for (std::size_t i = 1; i < rows.size(); ++i)
    EXPECT_LE(std::stod(rows[i - 1].at("figure_pst-exit")), std::stod(rows[i].at("figure_pst-exit")));
  EXPECT_TRUE(fs::exists(out / "best_baffle.obj"));
  EXPECT_TRUE(fs::exists(out / "pst_overlay.png"));
  const auto j = nlohmann::json::parse(read(out / "summary.json"));
  EXPECT_EQ(j["best_values"][0].get<double>(), std::stod(rows[0].at("length_mm")));

  const fs::path bad = kTmp / "sweep_bad";
  const CliRun b = run("sweep --quick --vary no_such_key=1:2:1 --out " + bad.string());
  EXPECT_EQ(b.code, 2);
  EXPECT_NE(b.err.find("no_such_key"), std::string::npos);
  EXPECT_FALSE(fs::exists(bad));
}

}  // namespace
