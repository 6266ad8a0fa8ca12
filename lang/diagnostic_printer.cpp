#include "diagnostic_printer.hpp"

#include <fmt/core.h>

#include "utf8.hpp"

namespace sbs {

namespace {
// The text of 1-based line `line`, without its line break; "" if there is no such line.
std::string_view line_of(std::string_view text, int line) {
  size_t start = 0;
  for (int l = 1; l < line; ++l) {
    size_t nl = text.find('\n', start);
    if (nl == std::string_view::npos) return {};
    start = nl + 1;
  }
  if (start > text.size()) return {};
  size_t end = text.find('\n', start);
  auto s = text.substr(start, end == std::string_view::npos ? text.size() - start : end - start);
  if (!s.empty() && s.back() == '\r') s.remove_suffix(1);
  return s;
}

// The source line and a caret under `column`. Control bytes print as '?' and bytes that are
// not UTF-8 as `<FF>` (as Clang does), so binary junk cannot garble a terminal and the caret
// stays under its character; very long lines are cut around the column.
void quote(std::string& out, std::string_view text, source_pos p) {
  if (!p.known() || text.empty()) return;
  auto line = line_of(text, p.line);
  size_t col = static_cast<size_t>(p.column > 0 ? p.column - 1 : 0);
  if (col > line.size()) col = line.size();
  std::string prefix;
  if (line.size() > 200) {
    size_t from = col > 80 ? col - 80 : 0;
    if (from > 0) prefix = "...";
    line = line.substr(from, 160);
    col -= from;
  }
  std::string shown = prefix, caret(prefix.size(), ' ');
  for (size_t i = 0; i < line.size();) {
    unsigned char c = static_cast<unsigned char>(line[i]);
    size_t n = utf8_length(line, i);
    if (n == 0) {
      shown += fmt::format("<{:02X}>", c);
      if (i < col) caret += "    ";
      ++i;
      continue;
    }
    if (n == 1) shown += (c < 0x20 && c != '\t') || c == 0x7f ? '?' : static_cast<char>(c);
    else shown += line.substr(i, n);
    if (i < col) caret += c == '\t' ? '\t' : ' ';  // one column per character
    i += n;
  }
  if (col > line.size()) caret.append(col - line.size(), ' ');
  out += shown;
  out += '\n';
  out += caret;
  out += "^\n";
}

std::string place(const std::string& file, source_pos p) {
  return p.known() ? fmt::format("{}:{}:{}", file, p.line, p.column) : file;
}
}  // namespace

const char* severity_name(severity s) {
  switch (s) {
    case severity::error: return "error";
    case severity::warning: return "warning";
    case severity::note: return "note";
  }
  return "error";
}

std::string format_diagnostic(const diagnostic& d, std::string_view text) {
  std::string out = fmt::format("{}: {}: {}", place(d.file, d.pos), severity_name(d.severity),
                                d.message);
  if (!d.code.empty()) out += fmt::format(" [{}]", d.code);
  out += '\n';
  quote(out, text, d.pos);
  for (auto& n : d.notes) {
    out += fmt::format("{}: note: {}\n", place(d.file, n.pos), n.message);
    quote(out, text, n.pos);
  }
  return out;
}

std::string format_diagnostics(const diagnostics& ds, std::string_view text) {
  std::string out;
  for (auto& d : ds) out += format_diagnostic(d, text);
  return out;
}

}  // namespace sbs
