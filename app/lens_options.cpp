#include "app/lens_options.h"

#include <cmath>
#include <string_view>

#include "core/error.h"
#include "core/units.h"
#include "raytrace/surface_scatter.h"

namespace stray::app {
namespace {
constexpr const char* kPlacementFlags[] = {"--wavelength-nm", "--image-plane", "--detector-reflectance", "--lens-gap-mm",
                                          "--surface-scatter"};
}  // namespace

void add_lens_flags(CLI::App& cmd, LensFlags& f, const std::string& what) {
  cmd.add_option("--lens", f.lens,
                 what + ": trace this lens prescription (TOML lens file or Zemax .zmx, docs/cli.md) behind the exit disk "
                        "instead of the ideal lens: exact refraction, Fresnel ghosts, its edges and barrel as parts "
                        "(lens_edge_K, lens_mount_K, stop, barrel; default material lambertian:0.05 unless a --material "
                        "rule matches them); the mask scales with its EFL");
  cmd.add_option("--lens-scatter", f.lens_scatter,
                 what + " with the ideal lens: its lumped scatter in the exit-aperture plane (docs/model.md 5.3): none, "
                        "abg:A,B,G (BSDF 1/sr in direction cosines), table:FILE.csv (columns delta_beta,bsdf_sr or "
                        "angle_deg,bsdf_sr), roughness:SIGMA_NM[,SURFACES[,L[,S]]] (N-BK7 surfaces, scalar TIS), "
                        "cl:LEVEL[,SURFACES] (IEST-STD-CC1246E particles), or a sum joined by '+'")
      ->capture_default_str();
  cmd.add_option("--surface-scatter", f.surface_scatter,
                 "--lens: the scatter of every lens surface whose lens file states none (docs/model.md 5.5), on the "
                 "transmitted and the reflected side: none, roughness:SIGMA_NM[,1[,L[,S]]] (TIS with the surface's own "
                 "index step), cl:LEVEL, abg:A,B,G, table:FILE.csv, or a sum joined by '+'")
      ->capture_default_str();
  cmd.add_option("--wavelength-nm", f.wavelength_nm,
                 "--lens or --lens-scatter: wavelength, nm (glass indices and Fresnel; roughness TIS and particle diffraction)")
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
  if (given("--surface-scatter")) {
    // Checked here whether or not a surface takes it; parsed again per surface by place_lens.
    raytrace::SurfaceScatter::parse(o.surface_scatter, "--surface-scatter", base.wavelength_m, {}, 1.0, 1.5);
    base.surface_scatter = o.surface_scatter;
    base.surface_scatter_context = "--surface-scatter";
    base.surface_scatter_dir.clear();         // table files: relative to the working directory
  }
  return base;
}

bool lens_placement_given(const std::function<bool(const char*)>& given) {
  for (const char* flag : kPlacementFlags)
    if (given(flag)) return true;
  return false;
}

void refuse_lens_flags_without_lens(const std::function<bool(const char*)>& given, bool lens_scatter) {
  for (const char* flag : kPlacementFlags)
    if (given(flag) && !(lens_scatter && std::string_view(flag) == "--wavelength-nm"))
      throw_input_error("{}: applies to a traced lens only (give --lens FILE, or a scenario with optics.model = \"lens\")",
                        flag);
}

std::shared_ptr<const raytrace::LensScatter> lens_scatter_option(const LensFlags& o,
                                                                const std::function<bool(const char*)>& given,
                                                                std::shared_ptr<const raytrace::LensScatter> base,
                                                                double wavelength_m, const std::filesystem::path& base_dir,
                                                                bool focal_ideal) {
  if (given("--wavelength-nm")) {
    if (!(o.wavelength_nm >= 200 && o.wavelength_nm <= 20000))
      throw_input_error("--wavelength-nm {}: outside 200 … 20000 nm", o.wavelength_nm);
    wavelength_m = o.wavelength_nm * 1e-9;
  }
  if (given("--lens-scatter")) {
    if (o.lens_scatter != "none" && !focal_ideal)
      throw_input_error("--lens-scatter {}: lumps the scatter of the ideal lens; it needs --receiver focal without a "
                        "traced lens (a traced lens's surfaces scatter by their lens-file keys or --surface-scatter)",
                        o.lens_scatter);
    return std::make_shared<const raytrace::LensScatter>(
        raytrace::LensScatter::parse(o.lens_scatter, "--lens-scatter", wavelength_m));
  }
  if (!focal_ideal || !base || base->empty()) return nullptr;
  if (given("--wavelength-nm"))
    return std::make_shared<const raytrace::LensScatter>(
        raytrace::LensScatter::parse(base->description(), "optics.lens_scatter", wavelength_m, base_dir));
  return base;
}

}  // namespace stray::app
