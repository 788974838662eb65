// libFuzzer target: a TOML lens file (optics/lens_toml.h) on arbitrary bytes, placed for tracing
// (raytrace/traced_lens.h) with its surfaces' scatter (raytrace/surface_scatter.h: the scatter,
// roughness_nm and cleanliness_level keys; files with a `table:` term are skipped so the fuzzer never
// opens a path). Every scattering surface's sides are then evaluated at a few incidences: TIS and
// specular fraction finite and in [0, 1], a sampled direction finite with a positive pdf.
#include <cmath>
#include <string>

#include "core/error.h"
#include "core/random.h"
#include "optics/lens_toml.h"
#include "raytrace/surface_scatter.h"
#include "raytrace/traced_lens.h"
#include "tests/fuzz/fuzz_input.h"

namespace {

void check(bool ok) {
  if (!ok) __builtin_trap();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return stray::fuzz::feed(data, size, [](std::istream& in) {
    using namespace stray;
    const std::string text{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
    if (text.size() > 4000 || text.find("table:") != std::string::npos) return;
    const optics::Prescription lens = optics::parse_lens_toml(text, "fuzz.toml");
    raytrace::TracedLensOptions options;
    options.mechanics = false;
    const raytrace::TracedLens traced = raytrace::place_lens(lens, options, 0.01);
    Rng rng(1);
    for (const auto& s : traced.surfaces) {
      if (!s.scatter) continue;
      check(std::isfinite(s.field_a) && std::isfinite(s.field_b_m));
      for (double t : {0.0, 0.5, 1.2}) {
        const Eigen::Vector3d d_in(std::sin(t), 0.0, -std::cos(t));
        for (bool reflected : {false, true}) {
          const Eigen::Vector3d d_out = reflected ? Eigen::Vector3d(d_in.x(), 0.0, -d_in.z()) : d_in;
          const raytrace::ScatterSide side = raytrace::scatter_side(s, Eigen::Vector3d::Zero(), d_in, d_out, reflected);
          check(std::isfinite(side.in.tis) && side.in.tis >= 0 && side.specular >= 0 && side.specular <= 1);
          const raytrace::LensScatter::Sample smp = side.model->sample(side.in, rng);
          if (smp.valid) check(std::isfinite(smp.pdf_sr) && smp.pdf_sr > 0 && smp.direction.allFinite());
        }
      }
    }
  });
}
