#pragma once
// `stray albedo`, the work behind the words: the entrance irradiance of each albedo case, through
// the exit and focal PST curves when given (Earth and the Sun's direct share), and the off-axis
// spectrum of the cases as a CSV table.
#include <optional>
#include <ostream>
#include <vector>

#include "albedo/albedo_scene.h"
#include "albedo/entrance_irradiance.h"
#include "albedo/pst_table.h"
#include "albedo/reflectance_grid.h"

namespace stray::study {

struct AlbedoCaseIrradiance {
  albedo::AlbedoScene scene;
  albedo::AlbedoResult result;
  std::optional<albedo::PstConvolution> exit, focal, sun_exit, sun_focal;  // with the PST curve only
};

// One case per scene, in order; `exit_pst` / `focal_pst` may be null.
std::vector<AlbedoCaseIrradiance> albedo_cases(const std::vector<albedo::AlbedoScene>& scenes,
                                     const albedo::ReflectanceGrid& grid,
                                     const albedo::IntegrationOptions& integration,
                                     const albedo::PstTable* exit_pst, const albedo::PstTable* focal_pst);

// The spectrum E_G(θ,ψ), E_n(θ,ψ) of every case (bins with E_n = 0 left out), and PST × E_n for
// each curve given: one CSV row per bin, with a header.
void write_albedo_spectrum_csv(std::ostream& out, const std::vector<AlbedoCaseIrradiance>& cases,
                               const albedo::PstTable* exit_pst, const albedo::PstTable* focal_pst);

}  // namespace stray::study
