#include "albedo/toms_grid.h"

#include <charconv>
#include <cmath>
#include <fstream>
#include <regex>

#include <fmt/format.h>

#include "core/checkpoint.h"
#include "albedo/grid_limits.h"
#include "core/error.h"
#include "geometry/input_limits.h"

namespace stray::albedo {
namespace {

std::string strip_line_end(std::string line) {
  while (!line.empty() && (line.back() == '\r' || line.back() == ' ' || line.back() == '\t'))
    line.pop_back();
  return line;
}

// TOMS lines are under 100 characters; a longer one (a binary or sparse file) is refused.
constexpr std::size_t kMaxTomsLine = 4096;

bool blank(const std::string& s) { return s.find_first_not_of(" \t\r") == std::string::npos; }

// A number matched by the header or trailer patterns ("[0-9.]+", "-?[0-9]+(\.[0-9]*)?"), parsed
// without std::stod so that "." or 400 digits is an InputError, not std::invalid_argument or
// std::out_of_range.
double header_number(const std::string& path, int line_no, const std::string& text) {
  double v = 0.0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec != std::errc() || end != text.data() + text.size() || !std::isfinite(v))
    throw_input_error("{}: line {}: '{}' is not a number", path, line_no, text);
  return v;
}

struct Axis {
  int bins = 0;
  double first_centre_deg = 0.0;  // magnitude, W or S
  double last_centre_deg = 0.0;   // magnitude, E or N
  double step_deg = 0.0;
};

Axis parse_axis(const std::string& path, int line_no, const std::string& line, bool longitude) {
  static const std::regex lon_re(
      R"(^\s*Longitudes\s*:\s*(\d+)\s+bins\s+centered\s+on\s+([0-9.]+)\s*W\s+to\s+([0-9.]+)\s*E\s*\(\s*([0-9.]+)\s+degree\s+steps\s*\)\s*$)");
  static const std::regex lat_re(
      R"(^\s*Latitudes\s*:\s*(\d+)\s+bins\s+centered\s+on\s+([0-9.]+)\s*S\s+to\s+([0-9.]+)\s*N\s*\(\s*([0-9.]+)\s+degree\s+steps\s*\)\s*$)");
  std::smatch m;
  if (!std::regex_match(line, m, longitude ? lon_re : lat_re))
    throw_input_error("{}: line {}: not a TOMS level-3 {} header (expected \"{}: N bins centered on "
                      "X {} to X {} (S degree steps)\")",
                      path, line_no, longitude ? "longitude" : "latitude",
                      longitude ? "Longitudes" : "Latitudes", longitude ? "W" : "S", longitude ? "E" : "N");
  Axis a;
  const double bins = header_number(path, line_no, m[1]);
  if (bins > kTomsMaxBins)
    throw_input_error("{}: line {}: {} bins exceed the reader's limit of {} per axis", path, line_no, m[1].str(),
                      kTomsMaxBins);
  a.bins = static_cast<int>(bins);
  a.first_centre_deg = header_number(path, line_no, m[2]);
  a.last_centre_deg = header_number(path, line_no, m[3]);
  a.step_deg = header_number(path, line_no, m[4]);
  const double span = longitude ? 360.0 : 180.0;
  const double half = span / 2.0 - a.step_deg / 2.0;
  if (a.bins <= 0 || std::abs(a.bins * a.step_deg - span) > 1e-6 ||
      std::abs(a.first_centre_deg - half) > 1e-3 || std::abs(a.last_centre_deg - half) > 1e-3)
    throw_input_error("{}: line {}: {} bins of {} degrees centred from {} to {} do not tile {} degrees",
                      path, line_no, a.bins, a.step_deg, a.first_centre_deg, a.last_centre_deg, span);
  return a;
}

}  // namespace

bool looks_like_toms_file(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  try {
    if (!geometry::read_bounded_line(in, line, kMaxTomsLine, path, 1) ||
        !geometry::read_bounded_line(in, line, kMaxTomsLine, path, 2))
      return false;
  } catch (const InputError&) {
    return false;  // not TOMS; the CSV reader names the line
  }
  const auto pos = line.find_first_not_of(" \t");
  return pos != std::string::npos && line.compare(pos, 10, "Longitudes") == 0;
}

ReflectanceGrid read_toms_grid(const std::string& path, std::string* title) {
  note_input_file(path);
  std::ifstream in(path);
  if (!in) throw_input_error("{}: cannot open the TOMS grid file", path);
  return read_toms_grid(in, path, title);
}

ReflectanceGrid read_toms_grid(std::istream& in, const std::string& path, std::string* title) {
  std::string line;
  int line_no = 0;
  auto next = [&](const char* what) {
    if (!geometry::read_bounded_line(in, line, kMaxTomsLine, path, static_cast<std::size_t>(line_no) + 1))
      throw_input_error("{}: line {}: file ends early, expected {}", path, line_no + 1, what);
    ++line_no;
    line = strip_line_end(line);
  };
  next("the title line");
  if (title) *title = line.empty() ? line : line.substr(line.front() == ' ' ? 1 : 0);
  next("the Longitudes header");
  const Axis lon = parse_axis(path, line_no, line, true);
  next("the Latitudes header");
  const Axis lat = parse_axis(path, line_no, line, false);

  const auto n_lon = static_cast<std::size_t>(lon.bins);
  const auto n_lat = static_cast<std::size_t>(lat.bins);
  if (static_cast<std::uint64_t>(n_lon) * n_lat > max_grid_cells())
    throw_input_error("{}: line {}: the header announces {} × {} = {} cells; {}", path, line_no, n_lon, n_lat,
                      static_cast<std::uint64_t>(n_lon) * n_lat, grid_cell_limit_text());
  // Grown row by row as the rows are read, so a header announcing a huge grid over a short file
  // fails with "file ends early" instead of allocating the announced size.
  std::vector<double> values;
  std::vector<bool> missing;
  std::size_t clamped = 0;
  static const std::regex trailer_re(R"(^\s+lat\s*=\s*(-?[0-9]+(\.[0-9]*)?)$)");
  for (std::size_t r = 0; r < n_lat; ++r) {
    const double lat_centre = -90.0 + lat.step_deg * (static_cast<double>(r) + 0.5);
    values.resize((r + 1) * n_lon, 0.0);
    missing.resize((r + 1) * n_lon, false);
    std::size_t done = 0;
    while (done < n_lon) {
      next(fmt::format("the values of the row at lat = {:.1f}", lat_centre).c_str());
      const std::size_t count = std::min<std::size_t>(kTomsValuesPerLine, n_lon - done);
      const bool last = done + count == n_lon;
      if (line.empty() || line.front() != ' ')
        throw_input_error("{}: line {}: a value line must start with one blank", path, line_no);
      const std::size_t data_end = 1 + 3 * count;
      const std::size_t lat_pos = line.find("lat");
      // The trailer is "   lat = ..." after the row's last value: "lat" earlier means a short row.
      if (lat_pos != std::string::npos && (!last || lat_pos < data_end + 3))
        throw_input_error("{}: line {}: short row: the trailer comes after {} of {} values of the row at "
                          "lat = {:.1f}", path, line_no, done + (lat_pos >= 4 ? (lat_pos - 4) / 3 : 0), n_lon,
                          lat_centre);
      if (line.size() < data_end)
        throw_input_error("{}: line {}: short line: {} characters, expected {} values of 3 characters",
                          path, line_no, line.size(), count);
      for (std::size_t k = 0; k < count; ++k) {
        const std::string field = line.substr(1 + 3 * k, 3);
        const auto first = field.find_first_not_of(' ');
        if (first == std::string::npos)
          throw_input_error("{}: line {}: column {}: blank value field", path, line_no, 2 + 3 * k);
        int v = 0;
        bool negative = false;
        for (std::size_t i = first; i < field.size(); ++i) {
          const char ch = field[i];
          if (ch == '-' && i == first) { negative = true; continue; }
          if (ch < '0' || ch > '9')
            throw_input_error("{}: line {}: column {}: '{}' is not a 3-digit integer", path, line_no,
                              2 + 3 * k + i, field);
          v = v * 10 + (ch - '0');
        }
        if (negative && v == 0 && field.find_first_of("0123456789") == std::string::npos)
          throw_input_error("{}: line {}: column {}: '{}' is not a 3-digit integer", path, line_no,
                            2 + 3 * k, field);
        const std::size_t cell = r * n_lon + done + k;
        if (negative && -v < kTomsMinNoisePercent)
          throw_input_error("{}: line {}: column {}: negative reflectivity {} % (below the {} % noise floor)", path,
                            line_no, 2 + 3 * k, -v, kTomsMinNoisePercent);
        if (negative) {
          values[cell] = 0.0;
          ++clamped;
        } else if (v == kTomsFillValue) {
          missing[cell] = true;
          values[cell] = 0.0;
        } else if (v > 100.0 * kMaxReflectance) {
          throw_input_error("{}: line {}: column {}: reflectivity {} % exceeds {} %", path, line_no,
                            2 + 3 * k, v, 100.0 * kMaxReflectance);
        } else {
          values[cell] = v / 100.0;
        }
      }
      const std::string rest = line.substr(data_end);
      if (!last) {
        if (!blank(rest))
          throw_input_error("{}: line {}: unexpected characters after {} values: '{}'", path, line_no,
                            count, rest);
      } else {
        std::smatch m;
        if (!std::regex_match(rest, m, trailer_re))
          throw_input_error("{}: line {}: missing row trailer \"lat = {:.1f}\" after the last value of the row",
                            path, line_no, lat_centre);
        if (std::abs(header_number(path, line_no, m[1]) - lat_centre) > 1e-3)
          throw_input_error("{}: line {}: row trailer says lat = {}, expected {:.1f} (rows run south to north)",
                            path, line_no, m[1].str(), lat_centre);
      }
      done += count;
    }
  }
  while (geometry::read_bounded_line(in, line, kMaxTomsLine, path, static_cast<std::size_t>(line_no) + 1)) {
    ++line_no;
    if (!blank(line))
      throw_input_error("{}: line {}: data after the last row (expected {} rows)", path, line_no, n_lat);
  }
  return ReflectanceGrid(n_lat, n_lon, std::move(values), std::move(missing), path, clamped);
}

void write_toms_grid(std::ostream& out, const ReflectanceGrid& grid, const std::string& title) {
  const std::size_t n_lat = grid.rows(), n_lon = grid.columns();
  const double dlon = grid.lon_step_deg(), dlat = grid.lat_step_deg();
  out << ' ' << title << '\n';
  out << fmt::format(" Longitudes:  {:3d} bins centered on {:7.3f} W to {:7.3f} E  ({:4.2f} degree steps)  \n",
                     n_lon, 180.0 - dlon / 2.0, 180.0 - dlon / 2.0, dlon);
  out << fmt::format(" Latitudes :  {:3d} bins centered on {:5.1f}   S to {:5.1f}   N  ({:4.2f} degree steps)  \n",
                     n_lat, 90.0 - dlat / 2.0, 90.0 - dlat / 2.0, dlat);
  for (std::size_t r = 0; r < n_lat; ++r) {
    std::string text(1, ' ');
    for (std::size_t c = 0; c < n_lon; ++c) {
      long percent = kTomsFillValue;
      if (!grid.was_missing(r, c)) {
        percent = std::lround(grid.value(r, c) * 100.0);
        if (!(percent >= 0 && percent <= 100.0 * kMaxReflectance))
          throw_input_error("TOMS writer: cell (row {}, column {}) reflectance {} is outside 0..{}", r, c,
                            grid.value(r, c), kMaxReflectance);
      }
      text += fmt::format("{:3d}", percent);
      const bool end_of_row = c + 1 == n_lon;
      if (end_of_row) text += fmt::format("   lat = {:6.1f}", grid.cell_centre_lat_deg(r));
      if (end_of_row || (c + 1) % kTomsValuesPerLine == 0) {
        out << text << '\n';
        text.resize(1);
      }
    }
  }
}

}  // namespace stray::albedo
