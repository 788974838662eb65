// `stray bench --memory-paths N` (issue 16): the peak memory of a whole-curve adjoint run is
// measured in a child process and reported against its goal, and the child's temporary mesh is
// removed.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "cli/cli_run.h"

namespace stray::test {
namespace {

TEST(BenchCli, MemoryRunReportsTheChildsPeakAgainstItsGoal) {
  // Its own temporary folder (TMPDIR), to see that the child's mesh is removed.
  const std::filesystem::path tmp = std::filesystem::temp_directory_path() / ("stray_bench_cli_" + std::to_string(getpid()));
  std::filesystem::remove_all(tmp);
  std::filesystem::create_directories(tmp);
  // --target-rel-err 0.5: the full curve stops after its pilot (this test is about the child run).
  const CliRun r = run_command("TMPDIR='" + tmp.string() + "' '" + STRAY_EXE + "' ",
                               "--threads 2 bench --scale 0.01 --target-rel-err 0.5 --memory-paths 20000 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  const nlohmann::json& m = j.at("memory_run");
  EXPECT_EQ(m.at("paths").get<std::uint64_t>(), 20000u);
  EXPECT_EQ(m.at("angles").get<int>(), 181);
  EXPECT_EQ(m.at("method").get<std::string>(), "adjoint");
  EXPECT_GT(m.at("seconds").get<double>(), 0.0);
  // A stray process with the default baffle's scene holds tens of MB; a 20000-path run stays far
  // below the goal, except under AddressSanitizer (STRAY_SANITIZED=1, scripts/ci_sanitize.sh),
  // whose shadow memory and quarantine take hundreds of MB more.
  const double rss = m.at("peak_rss_mb").get<double>();
  EXPECT_GT(rss, 10.0);
  if (!std::getenv("STRAY_SANITIZED")) {
    EXPECT_LT(rss, 200.0);
  }
  const nlohmann::json& g = j.at("goals").at("memory_run_peak_rss_mb");
  EXPECT_DOUBLE_EQ(g.at("measured").get<double>(), rss);
  EXPECT_DOUBLE_EQ(g.at("goal_at_most").get<double>(), 200.0);
  EXPECT_EQ(g.at("met").get<bool>(), rss <= 200.0);
  EXPECT_TRUE(std::filesystem::is_empty(tmp));
  std::filesystem::remove_all(tmp);
}

TEST(BenchCli, MemoryPathsOutOfRangeIsExitTwo) {
  const CliRun r = run_stray("bench --memory-paths -5 --json");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--memory-paths"), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty());
}

}  // namespace
}  // namespace stray::test
