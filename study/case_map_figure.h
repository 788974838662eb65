#pragma once
// The picture of `stray albedo map`: the reflectance map of one albedo case (equirectangular,
// Earth-fixed latitude/longitude, resampled, night side darkened) with the geometry of the
// entrance-irradiance integral drawn over it — the visible cap, the terminator, the entrance
// plane's edge on the ground (albedo/case_geometry.h) and the sub-satellite and sub-solar points.
#include <string>

#include "albedo/case_geometry.h"
#include "albedo/reflectance_grid.h"
#include "plot/figure.h"

namespace stray::study {

struct CaseMapSpec {
  // As given on the command line, for the title.
  double altitude_km = 0, elevation_deg = 0, sun_theta_deg = 0, sun_phi_deg = 0;
  double entrance_irradiance_w_m2 = 0;  // E_G, in the title
  int columns = 720;                    // resampling in longitude (rows: columns / 2)
};

plot::Figure case_map_figure(const albedo::ReflectanceGrid& grid, const albedo::CaseGeometry& geometry,
                             const CaseMapSpec& spec);

}  // namespace stray::study
