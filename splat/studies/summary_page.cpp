#include "splat/studies/summary_page.hpp"

#include <algorithm>
#include <iostream>
#include <sstream>

#include <fmt/format.h>

#include "core/base/files.hpp"

namespace splat {

namespace fs = std::filesystem;

namespace {

std::string escape(const std::string& text) {
  std::string s;
  for (char c : text)
    s += c == '&' ? "&amp;" : c == '<' ? "&lt;" : c == '>' ? "&gt;" : c == '"' ? "&quot;" : std::string(1, c);
  return s;
}

// `code`, *emphasis* and [text](url) within one escaped line.
std::string inline_html(const std::string& line) {
  const std::string t = escape(line);
  std::string out;
  for (size_t i = 0; i < t.size(); ++i) {
    const char c = t[i];
    if (c == '`') {
      const size_t end = t.find('`', i + 1);
      if (end != std::string::npos) {
        out += "<code>" + t.substr(i + 1, end - i - 1) + "</code>";
        i = end;
        continue;
      }
    } else if (c == '*' && i + 1 < t.size() && t[i + 1] != ' ') {
      const size_t end = t.find('*', i + 1);
      if (end != std::string::npos) {
        out += "<em>" + t.substr(i + 1, end - i - 1) + "</em>";
        i = end;
        continue;
      }
    } else if (c == '[') {
      const size_t close = t.find("](", i);
      const size_t end = close == std::string::npos ? close : t.find(')', close);
      if (end != std::string::npos) {
        out += "<a href=\"" + t.substr(close + 2, end - close - 2) + "\">" + t.substr(i + 1, close - i - 1) +
               "</a>";
        i = end;
        continue;
      }
    }
    out += c;
  }
  return out;
}

std::vector<std::string> table_cells(const std::string& row) {
  std::vector<std::string> cells;
  std::string cell;
  for (size_t i = 1; i < row.size(); ++i) {  // past the first bar
    if (row[i] == '\\' && i + 1 < row.size() && row[i + 1] == '|') {
      cell += '|', ++i;
    } else if (row[i] == '|') {
      cells.push_back(cell), cell.clear();
    } else {
      cell += row[i];
    }
  }
  for (std::string& c : cells) {
    c.erase(0, c.find_first_not_of(' '));
    c.erase(c.find_last_not_of(' ') + 1);
  }
  return cells;
}

}  // namespace

std::string markdown_to_html(const std::string& markdown) {
  std::istringstream in(markdown);
  std::string html, paragraph, line;
  std::vector<std::string> table;
  auto flush = [&] {
    if (!paragraph.empty()) html += "<p>" + inline_html(paragraph) + "</p>\n", paragraph.clear();
    if (!table.empty()) {
      html += "<table>\n";
      for (size_t r = 0; r < table.size(); ++r) {
        if (r == 1 && table[r].find("---") != std::string::npos) continue;  // the header's rule
        html += "<tr>";
        for (const std::string& c : table_cells(table[r]))
          html += fmt::format("<{0}>{1}</{0}>", r == 0 ? "th" : "td", inline_html(c));
        html += "</tr>\n";
      }
      html += "</table>\n";
      table.clear();
    }
  };
  while (std::getline(in, line)) {
    if (line.rfind("|", 0) == 0) {
      if (!paragraph.empty()) flush();
      table.push_back(line);
      continue;
    }
    if (!table.empty()) flush();
    if (line.empty()) {
      flush();
    } else if (line.rfind("#", 0) == 0) {
      flush();
      const size_t level = std::min<size_t>(line.find_first_not_of('#'), 6);
      html += fmt::format("<h{0}>{1}</h{0}>\n", level,
                          inline_html(line.substr(std::min(level + 1, line.size()))));
    } else if (line.rfind("- ", 0) == 0) {
      flush();
      html += "<ul><li>" + inline_html(line.substr(2)) + "</li></ul>\n";
    } else {
      paragraph += (paragraph.empty() ? "" : " ") + line;
    }
  }
  flush();
  return html;
}

void write_summary_page(const fs::path& dir, const std::string& title, const std::string& markdown,
                        const std::vector<std::string>& notes) {
  std::string md = markdown;
  for (const std::string& n : notes) std::cerr << "splat: " << dir.string() << ": " << n << "\n";
  if (!notes.empty()) {
    md += "\n## Plots not drawn\n\n";
    for (const std::string& n : notes) md += "- " + n + "\n";
  }
  write_file_atomic((dir / "summary.md").string(), md);
  std::vector<std::string> pictures, data;
  for (const auto& entry : fs::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string(), ext = entry.path().extension().string();
    if (ext == ".png") pictures.push_back(name);
    if (ext == ".csv" || ext == ".json" || ext == ".gp" || ext == ".md" || ext == ".exr")
      data.push_back(name);
  }
  std::sort(pictures.begin(), pictures.end());
  std::sort(data.begin(), data.end());
  std::string html = fmt::format(
      "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>{}</title>\n<style>\n"
      "body {{ font-family: sans-serif; margin: 2em; max-width: 80em; }}\n"
      "table {{ border-collapse: collapse; margin: 1em 0; }} td, th {{ border: 1px solid #bbb; padding: "
      "0.2em 0.6em; "
      "text-align: right; }}\n"
      "figure {{ display: inline-block; margin: 0.5em; vertical-align: top; }} figure img {{ max-width: "
      "28em; }}\n"
      "code {{ background: #f2f2f2; }}\n</style></head><body>\n",
      escape(title));
  html += markdown_to_html(md);
  html += "<h2>Pictures</h2>\n";
  for (const std::string& p : pictures)
    html += fmt::format(
        "<figure><a href=\"{0}\"><img src=\"{0}\" alt=\"{0}\"></a><figcaption>{0}</figcaption></figure>\n",
        escape(p));
  html += "<h2>Data</h2>\n<ul>\n";
  for (const std::string& d : data) html += fmt::format("<li><a href=\"{0}\">{0}</a></li>\n", escape(d));
  html += "</ul>\n</body></html>\n";
  write_file_atomic((dir / "index.html").string(), html);
}

}  // namespace splat
