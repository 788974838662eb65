// libFuzzer target: the TOMS level-3 grid reader (albedo/toms_grid.h) on arbitrary bytes.
#include "albedo/toms_grid.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return stray::fuzz::feed(data, size, [](std::istream& in) {
    std::string title;
    const auto grid = stray::albedo::read_toms_grid(in, "fuzz.txt", &title);
    (void)grid.area_weighted_mean();
  });
}
