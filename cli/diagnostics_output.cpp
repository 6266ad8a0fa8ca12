#include "diagnostics_output.hpp"

#include <cstdio>

#include "lang/diagnostic_printer.hpp"

namespace sbs::cli {

void report(const diagnostics& ds, const std::string& text) {
  auto s = format_diagnostics(ds, text);
  std::fwrite(s.data(), 1, s.size(), stderr);
}

std::optional<compiled_rules> compile_and_report(const std::string& path, int* code, std::string* source) {
  std::string text;
  auto out = compile_file(path, text);
  report(out.diagnostics, text);
  if (source) *source = text;
  if (code) {
    bool unreadable = false;
    for (auto& d : out.diagnostics) unreadable |= d.code == "file" && d.severity == severity::error;
    *code = unreadable ? 2 : 1;
  }
  return std::move(out.rules);
}

}  // namespace sbs::cli
