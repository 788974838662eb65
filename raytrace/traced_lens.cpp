#include "raytrace/traced_lens.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "core/error.h"
#include "core/units.h"
#include "optics/lens_mechanics.h"
#include "optics/lens_metrics.h"
#include "optics/paraxial.h"
#include "raytrace/surface_scatter.h"

namespace stray::raytrace {

void parse_image_plane(const std::string& text, const std::string& context, TracedLensOptions& options) {
  if (text == "file") {
    options.image_plane = ImagePlane::file;
  } else if (text == "paraxial") {
    options.image_plane = ImagePlane::paraxial;
  } else if (text == "best-focus") {
    options.image_plane = ImagePlane::best_focus;
  } else {
    std::size_t used = 0;
    double mm = 0.0;
    try {
      mm = std::stod(text, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != text.size() || !(mm > 0 && std::isfinite(mm)))
      throw_input_error("{} '{}': give file, paraxial, best-focus or a positive distance in mm behind the last vertex",
                        context, text);
    options.image_plane = ImagePlane::distance;
    options.image_distance_m = mm * kMmToM;
  }
}

std::string image_plane_name(const TracedLensOptions& o) {
  switch (o.image_plane) {
    case ImagePlane::file: return "file";
    case ImagePlane::paraxial: return "paraxial";
    case ImagePlane::best_focus: return "best-focus";
    case ImagePlane::distance: return fmt::format("{:g} mm", o.image_distance_m * kMToMm);
  }
  return "?";
}

bool TracedLens::scatters() const {
  return std::any_of(surfaces.begin(), surfaces.end(), [](const OpticalSurface& s) { return s.scatter != nullptr; });
}

void set_field_transfer(std::vector<OpticalSurface>& surfaces) {
  STRAY_CHECK(!surfaces.empty() && surfaces.back().kind == OpticalSurface::Kind::detector);
  const std::size_t detector = surfaces.size() - 1;
  for (std::size_t j = 0; j < detector; ++j) {
    // (y, u) along the light (towards −z); refraction n'u' = n u − y c (n' − n).
    auto trace = [&](double y, double u) {
      double n = surfaces[j].index_below;
      for (std::size_t k = j + 1; k <= detector; ++k) {
        y += (surfaces[k - 1].vertex_z_m - surfaces[k].vertex_z_m) * u;
        if (k == detector) break;
        const OpticalSurface& s = surfaces[k];
        const double n2 = s.index_below;
        u = (n * u - y * s.shape.paraxial_curvature_per_m() * (n2 - n)) / n2;
        n = n2;
      }
      return y;
    };
    surfaces[j].field_a = trace(1.0, 0.0);
    surfaces[j].field_b_m = trace(0.0, 1.0);
  }
}

TracedLens place_lens(const optics::Prescription& given_lens, const TracedLensOptions& options, double exit_radius_m) {
  const std::string& at = given_lens.source.empty() ? given_lens.name : given_lens.source;
  if (!(options.detector_reflectance >= 0.0 && options.detector_reflectance < 1.0))
    throw_input_error("{}: detector reflectance {} outside [0, 1)", at, options.detector_reflectance);
  if (!(options.gap_m >= 0.0 && std::isfinite(options.gap_m)))
    throw_input_error("{}: lens gap {} mm must be ≥ 0", at, options.gap_m * kMToMm);
  if (given_lens.has_mirror()) throw_input_error("{}: a catadioptric lens (a mirror surface) is not traced yet", at);
  const double wl = options.wavelength_m;
  const optics::ParaxialResult para = optics::analyse_paraxial(given_lens, wl);
  // A surface without a semi-diameter (a .zmx without DIAM) gets the paraxial automatic one: the
  // marginal ray's height plus the chief ray's at the file's largest field (none: the axis only),
  // 5 % wider, as OpticStudio sizes automatic apertures to pass the beam.
  optics::Prescription lens = given_lens;
  const double field = given_lens.max_field_angle_rad.value_or(0.0);
  for (std::size_t i = 0; i < lens.surfaces.size(); ++i)
    if (!lens.surfaces[i].semi_diameter_m) {
      const double h = std::abs(para.marginal_heights_m.at(i)) + std::abs(para.chief_heights_m_per_rad.at(i) * std::tan(field));
      if (!(h > 0 && std::isfinite(h)))
        throw_input_error("{}: surface {} has no semi-diameter and no beam to size it from (DIAM in a .zmx, "
                          "semi_diameter_mm in a TOML lens)", at, i + 1);
      lens.surfaces[i].semi_diameter_m = 1.05 * h;
    }
  if (!(para.efl_m > 0 && std::isfinite(para.efl_m)))
    throw_input_error("{}: EFL {:.6g} mm at {:.6g} nm; only a positive (imaging) lens can be traced", at,
                      para.efl_m * kMToMm, wl * 1e9);

  TracedLens t;
  t.name = lens.name;
  t.prescription = lens;
  t.options = options;
  t.efl_m = para.efl_m;
  t.bfl_m = para.bfl_m;
  t.first_vertex_z_m = optics::first_vertex_z_for_gap(lens, options.gap_m);

  // The image plane along the light, from the first vertex.
  const std::size_t last = lens.surfaces.size() - 1;
  double image_t = lens.image_plane_z_m();
  switch (options.image_plane) {
    case ImagePlane::file: break;
    case ImagePlane::paraxial: image_t = para.paraxial_image_z_m; break;
    case ImagePlane::best_focus: image_t = para.paraxial_image_z_m + optics::best_focus(lens, wl).shift_m; break;
    case ImagePlane::distance: image_t = lens.vertex_z_m(last) + options.image_distance_m; break;
  }
  t.image_defocus_m = image_t - para.paraxial_image_z_m;
  t.detector_z_m = t.first_vertex_z_m - image_t;

  const std::vector<optics::LensElement> elements = optics::lens_elements(lens);
  double widest = exit_radius_m;
  for (const auto& e : elements) widest = std::max(widest, e.edge_radius_m);
  for (const auto& s : lens.surfaces) widest = std::max(widest, *s.semi_diameter_m);
  t.barrel_radius_m = std::max(widest + options.clearance_m, options.min_detector_radius_m);

  double lowest_z = 0.0;
  for (std::size_t i = 0; i < lens.surfaces.size(); ++i) {
    const double n_above = lens.index_before(i, wl), n_below = lens.index_after(i, wl);
    if (n_above == n_below && lens.surfaces[i].material.kind != optics::MaterialKind::glass &&
        (i == 0 || lens.surfaces[i - 1].material.kind != optics::MaterialKind::glass)) {
      if (!lens.surfaces[i].scatter.empty() && lens.surfaces[i].scatter != "none")
        throw_input_error("{}: surface {} joins air to air (a dummy or an air stop, not traced): its scatter '{}' "
                          "cannot apply", at, i + 1, lens.surfaces[i].scatter);
      continue;  // air to air: a dummy or an air stop
    }
    OpticalSurface s;
    s.kind = OpticalSurface::Kind::interface;
    s.name = fmt::format("lens_s{}", i + 1);
    s.shape = lens.surfaces[i];
    s.vertex_z_m = t.first_vertex_z_m - lens.vertex_z_m(i);
    s.radius_m = *lens.surfaces[i].semi_diameter_m;
    const bool cemented = i > 0 && lens.surfaces[i - 1].material.kind == optics::MaterialKind::glass &&
                          lens.surfaces[i].material.kind == optics::MaterialKind::glass;
    if (cemented)
      for (const auto& e : elements)
        if (i > e.first_surface && i < e.last_surface) s.radius_m = e.edge_radius_m;
    s.index_above = n_above;
    s.index_below = n_below;
    s.reflectance = lens.surfaces[i].coating_reflectance;
    const optics::Surface& given = lens.surfaces[i];
    if (!given.scatter.empty()) {
      const std::string context = given.scatter_context.empty() ? fmt::format("{}: surface {} scatter", at, i + 1)
                                                                : given.scatter_context;
      s.scatter = SurfaceScatter::parse(given.scatter, context, wl, std::filesystem::path(lens.source).parent_path(),
                                        n_above, n_below, cemented);
    } else if (options.surface_scatter != "none") {
      // The run-wide default: its particles only on the surfaces that face air.
      const std::string model = cemented ? SurfaceScatter::without_particles(options.surface_scatter) : options.surface_scatter;
      s.scatter = SurfaceScatter::parse(model, fmt::format("{} (surface {})", options.surface_scatter_context, i + 1), wl,
                                        options.surface_scatter_dir, n_above, n_below);
    }
    double z0 = 0, z1 = 0;
    s.z_range(z0, z1);
    lowest_z = std::min(lowest_z, z0);
    t.surfaces.push_back(std::move(s));
  }
  if (t.surfaces.empty()) throw_input_error("{}: no refracting surface to trace", at);
  {
    double z0 = 0, z1 = 0;
    t.surfaces.front().z_range(z0, z1);
    t.geometry.inner_top_z_m = z1;
    t.geometry.detector_z_m = t.detector_z_m;
    t.geometry.detector_reflectance = options.detector_reflectance;
  }
  if (!(t.detector_z_m < lowest_z))
    throw_input_error("{}: the image plane ({}) at z = {:.6g} mm is not behind the lowest lens point z = {:.6g} mm",
                      at, image_plane_name(options), t.detector_z_m * kMToMm, lowest_z * kMToMm);
  OpticalSurface det;
  det.kind = OpticalSurface::Kind::detector;
  det.name = "detector";
  det.vertex_z_m = t.detector_z_m;
  det.radius_m = t.barrel_radius_m;
  det.reflectance = options.detector_reflectance;
  t.surfaces.push_back(std::move(det));
  set_field_transfer(t.surfaces);

  if (options.mechanics) {
    optics::LensPlacement place;
    place.first_vertex_z_m = t.first_vertex_z_m;
    place.barrel_radius_m = t.barrel_radius_m;
    // The flange just below the exit plane, not in it: a baffle's own faces at z = 0 (a tube's
    // bottom rim) would otherwise coincide with it.
    place.top_z_m = -std::min(0.5 * options.gap_m, 1e-4);
    place.bottom_z_m = t.detector_z_m;
    place.top_hole_radius_m = exit_radius_m;
    t.mechanics = optics::lens_mechanics_mesh(lens, place);
  }
  return t;
}

}  // namespace stray::raytrace
