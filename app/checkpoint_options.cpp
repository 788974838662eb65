// The checkpoint flags and session of the long commands (app/checkpoint_options.h).
#include "app/checkpoint_options.h"

#include <cmath>
#include <vector>

#include "core/checkpoint.h"
#include "core/error.h"
#include "core/interrupt.h"
#include "core/log.h"
#include "stray/version.h"

namespace stray::app {
namespace {
std::vector<std::string> g_words;
constexpr double kDefaultEverySeconds = 600;
}  // namespace

void add_checkpoint_options(CLI::App* cmd, CheckpointFlags& flags) {
  cmd->add_option("--checkpoint", flags.checkpoint,
                  "Write a checkpoint to FILE every --checkpoint-every seconds, on SIGINT/SIGTERM and at the end "
                  "(written atomically; resume with --resume FILE)")
      ->group("Checkpoints");
  cmd->add_option("--checkpoint-every", flags.every_seconds,
                  "Seconds between checkpoints (default: the scenario's run.checkpoint_minutes, else 600 s; 0: after "
                  "every chunk of 256 path blocks)")
      ->check(CLI::Range(0.0, 1e9))
      ->group("Checkpoints");
  cmd->add_option("--resume", flags.resume,
                  "Continue the run saved in checkpoint FILE (same command line, seed and input files; refused "
                  "naming what changed otherwise); the result equals an uninterrupted run's, for any --threads and "
                  "rank count. Checkpoints go on into FILE unless --checkpoint names another")
      ->group("Checkpoints");
}

void remember_command_line(int argc, char** argv) {
  g_words.assign(argv + 1, argv + argc);
}

std::string fingerprint_command_line() {
  // Flags that change neither the numbers nor which inputs are read: where and how results are
  // written, the thread count, the checkpoint flags, the input size limits (the inputs themselves
  // are hashed; the seed is an item of its own).
  static const std::vector<std::string> with_value{"--checkpoint",    "--checkpoint-every", "--resume",
                                                   "--threads",       "--seed",             "--out",
                                                   "--plot",          "--csv",              "--max-triangles",
                                                   "--max-grid-cells", "--max-stars"};
  std::string out;
  for (std::size_t i = 0; i < g_words.size(); ++i) {
    const std::string& w = g_words[i];
    if (w == "--quiet" || w == "--json") continue;
    bool skip = false;
    for (const auto& flag : with_value) {
      if (w == flag) {
        ++i;  // and its value
        skip = true;
      } else if (w.starts_with(flag + "=")) {
        skip = true;
      }
    }
    if (skip) continue;
    if (!out.empty()) out += ' ';
    out += w;
  }
  return out;
}

void with_checkpoints(const CheckpointFlags& flags, const GlobalOptions& global,
                      const std::function<void(const std::function<void(double)>&)>& work) {
  if (flags.checkpoint.empty() && flags.resume.empty()) {
    work([](double) {});
    return;
  }
  CheckpointSettings settings;
  settings.write_path = flags.checkpoint.empty() ? flags.resume : flags.checkpoint;
  settings.resume_path = flags.resume;
  settings.every_seconds = flags.every_seconds.value_or(kDefaultEverySeconds);
  settings.command = fingerprint_command_line();
  settings.seed = global.seed;
  settings.version = kVersion;
  const auto dir = settings.write_path.has_parent_path() ? settings.write_path.parent_path() : std::filesystem::path(".");
  if (!std::filesystem::is_directory(dir))
    throw_input_error("--checkpoint {}: folder '{}' does not exist", settings.write_path.string(), dir.string());
  begin_checkpoints(settings);
  try {
    work([&](double minutes) {
      if (!flags.every_seconds) set_checkpoint_interval(minutes * 60.0);
    });
  } catch (const Interrupted&) {
    if (const auto file = write_checkpoint_on_stop())
      log_warn("checkpoint: stopped; {} holds the finished blocks: continue with --resume {}", file->string(),
               file->string());
    abandon_checkpoints();
    throw;
  } catch (...) {
    abandon_checkpoints();
    throw;
  }
  end_checkpoints();
}

}  // namespace stray::app
