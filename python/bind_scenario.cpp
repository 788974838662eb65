// stray.Scenario (study/scenario.h) and stray.Baffle (geometry: the parametric builder and the
// mesh importer/exporter).
#include <algorithm>
#include <string>
#include <utility>
#include <vector>

#include <fmt/format.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include "core/units.h"
#include "geometry/baffle_builder.h"
#include "geometry/mesh.h"
#include "geometry/mesh_io.h"
#include "python/baffle.h"
#include "python/bindings.h"
#include "study/scenario.h"

namespace stray::python {

void bind_scenario(py::module_& m) {
  py::class_<study::Scenario>(m, "Scenario",
                              "A checked scenario (TOML; every key with unit and default: `stray run --print-defaults`, "
                              "or stray.scenario_reference()). Every function taking scenario= accepts one, a path, a "
                              "dict or None (the built-in default).")
      .def(py::init([](const py::object& source) { return scenario_arg(source); }), py::arg("source") = py::none(),
           "Scenario(source=None): None → the built-in default (= assets/scenarios/starmapper.toml); a path → that "
           "file; a dict → the default with its keys over it, e.g. {'pst': {'rays': 2000, 'angles_deg': '0:90:2'}, "
           "'baffle': {'preset': 'tube', 'set': {'length_mm': 100.0}}} (each key as `stray run --set KEY=VALUE`).")
      .def_static("load", &study::Scenario::load, py::arg("path"), "Load and check a scenario file (InputError naming FILE:LINE and key).")
      .def_static("defaults", [] { return study::Scenario::from_command_line("", {}); }, "The built-in default scenario.")
      .def(
          "set",
          [](study::Scenario& s, const std::string& key, const py::object& value) { s.set(key, toml_value(value)); },
          py::arg("key"), py::arg("value"),
          "Set one key ('pst.rays', 'baffle.set', …) to a Python value, checked like `stray run --set KEY=VALUE`; the "
          "value in the key's unit (its name says it: *_deg degrees, *_mm millimetres, *_km kilometres, *_w_m2 W/m²).")
      .def(
          "update",
          [](study::Scenario& s, const py::dict& d) {
            for (const auto& [key, value] : scenario_settings(d)) s.set(key, value);
          },
          py::arg("keys"), "Set every key of a dict ({'pst': {'rays': 2000}} or {'pst.rays': 2000}) as Scenario.set.")
      .def("to_toml", &study::Scenario::to_toml, "The keys given as a TOML document that loads back to this scenario.")
      .def("to_dict", [](const study::Scenario& s) { return to_python(s.to_json()); },
           "Every key and value (defaults included) as summary.json's 'scenario'.")
      .def_property_readonly("file", [](const study::Scenario& s) { return s.file().string(); },
                             "The scenario file ('' for the default or a dict); relative paths resolve against its folder.")
      .def("__repr__", [](const study::Scenario& s) {
        return "stray.Scenario(" + (s.file().empty() ? std::string("built-in default") : s.file().string()) + ")";
      });
  m.def("scenario_reference", &study::scenario_reference,
        "Every scenario key with its unit, default and meaning, as a commented TOML document (`stray run --print-defaults`).");

  py::class_<Baffle>(m, "Baffle", "A baffle mesh of named parts (sensor frame: boresight +z, exit aperture in z = 0).")
      .def_property_readonly("parts", [](const Baffle& b) {
        std::vector<std::string> names;
        for (const auto& p : b.mesh.parts) names.push_back(p.name);
        return names;
      }, "Part names, in order (material rules match them).")
      .def_property_readonly("triangles", [](const Baffle& b) { return b.mesh.triangle_count(); }, "Number of triangles.")
      .def_property_readonly("source", [](const Baffle& b) { return b.source; }, "'generated PRESET' or the mesh file.")
      .def_property_readonly("bbox_mm", [](const Baffle& b) {
        double lo[3] = {1e308, 1e308, 1e308}, hi[3] = {-1e308, -1e308, -1e308};
        for (const auto& p : b.mesh.parts)
          for (const auto& v : p.vertices_m)
            for (int i = 0; i < 3; ++i) lo[i] = std::min(lo[i], v[i] * kMToMm), hi[i] = std::max(hi[i], v[i] * kMToMm);
        return std::make_pair(std::vector<double>(lo, lo + 3), std::vector<double>(hi, hi + 3));
      }, "Bounding box ((x, y, z) low, (x, y, z) high) in mm.")
      .def(
          "export", [](const Baffle& b, const std::filesystem::path& path, const std::string& units) {
            geometry::export_mesh(b.mesh, path.string(), geometry::parse_length_unit(units, "units"));
          },
          py::arg("path"), py::arg("units") = "mm", "Write the mesh (format by extension, as `stray baffle generate --out`), lengths in units 'mm' or 'm'.")
      .def("__repr__", [](const Baffle& b) {
        return fmt::format("stray.Baffle({}, {} parts, {} triangles)", b.source, b.mesh.parts.size(), b.mesh.triangle_count());
      });

  m.def(
      "generate_baffle",
      [](const std::string& preset, const py::dict& settings) {
        std::vector<std::pair<std::string, std::string>> pairs;
        for (const auto& [k, v] : settings)
          pairs.emplace_back(py::str(k).cast<std::string>(),
                             py::isinstance<py::str>(v) ? v.cast<std::string>() : toml_value(v));
        const geometry::BafflePreset p = geometry::parse_baffle_preset(preset);
        const geometry::BaffleDesign d = geometry::build_baffle(geometry::baffle_spec(p, pairs));
        return Baffle{d.mesh, std::string("generated ") + geometry::preset_name(p)};
      },
      py::arg("preset") = "vaned", py::arg("settings") = py::dict(),
      "The parametric baffle (`stray baffle generate --preset PRESET --set KEY=VALUE`): preset 'tube', 'vaned' or "
      "'two-stage'; settings {key: value} in each key's unit (length_mm, radius_mm, field_x_deg, vanes, …; "
      "`stray baffle generate --help`).");
  m.def(
      "import_baffle",
      [](const std::filesystem::path& path, const std::string& units) {
        return Baffle{geometry::import_mesh(path.string(), geometry::parse_length_unit(units, "units")), path.string()};
      },
      py::arg("path"), py::arg("units") = "mm", "A baffle mesh file (any format assimp reads), lengths in units 'mm' or 'm'.");
}

}  // namespace stray::python
