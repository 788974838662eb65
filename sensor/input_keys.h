#pragma once
// A parameter table (Mitsuba style): each key has a unit, a default and a one-line description,
// is set by name from text in its unit (`--set KEY=VALUE`) and stored in SI.
#include <cmath>
#include <cstdlib>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "core/error.h"

namespace stray::sensor {

template <typename T>
struct Key {
  std::string key, unit, help;
  double T::*field;
  double si_per_unit;        // value[SI] = value[unit] · si_per_unit
  double min_value = 0.0;    // allowed range in the key's unit
  bool min_inclusive = false;
  double max_value = 1e300;
};

// Returns false when `key` is not in the table; throws InputError for a bad value.
template <typename T>
bool set_key(const std::vector<Key<T>>& table, T& target, const std::string& key, const std::string& value) {
  for (const auto& k : table) {
    if (k.key != key) continue;
    char* end = nullptr;
    const double v = std::strtod(value.c_str(), &end);
    if (value.empty() || end != value.c_str() + value.size() || !std::isfinite(v))
      throw_input_error("--set {}: '{}' is not a finite number", key, value);
    const bool low_ok = k.min_inclusive ? v >= k.min_value : v > k.min_value;
    if (!low_ok || v > k.max_value)
      throw_input_error("--set {}: {} is out of range ({} {}, at most {}) [{}]", key, value,
                        k.min_inclusive ? ">=" : ">", k.min_value, k.max_value, k.unit);
    target.*(k.field) = v * k.si_per_unit;
    return true;
  }
  return false;
}

template <typename T>
std::string keys_help(const std::vector<Key<T>>& table, const T& defaults) {
  std::string s;
  for (const auto& k : table)
    s += fmt::format("  {:34s} [{}] default {:.6g}: {}\n", k.key, k.unit, defaults.*(k.field) / k.si_per_unit, k.help);
  return s;
}

// Split "KEY=VALUE"; InputError when malformed.
inline std::pair<std::string, std::string> split_assignment(const std::string& a) {
  const auto eq = a.find('=');
  if (eq == std::string::npos || eq == 0) throw_input_error("--set: expected KEY=VALUE, got '{}'", a);
  return {a.substr(0, eq), a.substr(eq + 1)};
}

}  // namespace stray::sensor
