#include "optics/text_encoding.h"

#include <algorithm>
#include <cstdint>
#include <fstream>
#include <sstream>

#include "core/checkpoint.h"
#include "core/error.h"

namespace stray::optics {
namespace {

void append_utf8(std::string& out, std::uint32_t cp) {
  if (cp < 0x80) {
    out += static_cast<char>(cp);
  } else if (cp < 0x800) {
    out += static_cast<char>(0xC0 | (cp >> 6));
    out += static_cast<char>(0x80 | (cp & 0x3F));
  } else if (cp < 0x10000) {
    out += static_cast<char>(0xE0 | (cp >> 12));
    out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
    out += static_cast<char>(0x80 | (cp & 0x3F));
  } else {
    out += static_cast<char>(0xF0 | (cp >> 18));
    out += static_cast<char>(0x80 | ((cp >> 12) & 0x3F));
    out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
    out += static_cast<char>(0x80 | (cp & 0x3F));
  }
}

std::string utf16_to_utf8(std::string_view bytes, bool little_endian) {
  constexpr std::uint32_t kReplacement = 0xFFFD;
  auto unit = [&](std::size_t i) -> std::uint32_t {
    const auto lo = static_cast<unsigned char>(bytes[little_endian ? i : i + 1]);
    const auto hi = static_cast<unsigned char>(bytes[little_endian ? i + 1 : i]);
    return static_cast<std::uint32_t>(hi) << 8 | lo;
  };
  std::string out;
  out.reserve(bytes.size() / 2);
  const std::size_t n = bytes.size() & ~std::size_t{1};  // a trailing odd byte is dropped
  for (std::size_t i = 0; i < n; i += 2) {
    const std::uint32_t u = unit(i);
    if (u >= 0xD800 && u <= 0xDBFF && i + 2 < n) {
      const std::uint32_t low = unit(i + 2);
      if (low >= 0xDC00 && low <= 0xDFFF) {
        append_utf8(out, 0x10000 + ((u - 0xD800) << 10) + (low - 0xDC00));
        i += 2;
        continue;
      }
    }
    append_utf8(out, u >= 0xD800 && u <= 0xDFFF ? kReplacement : u);
  }
  return out;
}

bool starts_with(std::string_view s, std::string_view prefix) { return s.substr(0, prefix.size()) == prefix; }

}  // namespace

TextEncoding detect_text_encoding(std::string_view bytes) {
  if (starts_with(bytes, "\xFF\xFE")) return TextEncoding::utf16le;
  if (starts_with(bytes, "\xFE\xFF")) return TextEncoding::utf16be;
  if (starts_with(bytes, "\xEF\xBB\xBF")) return TextEncoding::utf8;
  // No BOM: ASCII text in UTF-16 has a NUL in every other byte.
  std::size_t nul_even = 0, nul_odd = 0;
  const std::size_t n = std::min<std::size_t>(bytes.size(), 4096);
  for (std::size_t i = 0; i < n; ++i)
    if (bytes[i] == '\0') ++(i % 2 == 0 ? nul_even : nul_odd);
  const std::size_t pairs = n / 2;
  if (pairs > 0 && nul_odd > pairs / 2 && nul_odd > 4 * nul_even) return TextEncoding::utf16le;
  if (pairs > 0 && nul_even > pairs / 2 && nul_even > 4 * nul_odd) return TextEncoding::utf16be;
  return TextEncoding::utf8;
}

std::string decode_text(std::string_view bytes) {
  switch (detect_text_encoding(bytes)) {
    case TextEncoding::utf16le:
      return utf16_to_utf8(starts_with(bytes, "\xFF\xFE") ? bytes.substr(2) : bytes, true);
    case TextEncoding::utf16be:
      return utf16_to_utf8(starts_with(bytes, "\xFE\xFF") ? bytes.substr(2) : bytes, false);
    case TextEncoding::utf8:
      break;
  }
  return std::string(starts_with(bytes, "\xEF\xBB\xBF") ? bytes.substr(3) : bytes);
}

std::string read_text_file(const std::filesystem::path& file) {
  if (!std::filesystem::is_regular_file(file)) throw_input_error("{}: file not found", file.string());
  // Bounded (issue 18): a lens file or catalogue is kilobytes; a larger file is not one.
  constexpr std::uintmax_t kMaxTextFileBytes = 64u << 20;
  std::error_code size_error;
  if (const auto size = std::filesystem::file_size(file, size_error); !size_error && size > kMaxTextFileBytes)
    throw_input_error("{}: {} bytes, more than the {} MiB a lens or glass file may hold", file.string(), size,
                      kMaxTextFileBytes >> 20);
  note_input_file(file);
  std::ifstream in(file, std::ios::binary);
  std::ostringstream bytes;
  bytes << in.rdbuf();
  if (!in) throw_input_error("{}: cannot read the file", file.string());
  return decode_text(bytes.str());
}

}  // namespace stray::optics
