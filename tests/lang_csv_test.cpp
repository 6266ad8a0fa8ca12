// The one CSV writer and reader (lang/csv.hpp) and the one time format (lang/seconds.hpp).
#include <doctest/doctest.h>

#include <string>
#include <vector>

#include "lang/csv.hpp"
#include "lang/seconds.hpp"

using namespace sbs;

namespace {
std::vector<std::vector<std::string>> read_all(const std::string& text) {
  csv_reader r(text);
  std::vector<std::vector<std::string>> out;
  std::vector<std::string> f;
  while (r.next(f)) out.push_back(f);
  return out;
}
}  // namespace

TEST_CASE("a field is quoted only when it must be, its quotes doubled") {
  CHECK(csv_field("r1") == "r1");
  CHECK(csv_field("") == "");
  CHECK(csv_field("r,1") == "\"r,1\"");
  CHECK(csv_field("say \"hi\"") == "\"say \"\"hi\"\"\"");
  CHECK(csv_field("two\nlines") == "\"two\nlines\"");
  CHECK(csv_field("cr\r") == "\"cr\r\"");
}

TEST_CASE("hostile names read back as they were written, one field each") {
  const std::vector<std::string> names = {"r,1 \"q\"\n", "\"", ",", "\r\n", "plain", "", "a\"\"b", "x,\"y\",z\r"};
  std::string text = "time,robot,situation\n";
  for (const auto& n : names) text += "0.1," + csv_field(n) + ",S1\n";
  const auto rows = read_all(text);
  REQUIRE(rows.size() == names.size() + 1);
  CHECK(rows[0] == std::vector<std::string>{"time", "robot", "situation"});
  for (std::size_t i = 0; i < names.size(); ++i) {
    CAPTURE(i);
    CHECK(rows[i + 1] == std::vector<std::string>{"0.1", names[i], "S1"});
  }
}

TEST_CASE("the reader: CRLF, empty fields, blank lines, lines of a record, bad quoting") {
  CHECK(read_all("a,b\r\n,\r\n\r\nc\n") ==
        std::vector<std::vector<std::string>>{{"a", "b"}, {"", ""}, {"c"}});
  CHECK(read_all("a,") == std::vector<std::vector<std::string>>{{"a", ""}});
  csv_reader r("h\n\"x\ny\",1\nlast\n");
  std::vector<std::string> f;
  REQUIRE(r.next(f));
  CHECK(r.line() == 1);
  REQUIRE(r.next(f));
  CHECK(r.line() == 2);
  CHECK(f == std::vector<std::string>{"x\ny", "1"});
  REQUIRE(r.next(f));
  CHECK(r.line() == 4);  // the quoted line break counts
  CHECK_FALSE(r.next(f));
  CHECK_THROWS_AS(read_all("a\n\"open,1\n"), csv_error);
  try {
    read_all("a\n\"q\"x,1\n");
    FAIL("text after a closing quote was read");
  } catch (const csv_error& e) {
    CHECK(e.line == 2);
    CHECK(std::string(e.what()) == "text after a closing quote");
  }
}

TEST_CASE("times print as the decimal of their cycles") {
  double t = 0;
  for (int i = 0; i < 597; ++i) t += 0.1;  // a sum of cycles drifts
  CHECK(t != 59.7);
  CHECK(seconds_text(t) == "59.7");
  CHECK(exact_seconds(t) == 59.7);
  CHECK(seconds_text(3 * 0.1) == "0.3");  // 0.30000000000000004
  CHECK(seconds_text(600) == "600");
  CHECK(seconds_text(0.001) == "0.001");
  CHECK(seconds_text(-1) == "-1");
  CHECK(seconds_text(1e9 + 0.1) == "1000000000.1");
  CHECK(exact_seconds(exact_seconds(t)) == exact_seconds(t));  // idempotent: a merge reads back what it wrote
}
