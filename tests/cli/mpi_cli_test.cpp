// Determinism across processes (issues 8 and 9).
//  - Under `mpirun -np 2` every estimator traces only the path blocks its rank owns and the block
//    tallies are summed over the ranks before the usual in-order merge; each tally element is
//    non-zero on one rank only and x + 0 = x exactly, so `stray pst --json` (forward and adjoint)
//    prints the identical PST, 1σ errors, by_order and by_part as one process with the same seed,
//    and `stray run --quick` writes the identical summary.json numbers and CSVs (timings and the
//    thread count aside). Only rank 0 writes: the output folder holds exactly the single-process
//    files, no temporaries. A bad flag fails alike on every rank: exit 2, the message once.
//  - A different --seed draws independent paths: the PST changes, but by no more than 5σ of the
//    two estimates combined (independent estimates: variances add).
// The MPI tests need a -DSTRAY_MPI=ON build and mpirun on PATH (OpenMPI 4.1, as root in a
// container: --allow-run-as-root --oversubscribe, btl_vader_single_copy_mechanism=none).
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <set>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli/cli_run.h"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using stray::test::CliRun;
using stray::test::run_stray;

// The baffle of every test here: the default vaned preset, written once per test folder.
fs::path vaned_baffle(const fs::path& dir) {
  const fs::path mesh = dir / "vaned.obj";
  const CliRun r = run_stray("baffle generate --preset vaned --out '" + mesh.string() + "'");
  EXPECT_EQ(r.code, 0) << r.err;
  return mesh;
}

std::string pst_args(const fs::path& mesh, const std::string& method, const std::string& seed = "5") {
  return "pst --baffle '" + mesh.string() + "' --material 'vane_*=abg:0.01,0.05,1.8,0.02' --material '*=lambertian:0.04'" +
         " --angles 0:60:12 --rays 3000 --max-order 4 --method " + method + " --seed " + seed + " --json";
}

#ifdef STRAY_HAVE_MPI

// The JSON of a PST curve without its run time.
json numbers_of(const std::string& out) {
  json j = json::parse(out);
  j.erase("seconds");
  return j;
}

bool have_mpirun() { return std::system("command -v mpirun >/dev/null 2>&1") == 0; }

// `mpirun -np N stray ARGS`, captured like run_stray (cli_run.h) captures `stray ARGS`.
CliRun run_ranks(int ranks, const std::string& args, const fs::path& cwd = {}) {
  const std::string launcher = "OMPI_MCA_btl_vader_single_copy_mechanism=none OMPI_MCA_rmaps_base_oversubscribe=1 "
                               "mpirun --allow-run-as-root --oversubscribe -np " +
                               std::to_string(ranks) + " '" + STRAY_EXE + "' ";
  return stray::test::run_command(launcher, args, cwd);
}

class Mpi : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!have_mpirun()) GTEST_SKIP() << "mpirun not on PATH";
    dir_ = stray::test::scratch_dir("stray_mpi");
  }
  fs::path dir_;
};

TEST_F(Mpi, PstOnTwoRanksEqualsOneProcessForwardAndAdjoint) {
  const fs::path mesh = vaned_baffle(dir_);
  for (const std::string method : {"forward", "adjoint"}) {
    const CliRun one = run_stray(pst_args(mesh, method)), two = run_ranks(2, pst_args(mesh, method));
    ASSERT_EQ(one.code, 0) << one.err;
    ASSERT_EQ(two.code, 0) << two.err;
    const json a = numbers_of(one.out), b = numbers_of(two.out);  // stdout holds rank 0's one object
    ASSERT_EQ(a["points"].size(), 6u);
    for (std::size_t i = 0; i < a["points"].size(); ++i) {
      const json &p = a["points"][i], &q = b["points"][i];
      EXPECT_EQ(p["pst"], q["pst"]) << method << " point " << i;
      EXPECT_EQ(p["pst_err"], q["pst_err"]) << method << " point " << i;
      EXPECT_EQ(p["by_order"], q["by_order"]) << method << " point " << i;
      EXPECT_EQ(p["by_part"], q["by_part"]) << method << " point " << i;
    }
    EXPECT_GT(a["points"][2]["scattered"].get<double>(), 0.0);  // a curve with scattered light
    EXPECT_EQ(a, b) << method;                                   // and every other number too
  }
}

TEST_F(Mpi, RunQuickOnTwoRanksWritesTheSameNumbers) {
  const fs::path d1 = dir_ / "one", d2 = dir_ / "two";
  const CliRun one = run_stray("run --quick --seed 7 --threads 1 --out '" + d1.string() + "'");
  const CliRun two = run_ranks(2, "run --quick --seed 7 --threads 1 --out '" + d2.string() + "'");
  ASSERT_EQ(one.code, 0) << one.err;
  ASSERT_EQ(two.code, 0) << two.err;
  json a = json::parse(stray::test::slurp(d1 / "summary.json")), b = json::parse(stray::test::slurp(d2 / "summary.json"));
  EXPECT_EQ(a["headline"], b["headline"]);
  EXPECT_EQ(a["pst_exit"], b["pst_exit"]);
  EXPECT_EQ(a["pst_focal"], b["pst_focal"]);
  EXPECT_EQ(a["cases"], b["cases"]);
  EXPECT_EQ(a["mpi_ranks"], 1);
  EXPECT_EQ(b["mpi_ranks"], 2);
  for (const char* csv : {"pst_exit.csv", "pst_focal.csv", "albedo_cases.csv", "orbit.csv", "detection.csv"})
    EXPECT_EQ(stray::test::slurp(d1 / csv), stray::test::slurp(d2 / csv)) << csv;
  // Only rank 0 wrote: the same files, no temporaries, no second folder.
  std::set<std::string> f1, f2;
  for (const auto& e : fs::directory_iterator(d1)) f1.insert(e.path().filename().string());
  for (const auto& e : fs::directory_iterator(d2)) f2.insert(e.path().filename().string());
  EXPECT_EQ(f1, f2);
  EXPECT_FALSE(fs::exists(d2.string() + ".tmp"));
  EXPECT_FALSE(fs::exists(d2.string() + ".old"));
}

TEST_F(Mpi, BadInputFailsAlikeOnEveryRank) {
  const fs::path mesh = vaned_baffle(dir_);
  const fs::path out = dir_ / "pst.csv";
  const CliRun r = run_ranks(2, "pst --baffle '" + mesh.string() + "' --angles 0:10:5 --material 'nothing=absorber' --out '" +
                                    out.string() + "'");
  EXPECT_EQ(r.code, 2) << r.err;
  const auto first = r.err.find("stray: error:");
  ASSERT_NE(first, std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("stray: error:", first + 1), std::string::npos) << "printed once, by rank 0: " << r.err;
  EXPECT_FALSE(fs::exists(out));
}

#else

TEST(Mpi, NotBuiltWithMpi) { GTEST_SKIP() << "configure with -DSTRAY_MPI=ON for the mpirun tests"; }

#endif

TEST(Seed, DifferentSeedChangesThePstWithinItsErrors) {
  const fs::path dir = stray::test::scratch_dir("stray_seed");
  const fs::path mesh = vaned_baffle(dir);
  const CliRun a = run_stray(pst_args(mesh, "adjoint", "5")), b = run_stray(pst_args(mesh, "adjoint", "6"));
  ASSERT_EQ(a.code, 0) << a.err;
  ASSERT_EQ(b.code, 0) << b.err;
  const json ja = json::parse(a.out), jb = json::parse(b.out);
  int changed = 0;
  for (std::size_t i = 0; i < ja["points"].size(); ++i) {
    const double x = ja["points"][i]["pst"], y = jb["points"][i]["pst"];
    const double sx = ja["points"][i]["pst_err"], sy = jb["points"][i]["pst_err"];
    changed += x != y ? 1 : 0;
    EXPECT_LE(std::abs(x - y), 5 * std::hypot(sx, sy)) << "point " << i << ": " << x << " vs " << y;
  }
  EXPECT_GT(changed, 0);
}

}  // namespace
