// Text decoding for lens files: a UTF-16 file (LE or BE, with a BOM or recognised by its NUL bytes)
// becomes the UTF-8 of the same characters, including a non-ASCII one (Ø, U+00D8) and a character
// outside the BMP (a surrogate pair); UTF-8 and ASCII pass through, a UTF-8 BOM is dropped.
#include <gtest/gtest.h>

#include "optics/text_encoding.h"

namespace stray::optics {
namespace {

std::string utf16(const std::u16string& s, bool little_endian, bool bom) {
  std::string out;
  auto put = [&](char16_t u) {
    const char lo = static_cast<char>(u & 0xFF), hi = static_cast<char>(u >> 8);
    if (little_endian) out += lo, out += hi;
    else out += hi, out += lo;
  };
  if (bom) put(0xFEFF);
  for (char16_t u : s) put(u);
  return out;
}

TEST(TextEncoding, Utf16BecomesUtf8) {
  const std::u16string text = u"NAME \u00D8 25.4 \U0001F52D\r\nSURF 0\r\n";
  const std::string expected = "NAME \xC3\x98 25.4 \xF0\x9F\x94\xAD\r\nSURF 0\r\n";
  for (bool le : {true, false}) {
    for (bool bom : {true, false}) {
      const std::string bytes = utf16(text, le, bom);
      EXPECT_EQ(detect_text_encoding(bytes), le ? TextEncoding::utf16le : TextEncoding::utf16be) << le << bom;
      EXPECT_EQ(decode_text(bytes), expected) << le << bom;
    }
  }
}

TEST(TextEncoding, Utf8PassesThrough) {
  EXPECT_EQ(detect_text_encoding("SURF 0\n"), TextEncoding::utf8);
  EXPECT_EQ(decode_text("SURF 0\n"), "SURF 0\n");
  EXPECT_EQ(decode_text("\xEF\xBB\xBFSURF 0\n"), "SURF 0\n");
  EXPECT_EQ(decode_text("NAME \xD8\n"), "NAME \xD8\n");  // ISO-8859-1 bytes are left alone
  EXPECT_EQ(decode_text(""), "");
  // A lone surrogate becomes U+FFFD.
  EXPECT_EQ(decode_text(utf16(u"A\xD800" u"B", true, true)), "A\xEF\xBF\xBD" "B");
}

}  // namespace
}  // namespace stray::optics
