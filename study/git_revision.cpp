// The source revision of a run (study/git_revision.h).
#include "study/git_revision.h"

#include <cstdio>
#include <filesystem>
#include <system_error>

#include <fmt/format.h>

#include "stray/version.h"

namespace stray::study {
namespace {

std::string shell_output(const std::string& command) {
  std::string out;
  FILE* p = popen(command.c_str(), "r");
  if (!p) return out;
  char buf[256];
  std::size_t n;
  while ((n = fread(buf, 1, sizeof buf, p)) > 0) out.append(buf, n);
  if (pclose(p) != 0) return "";
  while (!out.empty() && (out.back() == '\n' || out.back() == '\r')) out.pop_back();
  return out;
}

}  // namespace

GitRevision read_git_revision() {
  GitRevision g;
  g.source = fmt::format("git rev-parse HEAD in {} at run time", kSourceDir);
  std::error_code ec;
  if (!std::filesystem::exists(std::filesystem::path(kSourceDir) / ".git", ec)) {
    g.revision = "unknown";
    g.source = fmt::format("unknown: {} is not a git checkout", kSourceDir);
    return g;
  }
  const std::string dir = fmt::format("'{}'", kSourceDir);
  g.revision = shell_output("git -C " + dir + " rev-parse HEAD 2>/dev/null");
  if (g.revision.empty()) {
    g.revision = "unknown";
    return g;
  }
  if (!shell_output("git -C " + dir + " status --porcelain --untracked-files=no 2>/dev/null").empty())
    g.revision += "-dirty";
  return g;
}

}  // namespace stray::study
