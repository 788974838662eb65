#include "core/output_file.h"

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <system_error>

#include "core/error.h"
#include "core/interrupt.h"
#include "core/work_share.h"

namespace stray {
namespace fs = std::filesystem;

namespace {
fs::path temporary_beside(const fs::path& path) {
  // Keep the extension last: format-by-extension writers (assimp, OpenCV) must still see it.
  const fs::path dir = path.has_parent_path() ? path.parent_path() : fs::path(".");
  return dir / fmt::format(".{}.tmp{}{}", path.stem().string(), getpid(), path.extension().string());
}

// Removes a temporary file or folder when it goes out of scope, unless it was committed.
class TemporaryGuard {
 public:
  explicit TemporaryGuard(fs::path p) : path_(std::move(p)) {}
  ~TemporaryGuard() {
    if (path_.empty()) return;
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  TemporaryGuard(const TemporaryGuard&) = delete;
  TemporaryGuard& operator=(const TemporaryGuard&) = delete;
  void release() { path_.clear(); }

 private:
  fs::path path_;
};
}  // namespace

void commit_file_atomically(const fs::path& path,
                            const std::function<void(const std::string&)>& writer) {
  const fs::path dir = path.has_parent_path() ? path.parent_path() : fs::path(".");
  if (!fs::is_directory(dir))
    throw_input_error("{}: cannot write: folder '{}' does not exist", path.string(), dir.string());
  if (!work_share().writes_outputs()) return;
  const fs::path tmp = temporary_beside(path);
  TemporaryGuard guard(tmp);
  writer(tmp.string());
  if (!fs::exists(tmp)) throw_input_error("{}: the writer produced no file", path.string());
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) throw_input_error("{}: cannot write: {}", path.string(), ec.message());
  guard.release();
}

void write_file_atomically(const fs::path& path, const std::function<void(std::ostream&)>& writer) {
  commit_file_atomically(path, [&](const std::string& tmp) {
    std::ofstream out(tmp, std::ios::binary);
    if (!out) throw_input_error("{}: cannot open for writing", path.string());
    errno = 0;
    writer(out);
    out.flush();
    if (out) out.close();
    // errno of the failing write(2): ENOSPC for a full disk, EFBIG past a file size limit.
    if (!out) throw_input_error("{}: write failed: {}; the previous file is kept", path.string(),
                                errno ? std::strerror(errno) : "unknown reason");
  });
}

void replace_folder_atomically(const fs::path& dir, const std::function<void(const fs::path&)>& writer) {
  if (dir.empty()) throw_input_error("--out: empty folder name");
  if (fs::exists(dir) && !fs::is_directory(dir)) throw_input_error("{}: exists and is not a folder", dir.string());
  if (!work_share().writes_outputs()) return;
  const fs::path tmp = fs::path(dir.string() + ".tmp");
  const fs::path old = fs::path(dir.string() + ".old");
  std::error_code ec;
  fs::remove_all(tmp, ec);  // a leftover of a run killed hard
  TemporaryGuard guard(tmp);
  fs::create_directories(tmp, ec);
  if (ec) throw_input_error("{}: cannot create: {}", tmp.string(), ec.message());
  writer(tmp);
  throw_if_stopped();  // a stop while writing: keep the previous DIR
  fs::remove_all(old, ec);
  if (fs::exists(dir)) {
    fs::rename(dir, old, ec);
    if (ec) throw_input_error("{}: cannot replace: {}", dir.string(), ec.message());
  }
  fs::rename(tmp, dir, ec);
  if (ec) {
    std::error_code ignored;
    if (fs::exists(old)) fs::rename(old, dir, ignored);  // put the previous report back
    throw_input_error("{}: cannot replace: {}", dir.string(), ec.message());
  }
  guard.release();
  fs::remove_all(old, ec);
}

}  // namespace stray
