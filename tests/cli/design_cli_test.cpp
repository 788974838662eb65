// End-to-end runs of `stray design` (issue 16) on the fast tube scenario (R = 28 mm = the exit
// aperture) with black walls (absorber): the exit PST at θ is then the direct part alone, in
// closed form (docs/model.md §1): the overlap fraction of two circles of radius R whose centres
// are L·tan θ apart, times cos θ. At θ = 10° it falls with the length L all the way from 100 mm
// to 300 mm (L·tan θ = 17.6 … 52.9 mm < 2R), so:
// - the optimiser must end at the upper bound (within 2 % of the range), the best PST must match
//   the closed form at the best length within 3σ + 0.5 % (the N-gon tube's corners), and the best
//   must be better than the start beyond 3σ on the independent-seed confirmation;
// - with --constraint length_mm<=200 the best must not pass 200 mm (the mesh's extent) and come
//   within 10 mm of it;
// - a whole-number variable is enumerated: every value of segments=8:10 evaluated once, whole.
// Bad input exits 2 naming the flag and leaves no output folder.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>

#include <nlohmann/json.hpp>

#include "cli/cli_run.h"

namespace {
namespace fs = std::filesystem;
using nlohmann::json;
using stray::test::CliRun;

const fs::path kScenario = fs::path(STRAY_SOURCE_DIR) / "tests" / "cli" / "scenarios" / "fast_starmapper.toml";
const std::string kBlack = " --set 'materials.assign=[\"*=absorber\"]' --set pst.rays=4000 --at-deg 10";

// Lens-shaped overlap of two circles of radius r, centres d apart, over the circle's area.
double overlap_fraction(double r, double d) {
  if (d >= 2 * r) return 0.0;
  const double area = 2 * r * r * std::acos(d / (2 * r)) - 0.5 * d * std::sqrt(4 * r * r - d * d);
  return area / (M_PI * r * r);
}

double direct_pst(double length_mm, double theta_deg) {
  const double t = theta_deg * M_PI / 180;
  return overlap_fraction(28.0, length_mm * std::tan(t)) * std::cos(t);
}

json run_design(const std::string& args, const fs::path& out) {
  const CliRun r = stray::test::run_stray("design " + kScenario.string() + args + " --out " + out.string() + " --json");
  EXPECT_EQ(r.code, 0) << r.err;
  if (r.code != 0) return json::object();
  return json::parse(stray::test::slurp(out / "design.json"));
}

TEST(DesignCli, FindsTheLongestTubeAndItsClosedFormPst) {
  const fs::path dir = stray::test::scratch_dir("stray_design_cli");
  const fs::path out = dir / "design";
  const json d = run_design(" --vary length_mm=100:300 --evaluations 10" + kBlack, out);
  ASSERT_TRUE(d.contains("best"));
  const double best_length = d["best"]["values"]["length_mm"].get<double>();
  EXPECT_GT(best_length, 296.0);
  const double pst = d["best"]["objective"].get<double>(), err = d["best"]["objective_err"].get<double>();
  const double expected = direct_pst(best_length, 10);
  EXPECT_NEAR(pst, expected, 3 * err + 0.005 * expected);
  EXPECT_NEAR(d["start"]["values"]["length_mm"].get<double>(), 100.0, 1e-12);  // the scenario's own length
  EXPECT_NEAR(d["start"]["objective"].get<double>(), direct_pst(100, 10),
              3 * d["start"]["objective_err"].get<double>() + 0.005 * direct_pst(100, 10));
  EXPECT_TRUE(d["improvement"]["beyond_3sigma"].get<bool>());
  EXPECT_GT(d["best"]["confirm"]["seed"].get<std::uint64_t>(), 1u);
  // The budget: the start, at most 10 searched designs, two confirmations.
  int search = 0, confirm = 0;
  for (const auto& e : d["evaluations"]) {
    search += e["phase"] == "search";
    confirm += e["phase"] == "confirm";
  }
  EXPECT_LE(search, 10);
  EXPECT_EQ(confirm, 2);
  EXPECT_NEAR(d["best"]["length_mm"].get<double>(), best_length, 1e-6);  // the mesh's own extent
  for (const char* f : {"design.md", "convergence.png", "pst_overlay.png", "best_baffle.obj", "best_scenario.toml"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  // The best scenario runs as it is, from any folder, and traces the best design again.
  const fs::path copy = dir / "elsewhere";
  fs::create_directories(copy);
  fs::copy_file(out / "best_scenario.toml", copy / "best.toml");
  const CliRun p = stray::test::run_stray("pst --scenario " + (copy / "best.toml").string() + " --angles 10 --json");
  ASSERT_EQ(p.code, 0) << p.err;
  const json pj = json::parse(p.out);
  const double again = pj["points"][0]["pst"].get<double>(), again_err = pj["points"][0]["pst_err"].get<double>();
  EXPECT_NEAR(again, expected, 3 * again_err + 0.005 * expected);
  fs::remove_all(dir);
}

TEST(DesignCli, ALengthConstraintHoldsAndIsReached) {
  const fs::path dir = stray::test::scratch_dir("stray_design_cli");
  const json d = run_design(" --vary length_mm=100:300 --constraint 'length_mm<=200' --algorithm cobyla --evaluations 14" +
                                kBlack,
                            dir / "design");
  ASSERT_TRUE(d.contains("best"));
  EXPECT_TRUE(d["any_feasible"].get<bool>());
  const double best_length = d["best"]["length_mm"].get<double>();
  EXPECT_LE(best_length, 200.0 + 1e-6);
  EXPECT_GT(best_length, 190.0);
  for (const auto& e : d["evaluations"])
    if (e["valid"].get<bool>() && e["feasible"].get<bool>()) {
      EXPECT_LE(e["values"]["length_mm"].get<double>(), 200.0 + 1e-6);
    }
  fs::remove_all(dir);
}

// A start outside the bounds is evaluated (the baseline of the verdict) but is no candidate: the
// search starts at the nearest bound and the best is one of the searched designs.
TEST(DesignCli, AStartOutsideTheBoundsIsNotACandidate) {
  const fs::path dir = stray::test::scratch_dir("stray_design_cli");
  const json d = run_design(" --vary length_mm=150:300 --evaluations 4" + kBlack, dir / "design");
  ASSERT_TRUE(d.contains("evaluations"));
  EXPECT_FALSE(d["start_in_space"].get<bool>());
  EXPECT_NEAR(d["evaluations"][0]["values"]["length_mm"].get<double>(), 100.0, 1e-12);  // the scenario's own
  EXPECT_NEAR(d["evaluations"][1]["values"]["length_mm"].get<double>(), 150.0, 1e-12);  // x0: the nearest bound
  EXPECT_NE(d["best"]["index"].get<int>(), 0);
  EXPECT_GE(d["best"]["values"]["length_mm"].get<double>(), 150.0);
  fs::remove_all(dir);
}

TEST(DesignCli, WholeNumberVariablesAreEnumerated) {
  const fs::path dir = stray::test::scratch_dir("stray_design_cli");
  const json d = run_design(" --vary segments=8:10 --evaluations 3" + kBlack, dir / "design");
  ASSERT_TRUE(d.contains("evaluations"));
  std::set<double> seen;
  for (const auto& e : d["evaluations"])
    if (e["phase"] == "search") seen.insert(e["values"]["segments"].get<double>());
  EXPECT_EQ(seen, (std::set<double>{8, 9, 10}));
  const double best = d["best"]["values"]["segments"].get<double>();
  EXPECT_EQ(best, std::round(best));
  fs::remove_all(dir);
}

TEST(DesignCli, BadInputExitsTwoWithNoOutput) {
  const fs::path dir = stray::test::scratch_dir("stray_design_cli");
  const fs::path out = dir / "design";
  auto refused = [&](const std::string& args, const std::string& message) {
    const CliRun r = stray::test::run_stray("design " + kScenario.string() + args + " --out " + out.string());
    EXPECT_EQ(r.code, 2) << args << "\n" << r.err;
    EXPECT_NE(r.err.find(message), std::string::npos) << args << "\n" << r.err;
    EXPECT_FALSE(fs::exists(out)) << args;
    EXPECT_FALSE(fs::exists(dir / "design.tmp")) << args;
  };
  refused(" --vary no_such_key=1:2", "--vary no_such_key");
  refused(" --vary length_mm=300:100", "MIN 300 must be below MAX 100");
  refused(" --vary length_mm=100:300 --constraint \"mass<=1\"", "--constraint mass");
  refused(" --vary length_mm=100:300 --objective elevation --altitude-km 650", "--altitude-km 650");
  refused(" --vary segments=8:20 --evaluations 3", "fewer than the 13 combinations");
  refused(" --vary length_mm=100:300 --set pst.target_rel_err=0.05", "pst.target_rel_err");
  refused(" --vary length_mm=100:300 --constraint \"pst-exit@95<=1e-3\"", "outside the scenario's PST angles");
  refused(" --vary length_mm=100:300 --at-deg 120", "--at-deg 120: outside the scenario's PST angles");
  const fs::path file = dir / "a_file";
  std::ofstream(file) << "x";
  const CliRun r = stray::test::run_stray("design " + kScenario.string() + " --vary length_mm=100:300 --out " + file.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("exists and is not a folder"), std::string::npos) << r.err;
  fs::remove_all(dir);
}

}  // namespace
