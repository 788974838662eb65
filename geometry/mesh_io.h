#pragma once
// Mesh files in and out through assimp.
//
// Import: any format assimp reads (OBJ, STL, PLY, glTF/GLB, 3MF, ...), triangulated, identical
// vertices joined, every node transform applied (the node graph is walked, so instanced meshes
// appear once per instance). Part names: the node name (when the mesh hangs below the root), else
// the mesh name, else the material name (assimp's placeholder "DefaultMaterial" does not count),
// else `part_N` (N = 1, 2, ... in file order). Meshes of the same name merge into one Part.
// Point and line primitives are dropped. Coordinates are read in the declared unit (mm or m) and
// stored in metres.
//
// Export: by extension, one aiMesh per part under a node of the same name, in the declared unit:
//   .obj  Wavefront OBJ without .mtl   keeps part names (`o` groups)
//   .gltf glTF 2 text, buffer embedded keeps part names (nodes and meshes)
//   .glb  glTF 2 binary                keeps part names
//   .ply  Stanford PLY (ASCII)         one unnamed mesh: triangles, bbox kept, names lost
//   .stl  STL (ASCII)                  one unnamed solid: triangles, bbox kept, names lost
//   .3mf  3MF                          keeps triangles and bbox (names: see mesh_io_test)
// Every user-caused failure throws stray::InputError whose message starts with the file name.
#include <array>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "geometry/mesh.h"

namespace stray::geometry {

enum class LengthUnit { mm, m };

// "mm" or "m"; anything else throws InputError naming `what` (e.g. "--units").
LengthUnit parse_length_unit(const std::string& text, const std::string& what);
double metres_per_unit(LengthUnit unit);
const char* unit_name(LengthUnit unit);

// Size limits of an imported baffle (sensor frame, after the unit conversion). A star-sensor
// baffle spans millimetres to metres: a mesh smaller than kMinMeshSize_m across is almost surely
// in metres read as mm, and a coordinate beyond kMaxCoordinate_m from the origin is either in mm
// read as m (a 100 mm baffle read as metres reaches 100 m) or corrupt (Embree traces in float: at
// 50 m its spacing is ~4 µm, still below any vane thickness; at 1e30 the geometry is meaningless).
inline constexpr double kMinMeshSize_m = 1e-3;   // bounding-box diagonal
inline constexpr double kMaxCoordinate_m = 50.0;

// Read a mesh file. Throws InputError (file named) for a missing or empty file, an extension
// assimp cannot read, a malformed or truncated file (assimp's message included), no triangles,
// a NaN/Inf coordinate (vertex index and part named), a triangle index out of range, or a size
// outside the limits above (the message suggests the other --units), or more triangles than
// max_triangles() allows (geometry/input_limits.h: checked from the header or a streaming count
// before assimp reads the file; the message names --max-triangles). Inverted normals and
// non-manifold edges are accepted: the tracer treats every surface as two-sided (it orients the
// normal against the incoming ray), and a vane welded to a wall is legitimately non-manifold;
// `stray baffle inspect` reports open and non-manifold edge counts.
Mesh import_mesh(const std::string& path, LengthUnit unit = LengthUnit::mm);

// The extension of `path`, with the dot, lower case ("" when none).
std::string lower_extension(const std::string& path);
// Whether `path` names a glTF 2.0 file (.glb or .gltf, any case): what export_scene writes.
bool is_gltf_path(const std::string& path);

// Extensions export_mesh accepts (with the dot, lower case).
std::vector<std::string> export_extensions();

// Write a mesh by the extension of `path` (see the table above), in `unit`. Throws InputError
// naming the file for an unknown extension, an empty mesh or a failed write. `path` is written
// directly: callers wrap this in core/output_file.h commit_file_atomically for the final output.
void export_mesh(const Mesh& mesh, const std::string& path, LengthUnit unit = LengthUnit::mm);

// Line segments of one colour (linear RGBA, 0…1), exported as one line-primitive mesh.
struct LineSet {
  std::string name;
  std::array<double, 4> rgba{1.0, 1.0, 1.0, 1.0};
  std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> segments_m;
};

// A glTF 2.0 scene (`path` .glb or .gltf, else InputError): the mesh's parts, part i with colour
// part_rgba[i] (alpha < 1: blended, semi-transparent), then one line mesh per non-empty LineSet,
// each under a node of its name, in `unit`. Written directly, as export_mesh.
void export_scene(const Mesh& mesh, const std::vector<std::array<double, 4>>& part_rgba, std::span<const LineSet> lines,
                  const std::string& path, LengthUnit unit = LengthUnit::mm);

}  // namespace stray::geometry
