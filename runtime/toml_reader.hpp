#pragma once
// The one reader of checked values out of a parsed TOML file, for robot model files
// (runtime/robot_model_file.cpp) and scenario files (sim/scenario_reader.cpp): every refusal
// names the file, the line:col and the dotted key, in the same words in both. A reader of one
// kind of file derives from it and says which error it throws (error). Not installed: it
// includes toml++.
#include <exception>
#include <initializer_list>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <toml++/toml.h>
#include <vector>

namespace sbs {

/// "prefix.key", or "key" at the top level.
std::string toml_key(const std::string& prefix, std::string_view key);

/// The kind of a TOML value with its article, as a message names it: "a string", "an integer".
std::string toml_type_name(const toml::node& n);

/// Reads one file's values; the key arguments are a table's dotted name (`prefix`, "" at the
/// top) and a key in it. The `opt_` readers leave `out` as it is and return false when the key
/// is absent; the others say "missing".
class toml_reader {
 public:
  /// Reads `file` (the name its messages give); `lines`: messages give line:col (false: the
  /// text is a command-line flag's, whose line and column say nothing).
  explicit toml_reader(std::string file, bool lines = true) : file_(std::move(file)), lines_(lines) {}
  virtual ~toml_reader() = default;

  /// Parses `text`; a syntax error is raised as "FILE:LINE:COL: what".
  toml::table parse(const std::string& text) const;

  /// Raises "FILE:LINE:COL: key 'KEY': MSG" (without line:col when `n` has none).
  [[noreturn]] void fail(const toml::node* n, const std::string& key, const std::string& msg) const;

  /// Every key of `t` must be in `allowed`: a misspelt key must not fall back to a default.
  /// `name_known`: the message lists the known keys.
  void only(const toml::table& t, const std::string& prefix, std::initializer_list<std::string_view> allowed,
            bool name_known = false) const;
  /// The same with a set of names (no list in the message).
  void only(const toml::table& t, const std::string& prefix, const std::set<std::string>& allowed) const;

  /// The node of a required key.
  const toml::node& need(const toml::table& t, const std::string& prefix, std::string_view k) const;
  /// `n` as a table (key: its name).
  const toml::table& table(const toml::node& n, const std::string& key) const;
  /// The required table `k` of `t`.
  const toml::table& sub(const toml::table& t, const std::string& prefix, std::string_view k) const;

  /// `n` as a finite number in [lo, hi] (an integer reads as its value).
  double number(const toml::node& n, const std::string& key, double lo, double hi) const;
  /// `n` as an integer in [lo, hi].
  int integer(const toml::node& n, const std::string& key, long long lo, long long hi) const;
  /// `n` as an array of finite numbers, each in [lo, hi].
  std::vector<double> numbers(const toml::node& n, const std::string& key, double lo, double hi) const;

  /// The required number `k` in [lo, hi].
  double num(const toml::table& t, const std::string& prefix, std::string_view k, double lo, double hi) const;
  /// The required string `k`.
  std::string str(const toml::table& t, const std::string& prefix, std::string_view k) const;
  /// The required array of numbers `k`, each in [lo, hi].
  std::vector<double> nums(const toml::table& t, const std::string& prefix, std::string_view k, double lo,
                           double hi) const;

  /// Number `k`, when given, in [lo, hi].
  bool opt_num(const toml::table& t, const std::string& prefix, std::string_view k, double& out,
               double lo = -1e300, double hi = 1e300) const;
  bool opt_num(const toml::table& t, const std::string& prefix, std::string_view k, std::optional<double>& out,
               double lo = -1e300, double hi = 1e300) const;
  /// Integer `k`, when given, in [lo, hi].
  bool opt_int(const toml::table& t, const std::string& prefix, std::string_view k, int& out, int lo, int hi) const;
  /// Boolean `k`, when given.
  bool opt_flag(const toml::table& t, const std::string& prefix, std::string_view k, bool& out) const;
  /// String `k`, when given.
  bool opt_str(const toml::table& t, const std::string& prefix, std::string_view k, std::string& out) const;
  /// Array of numbers `k`, when given (any finite values).
  bool opt_nums(const toml::table& t, const std::string& prefix, std::string_view k, std::vector<double>& out) const;

  /// The file the messages name.
  const std::string& file() const { return file_; }

 protected:
  /// The file kind's error with `message`, to be thrown (never null). Returned, not thrown, so
  /// that raise is [[noreturn]] to the compiler: it does not see through a virtual call.
  virtual std::exception_ptr error(const std::string& message) const = 0;

 private:
  /// Throws error(message).
  [[noreturn]] void raise(const std::string& message) const { std::rethrow_exception(error(message)); }

  std::string file_;
  bool lines_ = true;
};

}  // namespace sbs
