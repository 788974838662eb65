// End-to-end edge cases (issue 9).
//  - The same baffle written in millimetres and in metres gives the same PST once --units says
//    which: the geometry in metres is the same up to the last bit of the unit conversion, so with
//    the same seed the curves agree within their combined 3σ (in practice to rounding).
//  - Determinism for threads: `stray albedo --pst` sums its cells in fixed blocks, so --threads 1
//    and --threads 2 print identical JSON (pst forward/adjoint and run --quick are covered in
//    pst_cli_test and run_cli_test).
#include <cmath>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli/cli_run.h"
#include "cli/test_obj.h"

namespace {

namespace fs = std::filesystem;
using stray::test::CliRun;

void write_tube(const fs::path& file, double scale) {
  // 16 facets tangent to R = 20 mm, L = 100 mm, coordinates multiplied by `scale` (1e-3: metres).
  std::ofstream f(file);
  f.precision(17);
  const double r = 20.0 / std::cos(3.14159265358979323846 / 16);
  stray::test::write_obj_tube(f, r * scale, 100.0 * scale, 16);
}

TEST(EdgeCaseCli, MetresAndMillimetresGiveTheSamePst) {
  const fs::path dir = stray::test::scratch_dir("stray_edge_cli");
  write_tube(dir / "mm.obj", 1.0);
  write_tube(dir / "m.obj", 1e-3);
  const std::string tail = " --material '*=lambertian:0.5' --angles 0:30:10 --rays 4000 --aperture-radius-mm 20 --json";
  const CliRun mm = stray::test::run_stray("pst --baffle " + (dir / "mm.obj").string() + " --units mm" + tail);
  const CliRun m = stray::test::run_stray("pst --baffle " + (dir / "m.obj").string() + " --units m" + tail);
  ASSERT_EQ(mm.code, 0) << mm.err;
  ASSERT_EQ(m.code, 0) << m.err;
  const auto a = nlohmann::json::parse(mm.out)["points"], b = nlohmann::json::parse(m.out)["points"];
  ASSERT_EQ(a.size(), 4u);
  ASSERT_EQ(b.size(), 4u);
  for (std::size_t i = 0; i < a.size(); ++i) {
    const double pa = a[i]["pst"].get<double>(), pb = b[i]["pst"].get<double>();
    const double sigma = std::hypot(a[i]["pst_err"].get<double>(), b[i]["pst_err"].get<double>());
    EXPECT_NEAR(pa, pb, 3 * sigma + 1e-12) << "theta " << a[i]["theta_deg"];
    EXPECT_GT(pa, 0.0);
  }
  // Read with the wrong unit, the metre file is refused (too small for a baffle), not traced.
  const CliRun wrong = stray::test::run_stray("pst --baffle " + (dir / "m.obj").string() + " --units mm" + tail);
  EXPECT_EQ(wrong.code, 2);
  EXPECT_NE(wrong.err.find("--units"), std::string::npos) << wrong.err;
  fs::remove_all(dir);
}

TEST(EdgeCaseCli, AlbedoWithPstIsIdenticalForOneAndTwoThreads) {
  const fs::path dir = stray::test::scratch_dir("stray_edge_cli");
  {
    std::ofstream p(dir / "pst.csv");
    p << "theta_deg,psi_deg,pst,pst_err,direct,scattered,order1,order2,order3plus\n"
         "30,0,1e-4,1e-6,0,1e-4,1e-4,0,0\n60,0,1e-6,1e-8,0,1e-6,1e-6,0,0\n90,0,1e-8,1e-10,0,1e-8,1e-8,0,0\n";
  }
  const std::string args = "albedo --synthetic --altitude-km 500:700:200 --elevation-deg 22.5:30:7.5 --pst " +
                           (dir / "pst.csv").string() + " --json";
  const CliRun one = stray::test::run_stray("--threads 1 " + args), two = stray::test::run_stray("--threads 2 " + args);
  ASSERT_EQ(one.code, 0) << one.err;
  ASSERT_EQ(two.code, 0) << two.err;
  auto a = nlohmann::json::parse(one.out), b = nlohmann::json::parse(two.out);
  for (auto* j : {&a, &b}) {
    j->erase("seconds");
    j->erase("threads");
  }
  EXPECT_EQ(a.dump(), b.dump());
  ASSERT_EQ(a["cases"].size(), 4u);
  EXPECT_GT(a["cases"][0]["exit_irradiance_w_m2"].get<double>(), 0.0);
  fs::remove_all(dir);
}

}  // namespace
