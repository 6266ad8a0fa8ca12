// The language server's publishDiagnostics text, written directly for speed (issue 15: a
// 1000-behavior file within 1 s), must be exactly what nlohmann's dump() of the same params
// gives: on the paper's file, a big generated one, and messages with quotes, control bytes,
// non-ASCII and invalid UTF-8.
#include <doctest/doctest.h>

#include <fstream>
#include <sstream>

#include "lang/lint.hpp"
#include "lsp/features.hpp"
#include "lsp_client.hpp"

using namespace sbs;
using namespace sbs::lsp;

namespace {
std::string slow(const lint_result& r, const text_snapshot& t, const std::string& uri, position_encoding e, int v) {
  json j{{"jsonrpc", "2.0"}, {"method", "textDocument/publishDiagnostics"}, {"params", diagnostics_params(r, t, uri, e, v)}};
  return j.dump(-1, ' ', false, json::error_handler_t::replace);
}
}  // namespace

TEST_CASE("the direct publishDiagnostics text is dump()'s") {
  std::vector<std::string> texts = {sbs_test::read_file(std::string(SBS_SOURCE_DIR) + "/rules/yamada-saito.sbs"),
                                    sbs::test::big_rule_file(24, 200),
                                    "states {\n  a = object(x)\n}\n"};  // an error
  REQUIRE(texts[0].size() > 1000);
  for (auto& text : texts) {
    text_snapshot snap(text);
    auto r = lint_source(text, "x.sbs");
    REQUIRE_FALSE(r.diagnostics.empty());
    for (auto e : {position_encoding::utf8, position_encoding::utf16})
      for (int version : {-1, 7})
        CHECK(diagnostics_message(r, snap, "file:///a%20b/x.sbs", e, version) ==
              slow(r, snap, "file:///a%20b/x.sbs", e, version));
  }
  // Messages and notes with every kind of byte, and more notes than are listed.
  text_snapshot snap("line one\nline \xc3\xa9 two\n");
  lint_result r;
  diagnostic d;
  d.pos = {2, 3};
  d.code = "tie";
  d.message = "quote \" backslash \\ tab \t nl \n cr \r bell \x07 del \x7f e\xcc\x81 bad \xff\xfe end";
  d.subject = "B-\"1\"";
  for (int k = 0; k < 20; ++k) d.notes.push_back({{1, k % 5 + 1}, "note " + std::to_string(k) + " \x01"});
  r.diagnostics.push_back(d);
  d.notes.clear();
  d.subject.clear();
  d.pos = {};
  r.diagnostics.push_back(d);
  for (auto e : {position_encoding::utf8, position_encoding::utf16})
    CHECK(diagnostics_message(r, snap, "file:///\xc3\xa9.sbs", e, 3) == slow(r, snap, "file:///\xc3\xa9.sbs", e, 3));
}
