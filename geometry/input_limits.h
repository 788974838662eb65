#pragma once
// Size limits of input files (issue 18): the triangles of an imported mesh, checked before assimp
// allocates anything, and a text-line reader that never holds more than a bounded line.
//
// A fine star-sensor baffle has 1e5–1e6 triangles; the limit (default kDefaultMaxTriangles, the
// global flag `--max-triangles N`) refuses a mesh file that announces or holds more, with exit 2
// and the limit named, instead of letting the import and the Embree scene grow towards an
// out-of-memory kill. import_mesh (mesh_io.h) calls prescan_mesh_file before assimp reads a byte:
//   .stl  binary: the triangle count of the 84-byte header (whatever the body holds);
//         ASCII: the `endfacet` keywords counted in one streaming pass (bounded memory)
//   .ply  the header's `element face N` and `element vertex N` (polygons make at least as many
//         triangles as faces)
//   .obj  (mesh_io.cpp lint_obj) the `f` lines' triangles (corners − 2) and the `v` lines,
//         counted line by line; it stops at the first line past the limit
//   other formats: the file may be at most kBytesPerTriangleBound bytes per allowed triangle
//         (a binary STL's size); after the import the scene's triangles are counted again.
// Vertices may number at most 3 per allowed triangle (a triangle soup's count).
#include <cstdint>
#include <string>

namespace stray::geometry {

inline constexpr std::uint64_t kDefaultMaxTriangles = 10'000'000;
inline constexpr std::uint64_t kBytesPerTriangleBound = 50;  // a binary STL facet
inline constexpr std::size_t kMaxMeshTextLine = 1u << 20;     // 1 MiB: longer text lines are refused

// The limit in force (process-wide; `stray --max-triangles N` sets it before any command runs).
std::uint64_t max_triangles();
void set_max_triangles(std::uint64_t n);  // n >= 1

// The message tail naming the limit: "the limit is N triangles (--max-triangles)".
std::string triangle_limit_text();

// Refuses (InputError naming the file, the count and the limit) a .stl/.ply whose header
// announces more triangles or vertices than the limit allows, and a file of another format
// (except .obj, linted in mesh_io.cpp) larger than the byte bound. Reads at most the header
// (STL binary, PLY) or streams the file once in fixed chunks (ASCII STL).
void prescan_mesh_file(const std::string& path, const std::string& lower_ext);

// Reads one line of at most `max_len` characters (without the '\n'); false at the end of the
// stream. A longer line throws InputError "FILE: line N: longer than ...". Never allocates more
// than max_len + 1 characters, whatever the file holds (a sparse file of NUL bytes, one 4 GB line).
bool read_bounded_line(std::istream& in, std::string& line, std::size_t max_len, const std::string& path,
                       std::size_t line_no);

}  // namespace stray::geometry
