#pragma once
// Checkpoints and resume (docs/cli.md "Checkpoints", docs/model.md §1.13).
//
// A command that takes `--checkpoint FILE` / `--resume FILE` opens one session
// (begin_checkpoints). Every Monte Carlo block run of the command (raytrace/block_runner.h) then
// takes the next entry of the session, in the order the runs are made: that order depends only on
// the inputs, so entry k of a resumed command is entry k of the interrupted one. After each chunk a
// run stores its totals and the number of blocks merged; every `every_seconds` (and when the
// command is stopped by SIGINT/SIGTERM, and when it ends) the session writes every entry, the
// inputs' fingerprint and a checksum to FILE atomically (temporary file, fsync, rename). A resumed
// run restores entry k's totals and continues from its next block; as blocks are seeded by index
// and merged in block order, it ends bit-identical to an uninterrupted run, whatever the thread
// and rank counts.
//
// The fingerprint names the items a checkpoint is only valid for: the stray version, the seed,
// the command line (without the checkpoint and thread flags) and the content hash of every input
// file the readers opened (note_input_file). A resume whose items differ is refused with an
// InputError naming the item.
//
// File layout (little-endian; parse_checkpoint validates every length before reading):
//   "STRAYCKP" | u32 format = 1 | u64 n_items | n_items × (u64 len, key bytes, u64 len, value bytes)
//   | u64 n_entries | n_entries × (u64 blocks_done, u8 complete, u64 n_counts, u64[n_counts],
//   u64 n_values, f64[n_values]) | u64 FNV-1a-64 of every byte before it.
#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace stray {

// One block run's state: what raytrace/block_runner.cpp stores (its tallies, flattened).
struct CheckpointEntry {
  std::uint64_t blocks_done = 0;
  bool complete = false;  // the run finished (all blocks, or its stopping rule fired)
  std::vector<std::uint64_t> counts;
  std::vector<double> values;
};

struct CheckpointData {
  std::map<std::string, std::string> items;  // the fingerprint
  std::vector<CheckpointEntry> entries;
};

inline constexpr std::uint32_t kCheckpointFormat = 1;
// A checkpoint larger than this is refused before it is read (the limit is named in the error).
inline constexpr std::uint64_t kMaxCheckpointBytes = std::uint64_t{4} << 30;

std::string serialize_checkpoint(const CheckpointData& data);
// Throws InputError naming `what` (the file) on any truncation, corruption or bad length.
CheckpointData parse_checkpoint(std::string_view bytes, const std::string& what);
CheckpointData read_checkpoint(const std::filesystem::path& path);

struct CheckpointSettings {
  std::filesystem::path write_path;   // where the session writes (may equal resume_path)
  std::filesystem::path resume_path;  // empty: a fresh run
  double every_seconds = 600;         // 0: after every chunk
  std::string command;                // the command line, without checkpoint and thread flags
  std::uint64_t seed = 0;
  std::string version;
};

// Opens the session (reads and checks the resume file: InputError on any mismatch).
void begin_checkpoints(const CheckpointSettings& settings);
// The command finished: checks that the resumed checkpoint's inputs were all this run's, writes
// the final checkpoint and closes the session.
void end_checkpoints();
// On SIGINT/SIGTERM (main): writes what the finished chunks hold. Returns the file written, or
// nothing when no session is open. Never throws.
std::optional<std::filesystem::path> write_checkpoint_on_stop() noexcept;
bool checkpoints_open();
// The interval between writes, once the scenario that sets it has been read.
void set_checkpoint_interval(double seconds);
// Closes the session without writing (tests; a failed command).
void abandon_checkpoints() noexcept;

// Readers call this for every input file they open: its content hash joins the fingerprint (and,
// when resuming, is checked against the checkpoint's). No-op without a session.
void note_input_file(const std::filesystem::path& path);

// One block run's place in the session (raytrace/block_runner.cpp).
class CheckpointedRun {
 public:
  CheckpointedRun();  // takes the next entry when a session is open
  static CheckpointedRun none() { return CheckpointedRun(0); }  // takes no part
  bool active() const { return index_ >= 0; }
  // The state this run had when the checkpoint was written (resuming only).
  const CheckpointEntry* resumed() const;
  // After each chunk: keeps `state` and writes the file when the interval has elapsed.
  void save(CheckpointEntry state) const;
  // A description for errors: "block run 3 of checkpoint F".
  std::string where() const;

 private:
  explicit CheckpointedRun(int) {}
  int index_ = -1;
};

std::uint64_t fnv1a64(std::string_view bytes, std::uint64_t hash = 14695981039346656037ull);

}  // namespace stray
