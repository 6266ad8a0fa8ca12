// The parser: PEGTL actions that build the syntax tree (ast.hpp) from the grammar
// (grammar.hpp), and a control that turns must<> failures into diagnostics
// (grammar_errors.hpp) and limits the nesting depth.
#include "parser.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cstdint>
#include <map>

#include <fmt/core.h>

#include "grammar.hpp"
#include "grammar_errors.hpp"
#include "suggest.hpp"
#include "utf8.hpp"

namespace sbs {
namespace {

namespace pegtl = tao::pegtl;
namespace g = sbs::grammar;

/// Thrown when a file has more syntax errors than parse_limits::max_errors.
struct too_many_errors {};

source_pos pos_of(const pegtl::position& p) {
  return {static_cast<int>(p.line), static_cast<int>(p.column)};
}

/// What the parser found where it expected something else: "found `then`".
std::string describe_found(const char* cur, const char* end) {
  if (cur >= end) return "found end of file";
  unsigned char c = static_cast<unsigned char>(*cur);
  if (c == '\n' || c == '\r') return "found end of line";
  if (std::isalnum(c) || c == '_') {
    const char* p = cur;
    while (p < end && p - cur < 40 &&
           (std::isalnum(static_cast<unsigned char>(*p)) || *p == '_' || *p == '-' || *p == '.'))
      ++p;
    return fmt::format("found `{}`", std::string_view(cur, static_cast<size_t>(p - cur)));
  }
  if (c >= 0x20 && c < 0x7f) return fmt::format("found '{}'", static_cast<char>(c));
  // A character beyond ASCII is named as the editor shows it, with its code point; bytes that
  // are not UTF-8 (or a control character) as bytes.
  const std::string_view rest(cur, static_cast<size_t>(end - cur));
  if (size_t n = utf8_length(rest, 0); n > 1)
    return fmt::format("found '{}' (U+{:04X})", rest.substr(0, n), static_cast<std::uint32_t>(utf8_code_point(rest, 0, n)));
  return fmt::format("found byte 0x{:02x}", c);
}

struct parse_state {
  const parse_limits& limits;
  const std::string& file_name;
  ast::file file;
  diagnostics diags;
  std::map<std::size_t, ast::comment> comments;  // by byte: recovery may read one twice
  int depth = 0;
  bool in_duration = false;  // parsing the D of `for D`: its units are ms and s
  ast::name item_name;  // the leading name of the item being parsed, if any

  // The item being built; reset when an item starts.
  ast::expression expr;
  std::vector<int> stack;
  ast::sensor_group group;
  ast::state_decl state;
  source_pos never_pos;
  ast::action_decl action;
  ast::step step;
  ast::parameter param;
  ast::situation_decl situation;
  ast::name initial;
  ast::behavior_decl behavior;

  void reset() {
    item_name = {};
    expr = {};
    stack.clear();
    depth = 0;
    in_duration = false;
  }

  ast::expression take_expr() {
    ast::expression e = std::move(expr);
    e.root = stack.empty() ? -1 : stack.back();
    expr = {};
    stack.clear();
    return e;
  }

  std::map<std::size_t, ast::token> tokens;  // by byte, as comments
  template <class Iterator>
  void record_token(ast::token::kind k, const Iterator& at, std::string_view text);

  void error(source_pos p, std::string message) {
    if (diags.size() >= limits.max_errors) {
      diags.push_back({file_name, p, severity::error, "syntax",
                       fmt::format("too many errors ({}); giving up on this file",
                                   limits.max_errors),
                       {}, {}});
      throw too_many_errors{};
    }
    diags.push_back({file_name, p, severity::error, "syntax", std::move(message), {}, {}});
  }

  template <class Input>
  void syntax_error(const Input& in, const char* message) {
    if (!item_name.text.empty()) file.broken_items.push_back(std::move(item_name));
    item_name = {};
    error(pos_of(in.position()),
          fmt::format("{}, {}", message, describe_found(in.current(), in.end())));
  }

  template <class S>
  S* current() {
    return file.sections.empty() ? nullptr : std::get_if<S>(&file.sections.back());
  }

  int push_node(ast::expression::node n, const pegtl::position& p) {
    if (expr.nodes.size() >= limits.max_expression_nodes) {
      error(pos_of(p), fmt::format("expression too long (more than {} names and operators)",
                                   limits.max_expression_nodes));
      throw pegtl::parse_error("expression too long", p);
    }
    expr.nodes.push_back(std::move(n));
    return static_cast<int>(expr.nodes.size()) - 1;
  }
  int pop() {
    if (stack.empty()) return -1;
    int v = stack.back();
    stack.pop_back();
    return v;
  }
};

// ---- tokens: the rules that are one token each, recorded for the formatter ----------------

template <class Str>
constexpr bool is_keyword_rule(const g::keyword<Str>*) { return true; }
constexpr bool is_keyword_rule(const void*) { return false; }

template <class Rule>
constexpr std::optional<ast::token::kind> token_kind() {
  using k = ast::token::kind;
  if constexpr (is_keyword_rule(static_cast<const Rule*>(nullptr))) return k::keyword;
  else if constexpr (std::is_same_v<Rule, g::identifier>) return k::name;
  else if constexpr (std::is_base_of_v<g::quantity, Rule> || std::is_base_of_v<g::sensor_index, Rule>)
    return k::number;
  else if constexpr (std::is_base_of_v<g::string_lit, Rule>) return k::string;
  else if constexpr (std::is_base_of_v<g::lbrace, Rule> || std::is_base_of_v<g::rbrace, Rule> ||
                     std::is_base_of_v<g::lparen, Rule> || std::is_base_of_v<g::rparen, Rule> ||
                     std::is_base_of_v<g::equals, Rule> || std::is_base_of_v<g::colon, Rule> ||
                     std::is_base_of_v<g::comma, Rule> || std::is_base_of_v<g::arrow, Rule>)
    return k::punct;
  else return std::nullopt;
}

// ---- control: must<> failures become diagnostics; nesting is limited ----------------------

template <class Rule>
struct raising_control : pegtl::normal<Rule> {
  /// A token rule that matched while actions are on (not inside at<>/not_at<>) is recorded.
  template <pegtl::apply_mode A, pegtl::rewind_mode M, template <class...> class Action,
            template <class...> class Control, class Input, class... States>
  [[nodiscard]] static bool match(Input& in, States&&... st) {
    if constexpr (constexpr auto kind = token_kind<Rule>(); kind && A == pegtl::apply_mode::action) {
      auto begin = in.iterator();
      const char* from = in.current();
      bool ok = pegtl::normal<Rule>::template match<A, M, Action, Control>(in, st...);
      if (ok) (st.record_token(*kind, begin, std::string_view(from, static_cast<std::size_t>(in.current() - from))), ...);
      return ok;
    } else {
      return pegtl::normal<Rule>::template match<A, M, Action, Control>(in, st...);
    }
  }

  template <class Input, class... States>
  [[noreturn]] static void raise(const Input& in, States&&... st) {
    static_assert(g::error_message<Rule> != nullptr, "a rule under must<> needs a message");
    (st.syntax_error(in, g::error_message<Rule>), ...);
    throw pegtl::parse_error(g::error_message<Rule>, in);
  }
};

template <class Rule>
struct control : raising_control<Rule> {};

// A unit that is none of the grammar's: name the word, list the units, suggest the nearest
// (for a duration, the nearest duration unit).
template <>
struct control<g::unit> : pegtl::normal<g::unit> {
  template <class Input>
  [[noreturn]] static void raise(const Input& in, parse_state& st) {
    pegtl::memory_input word_in(in.current(), in.end(), "");
    (void)pegtl::parse<g::unit_word>(word_in);
    std::string_view word(in.current(), static_cast<std::size_t>(word_in.current() - in.current()));
    std::vector<std::string> all(g::unit_names.begin(), g::unit_names.end());
    std::vector<std::string> candidates = st.in_duration ? std::vector<std::string>{"ms", "s"} : all;
    std::string list;
    for (auto& u : all) list += (list.empty() ? "" : ", ") + u;
    if (!st.item_name.text.empty()) st.file.broken_items.push_back(std::move(st.item_name));
    st.item_name = {};
    st.error(pos_of(in.position()), fmt::format("unknown unit '{}'; units are {}{}", word, list,
                                                did_you_mean(word, candidates)));
    throw pegtl::parse_error(g::error_message<g::unit>, in);
  }
};

template <>
struct control<g::duration> : raising_control<g::duration> {
  template <class Input>
  static void start(const Input&, parse_state& st) { st.in_duration = true; }
  template <class Input>
  static void success(const Input&, parse_state& st) { st.in_duration = false; }
  template <class Input>
  static void failure(const Input&, parse_state& st) { st.in_duration = false; }
  template <class Input>
  static void unwind(const Input&, parse_state& st) { st.in_duration = false; }
};

template <>
struct control<g::factor> : raising_control<g::factor> {
  template <class Input>
  static void start(const Input& in, parse_state& st) {
    if (++st.depth > st.limits.max_nesting) {
      st.error(pos_of(in.position()),
               fmt::format("expression nested too deeply (more than {} levels of `not` and "
                           "parentheses)",
                           st.limits.max_nesting));
      throw pegtl::parse_error("nested too deeply", in);
    }
  }
  template <class Input>
  static void success(const Input&, parse_state& st) { --st.depth; }
  template <class Input>
  static void failure(const Input&, parse_state& st) { --st.depth; }
};

// ---- actions ------------------------------------------------------------------------------

template <class Rule>
struct action : pegtl::nothing<Rule> {};

ast::name name_of(const auto& in) { return {in.string(), pos_of(in.position())}; }

ast::quantity quantity_of(std::string_view text, source_pos pos) {
  ast::quantity q;
  q.pos = pos;
  std::string s(text);
  size_t i = 0;
  while (i < s.size() && (std::isdigit(static_cast<unsigned char>(s[i])) || s[i] == '.' ||
                          (i == 0 && (s[i] == '-' || s[i] == '+'))))
    ++i;
  q.number = s.substr(0, i);
  const char* b = q.number.data();
  if (!q.number.empty() && *b == '+') ++b;
  std::from_chars(b, q.number.data() + q.number.size(), q.value);
  size_t j = i;
  while (j < s.size() && (s[j] == ' ' || s[j] == '\t')) ++j;
  q.unit = s.substr(j);
  return q;
}
ast::quantity quantity_of(const auto& in) { return quantity_of(in.string_view(), pos_of(in.position())); }

template <class Iterator>
void parse_state::record_token(ast::token::kind k, const Iterator& at, std::string_view text) {
  source_pos p{static_cast<int>(at.line), static_cast<int>(at.column)};
  std::string t(text);
  if (k == ast::token::kind::number) {
    auto q = quantity_of(text, p);
    t = q.unit.empty() ? q.number : q.number + " " + q.unit;
  }
  tokens.emplace(at.byte, ast::token{k, std::move(t), p, at.byte});
}

std::string unescape(std::string_view quoted) {
  std::string out;
  for (size_t i = 1; i + 1 < quoted.size(); ++i) {
    if (quoted[i] == '\\' && i + 2 < quoted.size()) ++i;
    out += quoted[i];
  }
  return out;
}

template <>
struct action<g::comment> {
  template <class Input>
  static void apply(const Input& in, parse_state& st) {
    std::size_t byte = in.iterator().byte;
    std::string text = in.string();
    if (!text.empty() && text.back() == '\r') text.pop_back();
    // Own line when only blanks precede it on its line.
    const char* b = in.begin();
    const char* line_begin = b - (in.iterator().column - 1);
    bool own = true;
    for (const char* p = line_begin; p < b; ++p)
      if (*p != ' ' && *p != '\t') own = false;
    st.comments.emplace(byte, ast::comment{std::move(text), pos_of(in.position()), byte, own});
  }
};

// expressions
template <>
struct action<g::expr_name> {
  template <class Input>
  static void apply(const Input& in, parse_state& st) {
    ast::expression::node n;
    n.kind = ast::expression::op::name;
    n.name = in.string();
    n.pos = pos_of(in.position());
    st.stack.push_back(st.push_node(std::move(n), in.position()));
  }
};
template <ast::expression::op Op>
struct unary_action {
  template <class Input>
  static void apply(const Input& in, parse_state& st) {
    ast::expression::node n;
    n.kind = Op;
    n.lhs = st.pop();
    n.pos = pos_of(in.position());
    st.stack.push_back(st.push_node(std::move(n), in.position()));
  }
};
template <ast::expression::op Op>
struct binary_action {
  template <class Input>
  static void apply(const Input& in, parse_state& st) {
    ast::expression::node n;
    n.kind = Op;
    n.rhs = st.pop();
    n.lhs = st.pop();
    n.pos = pos_of(in.position());
    st.stack.push_back(st.push_node(std::move(n), in.position()));
  }
};
template <>
struct action<g::not_factor> : unary_action<ast::expression::op::not_> {};
template <>
struct action<g::paren> : unary_action<ast::expression::op::paren> {};
template <>
struct action<g::and_tail> : binary_action<ast::expression::op::and_> {};
template <>
struct action<g::or_tail> : binary_action<ast::expression::op::or_> {};

// section headers and ends
template <class Section>
struct open_section {
  template <class Input>
  static void apply(const Input& in, parse_state& st) {
    Section s;
    s.pos = pos_of(in.position());
    st.file.sections.emplace_back(std::move(s));
    st.reset();
  }
};
template <>
struct action<g::kw_sensors> : open_section<ast::sensors_section> {};
template <>
struct action<g::kw_states> : open_section<ast::states_section> {};
template <>
struct action<g::kw_actions> : open_section<ast::actions_section> {};
template <>
struct action<g::kw_recognizer> : open_section<ast::recognizer_section> {};
template <>
struct action<g::kw_situations> : open_section<ast::situations_section> {};
template <>
struct action<g::kw_sbs> : open_section<ast::sbs_section> {};
template <>
struct action<g::kw_default> : open_section<ast::default_section> {};

template <>
struct action<g::section_close> {
  template <class Input>
  static void apply(const Input& in, parse_state& st) {
    if (in.size() == 0 || st.file.sections.empty()) return;
    std::visit(
        [&](auto& s) {
          if constexpr (requires { s.end; }) s.end = pos_of(in.position());
        },
        st.file.sections.back());
  }
};
template <>
struct action<g::missing_rbrace> {
  template <class Input>
  static void apply(const Input& in, parse_state& st) {
    st.syntax_error(in.input(), g::error_message<g::missing_rbrace>);
  }
};

// sensors
template <>
struct action<g::group_name> {
  template <class Input>
  static void apply(const Input& in, parse_state& st) {
    st.reset();
    st.group = {name_of(in), {}, {}};
    st.item_name = name_of(in);
  }
};
template <>
struct action<g::sensor_index> {
  template <class Input>
  static void apply(const Input& in, parse_state& st) {
    long long v = 0;
    std::string s = in.string();
    auto r = std::from_chars(s.data(), s.data() + s.size(), v);
    if (r.ec != std::errc{} || v > 1000000) v = 1000000;  // the checker reports the range
    st.group.sensors.push_back(v);
    st.group.sensor_pos.push_back(pos_of(in.position()));
  }
};
template <>
struct action<g::group_item> {
  template <class Input>
  static void apply(const Input&, parse_state& st) {
    if (auto* s = st.current<ast::sensors_section>()) s->groups.push_back(std::move(st.group));
  }
};

// states
template <>
struct action<g::state_name> {
  template <class Input>
  static void apply(const Input& in, parse_state& st) {
    st.reset();
    st.state = {name_of(in), {}, std::nullopt};
    st.item_name = name_of(in);
  }
};
template <>
struct action<g::percept_kind> {
  template <class Input>
  static void apply(const Input& in, parse_state& st) { st.state.kind = name_of(in); }
};
template <>
struct action<g::percept_group> {
  template <class Input>
  static void apply(const Input& in, parse_state& st) { st.state.group = name_of(in); }
};
template <>
struct action<g::state_decl> {
  template <class Input>
  static void apply(const Input&, parse_state& st) {
    if (auto* s = st.current<ast::states_section>()) s->items.emplace_back(std::move(st.state));
  }
};
template <>
struct action<g::never_start> {
  template <class Input>
  static void apply(const Input& in, parse_state& st) {
    st.reset();
    st.never_pos = pos_of(in.position());
  }
};
template <>
struct action<g::never_decl> {
  template <class Input>
  static void apply(const Input&, parse_state& st) {
    if (auto* s = st.current<ast::states_section>())
      s->items.emplace_back(ast::never_decl{st.take_expr(), st.never_pos});
  }
};

// actions
template <>
struct action<g::action_name> {
  template <class Input>
  static void apply(const Input& in, parse_state& st) {
    st.reset();
    st.action = {name_of(in), {}};
    st.item_name = name_of(in);
  }
};
template <>
struct action<g::primitive_name> {
  template <class Input>
  static void apply(const Input& in, parse_state& st) { st.step = {name_of(in), {}, std::nullopt}; }
};
template <>
struct action<g::arg_quantity> {
  template <class Input>
  static void apply(const Input& in, parse_state& st) {
    auto q = quantity_of(in);
    st.step.args.push_back({q, std::nullopt, q.pos});
  }
};
template <>
struct action<g::arg_name> {
  template <class Input>
  static void apply(const Input& in, parse_state& st) {
    auto n = name_of(in);
    st.step.args.push_back({std::nullopt, n, n.pos});
  }
};
template <>
struct action<g::duration> {
  template <class Input>
  static void apply(const Input& in, parse_state& st) { st.step.duration = quantity_of(in); }
};
template <>
struct action<g::step> {
  template <class Input>
  static void apply(const Input&, parse_state& st) { st.action.steps.push_back(std::move(st.step)); }
};
template <>
struct action<g::action_item> {
  template <class Input>
  static void apply(const Input&, parse_state& st) {
    if (auto* s = st.current<ast::actions_section>()) s->actions.push_back(std::move(st.action));
  }
};

// recognizer
template <>
struct action<g::param_name> {
  template <class Input>
  static void apply(const Input& in, parse_state& st) {
    st.reset();
    st.param = {name_of(in), {}, std::nullopt};
  }
};
template <>
struct action<g::param_number> {
  template <class Input>
  static void apply(const Input& in, parse_state& st) { st.param.value = quantity_of(in); }
};
template <>
struct action<g::param_word> {
  template <class Input>
  static void apply(const Input& in, parse_state& st) {
    st.param.word = name_of(in);
    st.param.value.pos = st.param.word->pos;
  }
};
template <>
struct action<g::param_item> {
  template <class Input>
  static void apply(const Input&, parse_state& st) {
    if (auto* s = st.current<ast::recognizer_section>()) s->params.push_back(std::move(st.param));
  }
};

// situations
template <>
struct action<g::situation_name> {
  template <class Input>
  static void apply(const Input& in, parse_state& st) {
    st.reset();
    st.situation = {name_of(in), {}, {}, std::nullopt};
    st.item_name = name_of(in);
  }
};
template <>
struct action<g::situation_set> {
  template <class Input>
  static void apply(const Input& in, parse_state& st) { st.situation.set = name_of(in); }
};
template <>
struct action<g::situation_description> {
  template <class Input>
  static void apply(const Input& in, parse_state& st) {
    st.situation.description = unescape(in.string_view());
  }
};
template <>
struct action<g::situation_decl> {
  template <class Input>
  static void apply(const Input&, parse_state& st) {
    st.situation.condition = st.take_expr();
    if (auto* s = st.current<ast::situations_section>())
      s->items.emplace_back(std::move(st.situation));
  }
};
template <>
struct action<g::initial_name> {
  template <class Input>
  static void apply(const Input& in, parse_state& st) { st.initial = name_of(in); }
};
template <>
struct action<g::initial_decl> {
  template <class Input>
  static void apply(const Input& in, parse_state& st) {
    if (auto* s = st.current<ast::situations_section>())
      s->items.emplace_back(ast::initial_decl{std::move(st.initial), pos_of(in.position())});
  }
};

// sbs
template <>
struct action<g::sbs_name> {
  template <class Input>
  static void apply(const Input& in, parse_state& st) {
    if (auto* s = st.current<ast::sbs_section>()) s->name = name_of(in);
  }
};
template <>
struct action<g::sbs_description> {
  template <class Input>
  static void apply(const Input& in, parse_state& st) {
    if (auto* s = st.current<ast::sbs_section>()) s->description = unescape(in.string_view());
  }
};
template <>
struct action<g::sbs_parent> {
  template <class Input>
  static void apply(const Input& in, parse_state& st) {
    if (auto* s = st.current<ast::sbs_section>()) s->extends = name_of(in);
  }
};
template <>
struct action<g::behavior_id> {
  template <class Input>
  static void apply(const Input& in, parse_state& st) {
    st.reset();
    st.behavior = {name_of(in), {}, {}, std::nullopt};
    st.item_name = name_of(in);
  }
};
template <>
struct action<g::behavior_action> {
  template <class Input>
  static void apply(const Input& in, parse_state& st) { st.behavior.action = name_of(in); }
};
template <>
struct action<g::behavior_description> {
  template <class Input>
  static void apply(const Input& in, parse_state& st) {
    st.behavior.description = unescape(in.string_view());
  }
};
template <>
struct action<g::behavior> {
  template <class Input>
  static void apply(const Input&, parse_state& st) {
    st.behavior.condition = st.take_expr();
    if (auto* s = st.current<ast::sbs_section>()) s->behaviors.push_back(std::move(st.behavior));
  }
};

// default
template <>
struct action<g::default_action> {
  template <class Input>
  static void apply(const Input& in, parse_state& st) {
    if (auto* s = st.current<ast::default_section>()) s->action = name_of(in);
  }
};

}  // namespace

parse_result parse(std::string_view text, const std::string& file_name,
                   const parse_limits& limits) {
  parse_state st{limits, file_name, {}, {}, {}, 0, false, {}, {}, {}, {}, {}, {}, {}, {}, {}, {}, {}, {}, {}};
  if (text.size() > limits.max_bytes) {
    st.diags.push_back({file_name, {1, 1}, severity::error, "syntax",
                        fmt::format("file too large: {} bytes (the limit is {} bytes)",
                                    text.size(), limits.max_bytes),
                        {}, {}});
    return {std::move(st.file), std::move(st.diags)};
  }
  pegtl::memory_input in(text.data(), text.size(), file_name);
  try {
    pegtl::parse<g::file, action, control>(in, st);
    st.file.end = pos_of(in.position());
  } catch (const too_many_errors&) {
  } catch (const pegtl::parse_error& e) {
    // Every raise is caught by an item's or a section's recovery; this is a safety net.
    source_pos p = e.positions().empty() ? source_pos{1, 1} : pos_of(e.positions().front());
    st.diags.push_back({file_name, p, severity::error, "syntax", std::string(e.message()), {}, {}});
  }
  for (auto& [byte, c] : st.comments) st.file.comments.push_back(std::move(c));
  for (auto& [byte, t] : st.tokens) st.file.tokens.push_back(std::move(t));
  std::size_t last = text.find_last_not_of(" \t\r\n\f\v");
  if (last != std::string_view::npos) {
    std::size_t line_start = text.rfind('\n', last);
    line_start = line_start == std::string_view::npos ? 0 : line_start + 1;
    int line = 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(last), '\n'));
    st.file.last_text_end = {line, static_cast<int>(last - line_start) + 2};
  }
  return {std::move(st.file), std::move(st.diags)};
}

}  // namespace sbs
