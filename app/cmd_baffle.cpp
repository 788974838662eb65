// stray baffle generate | inspect (docs/cli.md "stray baffle").
#include <cmath>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "app/command_registry.h"
#include "core/error.h"
#include "core/log.h"
#include "core/output_file.h"
#include "core/units.h"
#include "geometry/baffle_builder.h"
#include "geometry/mesh_checks.h"
#include "geometry/mesh_io.h"

namespace stray::app {
namespace {

using geometry::BaffleDesign;
using geometry::LengthUnit;

struct GenerateOptions {
  std::string preset;
  std::vector<std::string> settings;
  std::string out;
  std::string units = "mm";
  bool json = false;
};

struct InspectOptions {
  std::string file;
  std::string units = "mm";
  bool json = false;
};

std::string keys_help() {
  std::string text = "Generator keys (--set KEY=VALUE; lengths in mm, angles in degrees):\n";
  for (const auto& k : geometry::baffle_keys())
    text += fmt::format("  {:<22} [{}] default {}\n      {} (presets: {})\n", k.name, k.unit, k.default_value, k.help,
                        k.presets);
  text += "Sensor frame: boresight +z, exit aperture = disk of radius exit_radius_mm in z = 0,\n"
          "baffle from z = 0 to z = length_mm (entrance at the top).";
  return text;
}

double mm(double m) { return m * kMToMm; }

nlohmann::json stops_json(const BaffleDesign& d) {
  nlohmann::json stops = nlohmann::json::array();
  for (const auto& s : d.stops)
    stops.push_back({{"name", s.name}, {"z_mm", mm(s.z_m)}, {"aperture_radius_mm", mm(s.radius_m)},
                     {"field_envelope_mm", mm(geometry::field_envelope_radius(d.rules, s.z_m))}});
  return stops;
}

void run_generate(const GenerateOptions& o) {
  const auto preset = geometry::parse_baffle_preset(o.preset);
  const LengthUnit unit = geometry::parse_length_unit(o.units, "--units");
  std::vector<std::pair<std::string, std::string>> settings;
  for (const auto& s : o.settings) settings.push_back(geometry::split_setting(s));
  const geometry::BaffleSpec spec = geometry::baffle_spec(preset, settings);

  // Refuse an unwritable format before building anything.
  std::string ext = std::filesystem::path(o.out).extension().string();
  for (auto& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  const auto writable = geometry::export_extensions();
  if (std::find(writable.begin(), writable.end(), ext) == writable.end())
    throw_input_error("--out {}: cannot write mesh format '{}' (writable: {})", o.out, ext, fmt::join(writable, " "));

  const BaffleDesign d = geometry::build_baffle(spec);
  const geometry::MeshReport report = geometry::check_mesh(d.mesh);
  commit_file_atomically(o.out, [&](const std::string& tmp) { geometry::export_mesh(d.mesh, tmp, unit); });

  const bool vaned = preset != geometry::BafflePreset::tube;
  // Direct cut-off: beyond it no straight ray through every aperture reaches the exit disk (in the
  // meridional plane a ray passes stop j and the exit only while tan θ < (r_j + a) / z_j).
  double cutoff_rad = kPi / 2;
  for (const auto& s : d.stops)
    cutoff_rad = std::min(cutoff_rad, std::atan((s.radius_m + spec.exit_radius_m) / s.z_m));
  const double direct_cutoff_deg = rad_to_deg(cutoff_rad);
  if (vaned && cutoff_rad > spec.exclusion_angle_rad)
    log_warn("exclusion angle {:.3f} deg is below the direct cut-off {:.3f} deg: sources in between reach the exit "
             "aperture directly", rad_to_deg(spec.exclusion_angle_rad), direct_cutoff_deg);
  log_info("baffle {}: {} parts, {} triangles, written to {} ({})", geometry::preset_name(preset), d.mesh.parts.size(),
           report.triangles, o.out, o.units);
  if (o.json) {
    nlohmann::json j;
    j["file"] = o.out;
    j["preset"] = geometry::preset_name(preset);
    j["units"] = o.units;
    j["triangles"] = report.triangles;
    j["parts"] = nlohmann::json::array();
    for (const auto& p : report.parts) j["parts"].push_back({{"name", p.name}, {"triangles", p.triangles}});
    j["length_mm"] = mm(spec.length_m);
    j["radius_mm"] = mm(spec.radius_m);
    j["wall_mm"] = mm(spec.wall_m);
    j["segments"] = spec.segments;
    if (vaned) {
      j["exit_radius_mm"] = mm(spec.exit_radius_m);
      j["entrance_radius_mm"] = mm(d.entrance_radius_m);
      j["field_half_angle_deg"] = rad_to_deg(spec.field_half_angle_rad);
      j["exclusion_angle_deg"] = rad_to_deg(spec.exclusion_angle_rad);
      j["direct_cutoff_deg"] = direct_cutoff_deg;
      j["stops"] = stops_json(d);
    }
    fmt::print("{}\n", j.dump(2));
    return;
  }
  fmt::print("baffle {} -> {} ({} parts, {} triangles, units {})\n", geometry::preset_name(preset), o.out,
             d.mesh.parts.size(), report.triangles, o.units);
  fmt::print("length_mm {:.3f}  radius_mm {:.3f}  wall_mm {:.3f}\n", mm(spec.length_m), mm(spec.radius_m), mm(spec.wall_m));
  if (vaned) {
    fmt::print("exit_radius_mm {:.3f}  field_half_angle_deg {:.3f}  exclusion_angle_deg {:.3f}  direct_cutoff_deg {:.3f}\n",
               mm(spec.exit_radius_m), rad_to_deg(spec.field_half_angle_rad), rad_to_deg(spec.exclusion_angle_rad),
               direct_cutoff_deg);
    fmt::print("{:<14} {:>10} {:>20} {:>19}\n", "stop", "z_mm", "aperture_radius_mm", "field_envelope_mm");
    for (const auto& s : d.stops)
      fmt::print("{:<14} {:>10.3f} {:>20.3f} {:>19.3f}\n", s.name, mm(s.z_m), mm(s.radius_m),
                 mm(geometry::field_envelope_radius(d.rules, s.z_m)));
  }
}

void run_inspect(const InspectOptions& o) {
  const LengthUnit unit = geometry::parse_length_unit(o.units, "--units");
  const geometry::Mesh mesh = geometry::import_mesh(o.file, unit);
  const geometry::MeshReport r = geometry::check_mesh(mesh);
  const Eigen::Vector3d lo = r.bbox.min_m * kMToMm, hi = r.bbox.max_m * kMToMm;
  if (o.json) {
    nlohmann::json j;
    j["file"] = o.file;
    j["units"] = o.units;
    j["triangles"] = r.triangles;
    j["vertices"] = r.vertices;
    j["welded_vertices"] = r.welded_vertices;
    j["parts"] = nlohmann::json::array();
    for (const auto& p : r.parts)
      j["parts"].push_back({{"name", p.name}, {"triangles", p.triangles}, {"vertices", p.vertices},
                            {"degenerate_triangles", p.degenerate_triangles}});
    j["bbox_mm"] = {lo.x(), lo.y(), lo.z(), hi.x(), hi.y(), hi.z()};
    j["size_mm"] = {hi.x() - lo.x(), hi.y() - lo.y(), hi.z() - lo.z()};
    j["open_edges"] = r.open_edges;
    j["nonmanifold_edges"] = r.nonmanifold_edges;
    j["degenerate_triangles"] = r.degenerate_triangles;
    fmt::print("{}\n", j.dump(2));
    return;
  }
  fmt::print("{} (read as {}): {} triangles, {} vertices ({} distinct positions), {} parts\n", o.file, o.units,
             r.triangles, r.vertices, r.welded_vertices, r.parts.size());
  fmt::print("{:<20} {:>10} {:>10} {:>12}\n", "part", "triangles", "vertices", "degenerate");
  for (const auto& p : r.parts)
    fmt::print("{:<20} {:>10} {:>10} {:>12}\n", p.name, p.triangles, p.vertices, p.degenerate_triangles);
  fmt::print("bbox_mm     x [{:.4f}, {:.4f}]  y [{:.4f}, {:.4f}]  z [{:.4f}, {:.4f}]\n", lo.x(), hi.x(), lo.y(), hi.y(),
             lo.z(), hi.z());
  fmt::print("open_edges {}  nonmanifold_edges {}  degenerate_triangles {}\n", r.open_edges, r.nonmanifold_edges,
             r.degenerate_triangles);
}

void add_baffle_command(CLI::App& parent, const GlobalOptions& /*global*/) {
  auto* baffle = parent.add_subcommand("baffle", "Generate and inspect baffle meshes");
  baffle->require_subcommand(1);

  auto g = std::make_shared<GenerateOptions>();
  auto* gen = baffle->add_subcommand("generate", "Build a parametric baffle and write it (format by extension)");
  gen->add_option("--preset", g->preset, "tube | vaned | two-stage")->required()->check(CLI::IsMember({"tube", "vaned", "two-stage"}));
  gen->add_option("--set", g->settings, "KEY=VALUE generator setting (repeatable; keys below)");
  gen->add_option("--out", g->out, "Output mesh: .obj .stl .ply .gltf .glb .3mf")->required();
  gen->add_option("--units", g->units, "Unit of the written coordinates: mm or m")->capture_default_str()
      ->check(CLI::IsMember({"mm", "m"}));
  gen->add_flag("--json", g->json, "Print one JSON object (parts, stops) on stdout");
  gen->footer(keys_help());
  gen->callback([g] { run_generate(*g); });

  auto i = std::make_shared<InspectOptions>();
  auto* ins = baffle->add_subcommand("inspect", "Read a mesh and report parts, bounding box and mesh checks");
  ins->add_option("FILE", i->file, "Mesh file (any format assimp reads)")->required();
  ins->add_option("--units", i->units, "Unit of the file's coordinates: mm or m")->capture_default_str()
      ->check(CLI::IsMember({"mm", "m"}));
  ins->add_flag("--json", i->json, "Print one JSON object on stdout");
  ins->callback([i] { run_inspect(*i); });
}

const CommandRegistration reg{"baffle", 10, &add_baffle_command};

}  // namespace
}  // namespace stray::app
