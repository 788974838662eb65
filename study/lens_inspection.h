#pragma once
// `stray optics inspect` without the command line: a lens file read, checked at one wavelength, and
// its first-order figures (paraxial.h), on-axis real-ray spot at the paraxial image and at best
// focus, chief-ray field mapping up to the field edge, vignetting there (lens_metrics.h) and the
// two-bounce ghost foci (ghost_foci.h); as one JSON object or a text table.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "optics/ghost_foci.h"
#include "optics/lens_metrics.h"
#include "optics/paraxial.h"
#include "optics/prescription.h"
#include "optics/real_ray.h"

namespace stray::study {

// The field edge when neither the flag nor the lens file gives one.
inline constexpr double kDefaultInspectFieldDeg = 5.0;

struct LensInspectionRequest {
  std::filesystem::path lens_file;
  std::optional<double> wavelength_nm;   // none: the file's primary wavelength
  std::optional<double> field_edge_deg;  // none: the file's largest field, else kDefaultInspectFieldDeg
};

struct LensInspection {
  std::string file;
  optics::Prescription lens;
  double wavelength_m = 0.0;
  std::string wavelength_source;  // "--wavelength-nm", "lens file"
  double field_edge_rad = 0.0;
  std::string field_edge_source;  // "--field-deg", "lens file", "default"
  optics::ParaxialResult paraxial;
  optics::SpotResult spot;        // on axis, at the paraxial image plane
  optics::BestFocus focus;        // on axis
  std::vector<optics::FieldPoint> field;  // 0, 0.5, 0.7 and 1 × the field edge
  double vignetting_at_field_edge = 0.0;
  // Two-bounce ghosts with the detector as one more reflector; none for a lens with a mirror.
  std::optional<std::vector<optics::GhostFocus>> ghosts;
};

// InputError naming `flag` unless the wavelength is finite, positive and inside the data range of
// every glass of the lens.
void check_lens_wavelength(const optics::Prescription& lens, double wavelength_m, const std::string& flag);

// Read and analyse. InputError for a bad file, glass, wavelength or field angle.
LensInspection inspect_lens(const LensInspectionRequest& request);

nlohmann::json lens_inspection_json(const LensInspection& inspection);
std::string lens_inspection_text(const LensInspection& inspection);

}  // namespace stray::study
