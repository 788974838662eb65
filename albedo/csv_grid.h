#pragma once
// Headerless CSV latitude/longitude reflectance grids of any size: one line per latitude row from
// south to north, one comma-separated value per longitude column from west (180° W) to east, the
// rows of equal height tiling -90..90° and the columns tiling -180..180° (e.g. CERES 1° × 1°:
// 180 × 360; 10° × 10°: 18 × 36). Values are declared fractions (0..1.5) or percent (0..150).
// Every row must have the same number of values; empty fields, NaN, infinities, text, negative or
// too-large values are refused with the file, line and column. Blank lines are allowed only at
// the end of the file.
#include <istream>
#include <string>

#include "albedo/reflectance_grid.h"

namespace stray::albedo {

enum class GridUnits { fraction, percent };

GridUnits parse_grid_units(const std::string& text);  // "fraction" | "percent", else InputError

ReflectanceGrid read_csv_grid(const std::string& path, GridUnits units);
// Same, from a stream; `name` stands for the file in error messages.
ReflectanceGrid read_csv_grid(std::istream& in, const std::string& name, GridUnits units);

}  // namespace stray::albedo
