#pragma once
// Running the built `stray` executable (STRAY_EXE) from the end-to-end tests: exit status, stdout
// and stderr captured; and a fresh scratch folder per test.
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace stray::test {

struct CliRun {
  int code = -1;  // exit status; -1 when the process did not exit normally
  std::string out, err;
};

inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// `LAUNCHER ARGS` (shell words; LAUNCHER may set environment variables, e.g. "X=1 mpirun -np 2
// 'stray' "), run in folder `cwd` when given: exit status, stdout and stderr captured.
inline CliRun run_command(const std::string& launcher, const std::string& args,
                          const std::filesystem::path& cwd = {}) {
  static std::atomic<int> counter{0};
  const std::filesystem::path err_file =
      std::filesystem::temp_directory_path() /
      ("stray_cli_stderr_" + std::to_string(getpid()) + "_" + std::to_string(counter++) + ".txt");
  std::string cmd = launcher + args + " 2>'" + err_file.string() + "'";
  if (!cwd.empty()) cmd = "cd '" + cwd.string() + "' && " + cmd;
  CliRun r;
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return r;
  char buf[4096];
  for (std::size_t n; (n = fread(buf, 1, sizeof buf, p)) > 0;) r.out.append(buf, n);
  const int status = pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.err = slurp(err_file);
  std::filesystem::remove(err_file);
  return r;
}

// A path as one single-quoted shell word (for paths without a quote of their own).
inline std::string q(const std::filesystem::path& p) {
  std::string word = "'";
  word += p.string();
  word += '\'';
  return word;
}

// `s` with every `key` replaced by `value` ("{dir}" → the scratch folder in the table tests).
inline std::string substitute(std::string s, const std::string& key, const std::string& value) {
  for (std::size_t p; (p = s.find(key)) != std::string::npos;) s.replace(p, key.size(), value);
  return s;
}

// What every refused input must show (the bad-input and hostile-size tables): exit status 2, each
// of `message` on stderr, and no output: stdout empty when `output` is "", else no file
// dir/output.
inline void expect_refused(int code, const std::string& out, const std::string& err, const std::string& args,
                           const std::vector<std::string>& message, const std::filesystem::path& dir,
                           const std::string& output) {
  EXPECT_EQ(code, 2) << args << "\nstderr: " << err;
  for (const auto& part : message) EXPECT_NE(err.find(part), std::string::npos) << "'" << part << "' not in: " << err;
  if (output.empty()) {
    EXPECT_EQ(out, "") << "stdout must stay empty";
  } else {
    EXPECT_FALSE(std::filesystem::exists(dir / output)) << output << " was left behind";
  }
}

// `stray ARGS` (ARGS as shell words), run in folder `cwd` when given.
inline CliRun run_stray(const std::string& args, const std::filesystem::path& cwd = {}) {
  return run_command(std::string("'") + STRAY_EXE + "' ", args, cwd);
}

// A CSV file as rows of column name → cell text (plain CSV: no quoted commas; a trailing comma
// is an empty last cell).
inline std::vector<std::map<std::string, std::string>> read_csv_rows(const std::filesystem::path& path) {
  std::ifstream in(path);
  auto split = [](const std::string& s) {
    std::vector<std::string> out;
    std::stringstream ss(s);
    std::string cell;
    while (std::getline(ss, cell, ',')) out.push_back(cell);
    if (!s.empty() && s.back() == ',') out.push_back("");
    return out;
  };
  std::string line;
  std::vector<std::string> header;
  if (std::getline(in, line)) header = split(line);
  std::vector<std::map<std::string, std::string>> rows;
  while (std::getline(in, line)) {
    const auto cells = split(line);
    std::map<std::string, std::string> row;
    for (std::size_t i = 0; i < header.size() && i < cells.size(); ++i) row[header[i]] = cells[i];
    rows.push_back(row);
  }
  return rows;
}

// An empty folder for the running test: TMP/PREFIX_<test name>_<pid>.
inline std::filesystem::path scratch_dir(const std::string& prefix) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                    (prefix + "_" + info->name() + "_" + std::to_string(getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

// The names of the files in `dir`, sorted (what a refused command must not have added).
inline std::vector<std::string> files_in(const std::filesystem::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : std::filesystem::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

}  // namespace stray::test
