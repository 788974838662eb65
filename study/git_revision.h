#pragma once
// The source revision a run reports (summary.json `git_revision`, `git_revision_source`): HEAD of
// the checkout the library was built from, read at run time with git (never invented), with
// "-dirty" when tracked files differ; "unknown" (and why) when that folder is not a git checkout
// or git is missing. Shared by `stray run` and stray.run.
#include <string>

namespace stray::study {

struct GitRevision {
  std::string revision;  // the commit, "<commit>-dirty" or "unknown"
  std::string source;    // how it was read
};

GitRevision read_git_revision();

}  // namespace stray::study
