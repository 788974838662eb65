// Interruption (issue 9): SIGINT or SIGTERM during a long run asks it to stop; every estimator
// checks at the start of each block of 1024 paths (milliseconds), so the process ends well within
// a second of the signal, with exit status 128 + signal (130 for SIGINT, 143 for SIGTERM) and
// "stray: interrupted" on stderr. Nothing is left behind: no temporary file beside an --out file,
// no DIR.tmp, and an interrupted `stray run --out DIR` leaves the previous report in DIR
// byte-for-byte as it was (the new one would only have replaced it once complete).
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "cli/cli_run.h"

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

struct Stopped {
  int code = -1;         // exit status, -1 when ended by a signal
  double latency_s = 0;  // from the signal to the end of the process
  std::string err;
};

// Start `stray ARGS...` (no shell, so the signal reaches stray itself), send `signal_number`
// after `delay_s`, wait for the end.
Stopped run_and_signal(const std::vector<std::string>& args, double delay_s, int signal_number, const fs::path& dir) {
  const fs::path err_file = dir / "stderr.txt";
  std::vector<std::string> argv_s{STRAY_EXE};
  argv_s.insert(argv_s.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : argv_s) argv.push_back(a.data());
  argv.push_back(nullptr);
  const pid_t pid = fork();
  if (pid == 0) {
    if (!freopen(err_file.c_str(), "w", stderr) || !freopen("/dev/null", "w", stdout)) _exit(127);
    execv(argv[0], argv.data());
    _exit(127);
  }
  Stopped s;
  if (pid < 0) return s;
  std::this_thread::sleep_for(std::chrono::duration<double>(delay_s));
  kill(pid, signal_number);
  const auto sent = Clock::now();
  int status = 0;
  waitpid(pid, &status, 0);
  s.latency_s = std::chrono::duration<double>(Clock::now() - sent).count();
  s.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  s.err = stray::test::slurp(err_file);
  fs::remove(err_file);
  return s;
}

TEST(Interrupt, CtrlCDuringRunKeepsThePreviousReport) {
  const fs::path dir = stray::test::scratch_dir("stray_interrupt");
  const fs::path out = dir / "report";
  const stray::test::CliRun first = stray::test::run_stray("run --quick --out '" + out.string() + "'");
  ASSERT_EQ(first.code, 0) << first.err;
  const std::string report = stray::test::slurp(out / "report.md");
  const std::string summary = stray::test::slurp(out / "summary.json");
  ASSERT_FALSE(report.empty());
  // The full default scenario with a million paths per direction: minutes of PST work.
  const Stopped s = run_and_signal({"run", "--out", out.string(), "--set", "pst.rays=1000000"}, 1.0, SIGINT, dir);
  std::printf("stray run stopped %.3f s after SIGINT\n", s.latency_s);
  EXPECT_EQ(s.code, 130) << s.err;
  EXPECT_NE(s.err.find("stray: interrupted"), std::string::npos) << s.err;
  EXPECT_LT(s.latency_s, 1.0);
  EXPECT_EQ(stray::test::slurp(out / "report.md"), report);
  EXPECT_EQ(stray::test::slurp(out / "summary.json"), summary);
  EXPECT_FALSE(fs::exists(out.string() + ".tmp"));
  EXPECT_FALSE(fs::exists(out.string() + ".old"));
}

TEST(Interrupt, SigtermDuringPstLeavesNoFile) {
  const fs::path dir = stray::test::scratch_dir("stray_interrupt");
  const fs::path mesh = dir / "vaned.obj", csv = dir / "pst.csv";
  ASSERT_EQ(stray::test::run_stray("baffle generate --preset vaned --out '" + mesh.string() + "'").code, 0);
  const Stopped s = run_and_signal({"pst", "--baffle", mesh.string(), "--material", "*=lambertian:0.04", "--angles",
                                    "0:90:5", "--rays", "5000000", "--out", csv.string()},
                                   0.7, SIGTERM, dir);
  std::printf("stray pst stopped %.3f s after SIGTERM\n", s.latency_s);
  EXPECT_EQ(s.code, 143) << s.err;
  EXPECT_NE(s.err.find("stray: interrupted"), std::string::npos) << s.err;
  EXPECT_LT(s.latency_s, 1.0);
  EXPECT_FALSE(fs::exists(csv));
  for (const auto& e : fs::directory_iterator(dir))  // only the mesh: no temporary beside pst.csv
    EXPECT_EQ(e.path().filename(), "vaned.obj") << e.path();
}

}  // namespace
