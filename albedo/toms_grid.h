#pragma once
// TOMS level-3 gridded text files (docs/model.md §3), read and written exactly in this layout:
//
//   line 1   free title (date, instrument, quantity)
//   line 2   " Longitudes:  288 bins centered on 179.375 W to 179.375 E  (1.25 degree steps)  "
//   line 3   " Latitudes :  180 bins centered on  89.5   S to  89.5   N  (1.00 degree steps)  "
//   then, for each latitude row from south to north, its n_lon values west to east as
//   fixed-width 3-character integers (percent), 25 per line after one leading blank, the last
//   line of the row ending with the trailer "   lat = %6.1f" (the row's centre latitude).
//
// 999 is the fill value (no data); percent is converted to a 0..1 fraction and missing cells are
// filled by the rule of ReflectanceGrid. Values must be 0..150 %; small negative values down to
// kTomsMinNoisePercent (retrieval noise over dark scenes: the shared daily file has four −1 %
// cells) are set to 0 and counted (clamped_negative_cells), anything lower is refused. Anything else (header, row
// count, short or long line, non-digit, missing or wrong trailer) is refused with an InputError
// naming the file, the line and the reason. The bin counts are read from the header and must
// tile the sphere (n_lon · step = 360°, n_lat · step = 180°), at most kTomsMaxBins per axis.
#include <istream>
#include <ostream>
#include <string>

#include "albedo/reflectance_grid.h"

namespace stray::albedo {

inline constexpr int kTomsFillValue = 999;
inline constexpr int kTomsValuesPerLine = 25;
inline constexpr int kTomsMinNoisePercent = -5;
inline constexpr int kTomsMaxBins = 36000;  // per axis (0.01° steps); larger headers are refused

// Reads a TOMS level-3 file; `title` (optional) receives line 1 without its leading blank.
ReflectanceGrid read_toms_grid(const std::string& path, std::string* title = nullptr);
// Same, from a stream; `name` stands for the file in error messages.
ReflectanceGrid read_toms_grid(std::istream& in, const std::string& name, std::string* title = nullptr);

// True when line 2 of the file starts with "Longitudes" (after blanks): the TOMS layout.
bool looks_like_toms_file(const std::string& path);

// Writes `grid` in the TOMS layout: values as rounded percent, cells the grid marks as originally
// missing as 999. Throws InputError when a value does not fit the 0..150 % range.
void write_toms_grid(std::ostream& out, const ReflectanceGrid& grid, const std::string& title);

}  // namespace stray::albedo
