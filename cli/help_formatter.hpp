#pragma once
// --help's layout of a command's footer (its DESCRIPTION, Examples:, Output:, Files:, the text
// its man page is made of, cli/docgen.cpp): paragraphs wrapped at 100 columns, each section
// after a blank line, indented lines (commands, columns) as written.
#include <sstream>
#include <string>

#include <CLI/CLI.hpp>

namespace sbs::cli {

/// CLI11's formatter with the footer laid out for a terminal.
class help_formatter : public CLI::Formatter {
 public:
  std::string make_footer(const CLI::App* app) const override {
    const std::string footer = app->get_footer();
    if (footer.empty()) return {};
    std::istringstream in(footer);
    std::string o;
    for (std::string line; std::getline(in, line);) {
      if (line == "Examples:" || line == "Output:" || line == "Files:") o += "\n";
      if (line.starts_with("  ")) {
        o += line + "\n";
        continue;
      }
      std::size_t col = 0;  // words to 100 columns; a word longer than that stands alone
      std::istringstream words(line);
      for (std::string w; words >> w;) {
        if (col > 0 && col + 1 + w.size() > width) o += "\n", col = 0;
        o += (col > 0 ? " " : "") + w;
        col += (col > 0 ? 1 : 0) + w.size();
      }
      o += "\n";
    }
    return o;
  }

 private:
  static constexpr std::size_t width = 100;  ///< columns of a wrapped paragraph
};

}  // namespace sbs::cli
