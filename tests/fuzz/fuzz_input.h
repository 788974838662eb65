#pragma once
// Shared by the libFuzzer targets: run one reader on the fuzzer's bytes, treating stray::InputError
// (the reader's documented refusal) as a normal outcome. Any other exception escapes, so libFuzzer
// reports it (uncaught exception → abort) like a crash, leak, UB report or hang.
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>

#include "core/error.h"

namespace stray::fuzz {

template <class Reader>
int feed(const std::uint8_t* data, std::size_t size, Reader&& reader) {
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  try {
    reader(in);
  } catch (const stray::InputError&) {
    // expected refusal of a bad file
  }
  return 0;
}

}  // namespace stray::fuzz
