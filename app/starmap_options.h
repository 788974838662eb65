#pragma once
// Option helpers shared by the `stray starmap` subcommands (app/cmd_starmap.cpp and
// app/cmd_starmap_slit.cpp): the `--set KEY=VALUE` design inputs and their JSON echo.
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "app/command_registry.h"
#include "sensor/pmt_budget.h"

namespace stray::app {

// Every `--set KEY=VALUE` applied to the defaults (InputError naming the key).
sensor::StarmapperInputs parse_sets(const std::vector<std::string>& sets);
// The inputs in the units of their keys.
nlohmann::json inputs_json(const sensor::StarmapperInputs& in);

// Adds `slit` under `stray starmap` (app/cmd_starmap_slit.cpp).
void add_starmap_slit_command(CLI::App& starmap, const GlobalOptions& global);

}  // namespace stray::app
