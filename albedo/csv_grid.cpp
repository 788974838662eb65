#include "albedo/csv_grid.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>

#include "core/checkpoint.h"
#include "albedo/grid_limits.h"
#include "core/error.h"
#include "geometry/input_limits.h"

namespace stray::albedo {

GridUnits parse_grid_units(const std::string& text) {
  if (text == "fraction") return GridUnits::fraction;
  if (text == "percent") return GridUnits::percent;
  throw_input_error("--grid-units: '{}' is not one of fraction, percent", text);
}

ReflectanceGrid read_csv_grid(const std::string& path, GridUnits units) {
  note_input_file(path);
  std::ifstream in(path);
  if (!in) throw_input_error("{}: cannot open the CSV grid file", path);
  return read_csv_grid(in, path, units);
}

ReflectanceGrid read_csv_grid(std::istream& in, const std::string& path, GridUnits units) {
  const double scale = units == GridUnits::percent ? 0.01 : 1.0;
  const char* unit_name = units == GridUnits::percent ? "percent" : "fraction";
  std::vector<double> values;
  std::size_t n_lon = 0, n_lat = 0;
  std::string line;
  int line_no = 0, first_blank_line = 0;
  while (geometry::read_bounded_line(in, line, kMaxGridTextLine, path, static_cast<std::size_t>(line_no) + 1)) {
    ++line_no;
    while (!line.empty() && (line.back() == '\r' || line.back() == ' ')) line.pop_back();
    if (line.empty()) {
      if (first_blank_line == 0) first_blank_line = line_no;
      continue;
    }
    if (first_blank_line != 0)
      throw_input_error("{}: line {}: blank line inside the grid", path, first_blank_line);
    std::size_t count = 0, pos = 0;
    while (true) {
      const std::size_t comma = line.find(',', pos);
      const std::string field = line.substr(pos, comma == std::string::npos ? std::string::npos : comma - pos);
      ++count;
      const char* begin = field.c_str();
      char* end = nullptr;
      errno = 0;
      const double v = std::strtod(begin, &end);
      while (end && (*end == ' ' || *end == '\t')) ++end;
      if (field.find_first_not_of(" \t") == std::string::npos || end == begin || *end != '\0')
        throw_input_error("{}: line {}: column {}: '{}' is not a number", path, line_no, count, field);
      if (!std::isfinite(v))
        throw_input_error("{}: line {}: column {}: '{}' is not a finite number", path, line_no, count, field);
      const double rho = v * scale;
      if (rho < 0.0)
        throw_input_error("{}: line {}: column {}: negative reflectance {}", path, line_no, count, field);
      if (rho > kMaxReflectance)
        throw_input_error("{}: line {}: column {}: reflectance {} {} exceeds {} (wrong --grid-units?)", path,
                          line_no, count, field, unit_name, kMaxReflectance / scale);
      if (values.size() >= max_grid_cells())
        throw_input_error("{}: line {}: column {}: more than {} cells; {}", path, line_no, count, max_grid_cells(),
                          grid_cell_limit_text());
      values.push_back(rho);
      if (comma == std::string::npos) break;
      pos = comma + 1;
    }
    if (n_lat == 0) n_lon = count;
    else if (count != n_lon)
      throw_input_error("{}: line {}: {} values, but the first row has {}", path, line_no, count, n_lon);
    ++n_lat;
  }
  if (n_lat == 0) throw_input_error("{}: line 1: the CSV grid is empty", path);
  return ReflectanceGrid(n_lat, n_lon, std::move(values), {}, path);
}

}  // namespace stray::albedo
