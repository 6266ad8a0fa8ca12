// check + lint on source text. Kept apart from lint.cpp so that lint_model can be used (and
// tested) without the parser.
#include <cctype>
#include <set>
#include <tuple>

#include "compile.hpp"
#include "lint.hpp"

namespace sbs {

namespace {
// The identifier that starts at `pos` in `text`, or "": the subject of a checker diagnostic
// that did not name one (the checker points at the offending name).
std::string identifier_at(std::string_view text, source_pos pos) {
  if (!pos.known()) return {};
  std::size_t at = 0;
  for (int line = 1; line < pos.line; ++line) {
    at = text.find('\n', at);
    if (at == std::string_view::npos) return {};
    ++at;
  }
  at += static_cast<std::size_t>(std::max(pos.column, 1) - 1);
  auto word = [&](std::size_t i) {
    return i < text.size() && (std::isalnum(static_cast<unsigned char>(text[i])) || text[i] == '_');
  };
  if (at >= text.size() || !std::isalpha(static_cast<unsigned char>(text[at]))) return {};
  std::size_t end = at;
  while (true) {
    while (word(end)) ++end;
    if (end + 1 < text.size() && text[end] == '-' && word(end + 1)) ++end;
    else break;
  }
  return std::string(text.substr(at, end - at));
}
}  // namespace

lint_result lint_source(std::string_view text, const std::string& file_name,
                        const lint_options& options) {
  auto compiled = compile_source(text, file_name);
  lint_result out;
  out.diagnostics = std::move(compiled.diagnostics);
  for (auto& d : out.diagnostics) {
    if (d.file.empty()) d.file = file_name;
    if (d.subject.empty() && d.code != "syntax") d.subject = identifier_at(text, d.pos);
  }
  if (compiled.rules && !has_errors(out.diagnostics)) {
    auto m = compiled.rules->model;
    m.file = file_name;
    // One finding per code and place (below), so one tie per behavior is all that shows.
    auto opt = options;
    opt.every_tie = false;
    auto r = lint_model(m, opt);
    // The checker may already warn about some of what lint finds: keep one of each (the first
    // for a code and a place; a dead rule of two sets is reported in the first).
    std::set<std::tuple<std::string, int, int>> seen;
    for (auto& e : out.diagnostics) seen.insert({e.code, e.pos.line, e.pos.column});
    for (auto& d : r.diagnostics)
      if (seen.insert({d.code, d.pos.line, d.pos.column}).second) out.diagnostics.push_back(std::move(d));
    out.coverage = std::move(r.coverage);
  }
  return out;
}

}  // namespace sbs
