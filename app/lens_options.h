#pragma once
// The traced-lens flags shared by `stray pst` and `stray render --pst-map` (docs/cli.md "stray pst"):
// --lens FILE, --wavelength-nm, --image-plane, --detector-reflectance, --lens-gap-mm.
#include <functional>
#include <string>

#include <CLI/CLI.hpp>

#include "raytrace/traced_lens.h"

namespace stray::app {

struct LensFlags {
  std::string lens, image_plane = "file";
  double wavelength_nm = 550.0, detector_reflectance = 0.03, lens_gap_mm = 1.0;
};

// `what` names the mode the flags belong to in their help (e.g. "--receiver focal").
void add_lens_flags(CLI::App& cmd, LensFlags& flags, const std::string& what);

// The traced lens's options from the flags given (`given(flag)`), over `base` (the defaults or a
// scenario's). InputError naming the flag for a value out of range.
raytrace::TracedLensOptions lens_options(const LensFlags& flags, const std::function<bool(const char*)>& given,
                                         raytrace::TracedLensOptions base);
// True when any of the placement flags (not --lens itself) was given.
bool lens_placement_given(const std::function<bool(const char*)>& given);
// InputError when a placement flag is given without a lens.
void refuse_lens_flags_without_lens(const std::function<bool(const char*)>& given);

}  // namespace stray::app
