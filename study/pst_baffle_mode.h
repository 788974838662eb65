#pragma once
// `stray pst --baffle FILE` without a scenario (docs/cli.md "stray pst"): the defaults of that
// mode and the focal-plane field of its ideal lens. One place for app/cmd_pst.cpp and the Python
// module's stray.pst(baffle=PATH), so both trace the same problem for the same arguments.
#include <cstdint>
#include <string>

#include "geometry/focal_mask.h"

namespace stray::study {

inline constexpr double kPstApertureRadiusMm = 28.0;  // the 56 mm clear aperture of the design case
inline constexpr double kPstFocalLengthMm = 100.0;    // our choice; the design paper gives none
inline constexpr double kPstFieldXDeg = 3.0, kPstFieldYDeg = 6.0;  // field: 3° scan × 6° along the slits
inline constexpr double kPstSlitLengthDeg = 6.0, kPstSlitSpacingDeg = 3.0;  // docs/model.md §4
inline constexpr double kPstSlitSolidAngleDeg2 = 0.54;
inline constexpr std::uint64_t kPstRays = 100'000;
inline constexpr std::uint64_t kPstMaxRays = 10'000'000'000;  // --rays and pst.rays at most (docs/cli.md "Size limits")
inline constexpr int kPstMaxOrder = 6;
inline constexpr int kPstMaxGhostOrder = 2;
inline constexpr const char* kPstMethod = "forward";

// Throws InputError naming --aperture-radius-mm / --focal-length-mm unless both are positive and finite.
void check_pst_optics(double aperture_radius_mm, double focal_length_mm);

// The 3° × 6° field rectangle in the focal plane of the ideal lens of focal length f.
geometry::FocalMask pst_field_rectangle(double focal_length_m);

// The detector region of --mask: "none" → the field rectangle; "nslit" → the N-slit (η = 6°,
// a = 3°) of width slit_width_deg (0: from the slit solid angle B = 0.54 deg²). InputError names
// --mask or --slit-width-deg.
geometry::FocalMask pst_focal_mask(const std::string& mask, double focal_length_m, double slit_width_deg);

}  // namespace stray::study
