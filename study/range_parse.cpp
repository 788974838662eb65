#include "study/range_parse.h"

#include <charconv>
#include <cmath>
#include <string>

#include "core/error.h"

namespace stray::study {
namespace {

double parse_number(std::string_view token, std::string_view text, std::string_view flag) {
  double value = 0.0;
  const char* first = token.data();
  const char* last = token.data() + token.size();
  const auto [ptr, ec] = std::from_chars(first, last, value);
  if (token.empty() || ec != std::errc() || ptr != last)
    throw_input_error("{}: '{}' is not a range start:stop:step ('{}' is not a number)", flag, text, token);
  if (!std::isfinite(value)) throw_input_error("{}: '{}' contains a non-finite number", flag, text);
  return value;
}

}  // namespace

std::vector<double> parse_range(std::string_view text, std::string_view flag, std::size_t max_count) {
  std::vector<std::string_view> tokens;
  std::size_t begin = 0;
  while (true) {
    const std::size_t colon = text.find(':', begin);
    tokens.push_back(text.substr(begin, colon == std::string_view::npos ? std::string_view::npos : colon - begin));
    if (colon == std::string_view::npos) break;
    begin = colon + 1;
  }
  if (tokens.size() != 1 && tokens.size() != 3)
    throw_input_error("{}: '{}' is not a range start:stop:step or a single value", flag, text);
  const double start = parse_number(tokens[0], text, flag);
  if (tokens.size() == 1) return {start};
  const double stop = parse_number(tokens[1], text, flag);
  const double step = parse_number(tokens[2], text, flag);
  if (!(step > 0)) throw_input_error("{}: '{}': step must be positive", flag, text);
  if (stop < start) throw_input_error("{}: '{}': stop is below start", flag, text);
  // Count grid points start + i·step ≤ stop, with a tolerance of 1e-9 step so that a stop that
  // falls on the grid in decimal (0:90:0.1) is included despite binary rounding.
  const double span_steps = (stop - start) / step;
  if (span_steps + 1 > static_cast<double>(max_count))
    throw_input_error("{}: '{}' gives more than {} values", flag, text, max_count);
  const auto intervals = static_cast<std::size_t>(std::floor(span_steps + 1e-9));
  std::vector<double> values;
  values.reserve(intervals + 1);
  for (std::size_t i = 0; i <= intervals; ++i) values.push_back(start + static_cast<double>(i) * step);
  if (std::abs(values.back() - stop) <= 1e-9 * step) values.back() = stop;
  return values;
}

}  // namespace stray::study
