#pragma once
// A report as a list of blocks (headings, paragraphs, bullet lists, tables, figures), rendered
// to Markdown and to one self-contained HTML page (figures as base64 PNG data URIs), so the two
// reports always say the same thing.
#include <string>
#include <vector>

namespace stray::study {

struct DocBlock {
  enum class Kind { title, heading, paragraph, bullets, table, figure };
  Kind kind = Kind::paragraph;
  std::string text;                            // title/heading/paragraph text, figure caption
  std::vector<std::string> items;              // bullets
  std::vector<std::vector<std::string>> rows;  // table: first row is the header
  std::string figure_file;                     // figure: file name beside the report
  std::string figure_png;                      // figure: PNG bytes
};

class Document {
 public:
  void title(std::string t) { add(DocBlock::Kind::title, std::move(t)); }
  void heading(std::string t) { add(DocBlock::Kind::heading, std::move(t)); }
  void paragraph(std::string t) { add(DocBlock::Kind::paragraph, std::move(t)); }
  void bullets(std::vector<std::string> items);
  void table(std::vector<std::vector<std::string>> rows);
  void figure(std::string file, std::string caption, std::string png_bytes);

  std::string markdown() const;
  std::string html() const;

 private:
  void add(DocBlock::Kind k, std::string text);
  std::vector<DocBlock> blocks_;
};

std::string base64_encode(const std::string& bytes);

}  // namespace stray::study
