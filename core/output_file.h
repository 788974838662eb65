#pragma once
// Every output file is written to a temporary name beside its target and renamed when complete,
// so a failed or interrupted run never leaves a half-written file under the final name; the
// temporary is removed on every way out (error, InputError, stray::Interrupted).
//
//   write_file_atomically(path, [&](std::ostream& out) { out << csv; });
//   commit_file_atomically(path, [&](const std::string& tmp) { exporter.write(tmp); });
//   replace_folder_atomically(dir, [&](const fs::path& tmp_dir) { ...write files in tmp_dir... });
//
// Under MPI (core/work_share.h) only rank 0 writes: on the other ranks these check the target
// folder exactly as rank 0 does (so every rank fails alike) and then do nothing.
#include <filesystem>
#include <functional>
#include <ostream>
#include <string>

namespace stray {

// Write text through a stream; throws InputError naming the path when it cannot be written.
void write_file_atomically(const std::filesystem::path& path,
                           const std::function<void(std::ostream&)>& writer);

// For libraries that write by file name: `writer` receives a temporary path (same folder and
// extension as `path`) and must create it; it is renamed onto `path` when writer returns.
void commit_file_atomically(const std::filesystem::path& path,
                            const std::function<void(const std::string& tmp_path)>& writer);

// For output folders (`stray run --out DIR`): `writer` fills a fresh DIR.tmp, which then replaces
// DIR (the previous DIR is renamed to DIR.old and removed only once the new one is in place). On
// an error or an interruption DIR.tmp is removed and the previous DIR is left as it was.
void replace_folder_atomically(const std::filesystem::path& dir,
                               const std::function<void(const std::filesystem::path& tmp_dir)>& writer);

}  // namespace stray
