// Soak (issue 18): many consecutive runs and one long run keep their memory flat and leave no
// temporary behind. Each child's own peak RSS comes from wait4 (tests/cli/measured_run.h).
//  - 50 small `stray pst` calls in a row (CSV, JSON and PNG outputs by turns, into one folder): the
//    last five peaks are within 10 % (+ 5 MB) of the first five's, every call exits 0, and the
//    folder then holds only the named outputs, no `.*.tmp*` beside them;
//  - one long adjoint curve (181 angles × 3e6 paths) against the same curve at 3e5 paths: the
//    peak RSS within 10 % (the estimators trace in bounded chunks, raytrace/block_runner.h);
//  - every child runs with its own TMPDIR, which must be empty afterwards.
// Under AddressSanitizer (STRAY_SANITIZED=1, scripts/ci_sanitize.sh) fewer and shorter calls run
// and the RSS is not bounded (the shadow memory and the quarantine grow by themselves).
#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "cli/cli_run.h"
#include "cli/measured_run.h"

namespace {

namespace fs = std::filesystem;

bool sanitized() { return std::getenv("STRAY_SANITIZED") != nullptr; }

// Names in `dir` that look like a temporary of the atomic writers (`.NAME.tmp...`, `*.tmp`).
std::vector<std::string> temporaries(const fs::path& dir) {
  std::vector<std::string> found;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (name.find(".tmp") != std::string::npos) found.push_back(e.path().string());
  }
  return found;
}

struct Soak : ::testing::Test {
  fs::path dir, tmp;
  std::string env;
  void SetUp() override {
    dir = stray::test::scratch_dir("stray_soak");
    tmp = dir / "tmpdir";
    fs::create_directories(tmp);
    env = "TMPDIR='" + tmp.string() + "'";
  }
  void TearDown() override { fs::remove_all(dir); }
};

TEST_F(Soak, FiftyConsecutivePstCallsKeepMemoryFlatAndLeaveNoTemporary) {
  const int calls = sanitized() ? 10 : 50;
  const fs::path out = dir / "out";
  fs::create_directories(out);
  const std::string scenario = std::string(STRAY_SOURCE_DIR) + "/assets/scenarios/starmapper.toml";
  std::vector<double> rss;
  std::vector<std::string> expected;
  for (int i = 0; i < calls; ++i) {
    const std::string name = "pst_" + std::to_string(i % 10) + (i % 3 == 1 ? ".json" : ".csv");
    std::string args = "--threads 2 --seed " + std::to_string(i + 1) + " pst --scenario '" + scenario +
                       "' --method adjoint --angles 0:90:5 --rays 20000 --quiet --out '" + (out / name).string() + "'";
    if (i % 3 == 2) args += " --plot '" + (out / ("pst_" + std::to_string(i % 10) + ".png")).string() + "'";
    const stray::test::MeasuredRun r = stray::test::run_stray_measured(args, env);
    ASSERT_EQ(r.code, 0) << args << "\n" << r.err;
    rss.push_back(r.peak_rss_mb);
  }
  const auto mean = [](auto b, auto e) { return std::accumulate(b, e, 0.0) / static_cast<double>(e - b); };
  const double first = mean(rss.begin(), rss.begin() + 5), last = mean(rss.end() - 5, rss.end());
  RecordProperty("first_peak_rss_mb", std::to_string(first));
  RecordProperty("last_peak_rss_mb", std::to_string(last));
  std::printf("soak: %d pst calls, peak RSS first five %.1f MB, last five %.1f MB, max %.1f MB\n", calls, first, last,
              *std::max_element(rss.begin(), rss.end()));
  if (!sanitized()) {
    EXPECT_LE(last, first * 1.10 + 5.0) << "memory grew over consecutive calls";
  }
  EXPECT_TRUE(temporaries(dir).empty()) << temporaries(dir).front();
  EXPECT_TRUE(fs::is_empty(tmp)) << "a child left a file in its TMPDIR";
  for (const auto& e : fs::directory_iterator(out)) {
    const std::string name = e.path().filename().string();
    EXPECT_EQ(name.rfind("pst_", 0), 0u) << "unexpected file " << name;
  }
}

TEST_F(Soak, LongAdjointRunKeepsThePeakOfAShortOne) {
  const std::string scenario = std::string(STRAY_SOURCE_DIR) + "/assets/scenarios/starmapper.toml";
  const std::uint64_t short_paths = sanitized() ? 30000 : 300000, long_paths = sanitized() ? 300000 : 3000000;
  auto curve = [&](std::uint64_t paths) {
    const std::string args = "--threads 2 pst --scenario '" + scenario + "' --method adjoint --angles 0:90:0.5 --rays " +
                             std::to_string(paths) + " --quiet --json --out '" + (dir / ("pst_" + std::to_string(paths) + ".csv")).string() + "'";
    const stray::test::MeasuredRun r = stray::test::run_stray_measured(args, env);
    EXPECT_EQ(r.code, 0) << args << "\n" << r.err;
    return r;
  };
  const stray::test::MeasuredRun small = curve(short_paths), large = curve(long_paths);
  std::printf("soak: adjoint 181 angles, %llu paths %.1f MB in %.1f s, %llu paths %.1f MB in %.1f s\n",
              static_cast<unsigned long long>(short_paths), small.peak_rss_mb, small.seconds,
              static_cast<unsigned long long>(long_paths), large.peak_rss_mb, large.seconds);
  if (!sanitized()) {
    EXPECT_LE(large.peak_rss_mb, small.peak_rss_mb * 1.10) << "memory grew with the path count";
  }
  EXPECT_TRUE(temporaries(dir).empty()) << temporaries(dir).front();
  EXPECT_TRUE(fs::is_empty(tmp)) << "a child left a file in its TMPDIR";
  EXPECT_TRUE(fs::exists(dir / ("pst_" + std::to_string(long_paths) + ".csv")));
}

}  // namespace
