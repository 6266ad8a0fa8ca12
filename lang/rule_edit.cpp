#include "rule_edit.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include <fmt/core.h>

#include "format.hpp"
#include "parser.hpp"

namespace sbs {
namespace {

/// Byte offsets of line starts, for source_pos -> byte.
struct line_index {
  std::vector<std::size_t> starts{0};
  explicit line_index(std::string_view text) {
    for (std::size_t i = 0; i < text.size(); ++i)
      if (text[i] == '\n') starts.push_back(i + 1);
  }
  std::size_t byte(source_pos p) const {
    if (p.line < 1 || static_cast<std::size_t>(p.line) > starts.size()) return 0;
    return starts[static_cast<std::size_t>(p.line - 1)] + static_cast<std::size_t>(std::max(0, p.column - 1));
  }
  std::size_t line_start(source_pos p) const {
    if (p.line < 1 || static_cast<std::size_t>(p.line) > starts.size()) return 0;
    return starts[static_cast<std::size_t>(p.line - 1)];
  }
};

/// End of the quantity that starts at `begin`: its digits, then blanks and its unit.
std::size_t quantity_end(std::string_view text, std::size_t begin, const std::string& unit) {
  std::size_t i = begin;
  while (i < text.size() && (std::isdigit(static_cast<unsigned char>(text[i])) || text[i] == '.' ||
                             text[i] == '+' || text[i] == '-'))
    ++i;
  if (unit.empty()) return i;
  std::size_t j = i;
  while (j < text.size() && (text[j] == ' ' || text[j] == '\t')) ++j;
  if (text.substr(j, unit.size()) == unit) return j + unit.size();
  return i;
}

std::string step_word(const std::string& primitive, std::size_t arg) {
  if (primitive == "drive") return arg == 0 ? "left wheel speed" : "right wheel speed";
  if (primitive == "turn") return arg == 0 ? "angle" : "turning speed";
  return "turning speed";
}

}  // namespace

std::string number_text(double v) {
  std::string s = fmt::format("{:.3f}", v);
  while (!s.empty() && s.back() == '0') s.pop_back();
  if (!s.empty() && s.back() == '.') s.pop_back();
  if (s == "-0") s = "0";
  return s;
}

const number_site* edit_sites::find_number(std::string_view key) const {
  for (const auto& n : numbers)
    if (n.key == key) return &n;
  return nullptr;
}

const behavior_site* edit_sites::find_behavior(std::string_view id) const {
  for (const auto& b : behaviors)
    if (b.id == id) return &b;
  return nullptr;
}

std::optional<edit_sites> find_edit_sites(std::string_view text, const std::string& file_name) {
  auto parsed = parse(text, file_name);
  if (!parsed.diagnostics.empty()) return std::nullopt;
  const line_index lines(text);
  edit_sites out;
  bool first_id = true;
  for (const auto& sec : parsed.file.sections) {
    if (auto* a = std::get_if<ast::actions_section>(&sec)) {
      for (const auto& act : a->actions)
        for (std::size_t si = 0; si < act.steps.size(); ++si) {
          const auto& st = act.steps[si];
          const std::string prim = st.primitive.text;
          auto add = [&](const ast::quantity& q, number_kind k, const std::string& slot, const std::string& words) {
            number_site n;
            n.key = fmt::format("{}.{}.{}", act.name.text, si + 1, slot);
            n.owner = act.name.text;
            n.what = act.steps.size() > 1 ? fmt::format("{}: step {}'s {}", act.name.text, si + 1, words)
                                          : fmt::format("{}: {}", act.name.text, words);
            n.kind = k;
            n.value = q.value;
            n.unit = q.unit;
            n.begin = lines.byte(q.pos);
            n.end = quantity_end(text, n.begin, q.unit);
            n.item_line = lines.line_start(act.name.pos);
            out.numbers.push_back(std::move(n));
          };
          for (std::size_t ai = 0; ai < st.args.size(); ++ai) {
            if (!st.args[ai].value) continue;
            number_kind k = prim == "drive" ? number_kind::wheel_speed
                            : (prim == "turn" && ai == 0) ? number_kind::angle
                                                          : number_kind::turn_speed;
            static const char* drive_slot[] = {"left", "right"};
            std::string slot = prim == "drive" ? drive_slot[std::min<std::size_t>(ai, 1)]
                               : k == number_kind::angle ? "angle" : "speed";
            add(*st.args[ai].value, k, slot, step_word(prim, ai));
          }
          if (st.duration) add(*st.duration, number_kind::duration, "for", "duration");
        }
    } else if (auto* r = std::get_if<ast::recognizer_section>(&sec)) {
      for (const auto& p : r->params) {
        if (p.word) continue;  // push-group names a group: not a number
        number_site n;
        n.key = "recognizer." + p.name.text;
        n.owner = "recognizer";
        n.what = "recognizer " + p.name.text;
        n.kind = number_kind::parameter;
        n.parameter = p.name.text;
        n.value = p.value.value;
        n.unit = p.value.unit;
        n.begin = lines.byte(p.value.pos);
        n.end = quantity_end(text, n.begin, p.value.unit);
        n.item_line = lines.line_start(p.name.pos);
        out.numbers.push_back(std::move(n));
      }
    } else if (auto* s = std::get_if<ast::sbs_section>(&sec)) {
      out.sets.push_back({s->name.text, lines.byte(s->end)});
      for (const auto& b : s->behaviors) {
        behavior_site site;
        site.id = b.id.text;
        site.set = s->name.text;
        site.action = b.action.text;
        site.begin = lines.byte(b.action.pos);
        site.end = site.begin + b.action.text.size();
        site.item_line = lines.line_start(b.id.pos);
        out.behaviors.push_back(site);
        auto dash = site.id.rfind('-');
        if (dash != std::string::npos) {
          if (first_id) out.id_prefix = site.id.substr(0, dash + 1);
          first_id = false;
          try {
            out.max_number = std::max(out.max_number, std::stoi(site.id.substr(dash + 1)));
          } catch (const std::exception&) {
          }
        }
      }
    }
  }
  return out;
}

std::string describe_edit(const rule_edit& e, const edit_sites& sites) {
  switch (e.k) {
    case rule_edit::kind::number: {
      const auto* n = sites.find_number(e.target);
      if (!n) return "number " + e.target + " -> " + number_text(e.value);
      const std::string unit = n->unit.empty() ? "" : " " + n->unit;
      return fmt::format("{} {}{} -> {}{}", n->what, number_text(n->value), unit, number_text(e.value), unit);
    }
    case rule_edit::kind::action: {
      const auto* b = sites.find_behavior(e.target);
      return fmt::format("{}'s action {} -> {}", e.target, b ? b->action : "?", e.action);
    }
    case rule_edit::kind::add_behavior: {
      std::string cond;
      for (const auto& lit : e.condition) cond += (cond.empty() ? "" : " and ") + lit;
      return fmt::format("added to {}: {}: if {} then {}", e.target, e.id, cond, e.action);
    }
  }
  return "";
}

std::vector<rule_edit> net_edits(const std::vector<rule_edit>& edits, const edit_sites& sites) {
  std::vector<rule_edit> kept;
  std::map<std::pair<int, std::string>, std::size_t> slot;
  for (const auto& e : edits) {
    if (e.k == rule_edit::kind::add_behavior) {
      kept.push_back(e);
      continue;
    }
    auto key = std::make_pair(static_cast<int>(e.k), e.target);
    auto it = slot.find(key);
    if (it == slot.end()) {
      slot[key] = kept.size();
      kept.push_back(e);
    } else {
      kept[it->second] = e;
    }
  }
  std::vector<rule_edit> out;
  for (auto& e : kept) {
    if (e.k == rule_edit::kind::number) {
      const auto* n = sites.find_number(e.target);
      if (n && number_text(n->value) == number_text(e.value)) continue;  // set back to the original
    } else if (e.k == rule_edit::kind::action) {
      const auto* b = sites.find_behavior(e.target);
      if (b && b->action == e.action) continue;
    }
    out.push_back(std::move(e));
  }
  return out;
}

std::optional<std::string> apply_edits(std::string_view text, const std::string& file_name,
                                       const std::vector<rule_edit>& edits,
                                       const std::vector<std::string>& header, std::string& error) {
  auto sites = find_edit_sites(text, file_name);
  if (!sites) {
    error = file_name + " does not parse";
    return std::nullopt;
  }
  std::vector<rule_edit> net = net_edits(edits, *sites);
  std::vector<const rule_edit*> kept;
  for (const auto& e : net) kept.push_back(&e);
  struct splice {
    std::size_t begin, end;
    std::string text;
    std::size_t seq;
  };
  std::vector<splice> splices;
  auto mark = [](const std::string& what) { return "# sbs improve: " + what + "\n"; };
  for (std::size_t i = 0; i < kept.size(); ++i) {
    const auto& e = *kept[i];
    const std::string what = describe_edit(e, *sites);
    switch (e.k) {
      case rule_edit::kind::number: {
        const auto* n = sites->find_number(e.target);
        if (!n) {
          error = "no number " + e.target + " in " + file_name;
          return std::nullopt;
        }
        splices.push_back({n->item_line, n->item_line, mark(what), i});
        splices.push_back({n->begin, n->end, number_text(e.value) + (n->unit.empty() ? "" : " " + n->unit), i});
        break;
      }
      case rule_edit::kind::action: {
        const auto* b = sites->find_behavior(e.target);
        if (!b) {
          error = "no behavior " + e.target + " in " + file_name;
          return std::nullopt;
        }
        splices.push_back({b->item_line, b->item_line, mark(what), i});
        splices.push_back({b->begin, b->end, e.action, i});
        break;
      }
      case rule_edit::kind::add_behavior: {
        auto s = std::find_if(sites->sets.begin(), sites->sets.end(), [&](auto& x) { return x.name == e.target; });
        if (s == sites->sets.end() || e.condition.empty()) {
          error = "no set " + e.target + " in " + file_name;
          return std::nullopt;
        }
        std::string cond;
        for (const auto& lit : e.condition) cond += (cond.empty() ? "" : " and ") + lit;
        std::string line = mark("added to " + e.target + " for a coverage gap the runs spent time in") + e.id + ": if " + cond + " then " + e.action + "\n";
        // Before the '}': on its own line when the brace starts a line, else (`{}`) after a break.
        std::size_t at = s->close;
        std::size_t k = at;
        while (k > 0 && (text[k - 1] == ' ' || text[k - 1] == '\t')) --k;
        if (k > 0 && text[k - 1] == '\n') at = k;
        else line = "\n" + line;
        splices.push_back({at, at, line, i});
        break;
      }
    }
  }
  // From the end, so offsets stay valid; at one place, in edit order.
  std::stable_sort(splices.begin(), splices.end(), [](const splice& a, const splice& b) {
    if (a.begin != b.begin) return a.begin > b.begin;
    return a.seq > b.seq;
  });
  std::string out(text);
  for (const auto& s : splices) out.replace(s.begin, s.end - s.begin, s.text);
  if (!header.empty()) {
    std::string h;
    for (const auto& line : header) h += "# " + line + "\n";
    out = h + "\n" + out;
  }
  diagnostics errs;
  auto formatted = format_source(out, file_name, &errs);
  if (!formatted) {
    error = fmt::format("the edited {} does not parse{}", file_name,
                        errs.empty() ? "" : ": " + errs.front().message);
    return std::nullopt;
  }
  return formatted;
}

}  // namespace sbs
