#include "albedo/solar_ephemeris.h"

#include <cmath>
#include <regex>

#include "core/error.h"
#include "core/units.h"

namespace stray::albedo {
namespace {
double wrap_two_pi(double a) {
  a = std::fmod(a, 2 * kPi);
  return a < 0 ? a + 2 * kPi : a;
}
}  // namespace

double julian_date(int year, int month, int day, int hour, int minute, double second) {
  // Julian day number at noon (Fliegel & Van Flandern 1968), then the fraction from noon.
  const long a = (14 - month) / 12;
  const long y = year + 4800 - a;
  const long m = month + 12 * a - 3;
  const long jdn = day + (153 * m + 2) / 5 + 365 * y + y / 4 - y / 100 + y / 400 - 32045;
  return static_cast<double>(jdn) + (hour - 12) / 24.0 + minute / 1440.0 + second / 86400.0;
}

double parse_utc_date(const std::string& text, const std::string& flag) {
  static const std::regex re(R"(^(\d{4})-(\d{2})-(\d{2})(?:[T ](\d{2}):(\d{2})(?::(\d{2}(?:\.\d*)?))?)?Z?$)");
  std::smatch m;
  if (!std::regex_match(text, m, re))
    throw_input_error("{}: '{}' is not a UTC date YYYY-MM-DD[THH:MM[:SS]]", flag, text);
  const int year = std::stoi(m[1]), month = std::stoi(m[2]), day = std::stoi(m[3]);
  const int hour = m[4].matched ? std::stoi(m[4]) : 0, minute = m[5].matched ? std::stoi(m[5]) : 0;
  const double second = m[6].matched ? std::stod(m[6]) : 0.0;
  if (month < 1 || month > 12 || day < 1 || day > 31 || hour > 23 || minute > 59 || second >= 61.0)
    throw_input_error("{}: '{}' has a field out of range", flag, text);
  if (year < 1950 || year > 2050)
    throw_input_error("{}: '{}': the low-precision solar ephemeris is valid for 1950..2050", flag, text);
  return julian_date(year, month, day, hour, minute, second);
}

SunPosition sun_position(double jd) {
  const double n = jd - 2451545.0;
  const double L = deg_to_rad(280.460 + 0.9856474 * n);
  const double g = deg_to_rad(357.528 + 0.9856003 * n);
  const double lambda = L + deg_to_rad(1.915) * std::sin(g) + deg_to_rad(0.020) * std::sin(2 * g);
  const double eps = deg_to_rad(23.439 - 0.0000004 * n);
  SunPosition s;
  s.direction_eci = Eigen::Vector3d(std::cos(lambda), std::cos(eps) * std::sin(lambda), std::sin(eps) * std::sin(lambda));
  s.distance_au = 1.00014 - 0.01671 * std::cos(g) - 0.00014 * std::cos(2 * g);
  return s;
}

double gmst_rad(double jd) { return wrap_two_pi(deg_to_rad(280.46061837 + 360.98564736629 * (jd - 2451545.0))); }

}  // namespace stray::albedo
