#pragma once
// Edits of a rule file as text (`sbs improve`, docs/evidence.md): the places a search may change
// (an action's numbers, a recognizer parameter, a behavior's action, a set's members), and the
// application of a list of edits to the original text, each marked by a comment on its own
// line, the result laid out like `sbs fmt`. Works on the parser's syntax tree, so every
// comment of the file stays where it was; knows nothing of robots (the limits a number must
// keep are the caller's: lab/improve.cpp takes them from runtime/robot_model.hpp).
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace sbs {

/// What a number of a rule file means, for the limits it must keep.
enum class number_kind {
  wheel_speed,  ///< drive(L, R): a wheel speed, mm/s
  turn_speed,   ///< turn(A, V) / turn-toward(robot, V): the wheel speed while turning, mm/s
  duration,     ///< `for D` of a step, in ms or s as written
  angle,        ///< turn(A): deg
  parameter,    ///< a recognizer parameter (its unit as written)
};

/// One number the search may change.
struct number_site {
  std::string key;        ///< stable name: "push-straight.1.left", "recognizer.push-travel"
  std::string owner;      ///< the action's name, or "recognizer"
  std::string what;       ///< in words: "push-straight: step 1's left wheel speed"
  number_kind kind = number_kind::parameter;
  std::string parameter;  ///< kind parameter: the parameter's name ("push-travel")
  double value = 0;       ///< as written, in `unit`
  std::string unit;       ///< as written: "mm/s", "ms", "s", "deg", "mm", "%" or "" (bare)
  std::size_t begin = 0, end = 0;  ///< byte span of the quantity in the text
  std::size_t item_line = 0;       ///< byte offset of the line its item (action, parameter) starts on
};

/// One behavior whose action the search may change.
struct behavior_site {
  std::string id;      ///< "B-3"
  std::string set;     ///< the set it is declared in
  std::string action;  ///< its action as written
  std::size_t begin = 0, end = 0;  ///< byte span of the action name
  std::size_t item_line = 0;       ///< byte offset of its line
};

/// One set the search may add a behavior to.
struct set_site {
  std::string name;
  std::size_t close = 0;  ///< byte offset of its closing '}'
};

/// Every place of a file an edit can touch, in file order.
struct edit_sites {
  std::vector<number_site> numbers;
  std::vector<behavior_site> behaviors;
  std::vector<set_site> sets;
  std::string id_prefix = "B-";  ///< the prefix of the file's first behavior ID ("B-" for "B-12")
  int max_number = 0;            ///< the largest behavior number in the file
  const number_site* find_number(std::string_view key) const;
  const behavior_site* find_behavior(std::string_view id) const;
};

/// The edit sites of `text`; nullopt when it does not parse.
std::optional<edit_sites> find_edit_sites(std::string_view text, const std::string& file_name);

/// One edit of the original file.
struct rule_edit {
  enum class kind { number, action, add_behavior };
  kind k = kind::number;
  /// number: the site's key; action: the behavior's ID; add_behavior: the set's name.
  std::string target;
  /// number: the new value in the site's unit; unused otherwise.
  double value = 0;
  /// action, add_behavior: the action's name.
  std::string action;
  /// add_behavior: the IF part's literals ("forward-object", "not no-rotation"), and the ID.
  std::vector<std::string> condition;
  std::string id;
  bool operator==(const rule_edit&) const = default;
};

/// A number as the file writes it: at most 3 decimals, no trailing zeros ("84", "0.45").
std::string number_text(double v);

/// The edit in words, as its marking comment says it: "push-straight: step 1's left wheel
/// speed 60 -> 84 mm/s", "B-3's action push-clockwise -> push-straight", "added to SBS-1:
/// B-22: if forward-object and back-light then direction-change". `sites` are the original's.
std::string describe_edit(const rule_edit& e, const edit_sites& sites);

/// What a chain of edits (in the order a search found them) changes in the end: the last edit
/// of each number and of each behavior's action, at the place of its first, without those that
/// set a number or an action back to what the original (`sites`) has; additions all stay.
std::vector<rule_edit> net_edits(const std::vector<rule_edit>& edits, const edit_sites& sites);

/// `text` with `edits` applied (net_edits: one edit per number site and per behavior),
/// each marked by a comment line "# sbs improve: <describe_edit>" above its item, optional
/// `header` comment lines (each without '#') at the top, then formatted like `sbs fmt`.
/// nullopt and the reason in `error` when an edit names no site or the result does not parse.
std::optional<std::string> apply_edits(std::string_view text, const std::string& file_name,
                                       const std::vector<rule_edit>& edits,
                                       const std::vector<std::string>& header, std::string& error);

}  // namespace sbs
