// End-to-end runs of `stray sweep --meshes` (issue 8): each mesh file is one variant, traced with
// the scenario's estimator and ranked by the same figures as `--vary`.
// Physics of the ranking: two open tubes over the 28 mm exit aperture (black paint, ρ = 0.04),
// a wide short one (R = 40 mm, L = 100 mm) and a narrow long one (R = 28 mm, L = 200 mm). A
// collimated source at θ = 20° casts the entrance circle onto the exit plane shifted by L·tan θ:
// 36.4 mm for the short tube, less than R + R_exit = 68 mm, so a large direct part reaches the exit:
// docs/model.md §1, overlap fraction of the two circles (r = 28, R = 40, d = 36.4 mm: lens area / πr²
// = 0.5029) times cos 20° = 0.4725, plus at most ~0.01 of light scattered by the wall (checked
// within 3σ); 72.8 mm for the long tube, more than 28 + 28 = 56 mm, so no direct light
// at all and only light scattered by a 4 % Lambertian wall (PST of order 1e-2 or less). The long
// narrow tube therefore ranks first by PST at 20°, and the best mesh written out is that tube
// (bounding box up to z = 200 mm). A sweep over two generator keys is in run_cli_test.cpp.
// Bad input: --vary with --meshes, an unreadable mesh among the files, a mesh whose part no
// material rule matches: exit 2 naming the flag or the file, and no output folder (nor DIR.tmp).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli/cli_run.h"
#include "cli/test_obj.h"

namespace {
namespace fs = std::filesystem;
using stray::test::CliRun;

const fs::path kScenario = fs::path(STRAY_SOURCE_DIR) / "tests" / "cli" / "scenarios" / "fast_starmapper.toml";

fs::path write_tube(const fs::path& dir, const std::string& name, double radius_mm, double length_mm) {
  const fs::path path = dir / name;
  std::ofstream f(path);
  const int n = 48;
  stray::test::write_obj_tube(f, radius_mm / std::cos(3.14159265358979323846 / n), length_mm, n);
  return path;
}

std::vector<std::map<std::string, std::string>> read_csv(const fs::path& p) { return stray::test::read_csv_rows(p); }

TEST(SweepCli, MeshesRankedByPstTheLongNarrowTubeFirst) {
  const fs::path dir = stray::test::scratch_dir("stray_sweep_cli");
  const fs::path wide = write_tube(dir, "wide_short.obj", 40, 100), narrow = write_tube(dir, "narrow_long.obj", 28, 200);
  const fs::path out = dir / "sweep";
  const CliRun r = stray::test::run_stray("sweep " + kScenario.string() + " --meshes " + wide.string() + " " +
                                          narrow.string() + " --rank pst-exit --at-deg 20 --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.err;
  const auto rows = read_csv(out / "sweep.csv");
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].at("mesh"), narrow.string());
  EXPECT_EQ(rows[1].at("mesh"), wide.string());
  const double best = std::stod(rows[0].at("figure_pst-exit")), worst = std::stod(rows[1].at("figure_pst-exit"));
  EXPECT_GT(best, 0.0);  // scattered light only
  EXPECT_LT(best, 0.02);
  const double worst_err = std::stod(rows[1].at("pst_exit_at_err"));
  const double direct = 0.4725491;  // overlap fraction × cos θ (see the comment above)
  EXPECT_GT(worst, direct - 3 * worst_err);
  EXPECT_LT(worst, direct + 3 * worst_err + 0.01);
  EXPECT_GT(worst, 10 * best);
  const auto summary = nlohmann::json::parse(stray::test::slurp(out / "summary.json"));
  EXPECT_EQ(summary["best_mesh"], narrow.string());
  EXPECT_NE(stray::test::slurp(out / "sweep.md").find("narrow_long.obj"), std::string::npos);
  EXPECT_TRUE(fs::exists(out / "pst_overlay.png"));
  // The best mesh written out is the long tube: z up to 200 mm.
  const CliRun inspect = stray::test::run_stray("baffle inspect " + (out / "best_baffle.obj").string() + " --json");
  ASSERT_EQ(inspect.code, 0) << inspect.err;
  const auto bbox = nlohmann::json::parse(inspect.out)["bbox_mm"];
  EXPECT_NEAR(bbox[5].get<double>(), 200.0, 1e-3);  // the OBJ keeps ~6 digits
  EXPECT_NEAR(bbox[3].get<double>(), 28.0 / std::cos(3.14159265358979323846 / 48), 1e-3);
  fs::remove_all(dir);
}

TEST(SweepCli, MeshesBadInputExitsTwoWithNoOutput) {
  const fs::path dir = stray::test::scratch_dir("stray_sweep_cli");
  const fs::path good = write_tube(dir, "good.obj", 28, 200);
  const fs::path broken = dir / "broken.obj";
  std::ofstream(broken) << "this is not a mesh\n";
  // A part no rule of the scenario matches: materials.assign maps only "tube".
  const fs::path odd = dir / "odd.obj";
  {
    std::ofstream f(odd);
    stray::test::write_obj_tube(f, 30, 150, 12);
  }
  std::string text = stray::test::slurp(odd);
  text.replace(text.find("o tube"), 6, "o oddpart");
  std::ofstream(odd) << text;
  const fs::path tube_only = dir / "tube_only.toml";
  std::ofstream(tube_only) << "[baffle]\nmesh = \"good.obj\"\n[materials]\nassign = [\"tube=lambertian:0.04\"]\n"
                              "[pst]\nangles_deg = \"0:30:2\"\nrays = 500\nexclusion_angle_deg = 20.0\n";
  const fs::path out = dir / "sweep";
  const std::string base = "sweep " + kScenario.string() + " ";
  struct Case {
    std::string args, needle;
  };
  const Case cases[] = {
      {"--meshes " + good.string() + " --vary length_mm=200:250:50", "--vary"},
      {"--meshes " + good.string() + " " + (dir / "missing.obj").string(), "missing.obj"},
      {"--meshes " + good.string() + " " + broken.string(), "broken.obj"},
      {"", "--meshes"},
  };
  for (const auto& c : cases) {
    const CliRun r = stray::test::run_stray(base + c.args + " --out " + out.string());
    EXPECT_EQ(r.code, 2) << c.args << "\n" << r.err;
    EXPECT_NE(r.err.find(c.needle), std::string::npos) << c.args << "\n" << r.err;
    EXPECT_FALSE(fs::exists(out)) << c.args;
    EXPECT_FALSE(fs::exists(dir / "sweep.tmp")) << c.args;
  }
  {
    const CliRun r = stray::test::run_stray("sweep " + tube_only.string() + " --meshes " + good.string() + " " +
                                            odd.string() + " --out " + out.string());
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_NE(r.err.find("odd.obj"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("oddpart"), std::string::npos) << r.err;  // the unmatched part
    EXPECT_FALSE(fs::exists(out));
    EXPECT_FALSE(fs::exists(dir / "sweep.tmp"));
  }
  fs::remove_all(dir);
}

}  // namespace
