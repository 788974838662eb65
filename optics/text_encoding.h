#pragma once
// Text files as lens design programs write them: UTF-8 (with or without a BOM), or UTF-16 LE/BE
// (OpticStudio's default since about 2016) with a BOM, or without one (recognised by its NUL bytes).
// Everything is returned as UTF-8; an unpaired surrogate becomes U+FFFD.
#include <filesystem>
#include <string>
#include <string_view>

namespace stray::optics {

enum class TextEncoding { utf8, utf16le, utf16be };

// The encoding of raw file bytes: by BOM, else UTF-16 when NUL bytes sit mostly at odd (LE) or even
// (BE) offsets, else UTF-8 (which includes ASCII; other 8-bit text passes through as bytes).
TextEncoding detect_text_encoding(std::string_view bytes);

// The bytes as UTF-8, without a BOM.
std::string decode_text(std::string_view bytes);

// A whole file, decoded; InputError when it is not a readable file.
std::string read_text_file(const std::filesystem::path& file);

}  // namespace stray::optics
