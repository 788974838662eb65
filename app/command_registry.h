#pragma once
// Subcommands register themselves: each app/cmd_<name>.cpp holds
//
//   static const stray::app::CommandRegistration reg{"pst", 30, &add_pst_command};
//
// and `main` adds every registered command, in `order`, to the CLI11 application. The setup
// function creates the subcommand, its options, and a callback that does the work.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "albedo/grid_limits.h"
#include "geometry/input_limits.h"
#include "sensor/star_catalog.h"

namespace stray::app {

// Flags shared by every subcommand (docs/cli.md "Common rules").
struct GlobalOptions {
  int threads = 0;             // 0: all cores
  unsigned long long seed = 1;  // fixed default, printed in every output
  bool quiet = false;
  // Input size limits (issue 18; docs/cli.md "Size limits"); main hands them to the readers.
  std::uint64_t max_triangles = geometry::kDefaultMaxTriangles;
  std::uint64_t max_grid_cells = albedo::kDefaultMaxGridCells;
  std::uint64_t max_stars = sensor::kDefaultMaxStars;
};

using CommandSetup = void (*)(CLI::App& parent, const GlobalOptions& global);

struct CommandRegistration {
  CommandRegistration(const char* name, int order, CommandSetup setup);
};

struct RegisteredCommand {
  std::string name;
  int order;
  CommandSetup setup;
};

// Every registered command, sorted by order.
std::vector<RegisteredCommand> registered_commands();

}  // namespace stray::app
