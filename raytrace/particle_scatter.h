#pragma once
// Particulate contamination on an optical surface (docs/model.md §5.3), IEST-STD-CC1246E:
//     log10 N(x) = −0.926 (log10² x − log10² CL),   N = particles larger than x µm per 0.1 m².
// The covered fraction (PAC) integrates the particles' area π x²/4 over the size density −dN/dx
// from x = 1 µm (the standard's smallest size) up. Because log10 N(x) = −0.926 log10² x + const(CL),
// the size distribution's shape does not depend on CL: only its amount, by 10^(0.926 log10² CL).
//
// Scatter: each particle is an opaque disk of diameter x. By Babinet's principle it diffracts the
// power falling on its area into the Fraunhofer (Airy) pattern, BSDF in direction cosines
//     f_x(r) = (π a²)²/λ² · [2 J1(k a r)/(k a r)]²  per particle and unit area, a = x/2, k = 2π/λ,
// whose integral over the β-plane is π a²: summed over the size distribution the lobe integrates to
// the covered fraction. The light falling on the particles themselves is taken as absorbed (so the
// specular beam loses 2·PAC: the extinction theorem). For k a r > 30 the Airy factor is replaced by
// its average over the oscillation, 4/(π v³) (the size distribution averages the rings out).
#include "raytrace/radial_lobe.h"

namespace stray::raytrace {

// Particles larger than x_um per square metre at cleanliness level `level`.
double cc1246_count_per_m2(double x_um, double level);
// The fraction of the surface the particles cover (x ≥ 1 µm).
double covered_fraction(double level);
// The diffraction lobe of the CC1246E size distribution per unit covered fraction at `wavelength_m`
// (its integral over the whole β-plane is 1), tabulated on log-spaced knots.
RadialLobe particle_diffraction_lobe(double wavelength_m);

}  // namespace stray::raytrace
