#pragma once
// `stray albedo map`: the reflectance map (equirectangular, Earth-fixed latitude/longitude) of
// one albedo case with the geometry the entrance-irradiance integral uses drawn over it — the
// visible cap (Ω2, half-angle acos(R/(R+H)) about the sub-satellite point), the night side
// darkened and the terminator (Ω3's edge, 90° from the sub-solar point), the edge of the entrance
// plane's half-space (Ω1) on the ground, and the sub-satellite and sub-solar points — all mapped
// from the orbit frame with the case's own earth_from_frame rotation (albedo/albedo_scene.h).
#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include "albedo/reflectance_grid.h"
#include "app/command_registry.h"

namespace stray::app {

// Adds `map` under `stray albedo` and returns it (the parent skips its own work when it ran).
CLI::App* add_albedo_map_command(CLI::App& albedo, const GlobalOptions& global);

// The reflectance map named by exactly one of --grid FILE (TOMS level-3 text or CSV in
// `grid_units`), --uniform RHO, --synthetic; InputError naming the flags otherwise.
albedo::ReflectanceGrid load_reflectance_grid(const std::string& grid_file, const std::string& grid_units,
                                              std::optional<double> uniform, bool synthetic);

}  // namespace stray::app
