#include "document.hpp"

#include <cmath>
#include <cstdint>
#include <cstdio>

namespace quadtune::report {

std::string html_escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '&':
        out += "&amp;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string fmt(double v, int significant) {
  if (!std::isfinite(v)) return std::isinf(v) ? (v > 0 ? "∞" : "−∞") : "—";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", significant, v);
  return buf;
}

void Document::heading(int level, const std::string& text) {
  md_ += std::string(static_cast<size_t>(level), '#') + " " + text + "\n\n";
  body_ += "<h" + std::to_string(level) + ">" + html_escape(text) + "</h" + std::to_string(level) +
           ">\n";
}

void Document::paragraph(const std::string& text) {
  md_ += text + "\n\n";
  body_ += "<p>" + html_escape(text) + "</p>\n";
}

void Document::table(const std::vector<std::string>& header,
                     const std::vector<std::vector<std::string>>& rows) {
  md_ += "|";
  body_ += "<table>\n<thead><tr>";
  for (const std::string& h : header) {
    md_ += " " + h + " |";
    body_ += "<th>" + html_escape(h) + "</th>";
  }
  md_ += "\n|";
  for (size_t i = 0; i < header.size(); ++i) md_ += "---|";
  md_ += "\n";
  body_ += "</tr></thead>\n<tbody>\n";
  for (const auto& row : rows) {
    md_ += "|";
    body_ += "<tr>";
    for (const std::string& c : row) {
      md_ += " " + c + " |";
      body_ += "<td>" + html_escape(c) + "</td>";
    }
    md_ += "\n";
    body_ += "</tr>\n";
  }
  md_ += "\n";
  body_ += "</tbody></table>\n";
}

namespace {

// A figure's file name from its input's stem and what it shows: at most 100 bytes, a longer one
// cut and told apart by an FNV-1a hash of the whole, so that NAME.svg fits any file system's
// 255-byte limit and two long stems do not collide.
std::string figure_file_name(const std::string& name) {
  constexpr size_t kMaxName = 100;
  if (name.size() <= kMaxName) return name;
  std::uint64_t h = 14695981039346656037ULL;
  for (unsigned char c : name) h = (h ^ c) * 1099511628211ULL;
  char tail[20];
  std::snprintf(tail, sizeof tail, "-%016llx", static_cast<unsigned long long>(h));
  return name.substr(0, kMaxName - 17) + tail;
}

}  // namespace

void Document::figure(const std::string& figure_name, const std::string& svg,
                      const std::string& caption) {
  const std::string name = figure_file_name(figure_name);
  files_.push_back({name + ".svg", svg});
  md_ += "![" + caption + "](" + name + ".svg)\n\n*" + caption + "*\n\n";
  // Inline the SVG without its XML prolog so that the page needs no other file.
  std::string inline_svg = svg;
  const size_t at = inline_svg.find("<svg");
  if (at != std::string::npos) inline_svg = inline_svg.substr(at);
  body_ += "<figure id=\"" + html_escape(name) + "\">\n" + inline_svg + "\n<figcaption>" +
           html_escape(caption) + "</figcaption></figure>\n";
}

std::string Document::html(const std::string& title) const {
  return "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>" +
         html_escape(title) +
         "</title>\n<style>\nbody{font-family:Helvetica,Arial,sans-serif;max-width:1100px;"
         "margin:2em auto;padding:0 1em;color:#222}\ntable{border-collapse:collapse;margin:1em 0}"
         "\nth,td{border:1px solid #bbb;padding:0.25em 0.6em;text-align:right}\nth{background:"
         "#f0f0f0}\ntd:first-child,th:first-child{text-align:left}\nfigure{margin:1.5em 0}\n"
         "figure svg{max-width:100%;height:auto}\nfigcaption{font-style:italic;color:#555}\n"
         "</style>\n</head>\n<body>\n" +
         body_ + "</body>\n</html>\n";
}

}  // namespace quadtune::report
