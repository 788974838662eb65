#pragma once
// A lens file of either kind, chosen by its extension: .toml (lens_toml.h) or .zmx (zemax_reader.h).
#include <filesystem>

#include "optics/glass_catalog.h"
#include "optics/prescription.h"

namespace stray::optics {

// InputError for another extension.
Prescription read_lens_file(const std::filesystem::path& file, const GlassCatalog& catalog = GlassCatalog::standard());

}  // namespace stray::optics
