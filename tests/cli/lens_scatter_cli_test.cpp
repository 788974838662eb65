// End-to-end runs of the lumped lens scatter on the built executable (docs/cli.md --lens-scatter,
// [optics] lens_scatter, stray sweep's optics keys, stray run's answers):
//  - `stray pst --receiver focal --lens-scatter abg:A,B,2` reports the model's TIS at normal
//    incidence, π A ln(1 + 1/B), and at an angle outside the field on an absorbing baffle all of
//    the PST is optics_scatter, carried by the lens_scatter:TERM part;
//  - the scenario key gives the same numbers as the flag (same seed);
//  - `stray sweep --vary cl_level` on the default scenario (no wall in the field: the focal light is
//    all lens scatter) ranks by the focal PST at 40°, which grows with the level (×5 and ×17 from
//    100 to 500 to 900: the covered fraction's growth). On a baffle whose wall the field sees it
//    need not: the particles also take 2·PAC out of the specular beam;
//  - `stray run --quick` writes the cleanliness limit and the worst focal breakdown into
//    summary.json and the report's answers;
//  - bad input exits 2 naming the flag or key and leaves no file behind: --lens-scatter with the
//    exit receiver or a traced lens, an unknown model, a level out of range, a missing table, a
//    model that scatters more than it receives, lens_scatter beside model = "lens", an optics
//    sweep key ranked by the exit PST.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli/cli_run.h"

namespace {
namespace fs = std::filesystem;
using stray::test::CliRun;

fs::path scratch() { return stray::test::scratch_dir("stray_lens_scatter_cli"); }
CliRun run(const fs::path& dir, const std::string& args) { return stray::test::run_stray(args, dir); }
using stray::test::q;
fs::path src(const std::string& rel) { return fs::path(STRAY_SOURCE_DIR) / rel; }
const fs::path kBaffle = src("assets/baffles/starmapper_default.obj");
const fs::path kLens = src("assets/lenses/double_gauss_US583336-2.zmx");
const fs::path kFast = src("tests/cli/scenarios/fast_starmapper.toml");

void write(const fs::path& p, const std::string& text) { std::ofstream(p) << text; }

using stray::test::files_in;

TEST(LensScatterCli, PstReportsTheModelAndItsMechanism) {
  const fs::path dir = scratch();
  const double a = 2e-3, b = 4e-4;
  const CliRun r = run(dir, "pst --baffle " + q(kBaffle) + " --material '*=absorber' --receiver focal --lens-scatter abg:" +
                                std::to_string(a) + "," + std::to_string(b) + ",2 --angles 10 --rays 20000 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  const double tis = M_PI * a * std::log(1 + 1 / b);
  EXPECT_NEAR(j["lens_scatter"]["tis_normal"].get<double>(), tis, 1e-4 * tis);
  EXPECT_NEAR(j["lens_scatter"]["specular_transmittance_normal"].get<double>(), 1 - tis, 1e-4 * tis);
  const auto& p = j["points"][0];
  const double pst = p["pst"].get<double>();
  EXPECT_GT(pst, 0.0);
  EXPECT_NEAR(p["by_mechanism"]["optics_scatter"].get<double>(), pst, 1e-12 * pst);
  double lens_parts = 0;
  for (const auto& [name, v] : p["by_part"].items())
    if (name.rfind("lens_scatter:abg:", 0) == 0) lens_parts += v.get<double>();
  EXPECT_NEAR(lens_parts, pst, 1e-9 * pst);
}

TEST(LensScatterCli, ScenarioKeyEqualsTheFlag) {
  const fs::path dir = scratch();
  write(dir / "s.toml", "[baffle]\nmesh = " + nlohmann::json(kBaffle.string()).dump() +
                            "\n[materials]\nassign = [\"*=lambertian:0.04\"]\n[optics]\nlens_scatter = \"roughness:2,4\"\n"
                            "[pst]\nexclusion_angle_deg = 25.0\n");
  const std::string common = " --receiver focal --mask none --angles 20 --rays 20000 --method forward --json";
  const CliRun a = run(dir, "pst --scenario s.toml" + common);
  const CliRun b = run(dir, "pst --baffle " + q(kBaffle) + " --material '*=lambertian:0.04' --lens-scatter roughness:2,4" + common);
  ASSERT_EQ(a.code, 0) << a.err;
  ASSERT_EQ(b.code, 0) << b.err;
  const auto ja = nlohmann::json::parse(a.out), jb = nlohmann::json::parse(b.out);
  EXPECT_EQ(ja["points"][0]["pst"], jb["points"][0]["pst"]);
  EXPECT_EQ(ja["lens_scatter"]["model"], "roughness:2,4");
}

TEST(LensScatterCli, SweepVariesTheCleanlinessLevel) {
  const fs::path dir = scratch();
  // The default scenario (its vanes hide the walls from the field: all focal light is lens
  // scatter), few forward paths; cl_level replaces the 300 of roughness:1,6+cl:300.
  const CliRun r = run(dir, "sweep --set pst.rays=20000 --set 'pst.method=\"forward\"' --set 'pst.angles_deg=\"30:40:10\"' "
                                "--vary cl_level=100:900:400 --rank pst-focal --at-deg 40 --out sw");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(std::ifstream(dir / "sw" / "summary.json"));
  ASSERT_EQ(j["variants"].size(), 3u) << j.dump();
  std::vector<std::pair<double, double>> by_level;
  for (const auto& v : j["variants"]) by_level.emplace_back(v["values"][0].get<double>(), v["figure"].get<double>());
  std::sort(by_level.begin(), by_level.end());
  EXPECT_LT(by_level[0].second, by_level[1].second);  // more particles, more focal stray light
  EXPECT_LT(by_level[1].second, by_level[2].second);
  EXPECT_GT(by_level[0].second, 0.0);
}

TEST(LensScatterCli, RunReportsTheCleanlinessLimit) {
  const fs::path dir = scratch();
  const CliRun r = run(dir, "run --quick --out out");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(std::ifstream(dir / "out" / "summary.json"));
  const auto& c = j["headline"]["cleanliness_limit"];
  EXPECT_TRUE(c["computed"].get<bool>());
  EXPECT_EQ(c["levels_now"][0].get<double>(), 300.0);
  EXPECT_TRUE(c.contains("failing_level"));
  const auto& w = j["headline"]["worst_focal"];
  EXPECT_GT(w["focal_irradiance_w_m2"].get<double>(), 0.0);
  EXPECT_GT(w["by_mechanism_w_m2"]["optics_scatter"].get<double>(), 0.0);
  EXPECT_EQ(j["lens_scatter"]["model"], "roughness:1,6+cl:300");
  std::ifstream in(dir / "out" / "report.md");
  const std::string report((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto answers = report.substr(0, report.find("## Baffle and optics"));
  EXPECT_NE(answers.find("Cleanliness level (IEST-STD-CC1246E)"), std::string::npos);
  EXPECT_NE(answers.find("Worst focal stray irradiance"), std::string::npos);
}

TEST(LensScatterCli, BadInputExitsTwoAndWritesNothing) {
  const fs::path dir = scratch();
  const std::string base = "pst --baffle " + q(kBaffle) + " --material '*=absorber' --angles 20 --rays 100 --out o.json ";
  write(dir / "table.csv", "delta_beta,bsdf_sr\n0.01,1\n");
  const std::pair<std::string, std::string> cases[] = {
      {base + "--lens-scatter cl:300", "--lens-scatter"},                                   // exit receiver
      {base + "--receiver focal --lens " + q(kLens) + " --lens-scatter cl:300", "--lens-scatter"},
      {base + "--receiver focal --lens-scatter speckle:3", "speckle"},
      {base + "--receiver focal --lens-scatter cl:5000", "LEVEL"},
      {base + "--receiver focal --lens-scatter table:nowhere.csv", "nowhere.csv"},
      {base + "--receiver focal --lens-scatter table:table.csv", "two rows"},
      {base + "--receiver focal --lens-scatter abg:1,1e-6,2", "more than it receives"},
  };
  for (const auto& [args, needle] : cases) {
    const CliRun r = run(dir, args);
    EXPECT_EQ(r.code, 2) << args;
    EXPECT_NE(r.err.find(needle), std::string::npos) << args << ": " << r.err;
  }
  const CliRun r = run(dir, "run " + q(src("assets/scenarios/star_tracker_lens.toml")) +
                                " --set 'optics.lens_scatter=\"cl:300\"' --quick --out out_lens");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("optics.lens_scatter"), std::string::npos) << r.err;
  const CliRun s = run(dir, "sweep " + q(kFast) + " --vary cl_level=100:300:100 --out sw");
  EXPECT_EQ(s.code, 2);
  EXPECT_NE(s.err.find("--vary cl_level"), std::string::npos) << s.err;
  EXPECT_EQ(files_in(dir), (std::vector<std::string>{"table.csv"}));
}

}  // namespace
