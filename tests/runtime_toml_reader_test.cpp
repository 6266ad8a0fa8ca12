// The one TOML reader (runtime/toml_reader.hpp): every refusal names the file, the line:col
// (not for a flag's text) and the dotted key; the known keys are listed where asked; the opt_
// readers leave what they do not find, the others say "missing".
#include <doctest/doctest.h>

#include <stdexcept>
#include <string>

#include "runtime/toml_reader.hpp"

namespace {

struct test_error : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class reader : public sbs::toml_reader {
 public:
  using toml_reader::toml_reader;

 protected:
  std::exception_ptr error(const std::string& message) const override { return std::make_exception_ptr(test_error(message)); }
};

template <class F>
std::string refusal(F&& f) {
  try {
    f();
  } catch (const test_error& e) {
    return e.what();
  }
  return "(accepted)";
}

}  // namespace

TEST_CASE("a refusal names the file, the line:col and the key; a flag's text has no line") {
  const reader r("f.toml");
  const auto root = r.parse("[a]\nx = \"s\"\ny = 5\n");
  const auto& a = r.sub(root, "", "a");
  CHECK(refusal([&] { r.num(a, "a", "x", 0, 1); }) == "f.toml:2:5: key 'a.x': expected a number, found a string");
  CHECK(refusal([&] { r.num(a, "a", "y", 0, 1); }) == "f.toml:3:5: key 'a.y': 5 is out of range [0, 1]");
  CHECK(refusal([&] { r.num(a, "a", "z", 0, 1); }) == "f.toml:1:1: key 'a.z': missing");
  CHECK(refusal([&] { r.sub(root, "", "b"); }) == "f.toml:1:1: key 'b': missing");  // at the table's start
  const reader flag("--physics y=5", false);
  const auto t = flag.parse("y = 5\n");
  CHECK(refusal([&] { flag.num(t, "physics", "y", 0, 1); }) == "--physics y=5: key 'physics.y': 5 is out of range [0, 1]");
  CHECK(refusal([&] { r.parse("x = [1,"); }).rfind("f.toml:1:", 0) == 0);
}

TEST_CASE("unknown keys are refused, with the known ones where asked") {
  const reader r("f.toml");
  const auto root = r.parse("good = 1\nbda = 2\n");
  CHECK(refusal([&] { r.only(root, "", {"good", "bad"}); }) == "f.toml:2:7: key 'bda': unknown key");  // at its value
  CHECK(refusal([&] { r.only(root, "", {"good", "bad"}, true); }) ==
        "f.toml:2:7: key 'bda': unknown key (known here: good, bad)");
  CHECK(refusal([&] { r.only(root, "", {"good", "bda"}); }) == "(accepted)");
}

TEST_CASE("the opt_ readers leave what they do not find and check what they do") {
  const reader r("f.toml");
  const auto root = r.parse("n = 2.5\ni = 3\nb = true\ns = \"x\"\nv = [1, 2.5]\nw = [1, \"a\"]\nf = inf\n");
  double d = -1;
  CHECK_FALSE(r.opt_num(root, "", "absent", d));
  CHECK(d == -1);
  CHECK(r.opt_num(root, "", "n", d, 0, 10));
  CHECK(d == 2.5);
  std::optional<double> od;
  CHECK(r.opt_num(root, "", "i", od));
  CHECK(od == 3.0);
  int i = 0;
  CHECK(r.opt_int(root, "", "i", i, 0, 5));
  CHECK(i == 3);
  CHECK(refusal([&] { r.opt_int(root, "", "n", i, 0, 5); }) == "f.toml:1:5: key 'n': expected an integer, found a number");
  bool b = false;
  CHECK(r.opt_flag(root, "", "b", b));
  CHECK(b);
  CHECK(refusal([&] { r.opt_flag(root, "", "i", b); }) == "f.toml:2:5: key 'i': expected true or false, found an integer");
  std::string s;
  CHECK(r.opt_str(root, "", "s", s));
  CHECK(s == "x");
  std::vector<double> v;
  CHECK(r.opt_nums(root, "", "v", v));
  CHECK(v == std::vector<double>{1, 2.5});
  CHECK(refusal([&] { r.opt_nums(root, "", "w", v); }) == "f.toml:6:9: key 'w[1]': expected a number, found a string");
  CHECK(v == std::vector<double>{1, 2.5});  // unchanged by the refusal
  CHECK(refusal([&] { r.opt_num(root, "", "f", d); }) == "f.toml:7:5: key 'f': must be a finite number");
  CHECK(refusal([&] { r.nums(root, "", "v", 0, 2); }) == "f.toml:5:9: key 'v[1]': 2.5 is out of range [0, 2]");
}
