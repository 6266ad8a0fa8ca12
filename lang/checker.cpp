#include "checker.hpp"

#include <algorithm>
#include <map>
#include <set>

#include <fmt/core.h>

#include "parameters.hpp"
#include "suggest.hpp"

namespace sbs {

namespace {

struct percept_info {
  std::string_view name;
  percept_kind kind;
  bool needs_group;
};
constexpr percept_info percepts[] = {
    {"object", percept_kind::object, true},
    {"light", percept_kind::light, true},
    {"no-light", percept_kind::no_light, false},
    {"no-rotation", percept_kind::no_rotation, false},
    {"robot", percept_kind::robot, true},
    {"robot-leaving", percept_kind::robot_leaving, true},
};

}  // namespace

std::string_view percept_name(percept_kind k) {
  for (auto& p : percepts)
    if (p.kind == k) return p.name;
  return "?";
}

namespace {

const char* section_word(const ast::section& s) {
  switch (s.index()) {
    case 0: return "sensors";
    case 1: return "states";
    case 2: return "actions";
    case 3: return "recognizer";
    case 4: return "situations";
    case 5: return "sbs";
    default: return "default";
  }
}

source_pos section_pos(const ast::section& s) {
  return std::visit([](auto& x) { return x.pos; }, s);
}

const char* mt_text(bool M, bool T) {
  static const char* t[4] = {"not M and not T", "M and not T", "not M and T", "M and T"};
  return t[(M ? 1 : 0) | (T ? 2 : 0)];
}

struct checker {
  const ast::file& f;
  const std::string& file;
  diagnostics& out;
  sbs::model m;
  std::map<std::string, source_pos> group_pos, state_pos, action_pos, set_pos, situation_pos,
      behavior_pos;
  const ast::default_section* default_decl = nullptr;

  void error(source_pos p, std::string code, std::string message, std::string subject = {},
             std::vector<diagnostic_note> notes = {}) {
    out.push_back({file, p, severity::error, std::move(code), std::move(message),
                   std::move(subject), std::move(notes)});
  }

  /// Records a definition; reports [duplicate] (with a note at the first) when seen before.
  bool define(std::map<std::string, source_pos>& seen, const ast::name& n, const char* what) {
    auto [it, fresh] = seen.emplace(n.text, n.pos);
    if (!fresh)
      error(n.pos, "duplicate", fmt::format("{} `{}` is defined twice", what, n.text), n.text,
            {{it->second, "first defined here"}});
    return fresh;
  }

  template <class V>
  static std::vector<std::string> names_of(const V& v) {
    std::vector<std::string> r;
    for (auto& x : v) r.push_back(x.name);
    return r;
  }

  void unknown(const ast::name& n, const char* what, const std::vector<std::string>& known) {
    for (auto& b : f.broken_items)
      if (b.text == n.text) return;  // its definition had a syntax error, reported already
    error(n.pos, "unknown-name",
          fmt::format("unknown {} `{}`{}", what, n.text, did_you_mean(n.text, known)), n.text);
  }

  // ---- sections -------------------------------------------------------------------------

  void check_sections() {
    std::map<size_t, source_pos> first;
    for (auto& s : f.sections) {
      if (s.index() == 5) continue;  // sbs: any number
      auto [it, fresh] = first.emplace(s.index(), section_pos(s));
      if (!fresh)
        error(section_pos(s), "duplicate",
              fmt::format("a second `{}` section; each section may appear once (except sbs)",
                          section_word(s)),
              section_word(s), {{it->second, "first defined here"}});
    }
  }

  void declare_groups() {
    for (auto& s : f.sections)
      if (auto* sec = std::get_if<ast::sensors_section>(&s))
        for (auto& g : sec->groups) {
          if (!define(group_pos, g.name, "sensor group")) continue;
          sensor_group sg{g.name.text, {}, g.name.pos};
          std::set<long long> seen;
          for (size_t i = 0; i < g.sensors.size(); ++i) {
            long long x = g.sensors[i];
            if (x > max_sensor_index) {
              error(g.sensor_pos[i], "syntax",
                    fmt::format("sensor index {} is out of range: a Khepera's IR sensors are "
                                "0 to {}",
                                x, max_sensor_index),
                    g.name.text);
              continue;
            }
            if (!seen.insert(x).second) {
              error(g.sensor_pos[i], "duplicate",
                    fmt::format("sensor {} is listed twice in group `{}`", x, g.name.text),
                    g.name.text);
              continue;
            }
            sg.sensors.push_back(static_cast<int>(x));
          }
          m.groups.push_back(std::move(sg));
        }
  }

  void declare_states() {
    for (auto& s : f.sections)
      if (auto* sec = std::get_if<ast::states_section>(&s))
        for (auto& item : sec->items)
          if (auto* d = std::get_if<ast::state_decl>(&item)) {
            if (!define(state_pos, d->name, "state")) continue;
            if (m.states.size() >= max_states) {
              error(d->name.pos, "syntax",
                    fmt::format("too many states: at most {} (one bit each)", max_states),
                    d->name.text);
              continue;
            }
            state_def st{d->name.text, percept_kind::object, -1, d->name.pos};
            const percept_info* p = nullptr;
            for (auto& x : percepts)
              if (x.name == d->kind.text) p = &x;
            if (!p) {
              std::vector<std::string> kinds;
              for (auto& x : percepts) kinds.emplace_back(x.name);
              unknown(d->kind, "percept", kinds);
            } else {
              st.kind = p->kind;
              if (p->needs_group && !d->group)
                error(d->kind.pos, "syntax",
                      fmt::format("`{}` needs a sensor group, e.g. `{}(forward)`", p->name,
                                  p->name),
                      d->name.text);
              if (!p->needs_group && d->group)
                error(d->group->pos, "syntax",
                      fmt::format("`{}` takes no sensor group", p->name), d->name.text);
              if (p->needs_group && d->group) {
                st.group = m.find_group(d->group->text);
                if (st.group < 0) unknown(*d->group, "sensor group", names_of(m.groups));
              }
            }
            m.states.push_back(std::move(st));
          }
  }

  /// ast expression -> model expression; `resolve` maps a name to a variable or -1.
  template <class Resolve>
  expr convert(const ast::expression& e, Resolve resolve) {
    expr r;
    if (e.root < 0) return r;
    std::vector<int> map(e.nodes.size(), -1);
    bool ok = true;
    for (size_t i = 0; i < e.nodes.size(); ++i) {
      auto& n = e.nodes[i];
      switch (n.kind) {
        case ast::expression::op::name: {
          int v = resolve(ast::name{n.name, n.pos});
          if (v < 0) ok = false;
          map[i] = r.add_var(std::max(v, 0), n.pos);
          break;
        }
        case ast::expression::op::paren: map[i] = map[static_cast<size_t>(n.lhs)]; break;
        case ast::expression::op::not_:
          map[i] = r.add_not(map[static_cast<size_t>(n.lhs)], n.pos);
          break;
        case ast::expression::op::and_:
          map[i] = r.add_and(map[static_cast<size_t>(n.lhs)], map[static_cast<size_t>(n.rhs)], n.pos);
          break;
        case ast::expression::op::or_:
          map[i] = r.add_or(map[static_cast<size_t>(n.lhs)], map[static_cast<size_t>(n.rhs)], n.pos);
          break;
      }
      if (map[i] < 0) ok = false;
    }
    if (!ok) return expr{};
    r.root = map[static_cast<size_t>(e.root)];
    return r;
  }

  int resolve_state(const ast::name& n) {
    int i = m.find_state(n.text);
    if (i < 0) unknown(n, "state", names_of(m.states));
    return i;
  }

  void check_nevers() {
    for (auto& s : f.sections)
      if (auto* sec = std::get_if<ast::states_section>(&s))
        for (auto& item : sec->items)
          if (auto* d = std::get_if<ast::never_decl>(&item)) {
            auto e = convert(d->condition, [&](const ast::name& n) { return resolve_state(n); });
            if (e.root >= 0) m.nevers.push_back({std::move(e), d->pos});
          }
  }

  // ---- actions --------------------------------------------------------------------------

  /// A speed argument in mm/s; false after reporting why not.
  bool speed(const ast::argument& a, std::string_view prim, std::string_view what, double& v) {
    if (!a.value) {
      error(a.pos, "unit",
            fmt::format("`{}` expects {} in mm/s, not the name `{}`", prim, what, a.word->text));
      return false;
    }
    if (a.value->unit != "mm/s") {
      error(a.value->pos, "unit",
            fmt::format("`{}` expects {} in mm/s, not {}", prim, what,
                        a.value->unit.empty() ? std::string("a bare number")
                                              : fmt::format("`{}`", a.value->unit)));
      return false;
    }
    v = a.value->value;
    return true;
  }

  bool arg_count(const ast::step& st, size_t lo, size_t hi, const char* usage) {
    if (st.args.size() >= lo && st.args.size() <= hi) return true;
    source_pos p = st.args.size() > hi ? st.args[hi].pos : st.primitive.pos;
    error(p, "syntax",
          fmt::format("`{}` takes {}, got {} argument{}", st.primitive.text, usage,
                      st.args.size(), st.args.size() == 1 ? "" : "s"),
          st.primitive.text);
    return false;
  }

  void check_step(const ast::step& st, motor_step& ms) {
    ms.pos = st.primitive.pos;
    const std::string& p = st.primitive.text;
    bool takes_for = false;
    if (p == "drive") {
      ms.kind = primitive::drive;
      takes_for = true;
      if (arg_count(st, 2, 2, "2 arguments (left and right wheel speeds in mm/s)")) {
        speed(st.args[0], p, "the left wheel speed", ms.left_mm_s);
        speed(st.args[1], p, "the right wheel speed", ms.right_mm_s);
      }
    } else if (p == "turn") {
      ms.kind = primitive::turn;
      if (arg_count(st, 1, 2, "1 or 2 arguments (an angle in deg, then a speed in mm/s)")) {
        auto& a = st.args[0];
        if (!a.value || a.value->unit != "deg")
          error(a.pos, "unit",
                fmt::format("`turn` expects an angle in deg, e.g. `turn(90 deg)`, not {}",
                            !a.value ? fmt::format("the name `{}`", a.word->text)
                            : a.value->unit.empty()
                                ? std::string("a bare number")
                                : fmt::format("`{}`", a.value->unit)));
        else
          ms.angle_deg = a.value->value;
        if (st.args.size() == 2) speed(st.args[1], p, "the turning speed", ms.speed_mm_s);
      }
    } else if (p == "turn-toward") {
      ms.kind = primitive::turn_toward_robot;
      if (arg_count(st, 1, 2, "1 or 2 arguments (`robot`, then a speed in mm/s)")) {
        auto& a = st.args[0];
        if (!a.word || a.word->text != "robot")
          error(a.pos, "syntax",
                "`turn-toward` takes the bare name `robot`: `turn-toward(robot)`", p);
        if (st.args.size() == 2) speed(st.args[1], p, "the turning speed", ms.speed_mm_s);
      }
    } else if (p == "stop") {
      ms.kind = primitive::stop;
      takes_for = true;
      arg_count(st, 0, 0, "no arguments");
    } else {
      unknown(st.primitive, "motor primitive", {"drive", "turn", "turn-toward", "stop"});
      return;
    }
    if (st.duration) {
      auto& d = *st.duration;
      if (!takes_for)
        error(d.pos, "syntax",
              fmt::format("`{}` takes no `for`: it runs until its turn is done", p), p);
      else if (d.unit != "ms" && d.unit != "s")
        error(d.pos, "unit",
              fmt::format("`for` takes a duration in ms or s, not {}",
                          d.unit.empty() ? std::string("a bare number")
                                         : fmt::format("`{}`", d.unit)),
              p);
      else if (d.value < 0)
        error(d.pos, "unit", "`for` takes a duration that is not negative", p);
      else if (const double s = d.unit == "ms" ? d.value / 1000 : d.value; !(s <= max_duration_s))
        error(d.pos, "unit", fmt::format("`for` takes at most {:g} s (a day), not {} {}", max_duration_s, d.value, d.unit), p);
      else
        ms.duration_s = s;
    }
  }

  void check_actions() {
    for (auto& s : f.sections)
      if (auto* sec = std::get_if<ast::actions_section>(&s))
        for (auto& a : sec->actions) {
          if (!define(action_pos, a.name, "action")) continue;
          action_def ad{a.name.text, {}, a.name.pos};
          for (auto& st : a.steps) {
            motor_step ms;
            check_step(st, ms);
            ad.steps.push_back(ms);
          }
          m.actions.push_back(std::move(ad));
        }
  }

  // ---- recognizer -------------------------------------------------------------------------

  void check_recognizer() {
    std::map<std::string, source_pos> seen;
    std::vector<std::string> known;
    for (auto& row : recognizer_parameters()) known.emplace_back(row.name);
    for (auto& s : f.sections)
      if (auto* sec = std::get_if<ast::recognizer_section>(&s))
        for (auto& p : sec->params) {
          auto* info = find_parameter(p.name.text);
          if (!info) {
            error(p.name.pos, "unit",
                  fmt::format("unknown recognizer parameter `{}`{}", p.name.text,
                              did_you_mean(p.name.text, known)),
                  p.name.text);
            continue;
          }
          if (!define(seen, p.name, "recognizer parameter")) continue;
          if (p.word) {
            if (auto why = assign_parameter_name(*info, m.params, p.word->text))
              error(p.word->pos, "unit", *why, p.name.text);
            else if (m.find_group(p.word->text) < 0)
              unknown(*p.word, "sensor group", names_of(m.groups));
          } else if (auto why = assign_parameter(*info, m.params, p.value.value, p.value.unit, p.value.pos)) {
            error(p.value.pos, "unit", *why, p.name.text);
          }
        }
  }

  // ---- sets and behaviors -----------------------------------------------------------------

  enum class id_number { ok, none, too_large };
  // The number of a behavior ID: the digits after its last '-' (at most 9 of them, so that
  // any number fits an int).
  static id_number behavior_number(const std::string& id, int& number) {
    auto dash = id.rfind('-');
    if (dash == std::string::npos || dash + 1 >= id.size()) return id_number::none;
    std::string digits = id.substr(dash + 1);
    for (char c : digits)
      if (c < '0' || c > '9') return id_number::none;
    auto first = digits.find_first_not_of('0');
    std::string significant = first == std::string::npos ? "0" : digits.substr(first);
    if (significant.size() > 9) return id_number::too_large;
    number = std::stoi(significant);
    return id_number::ok;
  }

  void check_sets() {
    std::vector<const ast::sbs_section*> decls;
    for (auto& s : f.sections)
      if (auto* sec = std::get_if<ast::sbs_section>(&s)) {
        if (sec->name.text.empty()) continue;  // the header did not parse
        if (!define(set_pos, sec->name, "behavior set")) continue;
        behavior_set bs;
        bs.name = sec->name.text;
        bs.description = sec->description.value_or("");
        bs.pos = sec->name.pos;
        m.sets.push_back(std::move(bs));
        decls.push_back(sec);
      }
    // Behaviors: IDs unique in the whole file.
    for (size_t si = 0; si < decls.size(); ++si)
      for (auto& b : decls[si]->behaviors) {
        if (!define(behavior_pos, b.id, "behavior")) continue;
        if (m.behaviors.size() >= max_behaviors) {
          error(b.id.pos, "syntax", fmt::format("too many behaviors: at most {}", max_behaviors),
                b.id.text);
          continue;
        }
        behavior_def bd;
        bd.id = b.id.text;
        bd.pos = b.id.pos;
        bd.description = b.description.value_or("");
        bd.declared_in = static_cast<int>(si);
        if (auto n = behavior_number(b.id.text, bd.number); n == id_number::none)
          error(b.id.pos, "syntax",
                fmt::format("behavior ID `{}` has no number: the digits after its last '-' "
                            "order behaviors, e.g. `B-12`",
                            b.id.text),
                b.id.text);
        else if (n == id_number::too_large)  // at the digits
          error({b.id.pos.line, b.id.pos.column + static_cast<int>(b.id.text.rfind('-')) + 1}, "syntax",
                fmt::format("behavior ID `{}`: its number is too large (at most 999999999)", b.id.text), b.id.text);
        bd.condition = convert(b.condition, [&](const ast::name& n) { return resolve_state(n); });
        bd.propositions = bd.condition.variables();
        bd.action = m.find_action(b.action.text);
        if (bd.action < 0 && !b.action.text.empty())
          unknown(b.action, "action", names_of(m.actions));
        m.sets[si].own.push_back(static_cast<int>(m.behaviors.size()));
        m.behaviors.push_back(std::move(bd));
      }
    // extends: resolve, then break cycles after reporting each once.
    for (size_t si = 0; si < decls.size(); ++si)
      if (auto& e = decls[si]->extends) {
        int p = m.find_set(e->text);
        if (p < 0) unknown(*e, "behavior set", names_of(m.sets));
        m.sets[si].extends = p;
      }
    std::vector<bool> in_reported_cycle(m.sets.size(), false);
    for (size_t si = 0; si < m.sets.size(); ++si) {
      std::vector<int> chain{static_cast<int>(si)};
      int cur = m.sets[si].extends;
      while (cur >= 0 && std::find(chain.begin(), chain.end(), cur) == chain.end()) {
        chain.push_back(cur);
        cur = m.sets[static_cast<size_t>(cur)].extends;
      }
      if (cur != static_cast<int>(si)) continue;  // no cycle through si
      if (!in_reported_cycle[si]) {
        std::string path;
        for (int c : chain) path += m.sets[static_cast<size_t>(c)].name + " -> ";
        path += m.sets[si].name;
        error(decls[si]->extends->pos, "cycle", fmt::format("`extends` loops: {}", path),
              m.sets[si].name);
        for (int c : chain) in_reported_cycle[static_cast<size_t>(c)] = true;
      }
    }
    for (size_t si = 0; si < m.sets.size(); ++si)
      if (in_reported_cycle[si]) m.sets[si].extends = -1;
    // Members: own plus inherited, in precedence order.
    for (size_t si = 0; si < m.sets.size(); ++si) {
      auto& bs = m.sets[si];
      for (int cur = static_cast<int>(si); cur >= 0; cur = m.sets[static_cast<size_t>(cur)].extends)
        for (int b : m.sets[static_cast<size_t>(cur)].own) bs.members.push_back(b);
      std::stable_sort(bs.members.begin(), bs.members.end(), [&](int a, int b) {
        return takes_precedence(m.behaviors[static_cast<size_t>(a)], m.behaviors[static_cast<size_t>(b)]);
      });
      // The conflict rule cannot order two members with the same number.
      std::map<int, int> by_number;
      for (int b : bs.members) {
        auto& x = m.behaviors[static_cast<size_t>(b)];
        auto [it, fresh] = by_number.emplace(x.number, b);
        if (!fresh && (x.declared_in == static_cast<int>(si) ||
                       m.behaviors[static_cast<size_t>(it->second)].declared_in ==
                           static_cast<int>(si))) {
          auto& y = m.behaviors[static_cast<size_t>(it->second)];
          auto& later = x.pos.line > y.pos.line ? x : y;
          auto& earlier = x.pos.line > y.pos.line ? y : x;
          error(later.pos, "duplicate",
                fmt::format("behaviors `{}` and `{}` both have number {} in set `{}`: the "
                            "conflict rule could not order them",
                            earlier.id, later.id, x.number, bs.name),
                later.id, {{earlier.pos, fmt::format("`{}` is defined here", earlier.id)}});
        }
      }
    }
  }

  // ---- situations and default -------------------------------------------------------------

  void check_situations() {
    const ast::situations_section* first = nullptr;
    const ast::initial_decl* initial = nullptr;
    bool duplicate_situation = false;  // then coverage would be judged on half the truth
    for (auto& s : f.sections)
      if (auto* sec = std::get_if<ast::situations_section>(&s)) {
        if (!first) first = sec;
        for (auto& item : sec->items) {
          if (auto* d = std::get_if<ast::situation_decl>(&item)) {
            if (!define(situation_pos, d->name, "situation")) {
              duplicate_situation = true;
              continue;
            }
            situation_def sd;
            sd.name = d->name.text;
            sd.pos = d->name.pos;
            sd.description = d->description.value_or("");
            sd.condition = convert(d->condition, [&](const ast::name& n) {
              if (n.text == "M") return int{var_M};
              if (n.text == "T") return int{var_T};
              error(n.pos, "unknown-name",
                    fmt::format("unknown proposition `{}` in a situation: situations are "
                                "conditions over M and T{}",
                                n.text, did_you_mean(n.text, {"M", "T"})),
                    n.text);
              return -1;
            });
            sd.set = m.find_set(d->set.text);
            if (sd.set < 0) unknown(d->set, "behavior set", names_of(m.sets));
            m.situations.push_back(std::move(sd));
          } else if (auto* i = std::get_if<ast::initial_decl>(&item)) {
            if (initial)
              error(i->pos, "duplicate", "a second `initial`", "initial",
                    {{initial->pos, "first defined here"}});
            else
              initial = i;
          }
        }
      }
    if (!first) {
      error({1, 1}, "situation-gap",
            "no `situations` section: each of the four (M, T) combinations needs a situation");
      return;
    }
    bool all_resolved = !duplicate_situation;
    for (auto& s : m.situations) all_resolved = all_resolved && s.condition.root >= 0;
    if (all_resolved)
      for (int mt = 0; mt < 4; ++mt) {
        bool M = mt & 1, T = mt & 2;
        std::vector<size_t> covering;
        for (size_t i = 0; i < m.situations.size(); ++i)
          if (m.situations[i].condition.eval(static_cast<state_vector>(mt))) covering.push_back(i);
        if (covering.empty())
          error(first->pos, "situation-gap",
                fmt::format("no situation covers `{}`", mt_text(M, T)), mt_text(M, T));
        for (size_t k = 1; k < covering.size(); ++k) {
          auto& a = m.situations[covering[0]];
          auto& b = m.situations[covering[k]];
          error(b.pos, "situation-overlap",
                fmt::format("situations `{}` and `{}` both cover `{}`", a.name, b.name,
                            mt_text(M, T)),
                b.name, {{a.pos, fmt::format("`{}` is defined here", a.name)}});
        }
      }
    if (initial) {
      m.initial_situation = m.find_situation(initial->situation.text);
      if (m.initial_situation < 0)
        unknown(initial->situation, "situation", names_of(m.situations));
    } else if (all_resolved) {
      m.initial_situation = m.situation_of(false, false);  // the paper's robots start in S4
    }
  }

  void check_default() {
    for (auto& s : f.sections)
      if (auto* d = std::get_if<ast::default_section>(&s)) {
        if (default_decl) continue;  // reported as a duplicate section
        default_decl = d;
        if (d->action.text.empty()) continue;  // a syntax error already
        m.default_action = m.find_action(d->action.text);
        if (m.default_action < 0) unknown(d->action, "action", names_of(m.actions));
      }
    if (!default_decl) {
      // At the end of the last line with text, not past the file's last newline.
      std::string example = m.find_action("go-ahead") >= 0 || m.actions.empty()
                                ? std::string("go-ahead")
                                : m.actions.front().name;
      error(f.last_text_end, "syntax",
            fmt::format("missing `default ACTION`: add a line `default {}` at the end of the file, "
                        "naming the action taken when no behavior applies (the paper's: "
                        "go-ahead)",
                        example));
    }
  }

  void run() {
    m.file = file;
    check_sections();
    declare_groups();
    declare_states();
    check_nevers();
    check_actions();
    check_recognizer();
    check_sets();
    check_situations();
    check_default();
  }
};

}  // namespace

sbs::model check(const ast::file& file, const std::string& file_name, diagnostics& out) {
  checker c{file, file_name, out, {}, {}, {}, {}, {}, {}, {}, nullptr};
  c.run();
  return std::move(c.m);
}

}  // namespace sbs
