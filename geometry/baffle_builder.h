#pragma once
// The parametric baffle builder: closed solids of revolution with real thickness, every part named.
//
// SENSOR FRAME CONVENTION (raytrace/ relies on it, keep it exactly): boresight is +z; the exit
// aperture (the optics' clear aperture, the receiver) is the disk of radius exit_radius centred on
// the axis in the plane z = 0; the baffle extends from z = 0 to z = +length, the entrance at the
// top; light comes in travelling towards −z. Vertices in metres.
//
// Presets
//  tube       one part `tube`: an open hollow cylinder, inner radius `radius`, wall `wall`,
//             z ∈ [0, length].
//  vaned      `tube` + `entrance_lip` (a knife-edge annular plate whose top face is the entrance
//             plane z = length, aperture = field envelope at the entrance + clearance) +
//             `vane_1` … `vane_N` (knife-edge annular plates, vane_1 nearest the entrance), placed
//             by the classic construction (vane_placement.h) or evenly for a given count.
//  two-stage  a wider front stage ahead of the main tube: `tube` (main, inner radius `radius`,
//             z ∈ [0, length − front_length]), `stage_step` (the annular plate closing the front
//             stage at its bottom, its hole as wide as the main tube), `front_tube` (inner radius
//             `front_radius`), `entrance_lip` on the front tube, and vanes in both stages placed by
//             one construction: `front_vane_k` in the front stage, `vane_k` in the main tube.
//             The wide front stage keeps the entrance-lip and front-wall glints far from the axis;
//             the step is a large baffle stop that hides the whole front wall from the exit
//             aperture below a line, so the front stage needs few vanes.
// Knife-edge vane profile in (r, z): the edge at the aperture radius on the top face (facing the
// entrance; rounded with `tip_radius_mm`, 25 µm by default, and with an optional cylindrical land
// `tip_land_mm` below it, the innermost point staying at the aperture radius), a bevel at
// `bevel_angle` from the vane plane facing the exit aperture
// (so no directly lit surface but the edge faces the optics), the root embedded half a wall into
// the tube wall (no crack for light at the root). Surfaces of revolution are N-gons
// (N = `segments`) whose facets are tangent to the nominal circles (vertices at r / cos(π/N)):
// an aperture is never narrower than its nominal radius, and the tube's inner facet centred at
// azimuth 2π(k + ½)/N is the plane at distance `radius` from the axis.
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "geometry/mesh.h"
#include "geometry/vane_placement.h"

namespace stray::geometry {

enum class BafflePreset { tube, vaned, two_stage };

// "tube", "vaned" or "two-stage"; anything else throws InputError naming --preset.
BafflePreset parse_baffle_preset(const std::string& text);
const char* preset_name(BafflePreset preset);

// One generator key: `--set name=VALUE`, for the presets listed, with its unit and default.
struct BaffleKeyInfo {
  std::string name;
  std::string unit;           // "mm", "deg", "count", "" ...
  std::string default_value;  // as printed by --help (formatted from the defaults)
  std::string help;
  std::string presets;        // "tube vaned two-stage"
};
const std::vector<BaffleKeyInfo>& baffle_keys();
// A whole-number key (vanes, segments): a design optimiser enumerates it instead of rounding.
bool baffle_key_is_integer(const std::string& key);

// All parameters in SI (m, rad). Defaults are the starmapper's (see baffle_defaults.md/README).
struct BaffleSpec {
  BafflePreset preset = BafflePreset::vaned;
  double radius_m = 0.0, length_m = 0.0, wall_m = 0.0;
  int segments = 0;
  bool auto_vanes = true;
  int vane_count = 0;                 // when !auto_vanes
  std::optional<double> vane_aperture_m;  // fixed vane aperture radius; else envelope + clearance
  std::optional<double> entrance_radius_m;  // fixed entrance-lip aperture; else envelope + clearance
  double vane_thickness_m = 0.0, bevel_angle_rad = 0.0, tip_clearance_m = 0.0, min_gap_m = 0.0;
  double tip_radius_m = 0.0;  // radius of the knife edges' rounded corners (0: sharp)
  double tip_land_m = 0.0;    // height of the cylindrical land at each knife edge (0: none)
  double exit_radius_m = 0.0;
  double field_x_rad = 0.0, field_y_rad = 0.0, field_margin_rad = 0.0;
  double field_half_angle_rad = 0.0;  // explicit, or half-diagonal of the field + margin
  double exclusion_angle_rad = 0.0;
  double front_radius_m = 0.0, front_length_m = 0.0;  // two-stage
};

// Half-diagonal of a rectangular field fx × fy (full angles): atan(√(tan²(fx/2) + tan²(fy/2))).
double field_half_diagonal_rad(double field_x_rad, double field_y_rad);

// Parse `--set KEY=VALUE` settings over the preset's defaults. Throws InputError naming the key
// for an unknown key, a key the preset does not use, a malformed or out-of-range value.
BaffleSpec baffle_spec(BafflePreset preset, const std::vector<std::pair<std::string, std::string>>& settings);
// The value of a numeric key in a spec, in the key's unit (mm, deg, count); none for a key left
// `auto` (vanes, vane_aperture_mm, entrance_radius_mm) or unknown.
std::optional<double> baffle_key_value(const BaffleSpec& spec, const std::string& key);
// Split "KEY=VALUE" (InputError naming --set when there is no '=').
std::pair<std::string, std::string> split_setting(const std::string& text);

struct BaffleDesign {
  BaffleSpec spec;
  Mesh mesh;
  std::vector<Stop> stops;  // every aperture edge: entrance lip, step, vanes (front to back)
  std::vector<WallSection> walls;
  VaneRules rules;
  double entrance_radius_m = 0.0;  // entrance aperture (the lip, or the tube for `tube`)
};

// Build the mesh; throws InputError naming the key when the geometry is impossible (envelope
// beyond the wall, construction not closing, ...).
BaffleDesign build_baffle(const BaffleSpec& spec);

}  // namespace stray::geometry
