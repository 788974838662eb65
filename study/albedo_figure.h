#pragma once
// `stray albedo --plot`: one case → its off-axis spectrum E_G(θ), E_n(θ) (summed over ψ); several →
// the entrance (and exit/focal with a PST curve) irradiance against elevation, one curve per
// altitude (against altitude when only one elevation is given), with the requirement line on the
// exit panel.
#include <string>
#include <vector>

#include "plot/figure.h"
#include "study/albedo_cases.h"

namespace stray::study {

struct AlbedoFigureSpec {
  std::string grid_source;                     // in the title
  double bin_deg = 0.25;                       // the spectrum's θ bin, in the x label
  double requirement_w_m2 = 1e-7;              // exit-irradiance requirement line
  bool exit = false, focal = false;            // a PST curve for the exit / focal receiver
  std::vector<double> altitudes_km, elevations_deg;  // the grid of the cases, altitude-major
};

plot::Figure albedo_figure(const std::vector<AlbedoCaseIrradiance>& cases, const AlbedoFigureSpec& spec);

}  // namespace stray::study
