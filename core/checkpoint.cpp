// Checkpoints and resume (core/checkpoint.h).
#include "core/checkpoint.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <bit>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <fstream>
#include <memory>
#include <mutex>

#include "core/error.h"
#include "core/log.h"
#include "core/output_file.h"

namespace stray {
namespace fs = std::filesystem;

static_assert(std::endian::native == std::endian::little, "the checkpoint layout is little-endian");

std::uint64_t fnv1a64(std::string_view bytes, std::uint64_t hash) {
  for (const unsigned char c : bytes) {
    hash ^= c;
    hash *= 1099511628211ull;
  }
  return hash;
}

namespace {
constexpr std::string_view kMagic = "STRAYCKP";

template <typename T>
void put(std::string& out, T value) {
  char bytes[sizeof(T)];
  std::memcpy(bytes, &value, sizeof(T));
  out.append(bytes, sizeof(T));
}
void put_string(std::string& out, const std::string& s) {
  put<std::uint64_t>(out, s.size());
  out += s;
}

// Bounds-checked reading of a checkpoint's bytes: every read names the file and what was expected.
class Reader {
 public:
  Reader(std::string_view bytes, const std::string& what) : bytes_(bytes), what_(what) {}
  template <typename T>
  T get(const char* field) {
    need(sizeof(T), field);
    T value;
    std::memcpy(&value, bytes_.data() + at_, sizeof(T));
    at_ += sizeof(T);
    return value;
  }
  // A count of elements of `size` bytes each, checked against what is left before anything is
  // allocated (so a corrupted length never asks for gigabytes).
  std::uint64_t count(std::size_t size, const char* field) {
    const auto n = get<std::uint64_t>(field);
    if (n > (bytes_.size() - at_) / size)
      throw_input_error("{}: corrupted checkpoint: {} announces {} elements, only {} bytes are left", what_, field, n,
                        bytes_.size() - at_);
    return n;
  }
  std::string string(const char* field) {
    const std::uint64_t n = count(1, field);
    std::string s(bytes_.substr(at_, n));
    at_ += n;
    return s;
  }
  std::size_t offset() const { return at_; }

 private:
  void need(std::size_t n, const char* field) {
    if (bytes_.size() - at_ < n)
      throw_input_error("{}: truncated checkpoint: {} needs {} bytes at offset {}, {} are left", what_, field, n, at_,
                        bytes_.size() - at_);
  }
  std::string_view bytes_;
  const std::string& what_;
  std::size_t at_ = 0;
};

// Writes through POSIX calls so that a full disk (ENOSPC, EFBIG) is reported with its reason and
// the data is on the disk (fsync) before the rename makes it the checkpoint.
void write_synced(const std::string& tmp, const std::string& bytes, const fs::path& target) {
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw_input_error("{}: cannot write checkpoint: {}", target.string(), std::strerror(errno));
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const int err = n < 0 ? errno : ENOSPC;
      ::close(fd);
      throw_input_error("{}: cannot write checkpoint ({} of {} bytes written): {}; the previous checkpoint is kept",
                        target.string(), done, bytes.size(), std::strerror(err));
    }
    done += static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0 || ::close(fd) != 0)
    throw_input_error("{}: cannot write checkpoint: {}; the previous checkpoint is kept", target.string(),
                      std::strerror(errno));
}

using Clock = std::chrono::steady_clock;

struct Session {
  CheckpointSettings settings;
  std::optional<CheckpointData> resumed;
  std::map<std::string, std::string> inputs;  // "input PATH" → hash, as this run read them
  std::vector<CheckpointEntry> entries;
  int runs = 0;  // block runs started by this command
  Clock::time_point last_write = Clock::now();
};

std::mutex g_mutex;
std::unique_ptr<Session> g_session;

std::map<std::string, std::string> fingerprint(const Session& s) {
  std::map<std::string, std::string> items;
  if (s.resumed)  // inputs the resumed run read that this one has not read yet still hold
    for (const auto& [k, v] : s.resumed->items)
      if (k.starts_with("input ")) items[k] = v;
  for (const auto& [k, v] : s.inputs) items[k] = v;
  items["version"] = s.settings.version;
  items["seed"] = std::to_string(s.settings.seed);
  items["command"] = s.settings.command;
  return items;
}

void write_locked(Session& s) {
  CheckpointData data{fingerprint(s), s.entries};
  const std::string bytes = serialize_checkpoint(data);
  commit_file_atomically(s.settings.write_path,
                         [&](const std::string& tmp) { write_synced(tmp, bytes, s.settings.write_path); });
  s.last_write = Clock::now();
  log_info("checkpoint: wrote {} ({} block run(s), {} bytes)", s.settings.write_path.string(), s.entries.size(),
           bytes.size());
}

// "checkpoint: '--rays 20000', now: '--rays 30000'": the words between the common first and
// last words of two command lines (whole texts when they have no word in common).
std::string word_difference(const std::string& was, const std::string& now) {
  const auto split = [](const std::string& s) {
    std::vector<std::string> words;
    std::size_t at = 0;
    while (at <= s.size()) {
      const std::size_t end = std::min(s.find(' ', at), s.size());
      words.push_back(s.substr(at, end - at));
      at = end + 1;
    }
    return words;
  };
  const std::vector<std::string> a = split(was), b = split(now);
  std::size_t head = 0;
  while (head < a.size() && head < b.size() && a[head] == b[head]) ++head;
  std::size_t tail = 0;
  while (tail < a.size() - head && tail < b.size() - head && a[a.size() - 1 - tail] == b[b.size() - 1 - tail]) ++tail;
  const auto join = [&](const std::vector<std::string>& w) {
    const std::size_t first = head > 0 ? head - 1 : head;  // one word of context: the flag of a value
    std::string out;
    for (std::size_t i = first; i < w.size() - tail; ++i) {
      if (!out.empty()) out += ' ';
      out += w[i];
    }
    return out;
  };
  return fmt::format("checkpoint: '{}', now: '{}'", join(a), join(b));
}

std::string describe(const std::string& key) {
  if (key.starts_with("input ")) return "input file " + key.substr(6);
  return key;
}
}  // namespace

std::string serialize_checkpoint(const CheckpointData& data) {
  std::string out(kMagic);
  put<std::uint32_t>(out, kCheckpointFormat);
  put<std::uint64_t>(out, data.items.size());
  for (const auto& [k, v] : data.items) {
    put_string(out, k);
    put_string(out, v);
  }
  put<std::uint64_t>(out, data.entries.size());
  for (const auto& e : data.entries) {
    put<std::uint64_t>(out, e.blocks_done);
    put<std::uint8_t>(out, e.complete ? 1 : 0);
    put<std::uint64_t>(out, e.counts.size());
    for (const auto c : e.counts) put(out, c);
    put<std::uint64_t>(out, e.values.size());
    for (const auto v : e.values) put(out, v);
  }
  put<std::uint64_t>(out, fnv1a64(out));
  return out;
}

CheckpointData parse_checkpoint(std::string_view bytes, const std::string& what) {
  if (bytes.size() < kMagic.size() + 4 + 8 || bytes.substr(0, kMagic.size()) != kMagic)
    throw_input_error("{}: not a stray checkpoint (no STRAYCKP header)", what);
  std::uint64_t stored;
  std::memcpy(&stored, bytes.data() + bytes.size() - 8, 8);
  const std::string_view body = bytes.substr(0, bytes.size() - 8);
  if (fnv1a64(body) != stored)
    throw_input_error("{}: corrupted or truncated checkpoint (checksum mismatch over {} bytes)", what, body.size());
  Reader in(body, what);
  in.get<std::uint64_t>("magic");
  const auto format = in.get<std::uint32_t>("format");
  if (format != kCheckpointFormat)
    throw_input_error("{}: checkpoint format {} is not the format {} this stray reads", what, format,
                      kCheckpointFormat);
  CheckpointData data;
  const std::uint64_t n_items = in.count(16, "the item count");
  for (std::uint64_t i = 0; i < n_items; ++i) {
    std::string key = in.string("an item key");
    data.items[std::move(key)] = in.string("an item value");
  }
  const std::uint64_t n_entries = in.count(25, "the block run count");
  data.entries.resize(n_entries);
  for (auto& e : data.entries) {
    e.blocks_done = in.get<std::uint64_t>("blocks_done");
    const auto complete = in.get<std::uint8_t>("complete");
    if (complete > 1) throw_input_error("{}: corrupted checkpoint: complete flag {}", what, complete);
    e.complete = complete == 1;
    e.counts.resize(in.count(8, "a count array"));
    for (auto& c : e.counts) c = in.get<std::uint64_t>("a count");
    e.values.resize(in.count(8, "a value array"));
    for (auto& v : e.values) v = in.get<double>("a value");
  }
  if (in.offset() != body.size())
    throw_input_error("{}: corrupted checkpoint: {} bytes after the last block run", what, body.size() - in.offset());
  return data;
}

CheckpointData read_checkpoint(const fs::path& path) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) throw_input_error("{}: checkpoint not found (or not a file)", path.string());
  const auto size = fs::file_size(path, ec);
  if (ec) throw_input_error("{}: cannot read checkpoint: {}", path.string(), ec.message());
  if (size > kMaxCheckpointBytes)
    throw_input_error("{}: checkpoint of {} bytes exceeds the limit of {} bytes", path.string(), size,
                      kMaxCheckpointBytes);
  std::ifstream in(path, std::ios::binary);
  std::string bytes(size, '\0');
  if (!in.read(bytes.data(), static_cast<std::streamsize>(size)))
    throw_input_error("{}: cannot read checkpoint", path.string());
  return parse_checkpoint(bytes, path.string());
}

void begin_checkpoints(const CheckpointSettings& settings) {
  auto s = std::make_unique<Session>();
  s->settings = settings;
  if (!settings.resume_path.empty()) {
    CheckpointData data = read_checkpoint(settings.resume_path);
    const std::string file = settings.resume_path.string();
    const auto mismatch = [&](const char* key, const std::string& now) {
      const auto it = data.items.find(key);
      const std::string was = it == data.items.end() ? "(none)" : it->second;
      if (was != now)
        throw_input_error("{}: the checkpoint does not match this run: the {} changed ({})", file, key,
                          word_difference(was, now));
    };
    mismatch("version", settings.version);
    mismatch("seed", std::to_string(settings.seed));
    mismatch("command", settings.command);
    s->entries = data.entries;
    log_info("checkpoint: resuming from {} ({} block run(s))", file, data.entries.size());
    s->resumed = std::move(data);
  }
  const std::lock_guard lock(g_mutex);
  g_session = std::move(s);
}

void end_checkpoints() {
  const std::lock_guard lock(g_mutex);
  if (!g_session) return;
  std::unique_ptr<Session> s = std::move(g_session);
  if (s->resumed) {
    const std::string file = s->settings.resume_path.string();
    for (const auto& [k, v] : s->resumed->items)
      if (k.starts_with("input ") && !s->inputs.contains(k))
        throw_input_error("{}: the checkpoint does not match this run: {} was read by the checkpointed run, not by "
                          "this one", file, describe(k));
    if (s->resumed->entries.size() > static_cast<std::size_t>(s->runs))
      throw_input_error("{}: the checkpoint does not match this run: it holds {} block runs, this run made {}", file,
                        s->resumed->entries.size(), s->runs);
  }
  write_locked(*s);
}

std::optional<fs::path> write_checkpoint_on_stop() noexcept {
  try {
    const std::lock_guard lock(g_mutex);
    if (!g_session) return std::nullopt;
    write_locked(*g_session);
    return g_session->settings.write_path;
  } catch (const std::exception& e) {
    log_warn("checkpoint: {}", e.what());
    return std::nullopt;
  }
}

bool checkpoints_open() {
  const std::lock_guard lock(g_mutex);
  return g_session != nullptr;
}

void set_checkpoint_interval(double seconds) {
  const std::lock_guard lock(g_mutex);
  if (g_session) g_session->settings.every_seconds = seconds;
}

void abandon_checkpoints() noexcept {
  const std::lock_guard lock(g_mutex);
  g_session.reset();
}

void note_input_file(const fs::path& path) {
  const std::lock_guard lock(g_mutex);
  if (!g_session) return;
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) return;  // the reader reports what is wrong with it
  std::ifstream in(path, std::ios::binary);
  std::uint64_t hash = fnv1a64({});
  std::uint64_t size = 0;
  std::string buffer(1 << 20, '\0');
  while (in) {
    in.read(buffer.data(), static_cast<std::streamsize>(buffer.size()));
    const auto n = static_cast<std::size_t>(in.gcount());
    hash = fnv1a64(std::string_view(buffer.data(), n), hash);
    size += n;
  }
  const std::string key = "input " + path.lexically_normal().string();
  const std::string value = fmt::format("fnv1a64 {:016x}, {} bytes", hash, size);
  Session& s = *g_session;
  if (s.resumed) {
    const auto it = s.resumed->items.find(key);
    if (it != s.resumed->items.end() && it->second != value)
      throw_input_error("{}: the checkpoint does not match this run: {} changed since the checkpoint was written "
                        "(checkpoint: {}; now: {})",
                        s.settings.resume_path.string(), describe(key), it->second, value);
  }
  s.inputs[key] = value;
}

CheckpointedRun::CheckpointedRun() {
  const std::lock_guard lock(g_mutex);
  if (!g_session) return;
  index_ = g_session->runs++;
  if (g_session->entries.size() <= static_cast<std::size_t>(index_)) g_session->entries.resize(index_ + 1);
}

const CheckpointEntry* CheckpointedRun::resumed() const {
  const std::lock_guard lock(g_mutex);
  if (index_ < 0 || !g_session || !g_session->resumed) return nullptr;
  const auto& saved = g_session->resumed->entries;
  if (static_cast<std::size_t>(index_) >= saved.size()) return nullptr;
  const CheckpointEntry& e = saved[index_];
  // A run that was started but stopped before its first chunk was saved: nothing to restore.
  return e.complete || e.blocks_done > 0 ? &e : nullptr;
}

void CheckpointedRun::save(CheckpointEntry state) const {
  const std::lock_guard lock(g_mutex);
  if (index_ < 0 || !g_session) return;
  Session& s = *g_session;
  s.entries[index_] = std::move(state);
  const double elapsed = std::chrono::duration<double>(Clock::now() - s.last_write).count();
  if (elapsed >= s.settings.every_seconds) write_locked(s);
}

std::string CheckpointedRun::where() const {
  const std::lock_guard lock(g_mutex);
  const std::string file = g_session ? g_session->settings.resume_path.string() : std::string("?");
  return fmt::format("block run {} of checkpoint {}", index_, file);
}

}  // namespace stray
