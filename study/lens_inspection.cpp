#include "study/lens_inspection.h"

#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "core/error.h"
#include "core/units.h"
#include "optics/lens_file.h"

namespace stray::study {
namespace {

double mm(double m) { return m * kMToMm; }

// A JSON number, or null when not finite.
nlohmann::json number_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

// Fractions of the field edge the field mapping is given at.
constexpr double kFieldFractions[] = {0.0, 0.5, 0.7, 1.0};

}  // namespace

void check_lens_wavelength(const optics::Prescription& lens, double wavelength_m, const std::string& flag) {
  if (!std::isfinite(wavelength_m) || wavelength_m <= 0.0)
    throw_input_error("{} {}: the wavelength must be a positive number of nm", flag, wavelength_m * 1e9);
  for (std::size_t i = 0; i < lens.surfaces.size(); ++i) {
    const optics::Material& m = lens.surfaces[i].material;
    if (m.kind != optics::MaterialKind::glass) continue;
    if (wavelength_m < m.glass.min_wavelength_m || wavelength_m > m.glass.max_wavelength_m)
      throw_input_error("{} {}: outside the data range of glass {} (surface {} of {}: {:g} to {:g} nm)", flag,
                        wavelength_m * 1e9, m.glass.name, i + 1, lens.source, m.glass.min_wavelength_m * 1e9,
                        m.glass.max_wavelength_m * 1e9);
  }
}

LensInspection inspect_lens(const LensInspectionRequest& request) {
  LensInspection out;
  out.file = request.lens_file.string();
  out.lens = optics::read_lens_file(request.lens_file);
  const optics::Prescription& lens = out.lens;

  // Wavelength: the flag, else the file's primary one (a TOML file without one: 550 nm).
  if (request.wavelength_nm) {
    out.wavelength_m = *request.wavelength_nm * 1e-9;
    out.wavelength_source = "--wavelength-nm";
    check_lens_wavelength(lens, out.wavelength_m, "--wavelength-nm");
  } else {
    out.wavelength_m = lens.primary_wavelength_m();
    out.wavelength_source = lens.wavelengths_given ? "lens file" : "default; the lens file names none";
    check_lens_wavelength(lens, out.wavelength_m, out.file + ": primary wavelength");
  }

  // Field edge: the flag, else the file's largest field, else the default.
  if (request.field_edge_deg) {
    const double deg = *request.field_edge_deg;
    if (!std::isfinite(deg) || deg <= 0.0 || deg >= 90.0)
      throw_input_error("--field-deg {}: the field edge must be an angle in (0, 90) degrees", deg);
    out.field_edge_rad = deg_to_rad(deg);
    out.field_edge_source = "--field-deg";
  } else if (lens.max_field_angle_rad) {
    out.field_edge_rad = *lens.max_field_angle_rad;
    out.field_edge_source = "lens file";
  } else {
    out.field_edge_rad = deg_to_rad(kDefaultInspectFieldDeg);
    out.field_edge_source = "default";
  }

  const double w = out.wavelength_m;
  out.paraxial = optics::analyse_paraxial(lens, w);
  out.spot = optics::real_ray_spot_rms(lens, w, 0.0);
  out.focus = optics::best_focus(lens, w, 0.0);
  for (double f : kFieldFractions) out.field.push_back(optics::field_point(lens, w, f * out.field_edge_rad));
  out.vignetting_at_field_edge = optics::vignetted_fraction(lens, w, out.field_edge_rad);
  if (!lens.has_mirror()) out.ghosts = optics::two_bounce_ghost_foci(lens, w, /*include_image_plane=*/true);
  return out;
}

nlohmann::json lens_inspection_json(const LensInspection& in) {
  const optics::Prescription& lens = in.lens;
  const optics::ParaxialResult& p = in.paraxial;
  nlohmann::json j;
  j["lens"] = in.file;
  j["name"] = lens.name;
  j["wavelength_nm"] = in.wavelength_m * 1e9;
  j["wavelength_source"] = in.wavelength_source;
  j["efl_mm"] = number_or_null(mm(p.efl_m));
  j["bfl_mm"] = number_or_null(mm(p.bfl_m));
  j["epd_mm"] = mm(p.entrance_pupil_diameter_m);
  j["f_number"] = number_or_null(p.f_number);
  j["total_track_mm"] = mm(p.total_track_m);
  j["entrance_pupil_z_mm"] = mm(p.entrance_pupil_z_m);
  j["paraxial_image_z_mm"] = number_or_null(mm(p.paraxial_image_z_m));
  j["image_plane_defocus_mm"] = number_or_null(mm(p.image_plane_defocus_m));
  j["stop_surface"] = lens.stop_index() + 1;
  j["spot_rms_um"] = in.spot.rms_radius_m * 1e6;
  j["spot_rays"] = in.spot.rays;
  j["spot_rays_arrived"] = in.spot.arrived;
  j["spot_rms_best_focus_um"] = in.focus.rms_radius_m * 1e6;
  j["best_focus_shift_mm"] = mm(in.focus.shift_m);
  j["field_edge_deg"] = rad_to_deg(in.field_edge_rad);
  j["field_edge_source"] = in.field_edge_source;
  j["field"] = nlohmann::json::array();
  for (const optics::FieldPoint& f : in.field)
    j["field"].push_back({{"angle_deg", rad_to_deg(f.angle_rad)},
                          {"chief_ray_height_mm", number_or_null(mm(f.chief_ray_height_m))},
                          {"paraxial_height_mm", number_or_null(mm(f.paraxial_height_m))},
                          {"distortion_pct", number_or_null(100.0 * f.distortion)}});
  j["vignetting_at_field_edge"] = in.vignetting_at_field_edge;
  if (in.ghosts) {
    j["ghosts"] = nlohmann::json::array();
    for (const optics::GhostFocus& g : *in.ghosts)
      j["ghosts"].push_back({{"surfaces", {g.second_reflection + 1, g.first_reflection + 1}},
                             {"focus_from_image_mm", number_or_null(mm(g.focus_from_image_plane_m))},
                             {"image_height_ratio", number_or_null(g.image_height_ratio)}});
  } else {
    j["ghosts"] = nullptr;
  }
  j["surfaces"] = nlohmann::json::array();
  for (std::size_t i = 0; i < lens.surfaces.size(); ++i) {
    const optics::Surface& s = lens.surfaces[i];
    nlohmann::json e;
    e["surface"] = i + 1;
    e["radius_mm"] = s.curvature_per_m == 0.0 ? nlohmann::json(nullptr) : nlohmann::json(mm(1.0 / s.curvature_per_m));
    e["conic"] = s.conic;
    e["thickness_mm"] = mm(s.thickness_m);
    e["material"] = s.material.name();
    e["index"] = lens.index_after(i, in.wavelength_m);
    e["semi_diameter_mm"] = s.semi_diameter_m ? nlohmann::json(mm(*s.semi_diameter_m)) : nlohmann::json(nullptr);
    e["stop"] = s.is_stop || (i == lens.stop_index());
    if (!s.aspheric.empty()) e["aspheric"] = s.aspheric;
    e["scatter"] = s.scatter.empty() ? nlohmann::json(nullptr) : nlohmann::json(s.scatter);  // as the file states it
    j["surfaces"].push_back(e);
  }
  return j;
}

std::string lens_inspection_text(const LensInspection& in) {
  const optics::Prescription& lens = in.lens;
  const optics::ParaxialResult& p = in.paraxial;
  std::string t;
  auto line = [&t](const std::string& s) { t += s + "\n"; };
  line(fmt::format("lens {}{}", in.file, lens.name.empty() ? "" : fmt::format(" ({})", lens.name)));
  line(fmt::format("wavelength              {:.2f} nm ({})", in.wavelength_m * 1e9, in.wavelength_source));
  line(fmt::format("EFL                     {:.4f} mm", mm(p.efl_m)));
  line(fmt::format("BFL                     {:.4f} mm", mm(p.bfl_m)));
  line(fmt::format("entrance pupil diameter {:.4f} mm (at z = {:.4f} mm)", mm(p.entrance_pupil_diameter_m),
                   mm(p.entrance_pupil_z_m)));
  line(fmt::format("F/#                     {:.4f}", p.f_number));
  line(fmt::format("total track             {:.4f} mm", mm(p.total_track_m)));
  line(fmt::format("image plane defocus     {:.4f} mm (image plane − paraxial focus)", mm(p.image_plane_defocus_m)));
  line(fmt::format("spot RMS, paraxial image {:.3f} µm ({} of {} rays arrive)", in.spot.rms_radius_m * 1e6,
                   in.spot.arrived, in.spot.rays));
  line(fmt::format("spot RMS, best focus    {:.3f} µm at {:+.4f} mm from the paraxial image", in.focus.rms_radius_m * 1e6,
                   mm(in.focus.shift_m)));
  line(fmt::format("field edge              {:.3f} deg ({}); vignetting there {:.4f}", rad_to_deg(in.field_edge_rad),
                   in.field_edge_source, in.vignetting_at_field_edge));
  line("");
  line(fmt::format("{:>9} {:>16} {:>19} {:>15}", "angle_deg", "chief_height_mm", "paraxial_height_mm", "distortion_%"));
  for (const optics::FieldPoint& f : in.field)
    line(fmt::format("{:>9.3f} {:>16.5f} {:>19.5f} {:>15.5f}", rad_to_deg(f.angle_rad), mm(f.chief_ray_height_m),
                     mm(f.paraxial_height_m), 100.0 * f.distortion));
  line("");
  line(fmt::format("{:>4} {:>12} {:>10} {:>14} {:<10} {:>9} {:>18}", "surf", "radius_mm", "conic", "thickness_mm",
                   "material", "index", "semi_diameter_mm"));
  for (std::size_t i = 0; i < lens.surfaces.size(); ++i) {
    const optics::Surface& s = lens.surfaces[i];
    const std::string radius = s.curvature_per_m == 0.0 ? "plane" : fmt::format("{:.4f}", mm(1.0 / s.curvature_per_m));
    const std::string sd = s.semi_diameter_m ? fmt::format("{:.4f}", mm(*s.semi_diameter_m)) : "-";
    line(fmt::format("{:>4} {:>12} {:>10.4g} {:>14.4f} {:<10} {:>9.6f} {:>18}{}", i + 1, radius, s.conic, mm(s.thickness_m),
                     s.material.name(), lens.index_after(i, in.wavelength_m), sd,
                     (i == lens.stop_index() ? "  stop" : "") + (s.scatter.empty() ? "" : "  scatter " + s.scatter)));
  }
  line("");
  if (!in.ghosts) {
    line("ghosts: not computed for a lens with a mirror");
  } else {
    line(fmt::format("two-bounce ghosts (surface {} is the detector): focus from the image plane", lens.surfaces.size() + 1));
    for (const optics::GhostFocus& g : *in.ghosts)
      line(fmt::format("  surfaces {:>2},{:>2}  {:>12.4f} mm", g.second_reflection + 1, g.first_reflection + 1,
                       mm(g.focus_from_image_plane_m)));
  }
  return t;
}

}  // namespace stray::study
