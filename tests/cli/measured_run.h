#pragma once
// `stray ARGS` in a child process whose own peak resident memory is measured (issue 18): fork,
// `sh -c "ENV exec stray ARGS"` (so the measured process is stray itself), wait4 for that child
// alone, ru_maxrss (kB on Linux). No /usr/bin/time needed; each call measures only its child,
// unlike getrusage(RUSAGE_CHILDREN), which keeps the largest child so far.
#include <fcntl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <string>

#include "cli/cli_run.h"

namespace stray::test {

struct MeasuredRun {
  int code = -1;  // exit status; -1 when the process did not exit normally
  std::string out, err;
  double peak_rss_mb = 0.0;
  double seconds = 0.0;
};

// ENV: shell assignments put before the program ("TMPDIR='/x'"), or "". ARGS: shell words.
inline MeasuredRun run_stray_measured(const std::string& args, const std::string& env = {},
                                      const std::filesystem::path& cwd = {}) {
  static std::atomic<int> counter{0};
  const std::filesystem::path base = std::filesystem::temp_directory_path() /
                                     ("stray_measured_" + std::to_string(getpid()) + "_" + std::to_string(counter++));
  const std::string out_file = base.string() + ".out", err_file = base.string() + ".err";
  std::string cmd = env + (env.empty() ? "" : " ") + "exec '" + STRAY_EXE + "' " + args + " >'" + out_file +
                    "' 2>'" + err_file + "'";
  if (!cwd.empty()) cmd = "cd '" + cwd.string() + "' && " + cmd;
  MeasuredRun r;
  const auto start = std::chrono::steady_clock::now();
  const pid_t pid = fork();
  if (pid == 0) {
    execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  if (pid < 0) return r;
  int status = 0;
  struct rusage usage {};
  if (wait4(pid, &status, 0, &usage) != pid) return r;
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.peak_rss_mb = static_cast<double>(usage.ru_maxrss) / 1024.0;
  r.out = slurp(out_file);
  r.err = slurp(err_file);
  std::filesystem::remove(out_file);
  std::filesystem::remove(err_file);
  return r;
}

}  // namespace stray::test
