// libFuzzer target: the checkpoint reader (core/checkpoint.h) on arbitrary bytes. The checksum
// would refuse almost every mutation before the structure is read, so when the first byte is odd
// the target appends the right checksum to the rest: the length and count checks behind it are
// then fuzzed too. Every outcome must be a parsed checkpoint or an InputError.
#include <string>

#include "core/checkpoint.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const bool fix_checksum = data[0] & 1;
  return stray::fuzz::feed(data + 1, size - 1, [fix_checksum](std::istream& in) {
    std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (fix_checksum) {
      const std::uint64_t sum = stray::fnv1a64(bytes);
      bytes.append(reinterpret_cast<const char*>(&sum), sizeof sum);
    }
    const stray::CheckpointData d = stray::parse_checkpoint(bytes, "fuzz.ckpt");
    (void)d.entries.size();
  });
}
