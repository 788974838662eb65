// stray: the command line. Every subcommand lives in app/cmd_<name>.cpp and registers itself.
// Exit status (docs/cli.md): 0 success, 2 bad input or usage, 1 internal error; 130 / 143 when stopped
// by SIGINT / SIGTERM (128 + signal; a second signal ends the process at once).
// Under mpirun (app/mpi_context.h) every rank parses the same command line and runs the same
// command; the estimators share their path blocks out (core/work_share.h); only rank 0 prints
// results and writes files.
#include <signal.h>

#include <cstdio>
#include <exception>
#include <memory>
#include <optional>
#include <string>
#include <thread>

#include <CLI/CLI.hpp>
#include <oneapi/tbb/global_control.h>

#include "app/checkpoint_options.h"
#include "app/command_registry.h"
#include "app/mpi_context.h"
#include "albedo/grid_limits.h"
#include "geometry/input_limits.h"
#include "sensor/star_catalog.h"
#include "core/error.h"
#include "core/interrupt.h"
#include "core/log.h"
#include "core/work_share.h"
#include "stray/version.h"

namespace {
constexpr int kExitInput = 2;
constexpr int kExitInternal = 1;

extern "C" void on_stop_signal(int signal_number) { stray::request_stop(signal_number); }

// First SIGINT/SIGTERM: ask the run to stop at its next block (SA_RESETHAND puts the default
// action back, so a second signal ends the process at once).
void install_stop_handlers() {
  struct sigaction action {};
  action.sa_handler = on_stop_signal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESETHAND | SA_RESTART;
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

// The message of a failure; printed at once on rank 0. Ranks > 0 fail alike on the same input, so
// theirs is printed only when the failure was this rank's alone (app/mpi_context.h finish).
struct Failure {
  std::string message;
  void report(bool now) const {
    if (now && !message.empty()) std::fprintf(stderr, "%s", message.c_str());
  }
};

int run(int argc, char** argv, const stray::app::MpiContext& mpi, Failure& failure) {
  using namespace stray::app;
  using namespace stray;
  GlobalOptions global;
  CLI::App app{"stray: ray-traced stray-light and baffle analysis for satellite star sensors.\n"
               "Units: SI inside; degrees, km and mm at the boundary, named in every flag and key."};
  app.set_version_flag("--version", std::string("stray ") + stray::kVersion + (built_with_mpi() ? " (MPI)" : ""));
  app.require_subcommand(1);
  app.fallthrough();  // global flags may follow the subcommand
  app.add_option("--threads", global.threads, "Worker threads (default: all cores; per rank under mpirun)")
      ->check(CLI::Range(0, 4096));
  app.add_option("--seed", global.seed,
                 "Random seed; the same seed gives the same numbers for any --threads and any number of MPI ranks")
      ->check(CLI::Validator(  // CLI11 would wrap "-1" to 2^64 - 1
          [](const std::string& text) {
            return text.find_first_not_of("0123456789") == std::string::npos ? std::string{}
                                                                             : "must be an integer >= 0, got " + text;
          },
          ""))
      ->capture_default_str();
  app.add_flag("--quiet", global.quiet, "Only warnings and errors on stderr");
  // Input size limits (docs/cli.md "Size limits"): a larger input exits 2 naming the limit.
  const auto at_least_one = CLI::Range(std::uint64_t{1}, std::uint64_t{1'000'000'000'000});
  app.add_option("--max-triangles", global.max_triangles,
                 "Refuse a mesh file announcing or holding more triangles (checked before it is read)")
      ->check(at_least_one)->capture_default_str();
  app.add_option("--max-grid-cells", global.max_grid_cells,
                 "Refuse a reflectance grid file (TOMS, CSV) of more cells")
      ->check(at_least_one)->capture_default_str();
  app.add_option("--max-stars", global.max_stars, "Refuse a star catalogue of more stars")
      ->check(at_least_one)->capture_default_str();

  for (const auto& command : registered_commands()) command.setup(app, global);

  // The thread limit must exist before any subcommand callback runs; parse_complete_callback
  // fires after parsing and before the subcommand callbacks.
  std::unique_ptr<tbb::global_control> thread_limit;
  app.parse_complete_callback([&] {
    if (global.quiet && log_level() < LogLevel::warn) set_log_level(LogLevel::warn);  // ranks > 0 stay at error
    geometry::set_max_triangles(global.max_triangles);
    albedo::set_max_grid_cells(global.max_grid_cells);
    sensor::set_max_stars(global.max_stars);
    const int threads = global.threads > 0 ? global.threads
                                           : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    thread_limit = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                                         static_cast<std::size_t>(threads));
  });

  const bool speaks = mpi.rank() == 0;
  const std::string who = speaks ? "stray" : fmt::format("stray (rank {})", mpi.rank());
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    failure.message = fmt::format("{}: usage error: {}\nRun with --help for the options.\n", who, e.what());
    failure.report(speaks);
    return kExitInput;
  } catch (const stray::InputError& e) {
    failure.message = fmt::format("{}: error: {}\n", who, e.what());
    failure.report(speaks);
    return kExitInput;
  } catch (const stray::Interrupted&) {
    failure.message = fmt::format("{}: interrupted\n", who);
    failure.report(speaks);
    return 128 + stray::stop_signal();
  }
  return 0;
}
}  // namespace

int main(int argc, char** argv) {
  install_stop_handlers();
  stray::app::remember_command_line(argc, argv);
  int code = kExitInternal;
  try {
    stray::app::MpiContext mpi(argc, argv);
    mpi.install_work_share();
    if (mpi.rank() != 0) {
      // Only rank 0 prints results, progress and warnings (the same on every rank);
      // core/output_file.h: only rank 0 writes files.
      if (!std::freopen("/dev/null", "w", stdout)) return kExitInternal;
      stray::set_log_level(stray::LogLevel::error);
    }
    Failure failure;
    try {
      code = run(argc, argv, mpi, failure);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "stray: internal error%s: %s\n",
                   mpi.ranks() > 1 ? fmt::format(" on rank {}", mpi.rank()).c_str() : "", e.what());
      mpi.abort(kExitInternal);
      return kExitInternal;
    }
    std::fflush(stdout);
    code = mpi.finish(code, [&] { failure.report(mpi.rank() != 0); });
    // An interrupted rank may have left a collective unfinished: end the job rather than finalize.
    if (code > 128) mpi.abort(code);
    return code;  // ~MpiContext: MPI_Finalize
  } catch (const std::exception& e) {
    std::fprintf(stderr, "stray: internal error: %s\n", e.what());
    return kExitInternal;
  }
}
