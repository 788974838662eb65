// export_scene (geometry/mesh_io.h, `stray paths`): a glTF 2.0 scene re-read with assimp has one
// triangle mesh per part with its name and colour (alpha kept), and one line mesh per line set
// with every segment; other extensions are refused.
#include <filesystem>

#include <assimp/Importer.hpp>
#include <assimp/material.h>
#include <assimp/scene.h>
#include <gtest/gtest.h>

#include "core/error.h"
#include "geometry/baffle_builder.h"
#include "geometry/mesh_io.h"
#include "geometry/test_files.h"

namespace stray::geometry {
namespace {

TEST(SceneExport, PartsAndLineSetsComeBackFromGltf) {
  const Mesh mesh = build_baffle(baffle_spec(BafflePreset::tube, {})).mesh;
  std::vector<std::array<double, 4>> rgba(mesh.parts.size(), {0.5, 0.5, 0.5, 0.25});
  std::vector<LineSet> lines(2);
  lines[0].name = "order_1";
  lines[0].rgba = {1.0, 0.5, 0.0, 1.0};
  lines[0].segments_m = {{Eigen::Vector3d(0, 0, 0.3), Eigen::Vector3d(0.01, 0, 0.2)},
                         {Eigen::Vector3d(0.01, 0, 0.2), Eigen::Vector3d(0, 0.005, 0)}};
  lines[1].name = "order_2";
  lines[1].segments_m = {{Eigen::Vector3d(0, 0, 0.3), Eigen::Vector3d(0.02, 0, 0.1)}};
  for (const char* ext : {".glb", ".gltf"}) {
    const auto file = testing::scratch_dir() / (std::string("s") + ext);
    export_scene(mesh, rgba, lines, file.string(), LengthUnit::mm);
    Assimp::Importer importer;
    const aiScene* s = importer.ReadFile(file.string(), 0);
    ASSERT_NE(s, nullptr) << importer.GetErrorString();
    ASSERT_EQ(s->mNumMeshes, mesh.parts.size() + 2);
    std::size_t triangles = 0, line_meshes = 0, segments = 0;
    for (unsigned i = 0; i < s->mNumMeshes; ++i) {
      const aiMesh* m = s->mMeshes[i];
      if (m->mPrimitiveTypes == aiPrimitiveType_LINE) {
        ++line_meshes;
        segments += m->mNumFaces;
        const std::string name = m->mName.C_Str();
        EXPECT_TRUE(name == "order_1" || name == "order_2") << name;
        if (name == "order_1") {
          // In mm: the second segment ends at (0, 5, 0) mm.
          const aiFace& f = m->mFaces[1];
          EXPECT_NEAR(m->mVertices[f.mIndices[1]].y, 5.0, 1e-4);
        }
      } else {
        ASSERT_EQ(m->mPrimitiveTypes, aiPrimitiveType_TRIANGLE);
        triangles += m->mNumFaces;
        aiColor4D c;
        ASSERT_EQ(s->mMaterials[m->mMaterialIndex]->Get(AI_MATKEY_COLOR_DIFFUSE, c), AI_SUCCESS);
        EXPECT_NEAR(c.a, 0.25, 1e-6) << ext;  // semi-transparent
      }
    }
    EXPECT_EQ(line_meshes, 2u) << ext;
    EXPECT_EQ(segments, 3u) << ext;
    EXPECT_EQ(triangles, mesh.triangle_count()) << ext;
    // The triangles still import as the mesh (line primitives are dropped by import_mesh).
    EXPECT_EQ(import_mesh(file.string()).triangle_count(), mesh.triangle_count());
  }
  EXPECT_THROW(export_scene(mesh, rgba, lines, (testing::scratch_dir() / "s.obj").string()), InputError);
}

}  // namespace
}  // namespace stray::geometry
