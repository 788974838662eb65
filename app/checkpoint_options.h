#pragma once
// The checkpoint flags of the long commands (`pst`, `run`, `sweep`, `design`; docs/cli.md
// "Checkpoints"): --checkpoint FILE, --checkpoint-every SECONDS, --resume FILE, and the session
// of core/checkpoint.h around the command's work.
#include <functional>
#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include "app/command_registry.h"

namespace stray::app {

struct CheckpointFlags {
  std::string checkpoint;                 // write checkpoints to this file
  std::string resume;                     // continue from this checkpoint (and keep writing it)
  std::optional<double> every_seconds;    // default: the scenario's run.checkpoint_minutes, else 600 s
};

void add_checkpoint_options(CLI::App* cmd, CheckpointFlags& flags);

// main keeps the command line: its words, without the flags that change neither the numbers nor
// the inputs (--checkpoint, --checkpoint-every, --resume, --threads, --quiet; the outputs --out,
// --plot, --csv, --json; the size limits --max-triangles, --max-grid-cells, --max-stars; --seed,
// an item of its own), are the "command" of the fingerprint.
void remember_command_line(int argc, char** argv);
std::string fingerprint_command_line();

// Runs `work` inside a checkpoint session when --checkpoint or --resume was given (else just runs
// it). On SIGINT/SIGTERM the last checkpoint is written before stray::Interrupted goes on to main.
// `work` receives a function that sets the interval from the scenario (minutes; ignored when
// --checkpoint-every was given).
void with_checkpoints(const CheckpointFlags& flags, const GlobalOptions& global,
                      const std::function<void(const std::function<void(double minutes)>& scenario_interval)>& work);

}  // namespace stray::app
