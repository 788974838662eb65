#include "geometry/mesh_io.h"

#include <algorithm>
#include <cstdlib>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>

#include <assimp/Exporter.hpp>
#include <assimp/Importer.hpp>
#include <assimp/material.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include "core/checkpoint.h"
#include "core/error.h"
#include "geometry/input_limits.h"

namespace stray::geometry {
namespace fs = std::filesystem;

std::string lower_extension(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext;
}

bool is_gltf_path(const std::string& path) {
  const std::string ext = lower_extension(path);
  return ext == ".glb" || ext == ".gltf";
}

namespace {

// The exporter id for each extension we write (see the table in mesh_io.h).
struct ExportFormat {
  const char* extension;
  const char* assimp_id;
};
constexpr ExportFormat kExportFormats[] = {
    {".obj", "objnomtl"}, {".stl", "stl"}, {".ply", "ply"},
    {".gltf", "gltf2"},   {".glb", "glb2"}, {".3mf", "3mf"},
};

std::string material_name(const aiScene* scene, const aiMesh* mesh) {
  if (mesh->mMaterialIndex >= scene->mNumMaterials) return {};
  aiString name;
  if (scene->mMaterials[mesh->mMaterialIndex]->Get(AI_MATKEY_NAME, name) != AI_SUCCESS) return {};
  const std::string text = name.C_Str();
  return text == AI_DEFAULT_MATERIAL_NAME ? std::string() : text;
}

struct ImportState {
  const std::string& path;
  const aiScene* scene;
  double scale;  // metres per file unit
  Mesh mesh;
  std::map<std::string, std::size_t> part_index;
  std::size_t unnamed = 0;
  std::uint64_t triangles = 0;  // faces added so far, instances included
};

void add_mesh(ImportState& st, const aiNode* node, unsigned mesh_id, const aiMatrix4x4& world_from_mesh) {
  const aiMesh* am = st.scene->mMeshes[mesh_id];
  // Name: node (below the root) > mesh > material > part_N.
  std::string name;
  if (node != st.scene->mRootNode) name = node->mName.C_Str();
  if (name.empty()) name = am->mName.C_Str();
  if (name.empty()) name = material_name(st.scene, am);
  if (name.empty()) name = "part_" + std::to_string(++st.unnamed);

  // Instanced meshes count once per instance (the node graph may repeat a mesh many times).
  st.triangles += am->mNumFaces;
  if (st.triangles > max_triangles())
    throw_input_error("{}: the node graph instances more than {} triangles; {}", st.path, max_triangles(),
                      triangle_limit_text());
  auto [it, inserted] = st.part_index.emplace(name, st.mesh.parts.size());
  if (inserted) st.mesh.parts.push_back(Part{name, {}, {}});
  Part& part = st.mesh.parts[it->second];
  const auto base = static_cast<std::uint32_t>(part.vertices_m.size());

  for (unsigned i = 0; i < am->mNumVertices; ++i) {
    const aiVector3D v = world_from_mesh * am->mVertices[i];
    if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z))
      throw_input_error("{}: vertex {} of part '{}' is not finite ({}, {}, {})", st.path,
                        part.vertices_m.size(), name, v.x, v.y, v.z);
    part.vertices_m.emplace_back(v.x * st.scale, v.y * st.scale, v.z * st.scale);
  }
  for (unsigned f = 0; f < am->mNumFaces; ++f) {
    const aiFace& face = am->mFaces[f];
    if (face.mNumIndices != 3) continue;  // points and lines carry no surface
    std::array<std::uint32_t, 3> tri{};
    for (int k = 0; k < 3; ++k) {
      if (face.mIndices[k] >= am->mNumVertices)
        throw_input_error("{}: triangle {} of part '{}' uses vertex index {} out of range (the mesh has {} vertices)",
                          st.path, f, name, face.mIndices[k], am->mNumVertices);
      tri[k] = base + face.mIndices[k];
    }
    part.triangles.push_back(tri);
  }
}

void walk(ImportState& st, const aiNode* node, const aiMatrix4x4& world_from_parent) {
  const aiMatrix4x4 world_from_node = world_from_parent * node->mTransformation;
  for (unsigned i = 0; i < node->mNumMeshes; ++i) {
    if (node->mMeshes[i] >= st.scene->mNumMeshes)
      throw_input_error("{}: node '{}' refers to mesh {} out of range", st.path, node->mName.C_Str(), node->mMeshes[i]);
    add_mesh(st, node, node->mMeshes[i], world_from_node);
  }
  for (unsigned c = 0; c < node->mNumChildren; ++c) walk(st, node->mChildren[c], world_from_node);
}

// The glTF 2 text exporter writes its buffer to a `<stem>.bin` beside the file and refers to it by
// name. Embed it as a base64 data URI instead, so that the .gltf is one self-contained file that
// can be written atomically and renamed freely.
std::string base64(const std::vector<unsigned char>& in) {
  static constexpr char kAlphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((in.size() + 2) / 3 * 4);
  for (std::size_t i = 0; i < in.size(); i += 3) {
    const std::uint32_t b0 = in[i], b1 = i + 1 < in.size() ? in[i + 1] : 0, b2 = i + 2 < in.size() ? in[i + 2] : 0;
    const std::uint32_t triple = (b0 << 16) | (b1 << 8) | b2;
    out += kAlphabet[(triple >> 18) & 63];
    out += kAlphabet[(triple >> 12) & 63];
    out += i + 1 < in.size() ? kAlphabet[(triple >> 6) & 63] : '=';
    out += i + 2 < in.size() ? kAlphabet[triple & 63] : '=';
  }
  return out;
}

void embed_gltf_buffer(const std::string& path) {
  const fs::path bin = fs::path(path).replace_extension(".bin");
  if (!fs::exists(bin)) return;
  std::ifstream bin_in(bin, std::ios::binary);
  const std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(bin_in)), std::istreambuf_iterator<char>());
  bin_in.close();
  std::ifstream text_in(path, std::ios::binary);
  std::stringstream text;
  text << text_in.rdbuf();
  text_in.close();
  std::string json = text.str();
  const std::string quoted = fmt::format("\"{}\"", bin.filename().string());
  const auto at = json.find(quoted);
  std::error_code ec;
  if (at == std::string::npos) {
    fs::remove(bin, ec);
    throw_input_error("{}: the glTF exporter's buffer reference was not found", path);
  }
  json.replace(at, quoted.size(), fmt::format("\"data:application/octet-stream;base64,{}\"", base64(bytes)));
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << json;
  out.close();
  fs::remove(bin, ec);
  if (!out) throw_input_error("{}: write failed", path);
}

// Assimp's OBJ reader is lenient: a file cut short mid-statement ("v 0 1", "f 1 2") is read
// without complaint and NaN coordinates pass. Lint the text first so that such files are refused
// with the line number. Only statements we check are `v` (x y z [w]) and `f` (>= 3 corners whose
// vertex index is within the file's vertex count, negative = relative). Two streaming passes
// (the first counts the vertices, the second checks the corners), one bounded line at a time, so
// the lint's memory does not grow with the file; the first pass also counts the triangles
// (corners − 2 per face) and the vertices against the limit (geometry/input_limits.h) and stops
// at the first line past it, before assimp allocates anything.
void lint_obj(const std::string& path) {
  std::size_t vertices = 0;
  {
    std::ifstream in(path, std::ios::binary);
    std::string line;
    std::size_t line_no = 0;
    std::uint64_t triangles = 0;
    while (read_bounded_line(in, line, kMaxMeshTextLine, path, line_no + 1)) {
      ++line_no;
      if (const auto hash = line.find('#'); hash != std::string::npos) line.erase(hash);
      std::istringstream tokens(line);
      std::string keyword;
      if (!(tokens >> keyword)) continue;
      if (keyword == "v") {
        std::vector<std::string> coords;
        for (std::string tok; tokens >> tok;) coords.push_back(tok);
        if (coords.size() < 3 || coords.size() > 4)
          throw_input_error("{}: line {}: malformed vertex '{}' (expected x y z; truncated file?)", path, line_no, line);
        ++vertices;
        if (vertices > 3 * max_triangles())
          throw_input_error("{}: line {}: more than {} vertices (at most 3 per allowed triangle); {}", path, line_no,
                            3 * max_triangles(), triangle_limit_text());
        for (const auto& c : coords) {
          char* end = nullptr;
          const double x = std::strtod(c.c_str(), &end);
          if (end == c.c_str() || *end != '\0')
            throw_input_error("{}: line {}: vertex {} has a malformed coordinate '{}'", path, line_no, vertices, c);
          if (!std::isfinite(x))
            throw_input_error("{}: line {}: vertex {} is not finite ('{}')", path, line_no, vertices, c);
        }
      } else if (keyword == "f") {
        std::size_t corners = 0;
        for (std::string tok; tokens >> tok;) ++corners;
        if (corners >= 3) triangles += corners - 2;
        if (triangles > max_triangles())
          throw_input_error("{}: line {}: more than {} triangles; {}", path, line_no, max_triangles(),
                            triangle_limit_text());
      }
    }
  }
  std::ifstream in(path, std::ios::binary);
  std::string line;
  std::size_t no = 0;
  while (read_bounded_line(in, line, kMaxMeshTextLine, path, no + 1)) {
    ++no;
    if (const auto hash = line.find('#'); hash != std::string::npos) line.erase(hash);
    std::istringstream tokens(line);
    std::string keyword;
    if (!(tokens >> keyword) || keyword != "f") continue;
    std::size_t corners = 0;
    for (std::string tok; tokens >> tok; ++corners) {
      char* end = nullptr;
      const long index = std::strtol(tok.c_str(), &end, 10);
      if (end == tok.c_str() || (*end != '\0' && *end != '/'))
        throw_input_error("{}: line {}: malformed face corner '{}'", path, no, tok);
      const long count = static_cast<long>(vertices);
      if (index == 0 || index > count || index < -count)
        throw_input_error("{}: line {}: vertex index {} out of range (the file has {} vertices)", path, no, index, count);
    }
    if (corners < 3) throw_input_error("{}: line {}: face with {} corners (expected 3 or more; truncated file?)", path, no, corners);
  }
}

void check_mesh_size(const std::string& path, const Mesh& mesh, LengthUnit unit) {
  const char* other = unit == LengthUnit::mm ? "m" : "mm";
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(HUGE_VAL), hi = -lo;
  for (const Part& part : mesh.parts)
    for (const Eigen::Vector3d& v : part.vertices_m) {
      if (v.cwiseAbs().maxCoeff() > kMaxCoordinate_m)
        throw_input_error("{}: part '{}': coordinate ({:g}, {:g}, {:g}) m is beyond {:g} m from the origin: "
                          "huge coordinates (wrong --units? the file was read as {}; try {})",
                          path, part.name, v.x(), v.y(), v.z(), kMaxCoordinate_m, unit_name(unit), other);
      lo = lo.cwiseMin(v);
      hi = hi.cwiseMax(v);
    }
  const double size_m = (hi - lo).norm();
  if (size_m < kMinMeshSize_m)
    throw_input_error("{}: the mesh is only {:g} mm across (below {:g} mm): too small for a baffle "
                      "(wrong --units? the file was read as {}; try {})",
                      path, size_m * 1e3, kMinMeshSize_m * 1e3, unit_name(unit), other);
}

}  // namespace

LengthUnit parse_length_unit(const std::string& text, const std::string& what) {
  if (text == "mm") return LengthUnit::mm;
  if (text == "m") return LengthUnit::m;
  throw_input_error("{}: unknown length unit '{}' (expected mm or m)", what, text);
}

double metres_per_unit(LengthUnit unit) { return unit == LengthUnit::mm ? 1e-3 : 1.0; }
const char* unit_name(LengthUnit unit) { return unit == LengthUnit::mm ? "mm" : "m"; }

Mesh import_mesh(const std::string& path, LengthUnit unit) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) throw_input_error("{}: no such file", path);
  if (fs::file_size(path, ec) == 0) throw_input_error("{}: the file is empty", path);
  Assimp::Importer importer;
  const std::string ext = lower_extension(path);
  if (ext.empty() || !importer.IsExtensionSupported(ext))
    throw_input_error("{}: unknown mesh file extension '{}' (assimp reads: {})", path, ext, [&] {
      std::string list;
      importer.GetExtensionList(list);
      return list;
    }());
  // The size limit (geometry/input_limits.h) before assimp allocates anything.
  if (ext == ".obj") lint_obj(path);
  else prescan_mesh_file(path, ext);
  // Remove points and lines up front so that they do not count as faces.
  importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE, aiPrimitiveType_POINT | aiPrimitiveType_LINE);
  note_input_file(path);  // its content hash joins a checkpoint's fingerprint (core/checkpoint.h)
  const aiScene* scene =
      importer.ReadFile(path, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices | aiProcess_SortByPType);
  if (scene == nullptr) {
    const std::string why = importer.GetErrorString();
    if (why.find("No meshes remaining") != std::string::npos)
      throw_input_error("{}: the mesh has no triangles (only points or lines)", path);
    throw_input_error("{}: cannot read mesh: {}", path, why);
  }
  if (scene->mRootNode == nullptr || (scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE))
    throw_input_error("{}: cannot read mesh: the file is incomplete (no node graph)", path);

  // Formats without a count pre-scan were bounded by their file size; count what assimp built.
  std::uint64_t faces = 0;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) faces += scene->mMeshes[m]->mNumFaces;
  if (faces > max_triangles())
    throw_input_error("{}: the mesh holds {} faces; {}", path, faces, triangle_limit_text());

  ImportState st{path, scene, metres_per_unit(unit), {}, {}, 0, 0};
  walk(st, scene->mRootNode, aiMatrix4x4());
  std::erase_if(st.mesh.parts, [](const Part& p) { return p.triangles.empty(); });
  if (st.mesh.vertex_count() == 0) throw_input_error("{}: the mesh has no vertices", path);
  if (st.mesh.triangle_count() == 0) throw_input_error("{}: the mesh has no triangles", path);
  check_mesh_size(path, st.mesh, unit);
  return st.mesh;
}

std::vector<std::string> export_extensions() {
  std::vector<std::string> out;
  for (const auto& f : kExportFormats) out.emplace_back(f.extension);
  return out;
}

namespace {

aiVector3D to_ai(const Eigen::Vector3d& p) {
  return aiVector3D(static_cast<ai_real>(p.x()), static_cast<ai_real>(p.y()), static_cast<ai_real>(p.z()));
}

// One material per mesh, named; with a colour (linear RGBA; alpha < 1 is exported blended).
aiMaterial* named_material(const std::string& name, const std::array<double, 4>* rgba) {
  auto* material = new aiMaterial();
  const aiString ai_name(name);
  material->AddProperty(&ai_name, AI_MATKEY_NAME);
  if (rgba) {
    const aiColor4D colour(static_cast<float>((*rgba)[0]), static_cast<float>((*rgba)[1]), static_cast<float>((*rgba)[2]),
                           1.0f);
    material->AddProperty(&colour, 1, AI_MATKEY_COLOR_DIFFUSE);
    const float opacity = static_cast<float>((*rgba)[3]);
    material->AddProperty(&opacity, 1, AI_MATKEY_OPACITY);
  }
  return material;
}

// The mesh's parts (triangles) and the line sets (line primitives), one aiMesh, material and node
// each, written by the exporter of `path`'s extension.
void write_scene(const Mesh& mesh, const std::vector<std::array<double, 4>>* part_rgba, std::span<const LineSet> lines,
                 const std::string& path, LengthUnit unit) {
  const std::string ext = lower_extension(path);
  const auto* format = std::find_if(std::begin(kExportFormats), std::end(kExportFormats),
                                    [&](const ExportFormat& f) { return ext == f.extension; });
  if (format == std::end(kExportFormats)) {
    std::string list;
    for (const auto& e : export_extensions()) list += (list.empty() ? "" : " ") + e;
    throw_input_error("{}: cannot write mesh format '{}' (writable: {})", path, ext, list);
  }
  if (mesh.triangle_count() == 0) throw_input_error("{}: refusing to write a mesh without triangles", path);

  const double scale = 1.0 / metres_per_unit(unit);
  auto scene = std::make_unique<aiScene>();
  const auto n_parts = static_cast<unsigned>(mesh.parts.size());
  unsigned n_lines = 0;
  for (const LineSet& set : lines) n_lines += set.segments_m.empty() ? 0u : 1u;
  const unsigned n = n_parts + n_lines;
  scene->mRootNode = new aiNode("stray_mesh");
  scene->mRootNode->mNumChildren = n;
  scene->mRootNode->mChildren = new aiNode*[n];
  scene->mNumMeshes = n;
  scene->mMeshes = new aiMesh*[n];
  scene->mNumMaterials = n;
  scene->mMaterials = new aiMaterial*[n];
  auto add_node = [&](unsigned i, const std::string& name) {
    auto* node = new aiNode(name);
    node->mParent = scene->mRootNode;
    node->mNumMeshes = 1;
    node->mMeshes = new unsigned[1]{i};
    scene->mRootNode->mChildren[i] = node;
  };
  for (unsigned i = 0; i < n_parts; ++i) {
    const Part& part = mesh.parts[i];
    scene->mMaterials[i] = named_material(part.name, part_rgba ? &(*part_rgba)[i] : nullptr);
    auto* am = new aiMesh();
    scene->mMeshes[i] = am;
    am->mName = aiString(part.name);
    am->mMaterialIndex = i;
    am->mPrimitiveTypes = aiPrimitiveType_TRIANGLE;
    am->mNumVertices = static_cast<unsigned>(part.vertices_m.size());
    am->mVertices = new aiVector3D[am->mNumVertices];
    for (unsigned v = 0; v < am->mNumVertices; ++v) am->mVertices[v] = to_ai(part.vertices_m[v] * scale);
    am->mNumFaces = static_cast<unsigned>(part.triangles.size());
    am->mFaces = new aiFace[am->mNumFaces];
    for (unsigned f = 0; f < am->mNumFaces; ++f) {
      am->mFaces[f].mNumIndices = 3;
      am->mFaces[f].mIndices = new unsigned[3]{part.triangles[f][0], part.triangles[f][1], part.triangles[f][2]};
    }
    add_node(i, part.name);
  }
  unsigned i = n_parts;
  for (const LineSet& set : lines) {
    if (set.segments_m.empty()) continue;
    scene->mMaterials[i] = named_material(set.name, &set.rgba);
    auto* am = new aiMesh();
    scene->mMeshes[i] = am;
    am->mName = aiString(set.name);
    am->mMaterialIndex = i;
    am->mPrimitiveTypes = aiPrimitiveType_LINE;
    am->mNumVertices = static_cast<unsigned>(2 * set.segments_m.size());
    am->mVertices = new aiVector3D[am->mNumVertices];
    am->mNumFaces = static_cast<unsigned>(set.segments_m.size());
    am->mFaces = new aiFace[am->mNumFaces];
    for (unsigned f = 0; f < am->mNumFaces; ++f) {
      am->mVertices[2 * f] = to_ai(set.segments_m[f].first * scale);
      am->mVertices[2 * f + 1] = to_ai(set.segments_m[f].second * scale);
      am->mFaces[f].mNumIndices = 2;
      am->mFaces[f].mIndices = new unsigned[2]{2 * f, 2 * f + 1};
    }
    add_node(i, set.name);
    ++i;
  }

  Assimp::Exporter exporter;
  if (exporter.Export(scene.get(), format->assimp_id, path) != AI_SUCCESS)
    throw_input_error("{}: cannot write mesh: {}", path, exporter.GetErrorString());
  if (ext == ".gltf") embed_gltf_buffer(path);
}

}  // namespace

void export_mesh(const Mesh& mesh, const std::string& path, LengthUnit unit) { write_scene(mesh, nullptr, {}, path, unit); }

void export_scene(const Mesh& mesh, const std::vector<std::array<double, 4>>& part_rgba, std::span<const LineSet> lines,
                  const std::string& path, LengthUnit unit) {
  if (!is_gltf_path(path))
    throw_input_error("{}: a scene with paths is written as glTF 2.0 (.glb or .gltf), not '{}'", path,
                      lower_extension(path));
  STRAY_CHECK(part_rgba.size() == mesh.parts.size());
  write_scene(mesh, &part_rgba, lines, path, unit);
}

}  // namespace stray::geometry
