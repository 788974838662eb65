// libFuzzer target: the lumped lens scatter (raytrace/lens_scatter.h) on arbitrary bytes. An odd
// first byte reads the rest as a measured table (the `table:` file reader); an even one parses it
// as a model text (`abg:`, `roughness:`, `cl:` and sums; `table:` terms are skipped so the fuzzer
// never opens a path). A model that parses is then evaluated and sampled at a few incidences, and
// every number must be finite.
#include <cmath>
#include <string>

#include "core/error.h"
#include "core/random.h"
#include "raytrace/lens_scatter.h"
#include "tests/fuzz/fuzz_input.h"

namespace {

void check(bool ok) {
  if (!ok) __builtin_trap();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const bool table = data[0] & 1;
  return stray::fuzz::feed(data + 1, size - 1, [table](std::istream& in) {
    using stray::raytrace::LensScatter;
    if (table) {
      const auto lobe = LensScatter::read_table(in, "fuzz.csv");
      for (double r : {0.0, 1e-6, 0.01, 0.3, 1.9}) check(std::isfinite(lobe.eval(r)) && lobe.eval(r) >= 0);
      check(std::isfinite(lobe.disk_integral(0.5)));
      return;
    }
    const std::string text{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
    if (text.size() > 200 || text.find("table:") != std::string::npos) return;
    const LensScatter s = LensScatter::parse(text, "fuzz", 550e-9);
    stray::Rng rng(1);
    for (double t : {0.0, 0.7, 1.4}) {
      const Eigen::Vector3d d(std::sin(t), 0.0, -std::cos(t));
      check(std::isfinite(s.tis(d)) && s.tis(d) >= 0 && s.specular_transmittance(d) >= 0);
      const LensScatter::Sample smp = s.sample(d, rng);
      if (smp.valid) check(std::isfinite(smp.pdf_sr) && smp.pdf_sr > 0 && std::isfinite(s.eval(d, smp.direction)));
      const LensScatter::Incoming in_dir = s.sample_incoming(d, rng);
      if (in_dir.valid) check(std::isfinite(in_dir.weight) && in_dir.weight > 0);
    }
  });
}
