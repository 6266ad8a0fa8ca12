// libFuzzer target: any bytes through parse + check + lint, and fmt. Besides crashes and
// sanitizer reports, it fails on broken promises: fmt must be idempotent, and a formatted
// file must compile exactly when the original does.
#include <cstdint>
#include <cstdlib>
#include <cstdio>
#include <string>
#include <string_view>

#include "lang/compile.hpp"
#include "lang/format.hpp"
#include "lang/lint.hpp"
#include "lang/lint_report.hpp"
#include "lang/sarif.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // Rule files are a few KB; bigger inputs only slow the search down.
  if (size > 8192) return 0;
  std::string_view text(reinterpret_cast<const char*>(data), size);
  sbs::lint_options opt;
  opt.max_cubes = 50;
  // A small work budget (counted, so the same input always takes the same path): hostile
  // inputs reach the give-up and sampling code quickly instead of running for seconds.
  opt.budget_seconds = 0.25;
  auto r = sbs::lint_source(text, "fuzz.sbs", opt);
  nlohmann::json ds = nlohmann::json::array(), cov = nlohmann::json::array();
  sbs::append_lint_json(r, "fuzz.sbs", ds, cov);
  (void)sbs::sarif_log(r.diagnostics, "fuzz").dump();
  auto once = sbs::format_source(text, "fuzz.sbs");
  if (once) {
    auto twice = sbs::format_source(*once, "fuzz.sbs");
    if (!twice || *twice != *once) {
      std::fprintf(stderr, "fmt is not idempotent\n");
      std::abort();
    }
    bool before = sbs::compile_source(text, "fuzz.sbs").rules.has_value();
    bool after = sbs::compile_source(*once, "fuzz.sbs").rules.has_value();
    if (before != after) {
      std::fprintf(stderr, "fmt changed whether the file compiles\n");
      std::abort();
    }
  }
  return 0;
}
