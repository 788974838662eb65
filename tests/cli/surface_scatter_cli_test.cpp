// Scatter on the surfaces of a traced lens through the command line (docs/cli.md "Lens files",
// `--surface-scatter`, `[optics] surface_scatter`):
//  - a TOML lens whose first surface states roughness_nm and cleanliness_level: `stray pst --lens`
//    reports that surface's model and its TIS at normal incidence (scalar theory with the surface's
//    own index step, plus the covered fraction) in lens.surface_scatter, and each of its terms' share
//    of the focal PST in by_part ("lens_s1:roughness:2", "lens_s1:cl:500"); the second surface has none;
//  - --surface-scatter gives the second surface the run's model and leaves the first its own;
//  - `stray optics inspect --json` lists each surface's scatter as the file states it;
//  - bad input exits 2 naming the flag, key or file line, with no output file: --surface-scatter
//    without --lens, a SURFACES count on one surface, an unknown model in the lens file,
//    optics.surface_scatter in an ideal-lens scenario.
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
using stray::test::files_in;

fs::path scratch() { return stray::test::scratch_dir("stray_surface_scatter_cli"); }
CliRun run(const fs::path& dir, const std::string& args) { return stray::test::run_stray(args, dir); }
using stray::test::q;
fs::path src(const std::string& rel) { return fs::path(STRAY_SOURCE_DIR) / rel; }
const fs::path kBaffle = src("assets/baffles/starmapper_default.obj");

// A plano-convex N-BK7 singlet (f ≈ 100 mm) for the default baffle's 28 mm exit, its first surface
// rough and dusty; `first_scatter` replaces those keys when given.
void write_lens(const fs::path& file, const std::string& first_scatter = "roughness_nm = 2.0\ncleanliness_level = 500") {
  std::ofstream(file) << "name = \"scattering singlet\"\n[[surface]]\nradius_mm = 51.68\nthickness_mm = 12\n"
                         "material = \"N-BK7\"\nsemi_diameter_mm = 30\n"
                      << first_scatter << "\n[[surface]]\nthickness_mm = 92\nmaterial = \"air\"\nsemi_diameter_mm = 30\n";
}

std::string pst_args(const fs::path& lens, const std::string& extra) {
  return "pst --baffle " + q(kBaffle) +
         " --material '*=lambertian:0.04' --receiver focal --lens " + q(lens) + " --angles 2:4:2 --rays 20000 --json " + extra;
}

TEST(SurfaceScatterCli, LensFileScatterIsTracedAndReported) {
  const fs::path dir = scratch();
  write_lens(dir / "lens.toml");
  const CliRun r = run(dir, pst_args(dir / "lens.toml", ""));
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  const auto& ss = j["lens"]["surface_scatter"];
  ASSERT_EQ(ss.size(), 1u);
  EXPECT_EQ(ss[0]["surface"], "lens_s1");
  EXPECT_EQ(ss[0]["model"], "roughness:2+cl:500");
  // TIS at normal incidence: (2π (n − 1) σ/λ)² + PAC(500), n of N-BK7 at 550 nm from the inspection.
  const nlohmann::json inspect = nlohmann::json::parse(run(dir, "optics inspect lens.toml --json").out);
  const double n = inspect["surfaces"][0]["index"];
  const double roughness = std::pow(2 * M_PI * (n - 1) * 2e-9 / 550e-9, 2);
  const double pac = ss[0]["absorbed"];
  EXPECT_GT(pac, 1e-4);  // CL 500 covers ~0.2 %
  EXPECT_NEAR(ss[0]["tis_transmitted_normal"].get<double>(), roughness + pac, 1e-9 * (roughness + pac));
  EXPECT_NEAR(ss[0]["tis_reflected_normal"].get<double>(), std::pow(4 * M_PI * 2e-9 / 550e-9, 2) + pac, 1e-9);
  EXPECT_EQ(inspect["surfaces"][0]["scatter"], "roughness:2+cl:500");
  EXPECT_TRUE(inspect["surfaces"][1]["scatter"].is_null());
  for (const auto& p : j["points"]) {  // each surface term its own part
    const double rough = p["by_part"]["lens_s1:roughness:2"], dust = p["by_part"]["lens_s1:cl:500"];
    EXPECT_GT(rough, 0.0) << p["theta_deg"];
    EXPECT_GT(dust, 0.0) << p["theta_deg"];
    EXPECT_EQ(p["by_part"]["lens_s1"].get<double>(), 0.0);  // the surface's own part never scores
    EXPECT_FALSE(p["by_part"].contains("lens_s2:roughness:1"));
    EXPECT_GE(p["by_mechanism"]["optics_scatter"].get<double>(), (rough + dust) * (1 - 1e-12));
  }

  // The run's default for the surface that states none; the first keeps its own.
  const CliRun d = run(dir, pst_args(dir / "lens.toml", "--surface-scatter roughness:1"));
  ASSERT_EQ(d.code, 0) << d.err;
  const nlohmann::json k = nlohmann::json::parse(d.out);
  ASSERT_EQ(k["lens"]["surface_scatter"].size(), 2u);
  EXPECT_EQ(k["lens"]["surface_scatter"][0]["model"], "roughness:2+cl:500");
  EXPECT_EQ(k["lens"]["surface_scatter"][1]["model"], "roughness:1");
  for (const auto& p : k["points"]) EXPECT_GT(p["by_part"]["lens_s2:roughness:1"].get<double>(), 0.0);
  EXPECT_EQ(files_in(dir), (std::vector<std::string>{"lens.toml"}));
}

TEST(SurfaceScatterCli, BadSurfaceScatterExitsTwoNamingTheCause) {
  const fs::path dir = scratch();
  write_lens(dir / "lens.toml");
  write_lens(dir / "bogus.toml", "scatter = \"bogus:1\"");
  std::ofstream(dir / "ideal.toml") << "[optics]\nsurface_scatter = \"roughness:1\"\n";
  struct Case {
    std::string args, needle;
  };
  const std::vector<Case> cases = {
      {"pst --baffle " + q(kBaffle) + " --material '*=absorber' --receiver focal --angles 2:2:1 --surface-scatter roughness:1",
       "--surface-scatter"},
      {pst_args(dir / "lens.toml", "--surface-scatter cl:300,2"), "SURFACES must be 1"},
      {pst_args(dir / "lens.toml", "--surface-scatter roughness:1+abg:1,0,2"), "--surface-scatter term 'abg:1,0,2': B must be positive"},
      {pst_args(dir / "lens.toml", "--surface-scatter roughness:50"), "--surface-scatter (reflected side, in n = 1.0000)"},
      {pst_args(dir / "bogus.toml", ""), "bogus.toml:2: surface 1 scatter term 'bogus:1': unknown lens scatter model"},
      {"run ideal.toml --quick --out out", "optics.surface_scatter"},
  };
  for (const auto& [args, needle] : cases) {
    const CliRun r = run(dir, args);
    EXPECT_EQ(r.code, 2) << args;
    EXPECT_NE(r.err.find(needle), std::string::npos) << args << ": " << r.err;
  }
  EXPECT_EQ(files_in(dir), (std::vector<std::string>{"bogus.toml", "ideal.toml", "lens.toml"}));
}

}  // namespace
