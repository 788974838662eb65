#pragma once
// Lens files in TOML (docs/cli.md "Lens files (TOML)"):
//   name = "..."             optional
//   wavelength_nm = 550      optional, default 550
//   [[surface]]              in order from the object side; the object is at infinity
//   radius_mm = 51.68        or curvature_per_mm (not both); omitted or inf: a plane
//   conic = 0.0              optional
//   thickness_mm = 4.0       to the next surface (the last: to the image plane); negative after a mirror
//   material = "N-BK7"       the medium after the surface: "air", "mirror", a catalogue glass or
//                            alias, or "model:ND,VD" (a model glass, glass_catalog.h)
//   semi_diameter_mm = 12.7
//   coating = "ar:0.005"     optional: the reflectance of an AR coating ("uncoated": the default, Fresnel)
//   stop = true              optional: the aperture stop (default: the first surface)
// Unknown keys and bad values are InputErrors naming FILE:LINE and the key.
#include <filesystem>
#include <string>

#include "optics/glass_catalog.h"
#include "optics/prescription.h"

namespace stray::optics {

Prescription read_lens_toml(const std::filesystem::path& file, const GlassCatalog& catalog = GlassCatalog::standard());

// The same from text; `file` names it in messages.
Prescription parse_lens_toml(const std::string& text, const std::string& file,
                             const GlassCatalog& catalog = GlassCatalog::standard());

}  // namespace stray::optics
