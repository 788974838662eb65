#pragma once
// The size limit of a reflectance grid read from a file (issue 18). A grid costs 8 bytes a cell
// (a double) plus a bit for its missing flag, and while a CSV grid is read its vector may hold up
// to twice the cells read (growth by doubling): at the default of 1e8 cells at most ~1.7 GB. The
// finest grids in use are far below it (TOMS 1.25° × 1°: 51 840 cells; 0.05° global: 2.6e7).
// A TOMS header announcing more cells is refused before any value is read; a CSV grid (no
// header) is refused at the first row that takes it past the limit. `stray --max-grid-cells N`
// sets it before any command runs.
#include <atomic>
#include <cstdint>
#include <string>

#include <fmt/format.h>

namespace stray::albedo {

inline constexpr std::uint64_t kDefaultMaxGridCells = 100'000'000;
// A line of a grid file longer than this is refused (a CSV row of 1.6e6 ten-character values).
inline constexpr std::size_t kMaxGridTextLine = 16u << 20;

inline std::atomic<std::uint64_t>& max_grid_cells_storage() {
  static std::atomic<std::uint64_t> limit{kDefaultMaxGridCells};
  return limit;
}
inline std::uint64_t max_grid_cells() { return max_grid_cells_storage().load(std::memory_order_relaxed); }
inline void set_max_grid_cells(std::uint64_t n) { max_grid_cells_storage().store(n < 1 ? 1 : n, std::memory_order_relaxed); }
inline std::string grid_cell_limit_text() {
  return fmt::format("the limit is {} cells (raise it with --max-grid-cells N)", max_grid_cells());
}

}  // namespace stray::albedo
