#include "hover.hpp"

#include <algorithm>

#include <fmt/format.h>

#include "lint.hpp"
#include "lint_feasible.hpp"
#include "lint_order.hpp"
#include "parameters.hpp"

namespace sbs {

std::vector<behavior_standing> standing_of(const model& m, int b) {
  std::vector<behavior_standing> out;
  if (b < 0 || static_cast<std::size_t>(b) >= m.behaviors.size()) return out;
  // A hover answers at once: a fixed budget of work, counted (the same on every machine).
  lint_bdd::budget limits;
  limits.max_nodes = std::size_t{1} << 18;
  limits.max_steps = std::uint64_t{1} << 21;
  lint_bdd::manager mgr(static_cast<int>(m.states.size()), lint_variable_order(m), limits);
  lint_bdd::node feasible = lint_bdd::manager::zero, own = lint_bdd::manager::zero;
  lint_bdd::count_t total = 0;
  bool base = true;
  try {
    feasible = lint_feasible(m, mgr);
    total = mgr.count(feasible);
    own = mgr.land(feasible, mgr.from_expr(m.behaviors[static_cast<std::size_t>(b)].condition));
  } catch (const lint_bdd::budget_exceeded&) {
    base = false;
  }
  for (std::size_t s = 0; s < m.sets.size(); ++s) {
    auto ranked = ranked_members(m, static_cast<int>(s));
    auto it = std::find(ranked.begin(), ranked.end(), b);
    if (it == ranked.end()) continue;
    behavior_standing st{static_cast<int>(s), static_cast<int>(it - ranked.begin()) + 1,
                         static_cast<int>(ranked.size()), 0, total, own != lint_bdd::manager::zero, base};
    if (base && own != lint_bdd::manager::zero) {
      try {
        // Feasible states where b applies and no behavior ranked before it does: b minus the
        // union of those above, the union built as a balanced tree (small for related rules).
        std::vector<lint_bdd::node> parts;
        for (auto p = ranked.begin(); p != it; ++p)
          parts.push_back(mgr.from_expr(m.behaviors[static_cast<std::size_t>(*p)].condition));
        while (parts.size() > 1) {
          std::vector<lint_bdd::node> next;
          for (std::size_t k = 0; k + 1 < parts.size(); k += 2) next.push_back(mgr.lor(parts[k], parts[k + 1]));
          if (parts.size() % 2) next.push_back(parts.back());
          parts.swap(next);
        }
        st.wins = mgr.count(parts.empty() ? own : mgr.diff(own, parts[0]));
      } catch (const lint_bdd::budget_exceeded&) {
        st.known = false;
      }
    }
    out.push_back(st);
  }
  return out;
}

namespace {

std::string node_text(const ast::expression& e, int i) {
  if (i < 0 || static_cast<std::size_t>(i) >= e.nodes.size()) return "?";
  auto& n = e.nodes[static_cast<std::size_t>(i)];
  switch (n.kind) {
    case ast::expression::op::name: return n.name;
    case ast::expression::op::not_: return "not " + node_text(e, n.lhs);
    case ast::expression::op::and_: return node_text(e, n.lhs) + " and " + node_text(e, n.rhs);
    case ast::expression::op::or_: return node_text(e, n.lhs) + " or " + node_text(e, n.rhs);
    case ast::expression::op::paren: return "(" + node_text(e, n.lhs) + ")";
  }
  return "?";
}

std::string quantity_text(const ast::quantity& q) {
  return q.unit.empty() ? q.number : q.number + " " + q.unit;
}

std::string step_text(const ast::step& s) {
  std::string t = s.primitive.text + "(";
  for (std::size_t i = 0; i < s.args.size(); ++i) {
    if (i) t += ", ";
    auto& a = s.args[i];
    t += a.value ? quantity_text(*a.value) : a.word ? a.word->text : "";
  }
  t += ")";
  if (s.duration) t += " for " + quantity_text(*s.duration);
  return t;
}

std::string param(const model& m, std::string_view name) {
  auto* p = find_parameter(name);
  return p ? fmt::format("`{}` = {}", name, parameter_text(*p, m.params)) : std::string(name);
}

std::string sensors_of(const model& m, int g) {
  if (g < 0 || static_cast<std::size_t>(g) >= m.groups.size()) return "?";
  auto& gd = m.groups[static_cast<std::size_t>(g)];
  std::string s;
  for (int i : gd.sensors) s += (s.empty() ? "" : " ") + std::to_string(i);
  return fmt::format("`{}` (sensors {})", gd.name, s);
}

std::string state_hover(const model& m, const std::string& name) {
  int i = m.find_state(name);
  if (i < 0) return fmt::format("**state** `{}`", name);
  auto& st = m.states[static_cast<std::size_t>(i)];
  std::string g = sensors_of(m, st.group);
  std::string reads;
  switch (st.kind) {
    case percept_kind::object:
      reads = fmt::format("`object`: some IR proximity reading of {} is at or above {}", g,
                          param(m, "object-threshold"));
      break;
    case percept_kind::light:
      reads = fmt::format("`light`: the brightest ambient-light reading lies in {}, and the "
                          "spread exceeds {}", g, param(m, "light-tolerance"));
      break;
    case percept_kind::no_light:
      reads = fmt::format("`no-light`: all ambient-light readings lie within {} of each other",
                          param(m, "light-tolerance"));
      break;
    case percept_kind::no_rotation:
      reads = fmt::format("`no-rotation`: the motors are commanded to move but both encoders "
                          "report less than {} pulses a cycle", param(m, "stall-threshold"));
      break;
    case percept_kind::robot:
      reads = fmt::format("`robot`: another robot in {}: turns true, wheels still, when a reading "
                          "changes by {}; stays true while one stays at or above {}", g,
                          param(m, "change-threshold"), param(m, "presence-threshold"));
      break;
    case percept_kind::robot_leaving:
      reads = fmt::format("`robot-leaving`: for {} cycles after robot({}) turns false",
                          param(m, "leaving-window"),
                          st.group >= 0 ? m.groups[static_cast<std::size_t>(st.group)].name : "?");
      break;
  }
  return fmt::format("**state** `{}`\n\n{}", name, reads);
}

std::string behavior_hover(const ast::file& file, const model& m, bool checked,
                           const std::string& id) {
  std::string text = fmt::format("**behavior** `{}`", id);
  for (auto& sec : file.sections)
    if (auto* s = std::get_if<ast::sbs_section>(&sec))
      for (auto& b : s->behaviors)
        if (b.id.text == id) {
          text += fmt::format(" in `{}`\n\n`if {} then {}`", s->name.text,
                              expression_text(b.condition), b.action.text);
          if (b.description) text += "\n\n" + *b.description;
        }
  int b = m.find_behavior(id);
  if (!checked || b < 0) return text + "\n\n(rank and wins once the file checks without errors)";
  auto& bd = m.behaviors[static_cast<std::size_t>(b)];
  text += fmt::format("\n\n{} proposition{}", bd.propositions.size(),
                      bd.propositions.size() == 1 ? "" : "s");
  for (auto& s : standing_of(m, b)) {
    auto& set = m.sets[static_cast<std::size_t>(s.set)].name;
    if (!s.known) {
      text += fmt::format("\n- `{}`: rank {} of {}; the states it wins were not worked out (too "
                          "much work for a hover: `sbs lint` decides it)", set, s.rank, s.members);
      continue;
    }
    std::string verdict = !s.satisfiable ? "unsatisfiable" : s.wins == 0 ? "**dead**" : "live";
    text += fmt::format("\n- `{}`: rank {} of {}, wins {} of {} feasible states: {}", set,
                        s.rank, s.members, count_to_string(s.wins), count_to_string(s.feasible),
                        verdict);
  }
  return text;
}

std::string action_hover(const ast::file& file, const std::string& name) {
  std::string text = fmt::format("**action** `{}`", name);
  for (auto& sec : file.sections)
    if (auto* s = std::get_if<ast::actions_section>(&sec))
      for (auto& a : s->actions)
        if (a.name.text == name) {
          text += ", in order:";
          for (std::size_t i = 0; i < a.steps.size(); ++i)
            text += fmt::format("\n{}. `{}`", i + 1, step_text(a.steps[i]));
        }
  return text;
}

std::string situation_hover(const ast::file& file, const std::string& name) {
  std::string text = fmt::format("**situation** `{}`", name);
  for (auto& sec : file.sections)
    if (auto* s = std::get_if<ast::situations_section>(&sec))
      for (auto& item : s->items)
        if (auto* d = std::get_if<ast::situation_decl>(&item); d && d->name.text == name) {
          text += fmt::format(": when `{}`, set `{}` is active", expression_text(d->condition),
                              d->set.text);
          if (d->description) text += "\n\n" + *d->description;
        }
  return text;
}

std::string set_hover(const ast::file& file, const model& m, bool checked,
                      const std::string& name) {
  std::string text = fmt::format("**set** `{}`", name);
  for (auto& sec : file.sections)
    if (auto* s = std::get_if<ast::sbs_section>(&sec); s && s->name.text == name) {
      if (s->description) text += " \"" + *s->description + "\"";
      if (s->extends) text += fmt::format(", extends `{}`", s->extends->text);
      text += fmt::format("; declares {} behavior{}", s->behaviors.size(),
                          s->behaviors.size() == 1 ? "" : "s");
    }
  int i = m.find_set(name);
  if (checked && i >= 0)
    text += fmt::format(", holds {} in all", m.sets[static_cast<std::size_t>(i)].members.size());
  for (auto& sec : file.sections)
    if (auto* s = std::get_if<ast::situations_section>(&sec))
      for (auto& item : s->items)
        if (auto* d = std::get_if<ast::situation_decl>(&item); d && d->set.text == name)
          text += fmt::format("\n\nactive in `{}` (`{}`)", d->name.text, expression_text(d->condition));
  return text;
}

std::string parameter_hover(const ast::file& file, const std::string& name) {
  auto* p = find_parameter(name);
  if (!p) return fmt::format("**recognizer parameter** `{}`: unknown", name);
  std::string written;
  for (auto& sec : file.sections)
    if (auto* s = std::get_if<ast::recognizer_section>(&sec))
      for (auto& q : s->params)
        if (q.name.text == name) written = q.word ? q.word->text : quantity_text(q.value);
  return fmt::format("**recognizer parameter** `{}` = {}\n\n{}\n\nunit: {}; default: {}", name,
                     written.empty() ? "(default)" : written, p->doc, units_text(p->units),
                     parameter_text(*p, recognizer_params{}));
}

std::string group_hover(const model& m, const std::string& name) {
  int g = m.find_group(name);
  std::string text = fmt::format("**sensor group** {}", g >= 0 ? sensors_of(m, g) : "`" + name + "`");
  for (auto& st : m.states)
    if (g >= 0 && st.group == g) text += fmt::format("\n- read by `{}`", st.name);
  if (g >= 0 && m.params.push_group == name) text += "\n- watched by the recognizer for T (`push-group`)";
  return text;
}

}  // namespace

std::string expression_text(const ast::expression& e) { return node_text(e, e.root); }

std::string hover_text(const ast::file& file, const model& m, bool checked,
                       const name_occurrence& o) {
  switch (o.kind) {
    case name_kind::state: return state_hover(m, o.name);
    case name_kind::behavior: return behavior_hover(file, m, checked, o.name);
    case name_kind::action: return action_hover(file, o.name);
    case name_kind::situation: return situation_hover(file, o.name);
    case name_kind::set: return set_hover(file, m, checked, o.name);
    case name_kind::parameter: return parameter_hover(file, o.name);
    case name_kind::group: return group_hover(m, o.name);
  }
  return {};
}

}  // namespace sbs
