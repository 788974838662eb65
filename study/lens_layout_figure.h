#pragma once
// The lens-layout picture of `stray optics inspect --plot`: the meridional section (z to the right,
// y up, equal aspect, mm) with each surface's profile drawn from its sag over its semi-diameter,
// the element edges joined, the image plane, and fans of real rays (on axis and at the field edge)
// from in front of the lens to the paraxial image plane.
#include "optics/prescription.h"
#include "plot/figure.h"

namespace stray::study {

// `rays_per_fan` rays across the entrance-pupil diameter per bundle (at least 2).
plot::Figure lens_layout_figure(const optics::Prescription& lens, double wavelength_m, double field_edge_rad,
                                int rays_per_fan = 7);

}  // namespace stray::study
