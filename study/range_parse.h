#pragma once
// Ranges on the command line (docs/cli.md "Common rules"): `start:stop:step`, inclusive of stop when it
// falls on the grid, or a single value `start`. Values are in the flag's own unit (e.g. degrees).
//
//   parse_range("0:90:0.5", "--angles")  ->  {0, 0.5, ..., 90}   (181 values)
//   parse_range("10", "--angles")        ->  {10}
//
// Bad text (not numbers, NaN/Inf, step ≤ 0, stop < start, more than max_count values) throws
// stray::InputError naming the flag and the reason.
#include <cstddef>
#include <string_view>
#include <vector>

namespace stray::study {

std::vector<double> parse_range(std::string_view text, std::string_view flag,
                                std::size_t max_count = 1'000'000);

}  // namespace stray::study
