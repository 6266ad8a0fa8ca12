// The front door: read -> parse -> check -> compile one table per set.
#include "compile.hpp"

#include <algorithm>

#include <fmt/core.h>

#include "checker.hpp"
#include "file_reader.hpp"
#include "parser.hpp"

namespace sbs {

compile_output compile_source(std::string_view text, const std::string& file_name) {
  compile_output out;
  out.source = std::string(text);
  auto parsed = parse(text, file_name);
  out.diagnostics = std::move(parsed.diagnostics);
  if (text.size() > parse_limits{}.max_bytes) return out;  // refused unread
  auto m = check(parsed.file, file_name, out.diagnostics);
  std::stable_sort(out.diagnostics.begin(), out.diagnostics.end(),
                   [](const diagnostic& a, const diagnostic& b) {
                     if (a.pos.line != b.pos.line) return a.pos.line < b.pos.line;
                     return a.pos.column < b.pos.column;
                   });
  if (has_errors(out.diagnostics)) return out;
  compiled_rules rules;
  for (size_t i = 0; i < m.sets.size(); ++i)
    rules.tables.push_back(decision_table::compile(m, static_cast<int>(i)));
  rules.model = std::move(m);
  out.rules = std::move(rules);
  return out;
}

std::optional<std::string> read_source_file(const std::string& path, std::string& error) {
  static_assert(parse_limits{}.max_bytes == max_rules_bytes);
  return read_whole_file(path, error, max_rules_bytes);
}

compile_output compile_file(const std::string& path, std::string& text) {
  std::string error;
  auto t = read_source_file(path, error);
  if (!t) {
    compile_output out;
    out.diagnostics.push_back(
        {path, {}, severity::error, "file", fmt::format("cannot read `{}`: {}", path, error), path, {}});
    text.clear();
    return out;
  }
  text = std::move(*t);
  return compile_source(text, path);
}

compile_output compile_file(const std::string& path) {
  std::string text;
  return compile_file(path, text);
}

}  // namespace sbs
