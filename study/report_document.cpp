#include "study/report_document.h"

#include <fmt/format.h>

namespace stray::study {
namespace {

std::string md_cell(const std::string& s) {
  std::string out;
  for (char c : s) out += c == '|' ? std::string("\\|") : std::string(1, c);
  return out;
}

std::string html_escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '&': out += "&amp;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

// `code` spans of the Markdown text become <code> in HTML.
std::string html_inline(const std::string& s) {
  std::string out;
  bool code = false;
  std::string run;
  for (char c : s) {
    if (c == '`') {
      out += html_escape(run);
      run.clear();
      out += code ? "</code>" : "<code>";
      code = !code;
    } else {
      run += c;
    }
  }
  out += html_escape(run);
  if (code) out += "</code>";
  return out;
}

}  // namespace

std::string base64_encode(const std::string& bytes) {
  static const char* table = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const unsigned v = (static_cast<unsigned char>(bytes[i]) << 16) | (static_cast<unsigned char>(bytes[i + 1]) << 8) |
                       static_cast<unsigned char>(bytes[i + 2]);
    for (int k = 3; k >= 0; --k) out += table[(v >> (6 * k)) & 63];
  }
  if (i < bytes.size()) {
    unsigned v = static_cast<unsigned char>(bytes[i]) << 16;
    if (i + 1 < bytes.size()) v |= static_cast<unsigned char>(bytes[i + 1]) << 8;
    out += table[(v >> 18) & 63];
    out += table[(v >> 12) & 63];
    out += i + 1 < bytes.size() ? table[(v >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

void Document::add(DocBlock::Kind k, std::string text) {
  DocBlock b;
  b.kind = k;
  b.text = std::move(text);
  blocks_.push_back(std::move(b));
}

void Document::bullets(std::vector<std::string> items) {
  DocBlock b;
  b.kind = DocBlock::Kind::bullets;
  b.items = std::move(items);
  blocks_.push_back(std::move(b));
}

void Document::table(std::vector<std::vector<std::string>> rows) {
  DocBlock b;
  b.kind = DocBlock::Kind::table;
  b.rows = std::move(rows);
  blocks_.push_back(std::move(b));
}

void Document::figure(std::string file, std::string caption, std::string png_bytes) {
  DocBlock b;
  b.kind = DocBlock::Kind::figure;
  b.figure_file = std::move(file);
  b.text = std::move(caption);
  b.figure_png = std::move(png_bytes);
  blocks_.push_back(std::move(b));
}

std::string Document::markdown() const {
  std::string out;
  for (const auto& b : blocks_) {
    switch (b.kind) {
      case DocBlock::Kind::title: out += fmt::format("# {}\n\n", b.text); break;
      case DocBlock::Kind::heading: out += fmt::format("## {}\n\n", b.text); break;
      case DocBlock::Kind::paragraph: out += fmt::format("{}\n\n", b.text); break;
      case DocBlock::Kind::bullets:
        for (const auto& i : b.items) out += fmt::format("- {}\n", i);
        out += "\n";
        break;
      case DocBlock::Kind::table:
        for (std::size_t r = 0; r < b.rows.size(); ++r) {
          out += "|";
          for (const auto& c : b.rows[r]) out += fmt::format(" {} |", md_cell(c));
          out += "\n";
          if (r == 0) {
            out += "|";
            for (std::size_t c = 0; c < b.rows[0].size(); ++c) out += "---|";
            out += "\n";
          }
        }
        out += "\n";
        break;
      case DocBlock::Kind::figure: out += fmt::format("![{}]({})\n\n*{}*\n\n", b.text, b.figure_file, b.text); break;
    }
  }
  return out;
}

std::string Document::html() const {
  std::string out =
      "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>stray report</title>\n"
      "<style>body{font-family:sans-serif;max-width:1100px;margin:2em auto;padding:0 1em;color:#222}"
      "table{border-collapse:collapse;margin:1em 0}td,th{border:1px solid #bbb;padding:3px 8px;text-align:left}"
      "th{background:#eee}img{max-width:100%;border:1px solid #ddd}code{background:#f4f4f4}"
      "figure{margin:1.5em 0}figcaption{font-style:italic;color:#555}</style></head><body>\n";
  for (const auto& b : blocks_) {
    switch (b.kind) {
      case DocBlock::Kind::title: out += "<h1>" + html_inline(b.text) + "</h1>\n"; break;
      case DocBlock::Kind::heading: out += "<h2>" + html_inline(b.text) + "</h2>\n"; break;
      case DocBlock::Kind::paragraph: out += "<p>" + html_inline(b.text) + "</p>\n"; break;
      case DocBlock::Kind::bullets:
        out += "<ul>\n";
        for (const auto& i : b.items) out += "<li>" + html_inline(i) + "</li>\n";
        out += "</ul>\n";
        break;
      case DocBlock::Kind::table:
        out += "<table>\n";
        for (std::size_t r = 0; r < b.rows.size(); ++r) {
          out += "<tr>";
          for (const auto& c : b.rows[r]) out += (r == 0 ? "<th>" : "<td>") + html_inline(c) + (r == 0 ? "</th>" : "</td>");
          out += "</tr>\n";
        }
        out += "</table>\n";
        break;
      case DocBlock::Kind::figure:
        out += "<figure><img alt=\"" + html_escape(b.text) + "\" src=\"data:image/png;base64," +
               base64_encode(b.figure_png) + "\"><figcaption>" + html_inline(b.text) + "</figcaption></figure>\n";
        break;
    }
  }
  out += "</body></html>\n";
  return out;
}

}  // namespace stray::study
