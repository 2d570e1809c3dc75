// The report being written: Markdown and a self-contained HTML page (figures inlined as SVG,
// no script, no network) with the same headings, paragraphs, tables and figures; every figure is
// also a DIR/<name>.svg file.
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace quadtune::report {

class Document {
 public:
  void heading(int level, const std::string& text);
  void paragraph(const std::string& text);
  void table(const std::vector<std::string>& header,
             const std::vector<std::vector<std::string>>& rows);
  // Adds DIR/<name>.svg and shows it with its caption.
  void figure(const std::string& name, const std::string& svg, const std::string& caption);

  std::string markdown() const { return md_; }
  std::string html(const std::string& title) const;
  const std::vector<std::pair<std::string, std::string>>& files() const { return files_; }

 private:
  std::string md_, body_;
  std::vector<std::pair<std::string, std::string>> files_;  // name, content
};

std::string html_escape(const std::string& s);
std::string fmt(double v, int significant = 4);  // "—" for NaN / null

}  // namespace quadtune::report
