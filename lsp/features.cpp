#include "features.hpp"

#include <algorithm>
#include <regex>
#include <set>

#include "lang/format.hpp"
#include "lang/hover.hpp"
#include "lang/parameters.hpp"
#include "params.hpp"

namespace sbs::lsp {

namespace {

json pos_json(position p) { return {{"line", p.line}, {"character", p.character}}; }

json range_json(const document_view& d, std::size_t a, std::size_t b) {
  return {{"start", pos_json(d.text.at(a, d.encoding))}, {"end", pos_json(d.text.at(b, d.encoding))}};
}

json range_of(const document_view& d, const name_occurrence& o) {
  auto a = d.text.offset(o.pos);
  return range_json(d, a, a + o.name.size());
}

json location(const document_view& d, const name_occurrence& o) {
  return {{"uri", d.uri}, {"range", range_of(d, o)}};
}

position position_param(const json& params) {
  auto p = params_of(params)["position"];
  return {p["line"].integer(), p["character"].integer()};
}

// The name under the cursor of a textDocument/position request, or nullptr.
const name_occurrence* name_at(const document_view& d, const json& params) {
  auto sp = d.text.source_at(d.text.offset(position_param(params), d.encoding));
  return d.a.names.at(sp.line, sp.column);
}

constexpr std::size_t max_related = 16;

int severity_code(severity s) { return s == severity::error ? 1 : s == severity::warning ? 2 : 3; }

}  // namespace

std::string file_of_uri(const std::string& uri) {
  std::string path = uri.rfind("file://", 0) == 0 ? uri.substr(7) : uri;
  std::string out;
  for (std::size_t i = 0; i < path.size(); ++i) {
    if (path[i] == '%' && i + 2 < path.size() && std::isxdigit(static_cast<unsigned char>(path[i + 1])) &&
        std::isxdigit(static_cast<unsigned char>(path[i + 2]))) {
      out.push_back(static_cast<char>(std::stoi(path.substr(i + 1, 2), nullptr, 16)));
      i += 2;
    } else {
      out.push_back(path[i]);
    }
  }
  return out;
}

std::shared_ptr<const analysis> analyse(const std::string& text, const std::string& file) {
  auto a = std::make_shared<analysis>();
  a->parsed = parse(text, file);
  a->model = check(a->parsed.file, file, a->check_diagnostics);
  a->checked = !has_errors(a->parsed.diagnostics) && !has_errors(a->check_diagnostics);
  a->names = index_names(a->parsed.file);
  return a;
}

json diagnostics_params(const lint_result& r, const text_snapshot& text, const std::string& uri,
                        position_encoding e, int version) {
  json list = json::array();
  auto range = [&](source_pos p) {
    std::size_t a = p.known() ? text.offset(p) : 0;
    std::size_t b = p.known() ? text.token_end(a) : 0;
    return json{{"start", pos_json(text.at(a, e))}, {"end", pos_json(text.at(b, e))}};
  };
  for (auto& d : r.diagnostics) {
    json j{{"range", range(d.pos)},
           {"severity", severity_code(d.severity)},
           {"code", d.code},
           {"source", "sbs"},
           {"message", d.message}};
    json related = json::array();
    // An editor lists these under the finding: a dead rule of a big file can have hundreds
    // (each behavior that takes some of its states); past max_related the rest is one line.
    for (std::size_t k = 0; k < d.notes.size() && k < max_related; ++k) {
      auto& n = d.notes[k];
      related.push_back({{"location", {{"uri", uri}, {"range", range(n.pos.known() ? n.pos : d.pos)}}},
                         {"message", n.message}});
    }
    if (d.notes.size() > max_related)
      related.push_back({{"location", {{"uri", uri}, {"range", range(d.pos)}}},
                         {"message", "... and " + std::to_string(d.notes.size() - max_related) +
                                         " more notes (`sbs lint` prints them all)"}});
    if (!related.empty()) j["relatedInformation"] = related;
    if (!d.subject.empty()) j["data"] = {{"subject", d.subject}};
    list.push_back(std::move(j));
  }
  json p{{"uri", uri}, {"diagnostics", list}};
  if (version >= 0) p["version"] = version;
  return p;
}

namespace {
// A JSON string as dump() writes it (ensure_ascii off): plain ASCII directly, anything else
// (UTF-8, possibly invalid) through nlohmann itself so that replacement stays the same.
void put_string(std::string& out, const std::string& s) {
  bool plain = true;
  for (unsigned char c : s)
    if (c >= 0x80) plain = false;
  if (!plain) {
    out += json(s).dump(-1, ' ', false, json::error_handler_t::replace);
    return;
  }
  out += '"';
  for (unsigned char c : s) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\b': out += "\\b"; break;
      case '\f': out += "\\f"; break;
      case '\n': out += "\\n"; break;
      case '\r': out += "\\r"; break;
      case '\t': out += "\\t"; break;
      default:
        if (c < 0x20) {
          static const char hex[] = "0123456789abcdef";
          out += "\\u00";
          out += hex[c >> 4];
          out += hex[c & 15];
        } else {
          out += static_cast<char>(c);
        }
    }
  }
  out += '"';
}
}  // namespace

std::string diagnostics_message(const lint_result& r, const text_snapshot& text, const std::string& uri,
                                position_encoding e, int version) {
  std::string out = R"({"jsonrpc":"2.0","method":"textDocument/publishDiagnostics","params":{"diagnostics":[)";
  std::string quoted_uri;
  put_string(quoted_uri, uri);
  auto put_range = [&](source_pos p) {
    std::size_t a = p.known() ? text.offset(p) : 0;
    std::size_t b = p.known() ? text.token_end(a) : 0;
    auto s = text.at(a, e), t = text.at(b, e);
    out += R"({"end":{"character":)" + std::to_string(t.character) + R"(,"line":)" + std::to_string(t.line) +
           R"(},"start":{"character":)" + std::to_string(s.character) + R"(,"line":)" + std::to_string(s.line) + "}}";
  };
  for (std::size_t i = 0; i < r.diagnostics.size(); ++i) {
    auto& d = r.diagnostics[i];
    if (i) out += ',';
    out += R"({"code":)";
    put_string(out, d.code);
    if (!d.subject.empty()) {
      out += R"(,"data":{"subject":)";
      put_string(out, d.subject);
      out += '}';
    }
    out += R"(,"message":)";
    put_string(out, d.message);
    out += R"(,"range":)";
    put_range(d.pos);
    if (!d.notes.empty()) {
      out += R"(,"relatedInformation":[)";
      auto related = [&](source_pos p, const std::string& message, bool first) {
        if (!first) out += ',';
        out += R"({"location":{"range":)";
        put_range(p);
        out += R"(,"uri":)" + quoted_uri + R"(},"message":)";
        put_string(out, message);
        out += '}';
      };
      for (std::size_t k = 0; k < d.notes.size() && k < max_related; ++k)
        related(d.notes[k].pos.known() ? d.notes[k].pos : d.pos, d.notes[k].message, k == 0);
      if (d.notes.size() > max_related)
        related(d.pos, "... and " + std::to_string(d.notes.size() - max_related) +
                           " more notes (`sbs lint` prints them all)", false);
      out += ']';
    }
    out += R"(,"severity":)" + std::to_string(severity_code(d.severity)) + R"(,"source":"sbs"})";
  }
  out += R"(],"uri":)" + quoted_uri;
  if (version >= 0) out += R"(,"version":)" + std::to_string(version);
  out += "}}";
  return out;
}

json hover(const document_view& d, const json& params) {
  auto* o = name_at(d, params);
  if (!o) return nullptr;
  auto text = hover_text(d.a.parsed.file, d.a.model, d.a.checked, *o);
  if (text.empty()) return nullptr;
  return {{"contents", {{"kind", "markdown"}, {"value", text}}}, {"range", range_of(d, *o)}};
}

json definition(const document_view& d, const json& params) {
  auto* o = name_at(d, params);
  if (!o) return nullptr;
  auto* decl = d.a.names.declaration_of(o->kind, o->name);
  if (!decl) return nullptr;
  return location(d, *decl);
}

json references(const document_view& d, const json& params) {
  auto* o = name_at(d, params);
  json out = json::array();
  if (!o) return out;
  bool with_decl = true;
  if (auto p = params_of(params); p.has("context") && p["context"].has("includeDeclaration"))
    with_decl = p["context"]["includeDeclaration"].boolean();
  for (auto* r : d.a.names.occurrences_of(o->kind, o->name))
    if (with_decl || !r->declaration) out.push_back(location(d, *r));
  return out;
}

namespace {

// DocumentSymbol kinds (LSP 3.17).
enum symbol_kind { sk_module = 2, sk_namespace = 3, sk_class = 5, sk_method = 6, sk_property = 7,
                   sk_function = 12, sk_variable = 13, sk_key = 20, sk_enum_member = 22 };

json symbol(const document_view& d, const std::string& name, int kind, std::size_t a,
            std::size_t b, std::size_t sel_a, std::size_t sel_b, json children = json::array()) {
  json s{{"name", name.empty() ? std::string("?") : name},
         {"kind", kind},
         {"range", range_json(d, a, std::max(b, sel_b))},
         {"selectionRange", range_json(d, sel_a, sel_b)}};
  if (!children.empty()) s["children"] = std::move(children);
  return s;
}

// A line from `p` to its end, and the name's own range.
json item_symbol(const document_view& d, const ast::name& n, int kind, json children = json::array()) {
  auto a = d.text.offset(n.pos);
  auto line_end = d.text.text().find('\n', a);
  if (line_end == std::string::npos) line_end = d.text.text().size();
  return symbol(d, n.text, kind, a, line_end, a, a + n.text.size(), std::move(children));
}

}  // namespace

json document_symbols(const document_view& d, const json&) {
  json out = json::array();
  for (auto& sec : d.a.parsed.file.sections) {
    std::visit(
        [&](auto& s) {
          using T = std::decay_t<decltype(s)>;
          json children = json::array();
          std::string title;
          int kind = sk_namespace;
          if constexpr (std::is_same_v<T, ast::sensors_section>) {
            title = "sensors";
            for (auto& g : s.groups) children.push_back(item_symbol(d, g.name, sk_module));
          } else if constexpr (std::is_same_v<T, ast::states_section>) {
            title = "states";
            for (auto& item : s.items)
              if (auto* st = std::get_if<ast::state_decl>(&item))
                children.push_back(item_symbol(d, st->name, sk_variable));
          } else if constexpr (std::is_same_v<T, ast::actions_section>) {
            title = "actions";
            for (auto& a : s.actions) children.push_back(item_symbol(d, a.name, sk_function));
          } else if constexpr (std::is_same_v<T, ast::recognizer_section>) {
            title = "recognizer";
            for (auto& p : s.params) children.push_back(item_symbol(d, p.name, sk_property));
          } else if constexpr (std::is_same_v<T, ast::situations_section>) {
            title = "situations";
            for (auto& item : s.items)
              if (auto* si = std::get_if<ast::situation_decl>(&item))
                children.push_back(item_symbol(d, si->name, sk_enum_member));
          } else if constexpr (std::is_same_v<T, ast::sbs_section>) {
            title = s.name.text;
            kind = sk_class;
            for (auto& b : s.behaviors) children.push_back(item_symbol(d, b.id, sk_method));
          } else {
            title = "default " + s.action.text;
            kind = sk_key;
          }
          if (!s.pos.known()) return;
          std::size_t a = d.text.offset(s.pos);
          std::size_t b = a;
          if constexpr (requires { s.end; }) {
            if (s.end.known()) b = d.text.offset(s.end) + 1;
          }
          std::size_t line_end = d.text.text().find('\n', a);
          if (line_end == std::string::npos) line_end = d.text.text().size();
          b = std::max(b, line_end);
          for (auto& c : children) {
            auto e = d.text.offset({c["range"]["end"]["line"].get<int>(), c["range"]["end"]["character"].get<int>()},
                                   d.encoding);
            b = std::max(b, e);
          }
          std::size_t kw = std::is_same_v<T, ast::sbs_section> ? 3 : title.size();
          if constexpr (std::is_same_v<T, ast::default_section>) kw = 7;
          out.push_back(symbol(d, title, kind, a, b, a, a + kw, std::move(children)));
        },
        sec);
  }
  return out;
}

namespace {

// CompletionItemKind (LSP 3.17).
enum completion_kind { ck_function = 3, ck_variable = 6, ck_class = 7, ck_module = 9,
                       ck_property = 10, ck_keyword = 14, ck_enum_member = 20 };

// The words before the cursor on its line (names, `->`, `=`, `(`, `:`), the partial word at
// the cursor left out.
std::vector<std::string> words_before(std::string_view line) {
  std::vector<std::string> w;
  std::size_t i = 0;
  auto name_char = [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-'; };
  while (i < line.size()) {
    char c = line[i];
    if (c == '#') break;
    if (c == '"') {
      auto e = line.find('"', i + 1);
      if (e == std::string_view::npos) break;
      i = e + 1;
      continue;
    }
    if (c == '-' && i + 1 < line.size() && line[i + 1] == '>') {
      w.push_back("->");
      i += 2;
      continue;
    }
    if (name_char(c)) {
      std::size_t e = i;
      while (e < line.size() && name_char(line[e]) && !(line[e] == '-' && e + 1 < line.size() && line[e + 1] == '>')) ++e;
      w.emplace_back(line.substr(i, e - i));
      i = e;
      continue;
    }
    if (!std::isspace(static_cast<unsigned char>(c))) w.emplace_back(1, c);
    ++i;
  }
  return w;
}

bool has(const std::vector<std::string>& v, std::string_view s) {
  return std::find(v.begin(), v.end(), s) != v.end();
}

}  // namespace

json completion(const document_view& d, const json& params) {
  auto cursor = d.text.offset(position_param(params), d.encoding);
  auto sp = d.text.source_at(cursor);
  auto& text = d.text.text();
  std::size_t line_start = cursor - static_cast<std::size_t>(sp.column - 1);
  std::string_view prefix(text.data() + line_start, cursor - line_start);
  // Leave out the word being typed.
  std::size_t cut = prefix.size();
  while (cut > 0 && (std::isalnum(static_cast<unsigned char>(prefix[cut - 1])) || prefix[cut - 1] == '_' ||
                     (prefix[cut - 1] == '-' && !(cut < prefix.size() && prefix[cut] == '>'))))
    --cut;
  auto words = words_before(prefix.substr(0, cut));

  // The section the cursor is in: the last one starting before it and not closed before it.
  std::string section;
  for (auto& sec : d.a.parsed.file.sections)
    std::visit(
        [&](auto& s) {
          using T = std::decay_t<decltype(s)>;
          if (!s.pos.known()) return;
          if (s.pos.line > sp.line || (s.pos.line == sp.line && s.pos.column >= sp.column)) return;
          if constexpr (requires { s.end; }) {
            if (s.end.known() && (s.end.line < sp.line || (s.end.line == sp.line && s.end.column < sp.column))) {
              section.clear();
              return;
            }
          } else {
            if (s.pos.line < sp.line) {
              section.clear();
              return;
            }
          }
          if constexpr (std::is_same_v<T, ast::sensors_section>) section = "sensors";
          else if constexpr (std::is_same_v<T, ast::states_section>) section = "states";
          else if constexpr (std::is_same_v<T, ast::actions_section>) section = "actions";
          else if constexpr (std::is_same_v<T, ast::recognizer_section>) section = "recognizer";
          else if constexpr (std::is_same_v<T, ast::situations_section>) section = "situations";
          else if constexpr (std::is_same_v<T, ast::sbs_section>) section = "sbs";
          else section = "default";
        },
        sec);
  // A section's own header line reads as top level ("sbs X extends |", "default |").
  if (!words.empty() && (words[0] == "sbs" || words[0] == "default")) section = words[0] == "sbs" ? "sbs-header" : "default";

  json items = json::array();
  std::set<std::string> seen;
  auto add = [&](const std::string& label, int kind, const std::string& detail = {}) {
    if (!seen.insert(label).second) return;
    json it{{"label", label}, {"kind", kind}};
    if (!detail.empty()) it["detail"] = detail;
    items.push_back(std::move(it));
  };
  auto add_names = [&](name_kind k, int kind) {
    for (auto& n : d.a.names.declared(k)) add(n, kind, std::string(name_kind_text(k)));
  };
  auto add_keywords = [&](std::initializer_list<const char*> ks) {
    for (auto* k : ks) add(k, ck_keyword);
  };
  auto last = [&](std::initializer_list<const char*> of) -> std::string {
    for (auto it = words.rbegin(); it != words.rend(); ++it)
      for (auto* o : of)
        if (*it == o) return *it;
    return {};
  };

  if (section == "sbs") {
    auto l = last({"if", "then"});
    if (l == "then") add_names(name_kind::action, ck_function);
    else if (l == "if") {
      add_names(name_kind::state, ck_variable);
      add_keywords({"not", "and", "or", "then"});
    } else if (words.size() >= 2 && words[1] == ":") {
      add_keywords({"if"});
    }
  } else if (section == "sbs-header") {
    if (!words.empty() && words.back() == "extends") add_names(name_kind::set, ck_class);
    else if (words.size() >= 2) add_keywords({"extends"});
  } else if (section == "default") {
    if (words.size() == 1) add_names(name_kind::action, ck_function);
  } else if (section == "situations") {
    auto l = last({"->", "=", "initial"});
    if (l == "->") add_names(name_kind::set, ck_class);
    else if (l == "initial") add_names(name_kind::situation, ck_enum_member);
    else if (l == "=") {
      add("M", ck_variable, "another robot is around");
      add("T", ck_variable, "a box the robot can push");
      add_keywords({"not", "and", "or"});
    } else if (words.empty()) {
      add_keywords({"initial"});
    }
  } else if (section == "recognizer") {
    if (words.empty()) {
      for (auto& p : recognizer_parameters())
        add(std::string(p.name), ck_property, std::string(p.doc));
    } else if (words.size() >= 2 && words.back() == "=") {
      // `push-group = |`: the value is a sensor group's name
      if (auto* p = find_parameter(words[words.size() - 2]); p && p->units == unit_class::group)
        add_names(name_kind::group, ck_module);
    }
  } else if (section == "states") {
    if (has(words, "never")) {
      add_names(name_kind::state, ck_variable);
      add_keywords({"not", "and", "or"});
    } else if (!words.empty() && words.back() == "(") {
      add_names(name_kind::group, ck_module);
    } else if (!words.empty() && words.back() == "=") {
      for (auto* k : {"object", "light", "no-light", "no-rotation", "robot", "robot-leaving"})
        add(k, ck_function, "percept");
    } else if (words.empty()) {
      add_keywords({"never"});
    }
  } else if (section == "actions") {
    if (!words.empty() && (words.back() == "=" || words.back() == "then"))
      for (auto* k : {"drive", "turn", "turn-toward", "stop"}) add(k, ck_function, "motor primitive");
    else if (!words.empty() && words.back() == "(" && words.size() >= 2 && words[words.size() - 2] == "turn-toward")
      add("robot", ck_keyword);
    else if (!words.empty() && (words.back() == ")" || words.back() != "="))
      add_keywords({"then", "for"});
  } else if (section.empty()) {
    add_keywords({"sensors", "states", "actions", "recognizer", "situations", "sbs", "default"});
  }
  return {{"isIncomplete", false}, {"items", items}};
}

json formatting(const document_view& d, const json&) {
  auto formatted = format_source(d.text.text(), file_of_uri(d.uri));
  json edits = json::array();
  if (!formatted || *formatted == d.text.text()) return edits;
  edits.push_back({{"range", range_json(d, 0, d.text.text().size())}, {"newText", *formatted}});
  return edits;
}

namespace {
const name_occurrence* renamable_at(const document_view& d, const json& params) {
  auto* o = name_at(d, params);
  if (!o || o->kind == name_kind::parameter) return nullptr;  // parameter names are fixed
  return o;
}
}  // namespace

json prepare_rename(const document_view& d, const json& params) {
  auto* o = renamable_at(d, params);
  if (!o) return nullptr;
  return {{"range", range_of(d, *o)}, {"placeholder", o->name}};
}

json rename(const document_view& d, const json& params) {
  auto* o = renamable_at(d, params);
  if (!o) throw request_error(-32803, "nothing to rename here: no state, action, group, set, situation or behavior ID");
  auto new_name = params_of(params)["newName"].string();
  if (!is_identifier(new_name))
    throw request_error(-32803, "`" + new_name + "` is not an identifier (or is a keyword)");
  if (new_name != o->name && d.a.names.declaration_of(o->kind, new_name))
    throw request_error(-32803, std::string("the ") + std::string(name_kind_text(o->kind)) + " `" + new_name +
                                    "` already exists");
  json edits = json::array();
  for (auto* r : d.a.names.occurrences_of(o->kind, o->name))
    edits.push_back({{"range", range_of(d, *r)}, {"newText", new_name}});
  return {{"changes", {{d.uri, edits}}}};
}

json code_actions(const document_view& d, const json& params) {
  auto lint = d.lint;
  if (!lint) {
    // The worker has not diagnosed this text yet. Editors ask for code actions at every cursor
    // move, so this runs on the request thread with a small work budget: small files get
    // every action at once, a big one its did-you-means now and its cubes once diagnosed.
    lint_options opt;
    opt.budget_seconds = 0.25;
    lint = std::make_shared<lint_result>(lint_source(d.text.text(), file_of_uri(d.uri), opt));
  }
  auto r = params_of(params)["range"];
  std::size_t from = d.text.offset({r["start"]["line"].integer(), r["start"]["character"].integer()}, d.encoding);
  std::size_t to = d.text.offset({r["end"]["line"].integer(), r["end"]["character"].integer()}, d.encoding);
  auto diag_json = diagnostics_params(*lint, d.text, d.uri, d.encoding, -1)["diagnostics"];
  json out = json::array();
  static const std::regex mean("did you mean `([^`]+)`");
  for (std::size_t i = 0; i < lint->diagnostics.size(); ++i) {
    auto& g = lint->diagnostics[i];
    if (!g.pos.known()) continue;
    std::size_t a = d.text.offset(g.pos), b = d.text.token_end(a);
    // The finding's line touches the requested range.
    auto line_a = d.text.offset(source_pos{g.pos.line, 1});
    auto line_b = d.text.text().find('\n', a);
    if (line_b == std::string::npos) line_b = d.text.text().size();
    if (to < line_a || from > line_b) continue;
    std::smatch m;
    if (g.code == "unknown-name" && std::regex_search(g.message, m, mean)) {
      json edit{{"range", range_json(d, a, b)}, {"newText", m[1].str()}};
      out.push_back({{"title", "Change to `" + m[1].str() + "`"},
                     {"kind", "quickfix"},
                     {"diagnostics", json::array({diag_json[i]})},
                     {"isPreferred", true},
                     {"edit", {{"changes", {{d.uri, json::array({edit})}}}}}});
    }
    if (g.code == "coverage-gap" && d.a.checked) {
      int set = d.a.model.find_set(g.subject);
      const coverage_report* rep = nullptr;
      for (auto& c : lint->coverage)
        if (c.set == g.subject) rep = &c;
      const ast::sbs_section* sec = nullptr;
      for (auto& s : d.a.parsed.file.sections)
        if (auto* x = std::get_if<ast::sbs_section>(&s); x && x->name.text == g.subject) sec = x;
      if (set < 0 || !rep || !sec || !sec->end.known() || d.a.model.default_action < 0) continue;
      int next = 0;
      std::string prefix = "B-";
      for (auto& bd : d.a.model.behaviors) {
        next = std::max(next, bd.number);
        auto dash = bd.id.rfind('-');
        if (dash != std::string::npos) prefix = bd.id.substr(0, dash + 1);
      }
      auto& action = d.a.model.actions[static_cast<std::size_t>(d.a.model.default_action)].name;
      std::size_t close = d.text.offset(sec->end);
      auto& t = d.text.text();
      std::size_t ls = t.rfind('\n', close == 0 ? 0 : close - 1);
      ls = ls == std::string::npos || close == 0 ? 0 : ls + 1;
      bool alone = std::all_of(t.begin() + static_cast<long>(ls), t.begin() + static_cast<long>(close),
                               [](char c) { return c == ' ' || c == '\t'; });
      for (std::size_t k = 0; k < rep->cubes.size() && k < 3; ++k) {
        if (rep->cubes[k].empty()) continue;
        std::string cube;
        for (auto& lit : rep->cubes[k]) cube += (cube.empty() ? "" : " and ") + lit;
        std::string id = prefix + std::to_string(next + 1);
        std::string line = "  " + id + ": if " + cube + " then " + action + "\n";
        json edit{{"range", range_json(d, alone ? ls : close, alone ? ls : close)},
                  {"newText", alone ? line : "\n" + line}};
        out.push_back({{"title", "Add " + id + " to " + g.subject + " for [" + cube + "] (" +
                                     count_to_string(rep->cube_states[k]) + " uncovered states)"},
                       {"kind", "quickfix"},
                       {"diagnostics", json::array({diag_json[i]})},
                       {"edit", {{"changes", {{d.uri, json::array({edit})}}}}}});
      }
    }
  }
  return out;
}

}  // namespace sbs::lsp
