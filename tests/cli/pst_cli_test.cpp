// End-to-end runs of `stray pst` (docs/cli.md): the JSON keys of the contract, the CSV header, a
// physically bounded curve (PST ≤ 1 on the exit receiver; a bare absorbing tube has only direct
// light), bit-identical results for --threads 1 and 2 (per-path seeding, fixed-order reduction:
// the JSON matches except for the wall time), and exit status 2 with a message naming the
// flag/part/file on bad input, leaving no output file behind. `pst --scenario` reads the baffle,
// materials, optics, mask, angles, method, rays and max order from the scenario and traces the
// same problem as the equivalent --baffle flags: with the same seed the estimator draws the same
// counter-seeded paths, so every number (JSON and CSV) is identical; an explicit flag overrides
// the scenario; --baffle with --scenario, a bad scenario key or a missing scenario mesh exit 2.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "cli/cli_run.h"
#include "cli/test_obj.h"

namespace {
using stray::test::CliRun;
namespace fs = std::filesystem;


CliRun run(const std::string& args) { return stray::test::run_stray(args); }

// A vaned tube as OBJ (mm): open tube R = 28 mm, L = 100 mm, 48 facets, and an annular vane at
// z = 60 mm (inner radius 22 mm), as parts "tube" and "vane_1".
fs::path write_tube_obj(const fs::path& dir) {
  const fs::path path = dir / "tube.obj";
  std::ofstream f(path);
  const int n = 48;
  const double pi = 3.14159265358979323846;
  stray::test::write_obj_tube(f, 28.0 / std::cos(pi / n), 100, n);
  f << "o vane_1\n";
  for (int i = 0; i < n; ++i) {
    const double a = 2 * pi * i / n, k = 1.0 / std::cos(pi / n);
    f << "v " << 22 * k * std::cos(a) << " " << 22 * k * std::sin(a) << " 60\nv " << 28 * k * std::cos(a) << " "
      << 28 * k * std::sin(a) << " 60\n";
  }
  for (int i = 0; i < n; ++i) {
    const int o = 2 * n, i0 = o + 2 * i + 1, o0 = i0 + 1, i1 = o + 2 * ((i + 1) % n) + 1, o1 = i1 + 1;
    f << "f " << i0 << " " << o0 << " " << o1 << "\nf " << i0 << " " << o1 << " " << i1 << "\n";
  }
  return path;
}

fs::path scratch() { return stray::test::scratch_dir("stray_pst_cli"); }

TEST(PstCli, JsonContractAndBoundedCurve) {
  const fs::path dir = scratch();
  const fs::path mesh = write_tube_obj(dir);
  const CliRun r = run("pst --baffle " + mesh.string() + " --material '*=lambertian:0.04' --angles 0:60:20 --rays 4000 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["receiver"], "exit");
  EXPECT_EQ(j["method"], "forward");
  EXPECT_EQ(j["rays"], 4000);
  EXPECT_TRUE(j["seed"].is_number());
  EXPECT_TRUE(j["seconds"].is_number());
  ASSERT_EQ(j["points"].size(), 4u);
  for (const auto& p : j["points"]) {
    for (const char* key : {"theta_deg", "psi_deg", "pst", "pst_err", "direct", "scattered"}) EXPECT_TRUE(p[key].is_number()) << key;
    EXPECT_GE(p["by_order"].size(), 2u);
    EXPECT_TRUE(p["by_part"].contains("tube"));
    EXPECT_TRUE(p["by_part"].contains("vane_1"));
    EXPECT_LE(p["pst"].get<double>() - 3 * p["pst_err"].get<double>(), 1.0);
    EXPECT_NEAR(p["pst"].get<double>(), p["direct"].get<double>() + p["scattered"].get<double>(), 1e-12);
  }
  EXPECT_EQ(j["points"][2]["theta_deg"], 40.0);
  EXPECT_EQ(j["points"][2]["direct"], 0.0);  // beyond the cut-off tan θ = 2R/L
  EXPECT_GT(j["points"][2]["scattered"].get<double>(), 0.0);
  fs::remove_all(dir);
}

TEST(PstCli, ThreadsDoNotChangeTheNumbers) {
  const fs::path dir = scratch();
  const fs::path mesh = write_tube_obj(dir);
  const std::string args = "pst --baffle " + mesh.string() +
                           " --material 'vane_*=abg:0.002,0.01,2' --material '*=lambertian:0.04' --angles 10:40:15 "
                           "--rays 6000 --receiver focal --json";
  for (const char* method : {"forward", "adjoint"}) {
    CliRun one = run("--threads 1 " + args + " --method " + method), two = run("--threads 2 " + args + " --method " + method);
    ASSERT_EQ(one.code, 0) << one.err;
    ASSERT_EQ(two.code, 0) << two.err;
    auto a = nlohmann::json::parse(one.out), b = nlohmann::json::parse(two.out);
    a.erase("seconds");
    b.erase("seconds");
    EXPECT_EQ(a.dump(), b.dump()) << method;
    EXPECT_EQ(a["method"], method);
  }
  fs::remove_all(dir);
}

TEST(PstCli, CsvOutputFile) {
  const fs::path dir = scratch();
  const fs::path mesh = write_tube_obj(dir);
  const fs::path out = dir / "pst.csv";
  const CliRun r = run("pst --baffle " + mesh.string() + " --material '*=absorber' --angles 0:10:5 --rays 2000 --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.err;
  std::ifstream f(out);
  std::string header, line;
  std::getline(f, header);
  EXPECT_EQ(header, "theta_deg,psi_deg,pst,pst_err,direct,scattered,order1,order2,order3plus");
  int rows = 0;
  while (std::getline(f, line)) ++rows;
  EXPECT_EQ(rows, 3);
  fs::remove_all(dir);
}

TEST(PstCli, BadInputExitsTwoNamingTheCauseAndLeavesNoFile) {
  const fs::path dir = scratch();
  const fs::path mesh = write_tube_obj(dir);
  const fs::path out = dir / "pst.csv";
  const std::string base = "pst --baffle " + mesh.string() + " --rays 100 --out " + out.string() + " ";
  const std::pair<std::string, std::string> cases[] = {
      {"--material 'tube=absorber' --angles 0:10:5", "vane_1"},
      {"--material '*=lambertian:1.5' --angles 0:10:5", "--material"},
      {"--material '*=velvet' --angles 0:10:5", "velvet"},
      {"--material '*=absorber' --angles 10:0:5", "--angles"},
      {"--material '*=absorber' --angles 0:x:5", "--angles"},
      {"--material '*=absorber' --angles 0:200:50", "--angles"},
      {"--material '*=absorber' --angles 0:10:5 --method backwards", "--method"},
      {"--material '*=absorber' --angles 0:10:5 --aperture-radius-mm -3", "--aperture-radius-mm"},
      {"--material '*=absorber' --angles 0:10:5 --receiver focal --focal-length-mm 0", "--focal-length-mm"},
      {"--material '*=absorber' --angles 0:10:5 --mask nslit", "--mask"},
      {"--material '*=absorber' --angles 0:10:5 --units furlong", "--units"},
      {"--angles 0:10:5", "--material"},
  };
  for (const auto& [args, needle] : cases) {
    const CliRun r = run(base + args);
    EXPECT_EQ(r.code, 2) << args << "\n" << r.err;
    EXPECT_NE(r.err.find(needle), std::string::npos) << args << "\n" << r.err;
    EXPECT_FALSE(fs::exists(out)) << args;
  }
  const CliRun missing = run("pst --baffle " + (dir / "nope.obj").string() + " --material '*=absorber' --angles 0");
  EXPECT_EQ(missing.code, 2);
  EXPECT_NE(missing.err.find("nope.obj"), std::string::npos) << missing.err;
  const CliRun bad_ext = run("pst --baffle " + mesh.string() + " --material '*=absorber' --angles 0 --out " + (dir / "x.png").string());
  EXPECT_EQ(bad_ext.code, 2);
  EXPECT_FALSE(fs::exists(dir / "x.png"));
  fs::remove_all(dir);
}

// The scenario of the tube mesh of write_tube_obj (in the same folder): the defaults of the pst
// flags except the materials, rays and angles, so that the --baffle run below is the same problem.
fs::path write_tube_scenario(const fs::path& dir, const std::string& extra = "") {
  const fs::path path = dir / "tube.toml";
  std::ofstream(path) << "[baffle]\nmesh = \"tube.obj\"\nunits = \"mm\"\n\n"
                         "[materials]\nassign = [\"vane_*=abg:0.002,0.01,2\", \"*=lambertian:0.04\"]\n\n"
                         "[optics]\naperture_radius_mm = 28.0\nfocal_length_mm = 100.0\n\n"
                         "[pst]\nangles_deg = \"10:40:15\"\nmethod = \"forward\"\nrays = 3000\nmax_order = 6\n"
                         "exclusion_angle_deg = 30.0\n"
                      << extra;
  return path;
}

const std::string kTubeFlags = " --material 'vane_*=abg:0.002,0.01,2' --material '*=lambertian:0.04' ";

nlohmann::json numbers_of(const CliRun& r) {
  auto j = nlohmann::json::parse(r.out);
  for (const char* k : {"seconds", "scenario", "baffle"}) j.erase(k);
  return j;
}

TEST(PstCli, ScenarioEqualsTheSameBaffleFlags) {
  const fs::path dir = scratch();
  const fs::path mesh = write_tube_obj(dir), scenario = write_tube_scenario(dir);
  // Exit receiver, forward estimator; the angles default to the scenario's pst.angles_deg.
  const CliRun a = run("pst --scenario " + scenario.string() + " --json");
  const CliRun b = run("pst --baffle " + mesh.string() + kTubeFlags + "--angles 10:40:15 --rays 3000 --method forward --json");
  ASSERT_EQ(a.code, 0) << a.err;
  ASSERT_EQ(b.code, 0) << b.err;
  const auto ja = nlohmann::json::parse(a.out);
  EXPECT_EQ(ja["scenario"], scenario.string());
  ASSERT_EQ(ja["points"].size(), 3u);
  EXPECT_GT(ja["points"][0]["pst"].get<double>(), 0.0);
  EXPECT_EQ(numbers_of(a).dump(), numbers_of(b).dump());
  // The CSV file, byte for byte.
  const CliRun c = run("pst --scenario " + scenario.string() + " --out " + (dir / "a.csv").string());
  const CliRun d = run("pst --baffle " + mesh.string() + kTubeFlags + "--angles 10:40:15 --rays 3000 --out " + (dir / "b.csv").string());
  ASSERT_EQ(c.code, 0) << c.err;
  ASSERT_EQ(d.code, 0) << d.err;
  EXPECT_EQ(stray::test::slurp(dir / "a.csv"), stray::test::slurp(dir / "b.csv"));
  fs::remove_all(dir);
}

TEST(PstCli, ScenarioFocalNSlitWithOverridesAndPlot) {
  const fs::path dir = scratch();
  const fs::path mesh = write_tube_obj(dir), scenario = write_tube_scenario(dir);
  // The scenario's focal plane is the default N-slit (η = 6°, a = 3°, B = 0.54 deg²), as
  // --mask nslit; --method, --rays and --angles on the command line override the scenario.
  const CliRun a = run("pst --scenario " + scenario.string() +
                       " --receiver focal --method adjoint --rays 4000 --angles 0:30:10 --json --plot " +
                       (dir / "p.png").string());
  const CliRun b = run("pst --baffle " + mesh.string() + kTubeFlags +
                       "--receiver focal --mask nslit --method adjoint --rays 4000 --angles 0:30:10 --json "
                       "--lens-scatter roughness:1,6+cl:300");  // the scenario default
  ASSERT_EQ(a.code, 0) << a.err;
  ASSERT_EQ(b.code, 0) << b.err;
  const auto ja = nlohmann::json::parse(a.out);
  EXPECT_EQ(ja["method"], "adjoint");
  EXPECT_EQ(ja["rays"], 4000);
  EXPECT_EQ(ja["points"].size(), 4u);
  EXPECT_EQ(numbers_of(a).dump(), numbers_of(b).dump());
  EXPECT_EQ(stray::test::slurp(dir / "p.png").substr(1, 3), "PNG");
  fs::remove_all(dir);
}

TEST(PstCli, ScenarioBadInputExitsTwo) {
  const fs::path dir = scratch();
  const fs::path mesh = write_tube_obj(dir), scenario = write_tube_scenario(dir);
  const fs::path out = dir / "pst.csv";
  CliRun r = run("pst --scenario " + scenario.string() + " --baffle " + mesh.string() + " --out " + out.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--baffle"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--scenario"), std::string::npos) << r.err;
  const fs::path bad_key = dir / "bad_key.toml";
  std::ofstream(bad_key) << "[pst]\nrays = 100\nraze = 3\n";
  r = run("pst --scenario " + bad_key.string() + " --out " + out.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("bad_key.toml:3"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("raze"), std::string::npos) << r.err;
  const fs::path bad_mesh = dir / "bad_mesh.toml";
  std::ofstream(bad_mesh) << "[baffle]\nmesh = \"nope.obj\"\n[pst]\nexclusion_angle_deg = 30.0\n";
  r = run("pst --scenario " + bad_mesh.string() + " --out " + out.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("nope.obj"), std::string::npos) << r.err;
  r = run("pst --scenario " + scenario.string() + " --material 'tube=absorber' --out " + out.string());
  EXPECT_EQ(r.code, 2);  // vane_1 unmatched by the overriding rules
  EXPECT_NE(r.err.find("vane_1"), std::string::npos) << r.err;
  r = run("pst --baffle " + mesh.string() + kTubeFlags + "--out " + out.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--angles"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
  fs::remove_all(dir);
}

}  // namespace

namespace {

// --target-rel-err (issue 16): the run stops at a whole chunk of 262144 paths per angle where every
// angle's 1σ is within the target, says so in the JSON, and gives the numbers of a plain run of
// that many paths; the scenario key does the same; a target out of range exits 2.
TEST(PstCli, TargetRelativeErrorStopsEarlyAndEqualsARunOfThatLength) {
  const fs::path dir = scratch();
  const fs::path mesh = write_tube_obj(dir);
  const std::string base = "pst --baffle " + mesh.string() + " --material '*=lambertian:0.3' --angles 0:30:30 --method adjoint";
  const CliRun r = run(base + " --rays 20000000 --target-rel-err 0.01 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j["target_reached"].get<bool>());
  EXPECT_EQ(j["target_rel_err"].get<double>(), 0.01);
  const auto paths = j["rays"].get<std::uint64_t>();
  EXPECT_EQ(paths % 262144, 0u);
  EXPECT_LT(paths, 20000000u);
  for (const auto& p : j["points"]) EXPECT_LE(p["pst_err"].get<double>(), 0.01 * p["pst"].get<double>());
  const CliRun plain = run(base + " --rays " + std::to_string(paths) + " --json");
  ASSERT_EQ(plain.code, 0) << plain.err;
  EXPECT_EQ(nlohmann::json::parse(plain.out)["points"].dump(), j["points"].dump());
  EXPECT_NE(r.err.find("target relative error 0.01 reached after"), std::string::npos) << r.err;
  const CliRun bad = run(base + " --rays 1000 --target-rel-err 0 --json");
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("--target-rel-err"), std::string::npos) << bad.err;
  fs::remove_all(dir);
}

// --method adjoint-binned: the JSON names the method and the bins (default 0.5° ring bins at a
// 0.5° step, the --bin-deg given otherwise), the direct part on a vaned tube is the same light as
// the plain adjoint's (within 4σ at each of 21 angles), and bins with another method, or a non-round focal mask without
// --bin-psi-deg, exit 2 naming the flag.
TEST(PstCli, AdjointBinnedReportsItsBinsAndRefusesWhatItCannotBin) {
  const fs::path dir = scratch();
  const fs::path mesh = write_tube_obj(dir);
  const std::string base = "pst --baffle " + mesh.string() + " --material '*=lambertian:0.3' --rays 20000 --json";
  const CliRun binned = run(base + " --angles 0:10:0.5 --method adjoint-binned");
  ASSERT_EQ(binned.code, 0) << binned.err;
  const auto j = nlohmann::json::parse(binned.out);
  EXPECT_EQ(j["method"], "adjoint-binned");
  EXPECT_NEAR(j["bins"]["theta_deg"].get<double>(), 0.5, 1e-9);
  EXPECT_EQ(j["bins"]["psi_deg"].get<double>(), 360.0);
  const CliRun plain = run(base + " --angles 0:10:0.5 --method adjoint");
  ASSERT_EQ(plain.code, 0) << plain.err;
  const auto k = nlohmann::json::parse(plain.out);
  EXPECT_TRUE(k["bins"].is_null());
  ASSERT_EQ(j["points"].size(), k["points"].size());
  for (std::size_t i = 0; i < j["points"].size(); ++i) {
    const auto& a = j["points"][i];
    const auto& b = k["points"][i];
    EXPECT_NEAR(a["direct"].get<double>(), b["direct"].get<double>(),
                4 * std::hypot(a["pst_err"].get<double>(), b["pst_err"].get<double>()) + 1e-12)
        << a["theta_deg"];  // 4σ: 21 comparisons
  }
  const CliRun wide = run(base + " --angles 30 --method adjoint-binned --bin-deg 2");
  ASSERT_EQ(wide.code, 0) << wide.err;
  EXPECT_NEAR(nlohmann::json::parse(wide.out)["bins"]["theta_deg"].get<double>(), 2.0, 1e-12);

  const CliRun forward = run(base + " --angles 30 --method forward --bin-deg 1");
  EXPECT_EQ(forward.code, 2);
  EXPECT_NE(forward.err.find("--bin-deg"), std::string::npos) << forward.err;
  const CliRun slit = run(base + " --angles 30 --method adjoint-binned --receiver focal --mask nslit");
  EXPECT_EQ(slit.code, 2);
  EXPECT_NE(slit.err.find("--bin-psi-deg"), std::string::npos) << slit.err;
  const CliRun slit_ok = run(base + " --angles 30 --method adjoint-binned --receiver focal --mask nslit --bin-psi-deg 30");
  EXPECT_EQ(slit_ok.code, 0) << slit_ok.err;
  fs::remove_all(dir);
}

}  // namespace
