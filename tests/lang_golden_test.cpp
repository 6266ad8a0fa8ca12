// Golden cases: tests/golden/NAME.sbs is checked, and its diagnostics (as `sbs check` prints
// them) must equal tests/golden/NAME.expected byte for byte. To add a case, write the .sbs and
// the .expected by hand (or from `sbs check` after reading it carefully).
#include <doctest/doctest.h>

#include <filesystem>

#include "lang/compile.hpp"
#include "lang/diagnostic_printer.hpp"
#include "lang_test_util.hpp"

using namespace sbs;

TEST_CASE("golden .sbs files give exactly their expected diagnostics") {
  auto dir = std::filesystem::path(SBS_SOURCE_DIR) / "tests" / "golden";
  int cases = 0;
  for (auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.path().extension() != ".sbs") continue;
    auto name = entry.path().filename().string();
    auto expected_path = entry.path();
    expected_path.replace_extension(".expected");
    REQUIRE_MESSAGE(std::filesystem::exists(expected_path), name << " has no .expected");
    auto text = test::read_text(entry.path().string());
    auto out = compile_source(text, name);
    CHECK_MESSAGE(format_diagnostics(out.diagnostics, text) == test::read_text(expected_path.string()),
                  name);
    ++cases;
  }
  CHECK(cases >= 5);
}
