#pragma once
// Counter-based random numbers: a generator is fully determined by (seed, stream ids), so a
// result depends on the seed and the path index only, never on thread count or scheduling.
//
//   Rng rng(seed, angle_index, path_index);   // one generator per path
//   double u = rng.uniform();                 // [0, 1)
//
// The state is a PCG32 generator (O'Neill 2014, XSH-RR output) whose initial state and stream
// are derived from the ids by the SplitMix64 finaliser, so neighbouring ids give unrelated streams.
#include <cstdint>

namespace stray {

// SplitMix64 finaliser (Steele, Lea, Flood 2014): a bijective 64-bit mix.
constexpr std::uint64_t mix64(std::uint64_t z) {
  z += 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

class Rng {
 public:
  explicit Rng(std::uint64_t seed, std::uint64_t stream_a = 0, std::uint64_t stream_b = 0) {
    const std::uint64_t key = mix64(mix64(mix64(seed) ^ stream_a) ^ (stream_b * 0xd1342543de82ef95ULL));
    inc_ = (mix64(key ^ 0x5851f42d4c957f2dULL) << 1u) | 1u;
    state_ = 0;
    next_u32();
    state_ += key;
    next_u32();
  }

  std::uint32_t next_u32() {
    const std::uint64_t old = state_;
    state_ = old * 6364136223846793005ULL + inc_;
    const auto xorshifted = static_cast<std::uint32_t>(((old >> 18u) ^ old) >> 27u);
    const auto rot = static_cast<std::uint32_t>(old >> 59u);
    return (xorshifted >> rot) | (xorshifted << ((32u - rot) & 31u));
  }

  // Uniform double in [0, 1) with 53 random bits.
  double uniform() {
    const std::uint64_t hi = next_u32() >> 5;  // 27 bits
    const std::uint64_t lo = next_u32() >> 6;  // 26 bits
    return static_cast<double>((hi << 26) | lo) * 0x1.0p-53;
  }

 private:
  std::uint64_t state_ = 0;
  std::uint64_t inc_ = 1;
};

}  // namespace stray
