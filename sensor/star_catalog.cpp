#include "sensor/star_catalog.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <fstream>
#include <optional>

#include "core/checkpoint.h"
#include "core/error.h"
#include "core/units.h"
#include "geometry/input_limits.h"

namespace stray::sensor {
namespace {

std::atomic<std::uint64_t> g_max_stars{kDefaultMaxStars};

bool next_line(std::istream& in, std::string& text, int& line, const std::filesystem::path& path) {
  if (!geometry::read_bounded_line(in, text, kMaxCatalogLine, path.string(), static_cast<std::size_t>(line) + 1))
    return false;
  ++line;
  return true;
}

void check_star_count(const std::filesystem::path& path, int line, std::size_t stars) {
  if (stars >= max_stars())
    throw_input_error("{}: line {}: more than {} stars; the limit is {} stars (raise it with --max-stars N)",
                      path.string(), line, max_stars(), max_stars());
}

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return {};
  return s.substr(b, s.find_last_not_of(" \t\r\n") - b + 1);
}

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

std::optional<double> parse_number(const std::string& text) {
  const std::string t = trim(text);
  if (t.empty()) return std::nullopt;
  double v = 0;
  const char* b = t.data();
  if (*b == '+') ++b;
  const auto [p, ec] = std::from_chars(b, t.data() + t.size(), v);
  if (ec != std::errc() || p != t.data() + t.size() || !std::isfinite(v)) return std::nullopt;
  return v;
}

std::ifstream open_catalog(const std::filesystem::path& path) {
  note_input_file(path);
  std::ifstream in(path);
  if (!in) throw_input_error("{}: cannot open star catalogue", path.string());
  return in;
}

void check_star(const std::filesystem::path& path, int line, double ra_deg, double dec_deg, double v) {
  if (!(dec_deg >= -90 && dec_deg <= 90)) throw_input_error("{}: line {}: declination {} outside [-90, 90] deg", path.string(), line, dec_deg);
  if (!(ra_deg >= 0 && ra_deg <= 360)) throw_input_error("{}: line {}: right ascension {} deg outside [0, 360]", path.string(), line, ra_deg);
  if (!(v > -5 && v < 30)) throw_input_error("{}: line {}: magnitude {} outside (-5, 30)", path.string(), line, v);
}

}  // namespace

std::vector<Star> read_xplanet_bsc(const std::filesystem::path& path) {
  auto in = open_catalog(path);
  return read_xplanet_bsc(in, path);
}

std::vector<Star> read_xplanet_bsc(std::istream& in, const std::filesystem::path& path) {
  std::vector<Star> stars;
  std::string text;
  int line = 0;
  while (next_line(in, text, line, path)) {
    const std::string t = trim(text);
    if (t.empty() || t[0] == '#') continue;
    // Three numbers, then an optional quoted name.
    std::string head = t, name;
    if (const auto q = t.find('"'); q != std::string::npos) {
      const auto q2 = t.find('"', q + 1);
      if (q2 == std::string::npos) throw_input_error("{}: line {}: unterminated star name", path.string(), line);
      head = t.substr(0, q);
      name = trim(t.substr(q + 1, q2 - q - 1));
    }
    std::vector<std::string> fields;
    std::size_t pos = 0;
    while (pos < head.size()) {
      const auto b = head.find_first_not_of(" \t", pos);
      if (b == std::string::npos) break;
      const auto e = head.find_first_of(" \t", b);
      fields.push_back(head.substr(b, e == std::string::npos ? std::string::npos : e - b));
      pos = e == std::string::npos ? head.size() : e;
    }
    if (fields.size() < 3) throw_input_error("{}: line {}: expected 'Dec RA Mag ...', got '{}'", path.string(), line, t);
    const auto dec = parse_number(fields[0]), ra_h = parse_number(fields[1]), v = parse_number(fields[2]);
    if (!dec) throw_input_error("{}: line {}: declination '{}' is not a number", path.string(), line, fields[0]);
    if (!ra_h) throw_input_error("{}: line {}: right ascension '{}' is not a number", path.string(), line, fields[1]);
    if (!v) throw_input_error("{}: line {}: magnitude '{}' is not a number", path.string(), line, fields[2]);
    if (!(*ra_h >= 0 && *ra_h <= 24)) throw_input_error("{}: line {}: right ascension {} h outside [0, 24]", path.string(), line, *ra_h);
    check_star(path, line, *ra_h * 15, *dec, *v);
    check_star_count(path, line, stars.size());
    stars.push_back({deg_to_rad(*ra_h * 15), deg_to_rad(*dec), *v, name});
  }
  if (stars.empty()) throw_input_error("{}: no stars in the catalogue", path.string());
  return stars;
}

std::vector<Star> read_star_csv(const std::filesystem::path& path) {
  auto in = open_catalog(path);
  return read_star_csv(in, path);
}

std::vector<Star> read_star_csv(std::istream& in, const std::filesystem::path& path) {
  auto split = [](const std::string& s) {
    std::vector<std::string> out;
    std::string cur;
    bool quoted = false;
    for (char c : s) {
      if (c == '"') quoted = !quoted;
      else if (c == ',' && !quoted) out.push_back(trim(cur)), cur.clear();
      else cur += c;
    }
    out.push_back(trim(cur));
    return out;
  };
  std::string text;
  int line = 0;
  std::vector<std::string> header;
  while (header.empty() && next_line(in, text, line, path)) {
    if (trim(text).empty() || trim(text)[0] == '#') continue;
    header = split(text);
  }
  if (header.empty()) throw_input_error("{}: empty CSV, expected a header with RA, Dec and V columns", path.string());
  int ra = -1, dec = -1, v = -1, name_col = -1;
  double ra_scale = 1.0;  // to degrees
  for (int i = 0; i < static_cast<int>(header.size()); ++i) {
    const std::string h = lower(header[static_cast<std::size_t>(i)]);
    if (h == "ra" || h == "ra_deg") ra = i, ra_scale = 1.0;
    else if (h == "ra_h" || h == "ra_hours") ra = i, ra_scale = 15.0;
    else if (h == "dec" || h == "dec_deg") dec = i;
    else if (h == "v" || h == "vmag" || h == "v_mag" || h == "mag" || h == "magnitude") v = i;
    else if (h == "name") name_col = i;
  }
  if (ra < 0 || dec < 0 || v < 0)
    throw_input_error("{}: line {}: header needs RA (ra, ra_deg, ra_h), Dec (dec, dec_deg) and V (v, vmag, mag) columns",
                      path.string(), line);
  const std::size_t needed = static_cast<std::size_t>(std::max({ra, dec, v}));
  std::vector<Star> stars;
  while (next_line(in, text, line, path)) {
    if (trim(text).empty() || trim(text)[0] == '#') continue;
    const auto f = split(text);
    if (f.size() <= needed) throw_input_error("{}: line {}: {} fields, expected at least {}", path.string(), line, f.size(), needed + 1);
    const auto r = parse_number(f[static_cast<std::size_t>(ra)]), d = parse_number(f[static_cast<std::size_t>(dec)]),
               m = parse_number(f[static_cast<std::size_t>(v)]);
    if (!r) throw_input_error("{}: line {}: RA '{}' is not a number", path.string(), line, f[static_cast<std::size_t>(ra)]);
    if (!d) throw_input_error("{}: line {}: Dec '{}' is not a number", path.string(), line, f[static_cast<std::size_t>(dec)]);
    if (!m) throw_input_error("{}: line {}: V '{}' is not a number", path.string(), line, f[static_cast<std::size_t>(v)]);
    check_star(path, line, *r * ra_scale, *d, *m);
    check_star_count(path, line, stars.size());
    stars.push_back({deg_to_rad(*r * ra_scale), deg_to_rad(*d), *m,
                     name_col >= 0 && static_cast<std::size_t>(name_col) < f.size() ? f[static_cast<std::size_t>(name_col)] : ""});
  }
  if (stars.empty()) throw_input_error("{}: no stars in the catalogue", path.string());
  return stars;
}

std::uint64_t max_stars() { return g_max_stars.load(std::memory_order_relaxed); }
void set_max_stars(std::uint64_t n) { g_max_stars.store(n < 1 ? 1 : n, std::memory_order_relaxed); }

std::vector<Star> read_star_catalog(const std::filesystem::path& path) {
  return lower(path.extension().string()) == ".csv" ? read_star_csv(path) : read_xplanet_bsc(path);
}

}  // namespace stray::sensor
