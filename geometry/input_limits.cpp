#include "geometry/input_limits.h"

#include <array>
#include <atomic>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <istream>
#include <sstream>

#include <fmt/format.h>

#include "core/error.h"

namespace stray::geometry {
namespace fs = std::filesystem;

namespace {
std::atomic<std::uint64_t> g_max_triangles{kDefaultMaxTriangles};

std::uint64_t file_size_or_zero(const std::string& path) {
  std::error_code ec;
  const auto size = fs::file_size(path, ec);
  return ec ? 0 : static_cast<std::uint64_t>(size);
}

void refuse(const std::string& path, const std::string& what) {
  throw_input_error("{}: {}; {}", path, what, triangle_limit_text());
}

// Binary STL: 80-byte header, uint32 count, 50 bytes per facet. Assimp takes a file as binary
// when its size is exactly 84 + 50·count, else as ASCII when it starts with "solid".
void prescan_stl(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::array<char, 84> head{};
  in.read(head.data(), head.size());
  const auto got = static_cast<std::size_t>(in.gcount());
  const std::uint64_t size = file_size_or_zero(path);
  std::uint32_t count = 0;
  if (got == head.size()) std::memcpy(&count, head.data() + 80, 4);  // little-endian, as the format
  const bool exact_binary = got == head.size() && size == 84 + 50ull * count;
  std::size_t first = 0;
  while (first < got && (head[first] == ' ' || head[first] == '\t')) ++first;
  const bool ascii = !exact_binary && got >= first + 5 && std::memcmp(head.data() + first, "solid", 5) == 0;
  if (!ascii) {
    if (got == head.size() && count > max_triangles())
      refuse(path, fmt::format("the binary STL header announces {} triangles", count));
    return;
  }
  // ASCII: count "endfacet" in fixed chunks (the keyword may straddle two chunks).
  in.clear();
  in.seekg(0);
  static constexpr char kKey[] = "endfacet";
  constexpr std::size_t kKeyLen = sizeof kKey - 1;
  std::string buf(1 << 20, '\0');
  std::size_t carry = 0;
  std::uint64_t facets = 0;
  while (in) {
    in.read(buf.data() + carry, static_cast<std::streamsize>(buf.size() - carry));
    const std::size_t n = carry + static_cast<std::size_t>(in.gcount());
    if (n < kKeyLen) break;
    for (const char* p = buf.data(); (p = static_cast<const char*>(memmem(p, buf.data() + n - p, kKey, kKeyLen)));
         p += kKeyLen)
      if (++facets > max_triangles())
        refuse(path, fmt::format("the ASCII STL holds more than {} facets", max_triangles()));
    carry = kKeyLen - 1;
    std::memmove(buf.data(), buf.data() + n - carry, carry);
  }
}

// PLY: an ASCII header up to "end_header" (also before binary data).
void prescan_ply(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::string line;
  std::size_t line_no = 0;
  while (line_no < 10000 && read_bounded_line(in, line, 4096, path, line_no + 1)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line == "end_header") return;
    std::istringstream words(line);
    std::string keyword, element;
    double count = 0;
    if (!(words >> keyword >> element >> count) || keyword != "element") continue;
    if (element == "face" && count > static_cast<double>(max_triangles()))
      refuse(path, fmt::format("line {}: the PLY header announces {:.0f} faces", line_no, count));
    if (element == "vertex" && count > 3.0 * static_cast<double>(max_triangles()))
      refuse(path, fmt::format("line {}: the PLY header announces {:.0f} vertices (at most 3 per allowed triangle)",
                               line_no, count));
  }
}

}  // namespace

std::uint64_t max_triangles() { return g_max_triangles.load(std::memory_order_relaxed); }

void set_max_triangles(std::uint64_t n) { g_max_triangles.store(n < 1 ? 1 : n, std::memory_order_relaxed); }

std::string triangle_limit_text() {
  return fmt::format("the limit is {} triangles (raise it with --max-triangles N)", max_triangles());
}

void prescan_mesh_file(const std::string& path, const std::string& lower_ext) {
  if (lower_ext == ".stl") return prescan_stl(path);
  if (lower_ext == ".ply") return prescan_ply(path);
  if (lower_ext == ".obj") return;  // counted by mesh_io.cpp's lint, line by line
  const std::uint64_t size = file_size_or_zero(path);
  const double bound = static_cast<double>(max_triangles()) * static_cast<double>(kBytesPerTriangleBound);
  if (static_cast<double>(size) > bound)
    refuse(path, fmt::format("the file holds {} bytes, more than {} bytes per allowed triangle ({:.0f} bytes)", size,
                             kBytesPerTriangleBound, bound));
}

bool read_bounded_line(std::istream& in, std::string& line, std::size_t max_len, const std::string& path,
                       std::size_t line_no) {
  line.clear();
  std::streambuf* sb = in.rdbuf();
  if (sb == nullptr) return false;
  bool any = false;
  for (;;) {
    const int c = sb->sbumpc();
    if (c == std::char_traits<char>::eof()) {
      in.setstate(std::ios::eofbit);
      if (!any) in.setstate(std::ios::failbit);
      return any;
    }
    any = true;
    if (c == '\n') return true;
    if (line.size() >= max_len)
      throw_input_error("{}: line {}: longer than {} characters (not a text file of this kind?)", path, line_no,
                        max_len);
    line.push_back(static_cast<char>(c));
  }
}

}  // namespace stray::geometry
