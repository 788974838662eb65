// libFuzzer target: the CSV latitude/longitude grid reader (albedo/csv_grid.h) on arbitrary bytes;
// the first byte picks the declared units (fraction or percent).
#include "albedo/csv_grid.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const auto units = data[0] & 1 ? stray::albedo::GridUnits::percent : stray::albedo::GridUnits::fraction;
  return stray::fuzz::feed(data + 1, size - 1, [units](std::istream& in) {
    const auto grid = stray::albedo::read_csv_grid(in, "fuzz.csv", units);
    (void)grid.area_weighted_mean();
    (void)grid.at(0.3, -2.0);
  });
}
