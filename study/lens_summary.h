#pragma once
// The traced lens of a run as its report states it (`stray run` with optics.model = "lens"): the
// prescription's first-order figures and on-axis real-ray spot at the traced wavelength, where the
// detector sits, and the lens-layout picture (study/lens_layout_figure.h) over the detector's field.
#include <string>

#include <nlohmann/json.hpp>

#include "geometry/focal_mask.h"
#include "plot/figure.h"
#include "study/lens_setup.h"

namespace stray::study {

struct LensSummary {
  std::string file, name;
  double wavelength_m = 0.0;
  double efl_m = 0.0, bfl_m = 0.0, epd_m = 0.0, f_number = 0.0, total_track_m = 0.0;
  double spot_paraxial_rms_m = 0.0, spot_best_rms_m = 0.0, best_focus_shift_m = 0.0;  // on axis
  std::string image_plane;
  double image_defocus_m = 0.0;  // detector plane − paraxial image plane
  double detector_reflectance = 0.0;
  std::size_t traced_surfaces = 0, mechanical_parts = 0;
  double field_corner_rad = 0.0;  // the detector mask's farthest corner, through the EFL
  nlohmann::json surface_scatter;  // study/lens_setup.h surface_scatter_json
  std::size_t scattering_surfaces = 0;
};

LensSummary summarize_lens(const LensSetup& lens, const geometry::FocalMask& mask);
nlohmann::json lens_summary_json(const LensSummary& summary);
// One line for the report's optics list.
std::string lens_summary_text(const LensSummary& summary);
plot::Figure lens_summary_figure(const LensSetup& lens, const LensSummary& summary);

}  // namespace stray::study
