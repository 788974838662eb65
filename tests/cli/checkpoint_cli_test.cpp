// Checkpoints and resume through the command line (issue 18; docs/cli.md "Checkpoints").
//  - `stray run` killed with SIGKILL at a random moment (several times), then resumed with
//    --resume and another --threads, writes summary.json with exactly the numbers of an
//    uninterrupted run (the timings and the thread count aside), and the same CSVs.
//  - `stray pst` stopped by SIGINT exits 130 after writing its checkpoint; resumed, its JSON equals
//    the uninterrupted one's; under `mpirun -np 2` too (when built with MPI). `stray sweep` (three
//    block runs, one per variant) alike: summary.json and sweep.csv equal; and `stray design`
//    stopped by SIGINT: design.json equal (timings aside).
//  - A resume is refused with exit 2 naming what changed: an input mesh edited since, another
//    --rays; a truncated checkpoint is refused; none of them leaves an output file.
//  - A full disk (RLIMIT_FSIZE, SIGXFSZ ignored: writes fail with EFBIG) while writing the
//    checkpoint or the --out file: exit 2 with the reason, and the previous file byte-for-byte intact.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <optional>
#include <cstdlib>
#include <filesystem>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli/cli_run.h"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using stray::test::CliRun;
using stray::test::run_stray;
using stray::test::slurp;

using stray::test::q;

// summary.json without what may differ between two runs of the same numbers.
json numbers_of_summary(const fs::path& dir) {
  json j = json::parse(slurp(dir / "summary.json"));
  for (const char* k : {"timings_s", "threads", "mpi_ranks"}) j.erase(k);
  return j;
}

json numbers_of_pst(const std::string& out) {
  json j = json::parse(out);
  j.erase("seconds");
  return j;
}

const std::string kScenario = std::string(STRAY_SOURCE_DIR) + "/tests/cli/scenarios/fast_starmapper.toml";

// `stray ARGS...` started without a shell; `signal_number` at a random moment after `file` has
// been (re)written, so that a checkpoint exists: U(0, max_extra_s) later. Returns the exit status,
// -1 when the signal ended it (SIGKILL). Waiting for the run's own checkpoint rather than a fixed
// delay keeps the moment inside the run on a fast, a loaded or a sanitizer build alike.
int signal_after_checkpoint(std::vector<std::string> args, const fs::path& file, int signal_number, std::mt19937& rng,
                            double max_extra_s, double* at_s = nullptr) {
  args.insert(args.begin(), STRAY_EXE);
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::fflush(stdout);  // or the child's freopen would print the parent's buffered lines again
  const auto before = fs::exists(file) ? fs::last_write_time(file) : fs::file_time_type::min();
  const auto start = std::chrono::steady_clock::now();
  const pid_t pid = fork();
  if (pid == 0) {
    if (!freopen("/dev/null", "w", stderr) || !freopen("/dev/null", "w", stdout)) _exit(127);
    execv(argv[0], argv.data());
    _exit(127);
  }
  if (pid < 0) return -2;
  const double extra = std::uniform_real_distribution<double>(0.0, max_extra_s)(rng);
  std::optional<std::chrono::steady_clock::time_point> signal_at;
  int status = 0;
  for (;;) {
    if (waitpid(pid, &status, WNOHANG) == pid) break;
    const auto now = std::chrono::steady_clock::now();
    if (!signal_at && fs::exists(file) && fs::last_write_time(file) != before)
      signal_at = now + std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(extra));
    if (signal_at && now >= *signal_at) {
      kill(pid, signal_number);
      waitpid(pid, &status, 0);
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  if (at_s) *at_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// Path counts: a fifth under the sanitizers (STRAY_SANITIZED=1, the CI's ASan tree), which run
// several times slower; the same assertions.
std::string rays(std::uint64_t n) { return std::to_string(std::getenv("STRAY_SANITIZED") ? n / 5 : n); }

// Arguments as single-quoted shell words, for run_stray.
std::string words(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& w : v) {
    if (!s.empty()) s += ' ';
    s += "'" + w + "'";
  }
  return s;
}

std::mt19937 test_rng(unsigned* seed_out) {
  std::random_device device;
  *seed_out = device();
  return std::mt19937(*seed_out);
}

TEST(Checkpoint, RunKilledAtRandomMomentsResumesToTheSameSummary) {
  const fs::path dir = stray::test::scratch_dir("stray_checkpoint");
  // Two PST block runs of 2 chunks each, then the albedo, orbit and detection stages.
  const std::string scenario_args = q(kScenario) + " --set pst.rays=" + rays(300000);
  const fs::path plain = dir / "plain", resumed = dir / "resumed", ckpt = dir / "run.ckpt";
  const CliRun a = run_stray("run " + scenario_args + " --quiet --out " + q(plain));
  ASSERT_EQ(a.code, 0) << a.err;

  unsigned seed = 0;
  std::mt19937 rng = test_rng(&seed);
  const std::vector<std::string> args{"run", kScenario, "--set", "pst.rays=" + rays(300000), "--quiet", "--out", resumed.string(),
                                      "--checkpoint-every", "0"};
  // Killed at a random moment after its first checkpoint; the resumed run killed at a random
  // moment after it has written one more (while it is still tracing, or later); the third
  // attempt finishes.
  int kills = 0;
  for (int attempt = 0; attempt < 2; ++attempt) {
    std::vector<std::string> run_args = args;
    run_args.insert(run_args.end(), {attempt == 0 ? "--checkpoint" : "--resume", ckpt.string()});
    double at_s = 0;
    const int code = signal_after_checkpoint(run_args, ckpt, SIGKILL, rng, attempt == 0 ? 1.0 : 2.0, &at_s);
    std::printf("attempt %d (random seed %u): %s after %.2f s\n", attempt, seed,
                code == -1 ? "SIGKILL" : ("exit " + std::to_string(code)).c_str(), at_s);
    ASSERT_TRUE(code == -1 || code == 0) << "attempt " << attempt << ": exit " << code;
    ASSERT_TRUE(fs::exists(ckpt));
    if (code == -1) ++kills;
  }
  ASSERT_GE(kills, 1) << "the run ended before it was killed";
  const CliRun b = run_stray("run " + scenario_args + " --quiet --threads 1 --out " + q(resumed) + " --resume " + q(ckpt));
  ASSERT_EQ(b.code, 0) << b.err;
  EXPECT_EQ(numbers_of_summary(plain), numbers_of_summary(resumed)) << "random seed " << seed;
  for (const char* csv : {"pst_exit.csv", "pst_focal.csv", "albedo_cases.csv", "orbit.csv", "detection.csv"})
    EXPECT_EQ(slurp(plain / csv), slurp(resumed / csv)) << csv;
  EXPECT_FALSE(fs::exists(resumed.string() + ".tmp"));
}

// A command writing --out DIR, three times: uninterrupted into DIR/plain; into DIR/resumed with
// checkpoints, stopped by `signal_number` at a random moment after its first checkpoint (exit
// `stopped_code`, no folder written); resumed with one thread. Returns {plain, resumed}.
std::pair<fs::path, fs::path> stop_and_resume(const std::vector<std::string>& args, const fs::path& dir,
                                              int signal_number, int stopped_code) {
  const fs::path plain = dir / "plain", resumed = dir / "resumed", ckpt = dir / "run.ckpt";
  const CliRun a = run_stray(words(args) + " --out " + q(plain));
  EXPECT_EQ(a.code, 0) << a.err;
  std::vector<std::string> b = args;
  b.insert(b.end(), {"--out", resumed.string(), "--checkpoint", ckpt.string(), "--checkpoint-every", "0"});
  unsigned seed = 0;
  std::mt19937 rng = test_rng(&seed);
  EXPECT_EQ(signal_after_checkpoint(b, ckpt, signal_number, rng, 0.3), stopped_code) << "random seed " << seed;
  EXPECT_TRUE(fs::exists(ckpt));
  EXPECT_FALSE(fs::exists(resumed));
  const CliRun c = run_stray(words(args) + " --threads 1 --out " + q(resumed) + " --resume " + q(ckpt));
  EXPECT_EQ(c.code, 0) << c.err;
  return {plain, resumed};
}

TEST(Checkpoint, SweepStoppedBySigtermResumesToTheSameRanking) {
  const auto [plain, resumed] = stop_and_resume(
      {"sweep", kScenario, "--vary", "length_mm=80:120:20", "--set", "pst.rays=" + rays(1000000), "--quiet"},
      stray::test::scratch_dir("stray_checkpoint"), SIGTERM, 143);
  ASSERT_FALSE(HasFailure());
  json ja = json::parse(slurp(plain / "summary.json")), jb = json::parse(slurp(resumed / "summary.json"));
  for (json* j : {&ja, &jb})
    for (const char* k : {"timings_s", "threads", "seconds"}) j->erase(k);
  EXPECT_EQ(ja, jb);
  EXPECT_EQ(slurp(plain / "sweep.csv"), slurp(resumed / "sweep.csv"));
}

// JSON without its timings ("seconds" at any depth).
json without_seconds(json j) {
  if (j.is_object()) {
    j.erase("seconds");
    for (auto& [k, v] : j.items()) v = without_seconds(v);
  } else if (j.is_array()) {
    for (auto& v : j) v = without_seconds(v);
  }
  return j;
}

TEST(Checkpoint, DesignStoppedBySigintResumesToTheSameDesign) {
  const auto [plain, resumed] = stop_and_resume({"design", kScenario, "--vary", "length_mm=80:120", "--evaluations", "5",
                                                 "--at-deg", "20", "--set", "pst.rays=" + rays(300000), "--quiet"},
                                                stray::test::scratch_dir("stray_checkpoint"), SIGINT, 130);
  ASSERT_FALSE(HasFailure());
  EXPECT_EQ(without_seconds(json::parse(slurp(plain / "design.json"))),
            without_seconds(json::parse(slurp(resumed / "design.json"))));
}

class CheckpointPst : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = stray::test::scratch_dir("stray_checkpoint");
    mesh_ = dir_ / "vaned.obj";
    const CliRun r = run_stray("baffle generate --preset vaned --out " + q(mesh_));
    ASSERT_EQ(r.code, 0) << r.err;
  }
  std::vector<std::string> args(const std::string& n = rays(2000000)) const {
    return {"pst", "--baffle", mesh_.string(), "--material", "*=lambertian:0.04", "--angles", "0:90:2", "--method",
            "adjoint", "--rays", n, "--json"};
  }
  fs::path dir_, mesh_;
};

TEST_F(CheckpointPst, SigintWritesACheckpointAndTheResumeEqualsTheUninterruptedRun) {
  const fs::path ckpt = dir_ / "pst.ckpt";
  const CliRun plain = run_stray(words(args()) + " --threads 2");
  ASSERT_EQ(plain.code, 0) << plain.err;
  std::vector<std::string> a = args();
  a.insert(a.end(), {"--checkpoint", ckpt.string(), "--checkpoint-every", "0"});
  unsigned seed = 0;
  std::mt19937 rng = test_rng(&seed);
  EXPECT_EQ(signal_after_checkpoint(a, ckpt, SIGINT, rng, 0.3), 130) << "random seed " << seed;
  ASSERT_TRUE(fs::exists(ckpt)) << "SIGINT wrote no checkpoint";
  const CliRun resumed = run_stray(words(args()) + " --threads 1 --resume " + q(ckpt));
  ASSERT_EQ(resumed.code, 0) << resumed.err;
  EXPECT_NE(resumed.err.find("blocks restored"), std::string::npos) << resumed.err;
  EXPECT_EQ(numbers_of_pst(plain.out), numbers_of_pst(resumed.out));
  // The finished checkpoint resumes to the same numbers without tracing.
  const CliRun again = run_stray(words(args()) + " --resume " + q(ckpt));
  ASSERT_EQ(again.code, 0) << again.err;
  EXPECT_NE(again.err.find("(finished)"), std::string::npos) << again.err;
  EXPECT_EQ(numbers_of_pst(plain.out), numbers_of_pst(again.out));

#ifdef STRAY_HAVE_MPI
  if (std::system("command -v mpirun >/dev/null 2>&1") == 0) {
    const fs::path ckpt2 = dir_ / "pst2.ckpt";
    std::vector<std::string> b = args();
    b.insert(b.end(), {"--checkpoint", ckpt2.string(), "--checkpoint-every", "0"});
    EXPECT_EQ(signal_after_checkpoint(b, ckpt2, SIGINT, rng, 0.3), 130) << "random seed " << seed;
    ASSERT_TRUE(fs::exists(ckpt2));
    const std::string launcher = "OMPI_MCA_btl_vader_single_copy_mechanism=none OMPI_MCA_rmaps_base_oversubscribe=1 "
                                 "mpirun --allow-run-as-root --oversubscribe -np 2 '" +
                                 std::string(STRAY_EXE) + "' ";
    const CliRun two = stray::test::run_command(launcher, words(args()) + " --threads 1 --resume " + q(ckpt2));
    ASSERT_EQ(two.code, 0) << two.err;
    EXPECT_EQ(numbers_of_pst(plain.out), numbers_of_pst(two.out)) << "resumed on 2 ranks";
  }
#endif
}

TEST_F(CheckpointPst, AResumeOfChangedInputsOrABrokenCheckpointIsRefused) {
  const fs::path ckpt = dir_ / "pst.ckpt", out = dir_ / "pst.json";
  const std::vector<std::string> small = args("20000");
  const CliRun first = run_stray(words(small) + " --checkpoint " + q(ckpt));
  ASSERT_EQ(first.code, 0) << first.err;
  const std::string saved = slurp(ckpt);

  const CliRun rays = run_stray(words(args("30000")) + " --resume " + q(ckpt) + " --out " + q(out));
  EXPECT_EQ(rays.code, 2);
  EXPECT_NE(rays.err.find("the command changed"), std::string::npos) << rays.err;
  EXPECT_NE(rays.err.find("--rays"), std::string::npos) << rays.err;

  // The mesh edited since (a comment line: the same triangles, another content hash).
  std::ofstream(mesh_, std::ios::binary | std::ios::app) << "# edited\n";
  const CliRun mesh = run_stray(words(small) + " --resume " + q(ckpt) + " --out " + q(out));
  EXPECT_EQ(mesh.code, 2);
  EXPECT_NE(mesh.err.find("input file " + mesh_.string() + " changed"), std::string::npos) << mesh.err;
  EXPECT_EQ(slurp(ckpt), saved) << "a refused resume must not touch the checkpoint";

  std::ofstream(dir_ / "cut.ckpt", std::ios::binary) << saved.substr(0, saved.size() / 2);
  const CliRun cut = run_stray(words(small) + " --resume " + q(dir_ / "cut.ckpt") + " --out " + q(out));
  EXPECT_EQ(cut.code, 2);
  EXPECT_NE(cut.err.find("truncated"), std::string::npos) << cut.err;
  EXPECT_FALSE(fs::exists(out));
}

TEST_F(CheckpointPst, AFullDiskKeepsThePreviousFiles) {
  const fs::path ckpt = dir_ / "pst.ckpt", out = dir_ / "pst.json";
  const std::vector<std::string> small = args("20000");
  const CliRun first = run_stray(words(small) + " --checkpoint " + q(ckpt) + " --out " + q(out));
  ASSERT_EQ(first.code, 0) << first.err;
  const std::string saved = slurp(ckpt), json_before = slurp(out);
  ASSERT_GT(saved.size(), 8192u);
  ASSERT_GT(json_before.size(), 8192u);
  // Files may grow to 4 KiB: the checkpoint's write fails with EFBIG.
  const std::string limited = "bash -c \"trap '' XFSZ; ulimit -f 4; exec '" + std::string(STRAY_EXE) + "' \\\"\\$@\\\"\" stray ";
  const CliRun full = stray::test::run_command(limited, words(args("30000")) + " --checkpoint " + q(ckpt));
  EXPECT_EQ(full.code, 2) << full.err;
  EXPECT_NE(full.err.find("cannot write checkpoint"), std::string::npos) << full.err;
  EXPECT_NE(full.err.find("File too large"), std::string::npos) << full.err;
  EXPECT_EQ(slurp(ckpt), saved);
  // The --out file alike.
  const CliRun out_full = stray::test::run_command(limited, words(args("30000")) + " --out " + q(out));
  EXPECT_EQ(out_full.code, 2) << out_full.err;
  EXPECT_NE(out_full.err.find("File too large"), std::string::npos) << out_full.err;
  EXPECT_EQ(slurp(out), json_before);
  for (const auto& e : fs::directory_iterator(dir_))
    EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();
}

}  // namespace
