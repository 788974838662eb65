// Mesh import/export through assimp.
// Expected: writing a mesh and reading it back keeps the triangle count exactly and the bounding
// box to float precision (assimp stores coordinates as 32-bit floats: ≤ 1e-7 relative, so 1e-4 mm
// on a 250 mm baffle); OBJ and glTF (.gltf/.glb) keep every part name; STL and PLY hold one
// unnamed mesh (names are lost by the formats themselves); 3MF keeps one object per part but
// assimp renames them. Node transforms are applied on import; the declared unit scales to metres.
// Every bad input is an InputError whose message names the file.
#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>

#include <gtest/gtest.h>

#include "core/error.h"
#include "geometry/baffle_builder.h"
#include "geometry/mesh_checks.h"
#include "geometry/mesh_io.h"
#include "geometry/test_files.h"

namespace stray::geometry {
namespace {

using testing::scratch_dir;
using testing::write_text;

Mesh small_baffle() {
  return build_baffle(baffle_spec(BafflePreset::vaned, {{"segments", "16"}})).mesh;
}

struct FormatCase {
  const char* extension;
  enum { names, one_unnamed, count_only } keeps;
};

class RoundTrip : public ::testing::TestWithParam<FormatCase> {};

TEST_P(RoundTrip, KeepsTrianglesBoxAndParts) {
  const FormatCase fc = GetParam();
  const Mesh mesh = small_baffle();
  const auto path = (scratch_dir() / (std::string("baffle") + fc.extension)).string();
  export_mesh(mesh, path);
  const Mesh back = import_mesh(path);

  EXPECT_EQ(back.triangle_count(), mesh.triangle_count());
  const BoundingBox a = bounding_box(mesh), b = bounding_box(back);
  EXPECT_NEAR((a.min_m - b.min_m).norm(), 0.0, 1e-7);
  EXPECT_NEAR((a.max_m - b.max_m).norm(), 0.0, 1e-7);
  EXPECT_EQ(check_mesh(back).open_edges, 0u);

  switch (fc.keeps) {
    case FormatCase::names:
      ASSERT_EQ(back.parts.size(), mesh.parts.size());
      for (std::size_t i = 0; i < mesh.parts.size(); ++i) {
        EXPECT_EQ(back.parts[i].name, mesh.parts[i].name);
        EXPECT_EQ(back.parts[i].triangles.size(), mesh.parts[i].triangles.size());
      }
      break;
    case FormatCase::one_unnamed:
      EXPECT_EQ(back.parts.size(), 1u);
      break;
    case FormatCase::count_only:
      EXPECT_EQ(back.parts.size(), mesh.parts.size());
      break;
  }
}

INSTANTIATE_TEST_SUITE_P(Formats, RoundTrip,
                         ::testing::Values(FormatCase{".obj", FormatCase::names}, FormatCase{".gltf", FormatCase::names},
                                           FormatCase{".glb", FormatCase::names},
                                           FormatCase{".stl", FormatCase::one_unnamed},
                                           FormatCase{".ply", FormatCase::one_unnamed},
                                           FormatCase{".3mf", FormatCase::count_only}),
                         [](const auto& info) { return std::string(info.param.extension + 1); });

TEST(MeshIo, GltfIsSelfContained) {
  // The .gltf must not depend on a side file: its buffer is embedded, so renaming it is safe.
  const auto dir = scratch_dir();
  export_mesh(small_baffle(), (dir / "a.gltf").string());
  EXPECT_FALSE(std::filesystem::exists(dir / "a.bin"));
  std::filesystem::rename(dir / "a.gltf", dir / "b.gltf");
  EXPECT_EQ(import_mesh((dir / "b.gltf").string()).triangle_count(), small_baffle().triangle_count());
}

TEST(MeshIo, UnitsScaleToMetres) {
  // The same file read as mm and as m differs by exactly 1000 in every coordinate.
  const auto path = write_text(scratch_dir() / "tri.obj", "o plate\nv 0 0 0\nv 10 0 0\nv 0 20 5\nf 1 2 3\n");
  const BoundingBox mm = bounding_box(import_mesh(path, LengthUnit::mm));
  const BoundingBox m = bounding_box(import_mesh(path, LengthUnit::m));
  EXPECT_DOUBLE_EQ(mm.max_m.y(), 0.020);
  EXPECT_DOUBLE_EQ(m.max_m.y(), 20.0);
  EXPECT_DOUBLE_EQ(m.max_m.z(), 1000.0 * mm.max_m.z());
  // Writing in metres and reading in metres gives the same mesh back.
  const Mesh mesh = small_baffle();
  const auto out = (scratch_dir() / "m.obj").string();
  export_mesh(mesh, out, LengthUnit::m);
  EXPECT_NEAR((bounding_box(import_mesh(out, LengthUnit::m)).max_m - bounding_box(mesh).max_m).norm(), 0.0, 1e-7);
}

// A glTF file whose one triangle mesh is used by two nodes, translated by +5 and −5 mm along z.
std::string two_node_gltf(const std::filesystem::path& dir, const std::string& upper, const std::string& lower) {
  const float pos[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  const std::uint16_t idx[3] = {0, 1, 2};
  std::string bin(sizeof pos + sizeof idx + 2, '\0');
  std::memcpy(bin.data(), pos, sizeof pos);
  std::memcpy(bin.data() + sizeof pos, idx, sizeof idx);
  write_text(dir / "tri.bin", bin);
  std::string json = R"({
 "asset": {"version": "2.0"},
 "scene": 0, "scenes": [{"nodes": [0, 1]}],
 "nodes": [{"name": "UPPER", "mesh": 0, "translation": [0, 0, 5]},
           {"name": "LOWER", "mesh": 0, "translation": [0, 0, -5]}],
 "meshes": [{"name": "tri", "primitives": [{"attributes": {"POSITION": 0}, "indices": 1}]}],
 "buffers": [{"uri": "tri.bin", "byteLength": 44}],
 "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 36}, {"buffer": 0, "byteOffset": 36, "byteLength": 6}],
 "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3", "min": [0,0,0], "max": [1,1,0]},
               {"bufferView": 1, "componentType": 5123, "count": 3, "type": "SCALAR"}]
})";
  json.replace(json.find("UPPER"), 5, upper);
  json.replace(json.find("LOWER"), 5, lower);
  return write_text(dir / "tri.gltf", json);
}

TEST(MeshIo, NodeTransformsApplied) {
  // Two parts named after the nodes, at z = +5 mm and −5 mm.
  const Mesh mesh = import_mesh(two_node_gltf(scratch_dir(), "upper", "lower"));
  ASSERT_EQ(mesh.parts.size(), 2u);
  EXPECT_EQ(mesh.parts[0].name, "upper");
  EXPECT_EQ(mesh.parts[1].name, "lower");
  EXPECT_NEAR(mesh.parts[0].vertices_m[0].z(), 0.005, 1e-12);
  EXPECT_NEAR(mesh.parts[1].vertices_m[0].z(), -0.005, 1e-12);
}

TEST(MeshIo, SameNameMergesIntoOnePart) {
  // Both nodes called `vane`: one part holding both triangles, one at each height.
  const Mesh mesh = import_mesh(two_node_gltf(scratch_dir(), "vane", "vane"));
  ASSERT_EQ(mesh.parts.size(), 1u);
  EXPECT_EQ(mesh.parts[0].name, "vane");
  ASSERT_EQ(mesh.parts[0].triangles.size(), 2u);
  EXPECT_NEAR(mesh.parts[0].vertices_m[mesh.parts[0].triangles[1][0]].z(), -0.005, 1e-12);
}

TEST(MeshIo, UnnamedMeshGetsPartN) {
  // ASCII PLY has no names at all: the part is called part_1.
  const auto path = write_text(scratch_dir() / "tri.ply",
                               "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                               "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
  const Mesh mesh = import_mesh(path);
  ASSERT_EQ(mesh.parts.size(), 1u);
  EXPECT_EQ(mesh.parts[0].name, "part_1");
}

// A bad input must throw InputError naming the file and containing `reason`.
void expect_refused(const std::string& path, const std::string& reason) {
  try {
    import_mesh(path);
    ADD_FAILURE() << path << " was accepted";
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(path), std::string::npos) << msg;
    EXPECT_NE(msg.find(reason), std::string::npos) << msg;
  }
}

TEST(MeshIoErrors, BadInputsNameTheFile) {
  const auto dir = scratch_dir();
  expect_refused((dir / "missing.obj").string(), "no such file");
  expect_refused(write_text(dir / "empty.obj", ""), "empty");
  expect_refused(write_text(dir / "cut.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nv 0 0"), "line 5");
  expect_refused(write_text(dir / "cutface.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2"), "line 4");
  expect_refused(write_text(dir / "nan.obj", "v 0 0 0\nv 1 0 0\nv 0 nan 0\nf 1 2 3\n"), "vertex 3 is not finite");
  expect_refused(write_text(dir / "inf.obj", "v 0 0 0\nv 1 0 inf\nv 0 1 0\nf 1 2 3\n"), "vertex 2 is not finite");
  expect_refused(write_text(dir / "range.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 7\n"), "out of range");
  expect_refused(write_text(dir / "points.obj", "v 0 0 0\nv 1 0 0\np 1\n"), "no triangles");
  expect_refused(write_text(dir / "mesh.xyz", "hello\n"), "unknown mesh file extension");
  expect_refused(write_text(dir / "nan.ply",
                            "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                            "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 nan 0\n3 0 1 2\n"),
                 "not finite");
  // A binary file cut short: assimp's own message is passed on.
  export_mesh(small_baffle(), (dir / "whole.glb").string());
  std::ifstream in(dir / "whole.glb", std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  expect_refused(write_text(dir / "cut.glb", bytes.substr(0, bytes.size() / 3)), "cannot read mesh");
}

TEST(MeshIoErrors, ExportRefusesUnknownExtension) {
  const auto path = (scratch_dir() / "mesh.xyz").string();
  try {
    export_mesh(small_baffle(), path);
    ADD_FAILURE() << "accepted .xyz";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos);
  }
  EXPECT_FALSE(std::filesystem::exists(path));
}

}  // namespace
}  // namespace stray::geometry
