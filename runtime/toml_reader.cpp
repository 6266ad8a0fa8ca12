// The one TOML value reader (runtime/toml_reader.hpp).
#include "runtime/toml_reader.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace sbs {

std::string toml_key(const std::string& prefix, std::string_view key) {
  return prefix.empty() ? std::string(key) : prefix + "." + std::string(key);
}

std::string toml_type_name(const toml::node& n) {
  switch (n.type()) {
    case toml::node_type::string: return "a string";
    case toml::node_type::integer: return "an integer";
    case toml::node_type::floating_point: return "a number";
    case toml::node_type::boolean: return "a boolean";
    case toml::node_type::table: return "a table";
    case toml::node_type::array: return "an array";
    default: return "a date/time";
  }
}

toml::table toml_reader::parse(const std::string& text) const {
  try {
    return toml::parse(text, file_);
  } catch (const toml::parse_error& e) {
    raise(fmt::format("{}:{}:{}: {}", file_, e.source().begin.line, e.source().begin.column, e.description()));
  }
}

void toml_reader::fail(const toml::node* n, const std::string& key, const std::string& msg) const {
  const auto line = n ? n->source().begin.line : 0;
  if (line > 0 && lines_) raise(fmt::format("{}:{}:{}: key '{}': {}", file_, line, n->source().begin.column, key, msg));
  raise(fmt::format("{}: key '{}': {}", file_, key, msg));
}

void toml_reader::only(const toml::table& t, const std::string& prefix, std::initializer_list<std::string_view> allowed,
                       bool name_known) const {
  for (auto&& [k, v] : t)
    if (std::find(allowed.begin(), allowed.end(), k.str()) == allowed.end())
      fail(&v, toml_key(prefix, k.str()),
           name_known ? fmt::format("unknown key (known here: {})", fmt::join(allowed, ", ")) : "unknown key");
}

void toml_reader::only(const toml::table& t, const std::string& prefix, const std::set<std::string>& allowed) const {
  for (auto&& [k, v] : t)
    if (!allowed.count(std::string(k.str()))) fail(&v, toml_key(prefix, k.str()), "unknown key");
}

const toml::node& toml_reader::need(const toml::table& t, const std::string& prefix, std::string_view k) const {
  if (auto* n = t.get(k)) return *n;
  fail(&t, toml_key(prefix, k), "missing");
}

const toml::table& toml_reader::table(const toml::node& n, const std::string& key) const {
  if (auto* t = n.as_table()) return *t;
  fail(&n, key, fmt::format("expected a table, found {}", toml_type_name(n)));
}

const toml::table& toml_reader::sub(const toml::table& t, const std::string& prefix, std::string_view k) const {
  return table(need(t, prefix, k), toml_key(prefix, k));
}

double toml_reader::number(const toml::node& n, const std::string& key, double lo, double hi) const {
  double v = 0;
  if (auto i = n.as_integer()) v = static_cast<double>(i->get());
  else if (auto f = n.as_floating_point()) v = f->get();
  else fail(&n, key, fmt::format("expected a number, found {}", toml_type_name(n)));
  if (!std::isfinite(v)) fail(&n, key, "must be a finite number");
  if (v < lo || v > hi) fail(&n, key, fmt::format("{} is out of range [{}, {}]", v, lo, hi));
  return v;
}

int toml_reader::integer(const toml::node& n, const std::string& key, long long lo, long long hi) const {
  auto i = n.as_integer();
  if (!i) fail(&n, key, fmt::format("expected an integer, found {}", toml_type_name(n)));
  if (i->get() < lo || i->get() > hi) fail(&n, key, fmt::format("{} is out of range [{}, {}]", i->get(), lo, hi));
  return static_cast<int>(i->get());
}

std::vector<double> toml_reader::numbers(const toml::node& n, const std::string& key, double lo, double hi) const {
  auto a = n.as_array();
  if (!a) fail(&n, key, fmt::format("expected an array of numbers, found {}", toml_type_name(n)));
  std::vector<double> v;
  for (std::size_t i = 0; i < a->size(); ++i) v.push_back(number((*a)[i], fmt::format("{}[{}]", key, i), lo, hi));
  return v;
}

double toml_reader::num(const toml::table& t, const std::string& prefix, std::string_view k, double lo,
                        double hi) const {
  return number(need(t, prefix, k), toml_key(prefix, k), lo, hi);
}

std::string toml_reader::str(const toml::table& t, const std::string& prefix, std::string_view k) const {
  std::string out;
  if (!opt_str(t, prefix, k, out)) need(t, prefix, k);  // says "missing"
  return out;
}

std::vector<double> toml_reader::nums(const toml::table& t, const std::string& prefix, std::string_view k, double lo,
                                      double hi) const {
  return numbers(need(t, prefix, k), toml_key(prefix, k), lo, hi);
}

bool toml_reader::opt_num(const toml::table& t, const std::string& prefix, std::string_view k, double& out, double lo,
                          double hi) const {
  auto* n = t.get(k);
  if (!n) return false;
  out = number(*n, toml_key(prefix, k), lo, hi);
  return true;
}

bool toml_reader::opt_num(const toml::table& t, const std::string& prefix, std::string_view k,
                          std::optional<double>& out, double lo, double hi) const {
  double v = 0;
  if (!opt_num(t, prefix, k, v, lo, hi)) return false;
  out = v;
  return true;
}

bool toml_reader::opt_int(const toml::table& t, const std::string& prefix, std::string_view k, int& out, int lo,
                          int hi) const {
  auto* n = t.get(k);
  if (!n) return false;
  out = integer(*n, toml_key(prefix, k), lo, hi);
  return true;
}

bool toml_reader::opt_flag(const toml::table& t, const std::string& prefix, std::string_view k, bool& out) const {
  auto* n = t.get(k);
  if (!n) return false;
  auto b = n->as_boolean();
  if (!b) fail(n, toml_key(prefix, k), fmt::format("expected true or false, found {}", toml_type_name(*n)));
  out = b->get();
  return true;
}

bool toml_reader::opt_str(const toml::table& t, const std::string& prefix, std::string_view k, std::string& out) const {
  auto* n = t.get(k);
  if (!n) return false;
  auto s = n->as_string();
  if (!s) fail(n, toml_key(prefix, k), fmt::format("expected a string, found {}", toml_type_name(*n)));
  out = s->get();
  return true;
}

bool toml_reader::opt_nums(const toml::table& t, const std::string& prefix, std::string_view k,
                           std::vector<double>& out) const {
  auto* n = t.get(k);
  if (!n) return false;
  constexpr double inf = std::numeric_limits<double>::infinity();
  out = numbers(*n, toml_key(prefix, k), -inf, inf);
  return true;
}

}  // namespace sbs
