// libFuzzer target: the star catalogue readers (sensor/star_catalog.h) on arbitrary bytes; the
// first byte picks the layout (xplanet BSC or CSV with a header).
#include "sensor/star_catalog.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const bool csv = data[0] & 1;
  return stray::fuzz::feed(data + 1, size - 1, [csv](std::istream& in) {
    const auto stars = csv ? stray::sensor::read_star_csv(in, "fuzz.csv") : stray::sensor::read_xplanet_bsc(in, "fuzz");
    (void)stars.size();
  });
}
