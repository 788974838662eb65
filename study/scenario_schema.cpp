// Every scenario key: type, default, unit and meaning. This table is the one source of the
// scenario reference (`stray run --print-defaults`) and of the strict checks in scenario.cpp.
// Defaults reproduce the default starmapper case: docs/model.md §4 design case, the default baffle,
// the docs/model.md §2 albedo reference case, a 500 km orbit.
#include "study/scenario.h"

#include <fmt/format.h>

#include "raytrace/block_runner.h"

namespace stray::study {
namespace {
KeySpec key(std::string path, KeyKind kind, std::string default_toml, std::string unit, std::string help,
            double min = -1e308, double max = 1e308, std::vector<std::string> choices = {}) {
  return KeySpec{std::move(path), kind, std::move(default_toml), std::move(unit), std::move(help), min, max,
                 std::move(choices)};
}
}  // namespace

const std::vector<KeySpec>& scenario_schema() {
  using K = KeyKind;
  static const std::vector<KeySpec> schema = {
      // [baffle]
      key("baffle.mesh", K::string, "", "", "Mesh file of the baffle (any format assimp reads), relative to the scenario file; when absent the preset is generated (sensor frame: exit aperture in z = 0, entrance at z = +L)"),
      key("baffle.preset", K::string, "\"vaned\"", "", "Baffle generator preset used when no mesh is given", -1e308, 1e308, {"tube", "vaned", "two-stage"}),
      key("baffle.units", K::string, "\"mm\"", "", "Units of the mesh file's coordinates", -1e308, 1e308, {"mm", "m"}),
      key("baffle.set", K::free_table, "{}", "", "Generator keys over the preset's defaults (as `stray baffle generate --set KEY=VALUE`; see `stray baffle generate --help`)"),
      // [materials]
      key("materials.assign", K::string_list, "[\"*=lambertian:0.04\"]", "", "Scatter model per part-name pattern, PATTERN=MODEL[:PARAMS], first match wins (absorber, mirror:R, lambertian:RHO, abg:A,B,G[,RHO])"),
      // [optics]
      key("optics.aperture_radius_mm", K::number, "28.0", "mm", "Optics clear aperture radius (the exit aperture of the baffle; 56 mm diameter in docs/model.md section 4)", 1e-3, 1e4),
      key("optics.focal_length_mm", K::number, "100.0", "mm", "Focal length of the ideal lens (the project's choice: the design paper gives none)", 1e-3, 1e5),
      key("optics.model", K::string, "\"ideal\"", "", "The lens behind the exit aperture: the ideal lens of focal_length_mm, or the traced prescription of lens_file (docs/model.md section 5)", -1e308, 1e308, {"ideal", "lens"}),
      key("optics.lens_file", K::string, "", "", "Lens prescription (TOML lens file or Zemax .zmx), relative to the scenario file; required with model = \"lens\""),
      key("optics.wavelength_nm", K::number, "550.0", "nm", "Wavelength of the traced lens (glass indices, Fresnel) or of the ideal lens's lens_scatter (roughness TIS, particle diffraction)", 200, 20000),
      key("optics.lens_scatter", K::string, "\"roughness:1,6+cl:300\"", "", "Lumped scatter of the ideal lens in its aperture plane (docs/model.md section 5.3): none, abg:A,B,G, table:FILE.csv (relative to the scenario file), roughness:SIGMA_NM[,SURFACES[,L[,S]]], cl:LEVEL[,SURFACES], or a sum joined by '+'. Default: six N-BK7 surfaces polished to 1 nm rms and one exposed surface at cleanliness level 300 (see assets/scenarios/starmapper.toml)"),
      key("optics.surface_scatter", K::string, "\"none\"", "", "With model = \"lens\": the scatter of every traced surface whose lens file states none (docs/model.md section 5.5), the lens_scatter grammar without SURFACES counts: none, roughness:SIGMA_NM[,1[,L[,S]]] (TIS with the surface's own index step), cl:LEVEL, abg:A,B,G, table:FILE.csv, or a sum joined by '+'"),
      key("optics.image_plane", K::string, "\"file\"", "", "Detector position with model = \"lens\": file (the lens file's last thickness), paraxial, best-focus, or a distance in mm behind the last vertex"),
      key("optics.detector_reflectance", K::number, "0.03", "", "Specular reflectance of the detector with model = \"lens\" (detector -> lens -> detector ghosts)", 0, 0.999),
      key("optics.lens_gap_mm", K::number, "1.0", "mm", "Gap from the exit plane z = 0 to the first lens surface", 0, 1e4),
      // [focal_plane]
      key("focal_plane.mask", K::string, "\"nslit\"", "", "Detector region on the focal plane: the N-slit, or the field rectangle", -1e308, 1e308, {"none", "nslit"}),
      key("focal_plane.field_x_deg", K::number, "3.0", "deg", "Full field across the slits (scan direction) of the rectangle with mask = \"none\"", 1e-3, 120),
      key("focal_plane.field_y_deg", K::number, "6.0", "deg", "Full field along the slits of the rectangle with mask = \"none\"", 1e-3, 120),
      key("focal_plane.slit_length_deg", K::number, "6.0", "deg", "N-slit straight slit angular length eta", 1e-3, 60),
      key("focal_plane.slit_spacing_deg", K::number, "3.0", "deg", "N-slit distance a between the straight slits", 1e-3, 60),
      key("focal_plane.slit_solid_angle_deg2", K::number, "0.54", "deg^2", "Sky solid angle B of the slit's transmitting area (sets the slit width)", 1e-6, 100),
      key("focal_plane.slit_width_deg", K::number, "", "deg", "N-slit width; overrides slit_solid_angle_deg2 when given", 1e-6, 10),
      // [pst]
      key("pst.angles_deg", K::string, "\"0:90:1\"", "deg", "Off-axis angles of the PST curve START:STOP:STEP (inclusive); the albedo spectrum is binned no wider than this step"),
      key("pst.azimuths_deg", K::number_list, "[0.0]", "deg", "Source azimuths psi about the boresight (one value: the curve is taken as axially symmetric)", -360, 360),
      key("pst.method", K::string, "\"adjoint\"", "", "PST estimator (adjoint: one set of backward paths gives every angle; adjoint-binned: the same with escape directions sampled through the entrance opening, the PST averaged over bins about each angle)", -1e308, 1e308, {"forward", "adjoint", "adjoint-binned"}),
      key("pst.bin_deg", K::number, "", "deg", "method = \"adjoint-binned\": full width of the off-axis bin about each angle (default: the smaller of 0.5 and the angle step)", 1e-3, 10),
      key("pst.bin_psi_deg", K::number, "", "deg", "method = \"adjoint-binned\": full width of the azimuth bin (default: 360, the whole ring, with an axially symmetric receiver; required with a non-round focal mask)", 1e-3, 360),
      key("pst.rays", K::integer, "500000", "", "Paths per receiver (adjoint) or per angle (forward); at most 1e10, as `stray pst --rays` (traced in chunks: memory stays flat, time grows linearly, Ctrl-C stops it)", 1, 1e10),
      key("pst.target_rel_err", K::number, "", "", fmt::format("Stop a PST curve once every angle's 1 sigma is at most this fraction of its PST (checked after each chunk of {} paths per angle; rays is then the most traced)", raytrace::kBlocksPerChunk * raytrace::kPathsPerBlock), 1e-6, 1),
      key("pst.max_order", K::integer, "6", "", "Maximum scatter order traced (the truncated power is reported)", 1, 100),
      key("pst.max_ghost_order", K::integer, "2", "", "Traced lens: reflections up to which direct light splits at Fresnel and detector reflections (ghosts in every path; 0: roulette only)", 0, 20),
      key("pst.exclusion_angle_deg", K::number, "", "deg", "Exclusion angle where the report quotes the PST; default: the generator's exclusion_angle_deg (required with a mesh file)", 0, 180),
      // [earth]
      key("earth.reflectance", K::string, "\"uniform\"", "", "Reflectance map source", -1e308, 1e308, {"uniform", "synthetic", "file"}),
      key("earth.grid_file", K::string, "", "", "TOMS level-3 text or headerless CSV lat/lon grid (with reflectance = \"file\"), relative to the scenario file"),
      key("earth.grid_percent", K::boolean, "false", "", "CSV grid values are percent (TOMS files are always percent)"),
      key("earth.uniform_reflectance", K::number, "0.30", "", "Lambertian reflectance with reflectance = \"uniform\"", 0, 1),
      key("earth.radius_km", K::number, "6378.3", "km", "Earth radius", 1, 1e5),
      key("earth.solar_w_m2", K::number, "830.36", "W/m^2", "Solar irradiance in the detector band at Earth (E_s = E_0 f_band / kappa)", 0, 1e5),
      key("earth.step_deg", K::number, "0.2", "deg", "Integration grid step on the visible cap", 0.01, 5),
      // [albedo]
      key("albedo.altitudes_km", K::string, "\"500:800:100\"", "km", "Altitudes H of the albedo cases START:STOP:STEP"),
      key("albedo.elevations_deg", K::string, "\"22.5:35:2.5\"", "deg", "Mounting elevations phi of the albedo cases START:STOP:STEP"),
      key("albedo.sun_deg", K::number_list, "[0.0, 20.0]", "deg", "Sun (theta_sun, Phi_sun) in the orbit frame of docs/model.md section 2", -360, 360),
      key("albedo.bin_deg", K::number, "0.25", "deg", "Off-axis bin width of the spectrum E_n(theta)", 0.01, 10),
      key("albedo.fov_deg", K::number, "90.0", "deg", "Only Earth cells within this half-angle of the boresight", 0.01, 180),
      key("albedo.requirement_w_m2", K::number, "1e-7", "W/m^2", "Earth-albedo stray irradiance requirement at the baffle exit", 0, 1e5),
      // [orbit]
      key("orbit.altitude_km", K::number, "500.0", "km", "Circular orbit altitude", 100, 1e6),
      key("orbit.inclination_deg", K::number, "97.4", "deg", "Orbit inclination", 0, 180),
      key("orbit.raan_deg", K::number, "0.0", "deg", "Right ascension of the ascending node", -360, 360),
      key("orbit.date", K::string, "\"2005-01-01\"", "", "UTC start date for the solar ephemeris and GMST (YYYY-MM-DD[THH:MM[:SS]])"),
      key("orbit.samples", K::integer, "96", "", "Time samples over one orbit period (at most 1e5, as `stray albedo orbit --samples`)", 2, 1e5),
      key("orbit.attitude", K::string, "\"orbital\"", "", "Sensor attitude: fixed in the local orbital frame, or spinning about the Sun direction", -1e308, 1e308, {"orbital", "sun-spin"}),
      key("orbit.elevation_deg", K::number, "30.0", "deg", "Boresight elevation above the local horizontal (attitude = orbital)", -90, 90),
      key("orbit.azimuth_deg", K::number, "0.0", "deg", "Boresight azimuth from the velocity towards the orbit normal (attitude = orbital)", -360, 360),
      key("orbit.spin_cone_deg", K::number, "90.0", "deg", "Angle between spin axis (Sun) and boresight (attitude = sun-spin)", 0, 180),
      key("orbit.spin_phases", K::integer, "12", "", "Boresight phases per time sample (attitude = sun-spin; mean and max reported)", 1, 3600),
      // [detector]
      key("detector.type", K::string, "\"pmt\"", "", "Detector model: photomultiplier behind the N-slit, or an imaging array", -1e308, 1e308, {"pmt", "array"}),
      key("detector.snr_threshold", K::number, "6.0", "", "Detection threshold on S/N", 1e-6, 1e6),
      key("detector.hv_cut_current_a", K::number, "1e-10", "A", "Stray cathode current above which the PMT high voltage is cut", 1e-30, 1),
      key("detector.pmt", K::free_table, "{}", "", "Photomultiplier keys (as `stray starmap snr --set KEY=VALUE`); aperture, focal length and slit follow [optics] and [focal_plane]"),
      key("detector.array", K::free_table, "{}", "", "Imaging array keys (as `stray detect --detector array --set KEY=VALUE`); the aperture follows [optics]"),
      // [outputs]
      key("outputs.plots", K::boolean, "true", "", "Write the PNG figures (and embed them in report.html)"),
      // [run]
      key("run.quick", K::boolean, "false", "", "Smoke-test run: few paths, 2 deg PST step, 1 deg Earth grid, 8 orbit samples (same as --quick)"),
      key("run.checkpoint_minutes", K::number, "10.0", "min", "Minutes between checkpoints when --checkpoint or --resume is given (0: after every chunk; --checkpoint-every overrides)", 0, 1e6),
  };
  return schema;
}

}  // namespace stray::study
