#include "study/lens_summary.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "core/units.h"
#include "optics/lens_metrics.h"
#include "optics/paraxial.h"
#include "study/lens_layout_figure.h"

namespace stray::study {

LensSummary summarize_lens(const LensSetup& setup, const geometry::FocalMask& mask) {
  const raytrace::TracedLens& t = setup.lens;
  LensSummary s;
  s.file = setup.file;
  s.name = setup.prescription.name;
  s.wavelength_m = t.options.wavelength_m;
  const optics::Prescription& traced = t.prescription;  // with any automatic semi-diameters
  const optics::ParaxialResult para = optics::analyse_paraxial(traced, s.wavelength_m);
  s.efl_m = para.efl_m;
  s.bfl_m = para.bfl_m;
  s.epd_m = para.entrance_pupil_diameter_m;
  s.f_number = para.f_number;
  s.total_track_m = para.total_track_m;
  const optics::BestFocus focus = optics::best_focus(traced, s.wavelength_m);
  s.spot_paraxial_rms_m = focus.paraxial_rms_radius_m;
  s.spot_best_rms_m = focus.rms_radius_m;
  s.best_focus_shift_m = focus.shift_m;
  s.image_plane = raytrace::image_plane_name(t.options);
  s.image_defocus_m = t.image_defocus_m;
  s.detector_reflectance = t.options.detector_reflectance;
  s.traced_surfaces = t.surfaces.size() - 1;  // without the detector
  s.mechanical_parts = t.mechanics.parts.size();
  const auto b = mask.bounds_m();
  const double reach = std::hypot(std::max(std::abs(b[0]), std::abs(b[2])), std::max(std::abs(b[1]), std::abs(b[3])));
  s.field_corner_rad = std::atan(reach / s.efl_m);
  s.surface_scatter = surface_scatter_json(t);
  s.scattering_surfaces = s.surface_scatter.size();
  return s;
}

nlohmann::json lens_summary_json(const LensSummary& s) {
  return {{"file", s.file},
          {"name", s.name},
          {"wavelength_nm", s.wavelength_m * 1e9},
          {"efl_mm", s.efl_m * kMToMm},
          {"bfl_mm", s.bfl_m * kMToMm},
          {"epd_mm", s.epd_m * kMToMm},
          {"f_number", s.f_number},
          {"total_track_mm", s.total_track_m * kMToMm},
          {"spot_rms_um", s.spot_paraxial_rms_m * 1e6},
          {"spot_rms_best_focus_um", s.spot_best_rms_m * 1e6},
          {"best_focus_shift_mm", s.best_focus_shift_m * kMToMm},
          {"image_plane", s.image_plane},
          {"image_defocus_mm", s.image_defocus_m * kMToMm},
          {"detector_reflectance", s.detector_reflectance},
          {"traced_surfaces", s.traced_surfaces},
          {"mechanical_parts", s.mechanical_parts},
          {"field_corner_deg", rad_to_deg(s.field_corner_rad)},
          {"surface_scatter", s.surface_scatter}};
}

std::string lens_summary_text(const LensSummary& s) {
  std::string scatter = "no surface scatter";
  if (s.scattering_surfaces > 0) {
    scatter = fmt::format("surface scatter on {} of {} surfaces:", s.scattering_surfaces, s.traced_surfaces);
    for (const auto& e : s.surface_scatter)
      scatter += fmt::format(" {} {} (TIS {:.3g} transmitted, {:.3g} reflected at normal incidence)",
                             e["surface"].get<std::string>(), e["model"].get<std::string>(),
                             e["tis_transmitted_normal"].get<double>(), e["tis_reflected_normal"].get<double>());
  }
  return fmt::format(
      "lens (traced): {} ({}), at {:.2f} nm: EFL {:.3f} mm, BFL {:.3f} mm, EPD {:.3f} mm, F/{:.2f}, track {:.2f} mm; "
      "on-axis spot RMS {:.1f} µm at the paraxial image, {:.1f} µm at best focus ({:+.3f} mm); detector at the {} image "
      "plane ({:+.3f} mm from the paraxial focus), reflectance {:g}; {} traced surfaces, {} mechanical parts; field "
      "corner {:.2f}°; {}",
      s.name, s.file, s.wavelength_m * 1e9, s.efl_m * kMToMm, s.bfl_m * kMToMm, s.epd_m * kMToMm, s.f_number,
      s.total_track_m * kMToMm, s.spot_paraxial_rms_m * 1e6, s.spot_best_rms_m * 1e6, s.best_focus_shift_m * kMToMm,
      s.image_plane, s.image_defocus_m * kMToMm, s.detector_reflectance, s.traced_surfaces, s.mechanical_parts,
      rad_to_deg(s.field_corner_rad), scatter);
}

plot::Figure lens_summary_figure(const LensSetup& lens, const LensSummary& s) {
  return lens_layout_figure(lens.lens.prescription, s.wavelength_m, s.field_corner_rad);
}

}  // namespace stray::study
