#pragma once
/// A study's summary as a reader opens it: summary.md (Markdown, linking its pictures) and
/// index.html (the same rendered, with every picture of the folder shown and every data file
/// linked; one file, no scripts, openable from disk). Plots that could not be drawn are said in
/// both, and the study still writes them.

#include <filesystem>
#include <string>
#include <vector>

namespace splat {

/// Writes DIR/summary.md (markdown, then a "Plots not drawn" section of `notes` if any) and
/// DIR/index.html.
void write_summary_page(const std::filesystem::path& dir, const std::string& title,
                        const std::string& markdown, const std::vector<std::string>& notes);

/// A small Markdown subset as HTML: headings, paragraphs, pipe tables, `code`, *emphasis*,
/// [links](url); everything else escaped.
std::string markdown_to_html(const std::string& markdown);

}  // namespace splat
