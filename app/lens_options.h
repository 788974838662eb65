#pragma once
// The traced-lens flags shared by `stray pst` and `stray render --pst-map` (docs/cli.md "stray pst"):
// --lens FILE, --wavelength-nm, --image-plane, --detector-reflectance, --lens-gap-mm.
#include <filesystem>
#include <functional>
#include <memory>
#include <string>

#include <CLI/CLI.hpp>

#include "raytrace/lens_scatter.h"
#include "raytrace/traced_lens.h"

namespace stray::app {

struct LensFlags {
  std::string lens, image_plane = "file", lens_scatter = "none", surface_scatter = "none";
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
// InputError when a placement flag is given without a lens (--wavelength-nm is also the lumped
// lens scatter's: allowed when `lens_scatter` is on).
void refuse_lens_flags_without_lens(const std::function<bool(const char*)>& given, bool lens_scatter = false);

// The ideal lens's lumped scatter: --lens-scatter (at --wavelength-nm, else `wavelength_m`) over the
// scenario's `base` (nullptr: none); re-read at --wavelength-nm when only that flag is given.
// `focal_ideal` is false for the exit receiver or a traced lens, where a model other than none is
// refused naming the flag. Table files are relative to the working directory (the flag) or to
// `base_dir` (the scenario's).
std::shared_ptr<const raytrace::LensScatter> lens_scatter_option(const LensFlags& flags,
                                                                const std::function<bool(const char*)>& given,
                                                                std::shared_ptr<const raytrace::LensScatter> base,
                                                                double wavelength_m, const std::filesystem::path& base_dir,
                                                                bool focal_ideal);

}  // namespace stray::app
