#include "app/lens_options.h"

#include <cmath>

#include "core/error.h"
#include "core/units.h"

namespace stray::app {
namespace {
constexpr const char* kPlacementFlags[] = {"--wavelength-nm", "--image-plane", "--detector-reflectance", "--lens-gap-mm"};
}  // namespace

void add_lens_flags(CLI::App& cmd, LensFlags& f, const std::string& what) {
  cmd.add_option("--lens", f.lens,
                 what + ": trace this lens prescription (TOML lens file or Zemax .zmx, docs/cli.md) behind the exit disk "
                        "instead of the ideal lens: exact refraction, Fresnel ghosts, its edges and barrel as parts "
                        "(lens_edge_K, lens_mount_K, stop, barrel; default material lambertian:0.05 unless a --material "
                        "rule matches them); the mask scales with its EFL");
  cmd.add_option("--wavelength-nm", f.wavelength_nm, "--lens: wavelength of the traced lens, nm (glass indices and Fresnel)")
      ->capture_default_str();
  cmd.add_option("--image-plane", f.image_plane,
                 "--lens: detector plane: file (the lens file's last thickness), paraxial, best-focus, or a distance "
                 "in mm behind the last vertex")
      ->capture_default_str();
  cmd.add_option("--detector-reflectance", f.detector_reflectance,
                 "--lens: specular reflectance of the detector (detector → lens → detector ghosts)")
      ->capture_default_str();
  cmd.add_option("--lens-gap-mm", f.lens_gap_mm, "--lens: gap from the exit plane z = 0 to the first lens surface, mm")
      ->capture_default_str();
}

raytrace::TracedLensOptions lens_options(const LensFlags& o, const std::function<bool(const char*)>& given,
                                         raytrace::TracedLensOptions base) {
  if (given("--wavelength-nm")) {
    if (!(o.wavelength_nm >= 200 && o.wavelength_nm <= 20000))
      throw_input_error("--wavelength-nm {}: outside 200 … 20000 nm", o.wavelength_nm);
    base.wavelength_m = o.wavelength_nm * 1e-9;
  }
  if (given("--detector-reflectance")) {
    if (!(o.detector_reflectance >= 0 && o.detector_reflectance < 1))
      throw_input_error("--detector-reflectance {}: outside [0, 1)", o.detector_reflectance);
    base.detector_reflectance = o.detector_reflectance;
  }
  if (given("--lens-gap-mm")) {
    if (!(o.lens_gap_mm >= 0 && std::isfinite(o.lens_gap_mm))) throw_input_error("--lens-gap-mm {}: must be ≥ 0", o.lens_gap_mm);
    base.gap_m = o.lens_gap_mm * kMmToM;
  }
  if (given("--image-plane")) raytrace::parse_image_plane(o.image_plane, "--image-plane", base);
  return base;
}

bool lens_placement_given(const std::function<bool(const char*)>& given) {
  for (const char* flag : kPlacementFlags)
    if (given(flag)) return true;
  return false;
}

void refuse_lens_flags_without_lens(const std::function<bool(const char*)>& given) {
  for (const char* flag : kPlacementFlags)
    if (given(flag))
      throw_input_error("{}: applies to a traced lens only (give --lens FILE, or a scenario with optics.model = \"lens\")",
                        flag);
}

}  // namespace stray::app
