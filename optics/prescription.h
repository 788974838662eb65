#pragma once
// A lens prescription (docs/model.md §5 "A lens prescription"): surfaces in order from the object side,
// the object at infinity, the last surface's thickness running to the image plane. SI inside.
//   Sag: z(r) = c r² / (1 + √(1 − (1 + k) c² r²)) + Σ_i a_i r^(2i+2)   (the a_i of an even asphere).
// After a mirror the light runs towards −z: thicknesses are negative (the Zemax convention).
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "optics/glass_catalog.h"

namespace stray::optics {

enum class MaterialKind { air, mirror, glass };

// The medium after a surface: air, a reflecting surface (the medium stays the one before it), or
// a glass (catalogue or model).
struct Material {
  MaterialKind kind = MaterialKind::air;
  Glass glass;  // kind == glass only

  static Material air() { return {}; }
  static Material mirror() { return {MaterialKind::mirror, {}}; }
  static Material of(Glass glass) { return {MaterialKind::glass, std::move(glass)}; }
  // "air", "mirror" or the glass's name.
  std::string name() const;
};

// Resolve a material name: "air", "mirror", "model:ND,VD" (a model glass), or a catalogue name or
// alias. InputError naming the material (with the nearest names for an unknown glass).
Material material_from_name(std::string_view name, const GlassCatalog& catalog);

struct Surface {
  double curvature_per_m = 0.0;  // c = 1/R; 0 for a plane
  double conic = 0.0;            // k: 0 sphere, −1 paraboloid
  // Even-asphere terms: aspheric[i] multiplies r^(2i+2) [m^(−2i−1)] (Zemax EVENASPH PARM i+1).
  std::vector<double> aspheric;
  double thickness_m = 0.0;      // to the next surface (the last: to the image plane)
  Material material;             // the medium after the surface
  std::optional<double> semi_diameter_m;      // the clear aperture; unknown when a file gives none
  std::optional<double> coating_reflectance;  // an AR coating's reflectance; none: uncoated Fresnel
  bool is_stop = false;
  // The surface's scatter model as the lens file states it (raytrace/surface_scatter.h parses it):
  // a sum of lens-scatter terms joined by '+' (roughness:SIGMA_NM, cl:LEVEL, abg:A,B,G,
  // table:FILE.csv); empty: none stated (a run-wide default may apply).
  std::string scatter;
  std::string scatter_context;  // where it was stated, for errors ("lens.toml:12: surface 1 scatter")

  // Sag z(r) [m]; NaN beyond the conic's domain (1 − (1 + k) c² r² < 0).
  double sag_m(double r_m) const;
  // dz/dr; NaN beyond the domain.
  double sag_slope(double r_m) const;
  // The curvature the paraxial trace sees: c + 2 a_0.
  double paraxial_curvature_per_m() const { return curvature_per_m + 2.0 * (aspheric.empty() ? 0.0 : aspheric[0]); }
};

struct Prescription {
  std::string name;
  std::string source;                       // the file it was read from
  std::vector<double> wavelengths_m{550e-9};
  std::size_t primary_wavelength = 0;       // index into wavelengths_m
  bool wavelengths_given = false;           // false: the file names none (550 nm assumed)
  std::vector<Surface> surfaces;
  // The aperture as the file states it (at most one is set); neither: the stop's semi-diameter.
  std::optional<double> entrance_pupil_diameter_m;
  std::optional<double> image_f_number;     // image-space F/# = EFL / EPD (object at infinity)
  // The largest field angle the file states (a .zmx's angle fields, FTYP type 0: max √(XFLN² + YFLN²)
  // over the fields in use); none when it states none or only the axis.
  std::optional<double> max_field_angle_rad;

  double primary_wavelength_m() const { return wavelengths_m.at(primary_wavelength); }
  // The surface marked as the stop, else the first surface.
  std::size_t stop_index() const;
  // Refractive index of the medium the light travels in before / after surface i (physical, > 0;
  // after a mirror the medium before it). Object space is air.
  double index_before(std::size_t i, double wavelength_m) const;
  double index_after(std::size_t i, double wavelength_m) const;
  // +1 while the light runs towards +z after surface i, −1 after an odd number of mirrors.
  int direction_after(std::size_t i) const;
  // z of surface i's vertex from the first vertex, and of the image plane.
  double vertex_z_m(std::size_t i) const;
  double image_plane_z_m() const { return vertex_z_m(surfaces.size()); }
  bool has_mirror() const;

  // Internal consistency the readers guarantee (InputError naming `source` otherwise): at least one
  // surface, finite numbers, positive semi-diameters, at most one stop, wavelengths in range.
  void validate() const;
};

}  // namespace stray::optics
