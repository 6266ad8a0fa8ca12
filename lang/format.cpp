#include "format.hpp"

#include <algorithm>
#include <cctype>
#include <vector>

#include "parser.hpp"

namespace sbs {

namespace {

enum class tok { word, keyword, number, string, punct, comment };

struct token {
  tok kind;
  std::string text;
  int line = 0;         ///< 1-based source line
  bool own_line = false;  ///< comments: nothing but blanks before them on their line
  int blank_before = 0;   ///< empty lines between the previous token and this one
};

bool ident_char(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; }

bool is_keyword(std::string_view w) {
  static const char* kws[] = {"sensors", "states", "actions", "recognizer", "situations", "sbs",
                              "extends", "if",     "then",    "and",        "or",         "not",
                              "default", "initial", "never",  "for"};
  for (auto* k : kws)
    if (w == k) return true;
  return false;
}

// The parser has accepted the text, so the lexer may be simple: it only has to agree with the
// grammar on where tokens start and end.
std::vector<token> lex(std::string_view s) {
  std::vector<token> out;
  std::size_t i = 0;
  int line = 1, newlines = 0;
  bool line_has_token = false;
  auto push = [&](tok k, std::string text, bool own = false) {
    token t{k, std::move(text), line, own, std::max(0, newlines - 1)};
    out.push_back(std::move(t));
    newlines = 0;
    line_has_token = true;
  };
  while (i < s.size()) {
    char c = s[i];
    if (c == '\n') {
      ++line, ++newlines, ++i;
      line_has_token = false;
      continue;
    }
    if (c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v') {
      ++i;
      continue;
    }
    if (c == '#') {
      std::size_t e = s.find('\n', i);
      if (e == std::string_view::npos) e = s.size();
      std::string text(s.substr(i, e - i));
      while (!text.empty() && (text.back() == '\r' || text.back() == ' ' || text.back() == '\t')) text.pop_back();
      push(tok::comment, text, !line_has_token);
      i = e;
      continue;
    }
    if (c == '"') {
      std::size_t e = i + 1;
      while (e < s.size() && s[e] != '"') e += s[e] == '\\' ? 2 : 1;
      e = std::min(e + 1, s.size());
      push(tok::string, std::string(s.substr(i, e - i)));
      i = e;
      continue;
    }
    bool digit_next = i + 1 < s.size() && std::isdigit(static_cast<unsigned char>(s[i + 1]));
    if (std::isdigit(static_cast<unsigned char>(c)) || ((c == '-' || c == '+') && digit_next)) {
      std::size_t e = i + 1;
      while (e < s.size() && (std::isdigit(static_cast<unsigned char>(s[e])) || s[e] == '.')) ++e;
      std::string text(s.substr(i, e - i));
      // A unit on the same line belongs to the number: `100 ms`, `-90deg`.
      std::size_t u = e;
      while (u < s.size() && (s[u] == ' ' || s[u] == '\t')) ++u;
      for (std::string_view unit : {"mm/s", "ms", "mm", "deg", "s", "%"}) {
        if (s.substr(u, unit.size()) != unit) continue;
        std::size_t after = u + unit.size();
        bool tail = after < s.size() && (ident_char(s[after]) ||
                                         (s[after] == '-' && after + 1 < s.size() && ident_char(s[after + 1])));
        if (tail) continue;
        text += " ";
        text += unit;
        e = after;
        break;
      }
      push(tok::number, text);
      i = e;
      continue;
    }
    if (std::isalpha(static_cast<unsigned char>(c))) {
      std::size_t e = i;
      while (true) {
        while (e < s.size() && ident_char(s[e])) ++e;
        if (e + 1 < s.size() && s[e] == '-' && ident_char(s[e + 1])) ++e;
        else break;
      }
      std::string w(s.substr(i, e - i));
      push(is_keyword(w) ? tok::keyword : tok::word, w);
      i = e;
      continue;
    }
    if (c == '-' && i + 1 < s.size() && s[i + 1] == '>') {
      push(tok::punct, "->");
      i += 2;
      continue;
    }
    push(tok::punct, std::string(1, c));
    ++i;
  }
  return out;
}

// One output line under construction: tokens joined by the spacing rules.
struct line_builder {
  std::string text;
  const token* last = nullptr;
  void add(const token& t) {
    if (last) {
      bool space = true;
      const std::string& p = last->text;
      if (t.text == ")" || t.text == "," || t.text == ":") space = false;
      if (last->kind == tok::punct && p == "(") space = false;
      if (t.text == "(" && last->kind == tok::word) space = false;
      if (space) text += ' ';
    }
    text += t.text;
    last = &t;
  }
  bool empty() const { return text.empty(); }
};

class formatter {
 public:
  explicit formatter(std::vector<token> ts) : t_(std::move(ts)) {}

  std::string run() {
    std::size_t i = 0;
    bool first = true;
    while (i < t_.size()) {
      const token& k = t_[i];
      if (k.kind == tok::comment) {  // top-level comment
        blank_if(!first && k.blank_before > 0);
        emit(0, k.text);
        ++i;
        first = false;
        continue;
      }
      // A section: one blank line before it, unless a comment right above belongs to it.
      if (!first && !(prev_was_comment_ && k.blank_before == 0)) blank_if(true);
      first = false;
      i = section(i);
    }
    return out_;
  }

 private:
  std::vector<token> t_;
  std::string out_;
  bool prev_was_comment_ = false;
  bool pending_blank_ = false;

  void blank_if(bool b) {
    if (b && !out_.empty()) pending_blank_ = true;
  }
  void emit(int indent, const std::string& s) {
    if (pending_blank_) out_ += '\n';
    pending_blank_ = false;
    out_ += std::string(static_cast<std::size_t>(indent), ' ') + s + '\n';
    prev_was_comment_ = !s.empty() && s[0] == '#';
  }
  // Appends trailing comments that stand right after token j (same source line).
  std::size_t trailing(std::size_t j, std::string& line) {
    while (j < t_.size() && t_[j].kind == tok::comment && !t_[j].own_line) {
      line += "  " + t_[j].text;
      ++j;
    }
    return j;
  }

  bool item_start(std::size_t j) const {
    const token& a = t_[j];
    if (a.kind == tok::keyword && (a.text == "never" || a.text == "initial")) return true;
    if (a.kind != tok::word || j + 1 >= t_.size()) return false;
    // Comments between a name and its `=` do not occur in parsed text.
    const token& b = t_[j + 1];
    return b.kind == tok::punct && (b.text == "=" || b.text == ":");
  }

  std::size_t section(std::size_t i) {
    line_builder head;
    // `default NAME` and any header up to its '{'.
    if (t_[i].text == "default") {
      head.add(t_[i++]);
      if (i < t_.size() && t_[i].kind != tok::comment) head.add(t_[i++]);
      std::string line = head.text;
      i = trailing(i, line);
      emit(0, line);
      return i;
    }
    while (i < t_.size() && !(t_[i].kind == tok::punct && t_[i].text == "{")) {
      if (t_[i].kind == tok::comment) {  // a comment inside a header: keep it, go on
        std::string line = head.text.empty() ? t_[i].text : head.text + "  " + t_[i].text;
        emit(0, line);
        head = line_builder{};
        ++i;
        continue;
      }
      head.add(t_[i++]);
    }
    if (i >= t_.size()) {
      if (!head.empty()) emit(0, head.text);
      return i;
    }
    head.add(t_[i++]);  // '{'
    // Items: [begin, end) token ranges; comments are their own entries.
    struct entry {
      std::size_t begin, end;
      bool comment;
      int blank_before;
    };
    std::vector<entry> entries;
    std::size_t j = i;
    std::string header = head.text;
    j = trailing(j, header);
    int depth = 0;
    while (j < t_.size()) {
      const token& k = t_[j];
      if (k.kind == tok::punct && k.text == "}" && depth == 0) break;
      if (k.kind == tok::comment) {
        entries.push_back({j, j + 1, true, k.blank_before});
        ++j;
        continue;
      }
      std::size_t b = j;
      int blank = k.blank_before;
      ++j;
      depth = 0;
      if (k.kind == tok::punct && k.text == "(") ++depth;
      while (j < t_.size()) {
        const token& n = t_[j];
        if (n.kind == tok::punct && n.text == "}" && depth == 0) break;
        if (depth == 0 && n.kind != tok::comment && item_start(j)) break;
        if (n.kind == tok::comment && n.own_line) {
          // An own-line comment inside an item only if the item goes on after it.
          std::size_t after = j;
          while (after < t_.size() && t_[after].kind == tok::comment) ++after;
          if (after >= t_.size() || item_start(after) || (t_[after].text == "}" && depth == 0)) break;
        }
        if (n.kind == tok::punct && n.text == "(") ++depth;
        if (n.kind == tok::punct && n.text == ")") --depth;
        ++j;
      }
      // Trailing comments right after the item belong to its line.
      while (j < t_.size() && t_[j].kind == tok::comment && !t_[j].own_line) ++j;
      entries.push_back({b, j, false, blank});
      depth = 0;
    }
    bool closed = j < t_.size();
    if (entries.empty()) {
      emit(0, header + (closed ? (header.find('#') == std::string::npos ? "}" : "") : ""));
      if (closed && header.find('#') != std::string::npos) emit(0, "}");
      return closed ? trailing_close(j) : j;
    }
    emit(0, header);
    // Alignment runs: consecutive `NAME =` items, broken by a blank line or a comment.
    std::vector<std::size_t> width(entries.size(), 0);
    for (std::size_t e = 0; e < entries.size();) {
      std::size_t f = e;
      std::size_t w = 0;
      while (f < entries.size() && !entries[f].comment && aligned(entries[f]) &&
             (f == e || entries[f].blank_before == 0)) {
        w = std::max(w, t_[entries[f].begin].text.size());
        ++f;
      }
      for (std::size_t g = e; g < f; ++g) width[g] = w;
      e = f == e ? e + 1 : f;
    }
    for (std::size_t e = 0; e < entries.size(); ++e) {
      auto& en = entries[e];
      if (e > 0) blank_if(en.blank_before > 0);
      if (en.comment) {
        emit(2, t_[en.begin].text);
        continue;
      }
      item(en.begin, en.end, width[e]);
    }
    pending_blank_ = false;  // none before '}'
    emit(0, "}");
    return trailing_close(j);
  }

  std::size_t trailing_close(std::size_t j) {
    ++j;  // '}'
    std::string tail;
    std::size_t k = trailing(j, tail);
    if (!tail.empty()) {
      // Attach to the '}' line just written.
      out_.pop_back();
      out_ += tail + '\n';
    }
    return k;
  }

  bool aligned(const auto& en) const {
    return en.end > en.begin + 1 && t_[en.begin].kind == tok::word && t_[en.begin + 1].text == "=";
  }

  void item(std::size_t b, std::size_t e, std::size_t width) {
    line_builder lb;
    int indent = 2;
    for (std::size_t j = b; j < e; ++j) {
      const token& k = t_[j];
      if (k.kind == tok::comment) {
        std::string line = lb.text;
        if (k.own_line) {
          if (!line.empty()) emit(indent, line);
          emit(2, k.text);
        } else {
          emit(indent, line + "  " + k.text);
        }
        lb = line_builder{};
        indent = 4;
        continue;
      }
      if (j == b + 1 && width > 0 && k.text == "=") {
        lb.text += std::string(width - t_[b].text.size(), ' ');
      }
      lb.add(k);
    }
    if (!lb.empty()) emit(indent, lb.text);
  }
};

}  // namespace

std::optional<std::string> format_source(std::string_view text, const std::string& file_name,
                                         diagnostics* errors) {
  auto parsed = parse(text, file_name);
  if (has_errors(parsed.diagnostics)) {
    if (errors) *errors = std::move(parsed.diagnostics);
    return std::nullopt;
  }
  return formatter(lex(text)).run();
}

}  // namespace sbs
