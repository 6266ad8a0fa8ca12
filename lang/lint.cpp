#include "lint.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fmt/format.h>
#include <map>
#include <optional>
#include <random>
#include <set>

#include "lint_bdd.hpp"
#include "lint_feasible.hpp"
#include "lint_order.hpp"
#include "reference.hpp"

namespace sbs {

using lint_bdd::count_t;
using lint_bdd::cube;
using lint_bdd::manager;
using lint_bdd::node;

std::string count_to_string(count_t n) {
  if (n == 0) return "0";
  std::string s;
  while (n > 0) {
    s.push_back(static_cast<char>('0' + static_cast<int>(n % 10)));
    n /= 10;
  }
  std::reverse(s.begin(), s.end());
  return s;
}

std::vector<int> ranked_members(const model& m, int set) {
  auto r = m.sets[static_cast<std::size_t>(set)].members;
  std::stable_sort(r.begin(), r.end(), [&](int a, int b) {
    return takes_precedence(m.behaviors[static_cast<std::size_t>(a)],
                            m.behaviors[static_cast<std::size_t>(b)]);
  });
  return r;
}

diagnostic lint_diag(const model& m, source_pos pos, severity sev, std::string code, std::string message,
                     std::string subject) {
  diagnostic d;
  d.file = m.file;
  d.pos = pos;
  d.severity = sev;
  d.code = std::move(code);
  d.message = std::move(message);
  d.subject = std::move(subject);
  return d;
}

namespace {

std::string join_ids(const model& m, const std::vector<int>& bs) {
  std::string s;
  for (std::size_t i = 0; i < bs.size(); ++i) {
    if (i) s += i + 1 == bs.size() ? (bs.size() > 2 ? ", and " : " and ") : ", ";
    s += m.behaviors[static_cast<std::size_t>(bs[i])].id;
  }
  return s;
}

std::vector<std::string> cube_literals(const model& m, const cube& c) {
  std::vector<std::string> lits;
  for (std::size_t v = 0; v < m.states.size(); ++v)
    if ((c.care >> v) & 1u) lits.push_back(((c.value >> v) & 1u ? "" : "not ") + m.states[v].name);
  return lits;
}

std::string cube_text(const std::vector<std::string>& lits) {
  if (lits.empty()) return "every state";
  std::string s;
  for (std::size_t i = 0; i < lits.size(); ++i) s += (i ? " and " : "") + lits[i];
  return s;
}

std::string percent(count_t part, count_t whole) {
  if (whole == 0) return "0%";
  long double r = static_cast<long double>(part) * 100.0L / static_cast<long double>(whole);
  return fmt::format("{:.1f}%", static_cast<double>(r));
}

// Cubes of the uncovered states: an irredundant sum of products when it fits in max_cubes
// and the budget, else the diagram's disjoint paths (each path's states are all uncovered).
void cubes_of(const model& m, manager& mgr, node feasible, node uncovered, const lint_options& opt,
              coverage_report& rep) {
  std::vector<cube> cubes;
  std::vector<std::pair<count_t, cube>> sized;
  bool isop_ok = false;
  try {
    // Infeasible states are don't-cares: a cube may contain some, so long as its feasible
    // states are all uncovered. That keeps the built-in exclusions out of the cubes.
    isop_ok = mgr.isop(uncovered, mgr.lor(uncovered, mgr.lnot(feasible)), opt.max_cubes, cubes);
    if (isop_ok)
      for (auto& c : cubes) sized.push_back({mgr.count(mgr.land(mgr.from_cube(c), uncovered)), c});
  } catch (const lint_bdd::budget_exceeded&) {
    isop_ok = false;  // the paths below build nothing
    sized.clear();
  }
  if (!isop_ok) {
    cubes.clear();
    mgr.paths(uncovered, opt.max_cubes, cubes);
    rep.truncated = true;
    // A path's assignments all reach true: its count is 2^(free variables); nothing to build.
    for (auto& c : cubes)
      sized.push_back({static_cast<count_t>(1) << (m.states.size() - static_cast<std::size_t>(c.literals())), c});
  }
  std::sort(sized.begin(), sized.end(), [](auto& a, auto& b) {
    if (a.first != b.first) return a.first > b.first;
    if (a.second.literals() != b.second.literals()) return a.second.literals() < b.second.literals();
    if (a.second.care != b.second.care) return a.second.care < b.second.care;
    return a.second.value < b.second.value;
  });
  for (auto& [n, c] : sized) {
    rep.cubes.push_back(cube_literals(m, c));
    rep.cube_states.push_back(n);
  }
}

// Wilson's score interval at 95%: good coverage for shares near 0 or 1 too.
diagnostic_estimate wilson(std::uint64_t hits, std::uint64_t n) {
  diagnostic_estimate e;
  e.samples = n;
  e.hits = hits;
  if (n == 0) {
    e.high = 1;
    return e;
  }
  double z = 1.959963984540054, p = static_cast<double>(hits) / static_cast<double>(n);
  double nn = static_cast<double>(n), z2 = z * z;
  double centre = (p + z2 / (2 * nn)) / (1 + z2 / nn);
  double half = z * std::sqrt(p * (1 - p) / nn + z2 / (4 * nn * nn)) / (1 + z2 / nn);
  e.share = p;
  e.low = std::max(0.0, centre - half);
  e.high = std::min(1.0, centre + half);
  if (hits == 0) e.low = 0;
  if (hits == n) e.high = 1;
  return e;
}

std::string share_text(double x) { return fmt::format("{:.2f}%", x * 100); }

// What one set's analysis found, before it becomes diagnostics.
struct set_findings {
  diagnostics ds;  // dead-rule, tie, unsatisfiable (own behaviors), coverage-gap
  coverage_report rep;
  bool complete = true;
};

// What the sets analysed so far reported that later ones must know.
struct file_findings {
  std::set<std::pair<int, int>> ties;  // (a, b): the tie of a and b is reported
  // With lint_options::every_tie false, (-1, b): b has its tie note; and the behaviors that
  // have their dead-rule finding (lint_source keeps one finding per code and place).
  std::set<int> dead;
  void merge(const file_findings& f) {
    ties.insert(f.ties.begin(), f.ties.end());
    dead.insert(f.dead.begin(), f.dead.end());
  }
};

// What one analysis may still do: nodes and steps on top of what its manager holds (the
// deterministic limits), and the wall-clock safety net.
struct allowance {
  std::size_t nodes = 0;
  std::uint64_t steps = 0;
  std::chrono::steady_clock::time_point deadline = std::chrono::steady_clock::time_point::max();
  // What the set was given in all (its attempts together): what a message says it gave up after.
  std::size_t set_nodes = 0;
  std::uint64_t set_steps = 0;
};

// The analyses of one set in `mgr`'s variable order, within `allow`. `seen` holds what earlier
// sets reported; what this one reports goes to `found`.
set_findings analyze_set(const model& m, int set, manager& mgr, const allowance& allow, const lint_options& opt,
                         const file_findings& seen, file_findings& found) {
  using clock = std::chrono::steady_clock;
  auto start = clock::now();
  set_findings out;
  auto& ds = out.ds;
  auto& sd = m.sets[static_cast<std::size_t>(set)];
  out.rep.set = sd.name;
  lint_bdd::budget b;
  b.max_nodes = mgr.size() + allow.nodes;
  b.max_steps = mgr.steps() + allow.steps;
  b.deadline = allow.deadline;
  b.cancel = opt.cancel;
  mgr.set_limits(b);
  auto gave_up = [&](lint_bdd::budget_exceeded::limit what) {
    using lim = lint_bdd::budget_exceeded::limit;
    if (what == lim::nodes) return fmt::format("after {} BDD nodes", allow.set_nodes);
    if (what == lim::steps) return fmt::format("after {} steps", allow.set_steps);
    double secs = std::chrono::duration<double>(clock::now() - start).count();
    return fmt::format("after {:.1f} s, the wall-clock safety limit (this result depends on the "
                       "machine's speed)", secs);
  };
  auto ranked = ranked_members(m, set);
  std::size_t cut = 0;  // ranked[0..cut) decided
  // What the members ranked above one take, in two parts: `outer`, the union of the members of
  // the earlier blocks of `block` members, and within its own block the members before it.
  // rest[i] is member i's feasible states outside its block's earlier members; it wins where
  // rest[i] meets the complement of above[i] (the outer union of its block). Folding a whole
  // block into the union at once rebuilds the big union once a block, not once a member.
  constexpr std::size_t block = 16;
  std::vector<node> rest(ranked.size(), manager::zero), above(ranked.size(), manager::zero),
      cond(m.behaviors.size(), manager::zero);
  std::vector<char> wins(ranked.size(), 0);
  std::vector<signed char> sat(m.behaviors.size(), -1);  // -1 not known
  node feasible = manager::zero, taken = manager::zero;
  bool have_feasible = false, have_taken = false;
  std::string why;
  try {
    feasible = lint_feasible(m, mgr);
    have_feasible = true;
    node outer = manager::zero, inner = manager::zero;
    for (std::size_t i = 0; i < ranked.size(); ++i) {
      auto bi = static_cast<std::size_t>(ranked[i]);
      if (i % block == 0 && i > 0) outer = mgr.lor(outer, inner), inner = manager::zero;
      cond[bi] = mgr.from_expr(m.behaviors[bi].condition);
      node own = mgr.land(feasible, cond[bi]);
      sat[bi] = own != manager::zero;
      rest[i] = mgr.diff(own, inner);
      above[i] = outer;
      wins[i] = mgr.meets_outside(rest[i], manager::one, outer);
      inner = mgr.lor(inner, cond[bi]);
      cut = i + 1;
    }
    taken = mgr.lor(outer, inner);
    have_taken = true;
  } catch (const lint_bdd::budget_exceeded& e) {
    why = gave_up(e.what);
    out.complete = false;
  }
  // Member j wins some state of x: x meets j's winning states.
  // (Disjoint IF parts are common and cheap to tell; the full question walks the union.)
  auto wins_in = [&](std::size_t j, node x) {
    return wins[j] && mgr.intersects(rest[j], x) && mgr.meets_outside(rest[j], x, above[j]);
  };
  for (int bi : sd.own)
    if (sat[static_cast<std::size_t>(bi)] == 0) {
      auto& bd = m.behaviors[static_cast<std::size_t>(bi)];
      ds.push_back(lint_diag(m, bd.pos, severity::warning, "unsatisfiable",
                             fmt::format("the IF part of {} is false in every feasible state", bd.id), bd.id));
    }
  // Dead rules among the decided members.
  for (std::size_t i = 0; i < cut; ++i) {
    auto bidx = static_cast<std::size_t>(ranked[i]);
    if (sat[bidx] != 1 || wins[i]) continue;
    // Dead here and in an earlier set: when one finding a place is wanted, that one stands.
    if (!opt.every_tie && seen.dead.count(static_cast<int>(bidx))) continue;
    if (!opt.every_tie) found.dead.insert(static_cast<int>(bidx));
    std::vector<int> winners, cover;
    bool listed = true;
    try {
      for (std::size_t j = 0; j < i; ++j)
        if (wins_in(j, cond[bidx])) winners.push_back(ranked[j]);
      // A few of the behaviors above it that already cover all its states (the paper's B-14:
      // B-18 or B-19 always applies): greedy, the one applying in most of what is left first.
      node rest = mgr.land(feasible, cond[bidx]);
      // Counting is the costly part: files with many winners per dead rule skip the search.
      if (winners.size() > 16) cover = winners, rest = manager::zero;
      while (rest != manager::zero) {
        // The winners alone cover b's states (each of its states has one), so pick from them.
        int best = -1;
        count_t best_n = 0;
        for (int w : winners) {
          node c = cond[static_cast<std::size_t>(w)];
          if (!mgr.intersects(rest, c)) continue;
          count_t n = mgr.count(mgr.land(rest, c));
          if (n > best_n) best = w, best_n = n;
        }
        if (best < 0) break;  // cannot happen: b is dead
        cover.push_back(best);
        rest = mgr.diff(rest, cond[static_cast<std::size_t>(best)]);
      }
    } catch (const lint_bdd::budget_exceeded& e) {
      listed = false;
      if (why.empty()) why = gave_up(e.what);
      out.complete = false;
    }
    auto& bd = m.behaviors[bidx];
    std::string msg;
    if (!listed) {
      msg = fmt::format("{} never wins in {}: behaviors above it always apply (which ones was not "
                        "worked out: the analysis gave up {})",
                        bd.id, sd.name, why);
    } else {
      std::string reason =
          cover.size() == 1
              ? fmt::format("{} always applies and ranks above it", join_ids(m, cover))
              : fmt::format("one of {} always applies and ranks above it", join_ids(m, cover));
      auto sorted_cover = cover;
      std::sort(sorted_cover.begin(), sorted_cover.end());
      auto sorted_winners = winners;
      std::sort(sorted_winners.begin(), sorted_winners.end());
      std::string taken_by = sorted_cover == sorted_winners
                                 ? std::string()
                                 : fmt::format("; its states go to {}", join_ids(m, winners));
      msg = fmt::format("{} never wins in {}: {}{}", bd.id, sd.name, reason, taken_by);
    }
    auto d = lint_diag(m, bd.pos, severity::warning, "dead-rule", msg, bd.id);
    for (int w : winners) {
      auto& wd = m.behaviors[static_cast<std::size_t>(w)];
      d.notes.push_back({wd.pos, fmt::format("{} ({} proposition{}) wins some of its states", wd.id,
                                             wd.propositions.size(), wd.propositions.size() == 1 ? "" : "s")});
    }
    ds.push_back(std::move(d));
  }
  // A tie matters where the higher-ranked of two equal-size behaviors wins and the other one
  // applies too: only the numbers decide there.
  bool ties_complete = true;
  try {
    for (std::size_t i = 0; i < cut; ++i) {
      if (!wins[i]) continue;
      auto a = static_cast<std::size_t>(ranked[i]);
      for (std::size_t j = i + 1; j < ranked.size(); ++j) {
        auto bj = static_cast<std::size_t>(ranked[j]);
        if (m.behaviors[bj].propositions.size() != m.behaviors[a].propositions.size()) break;
        if (seen.ties.count({static_cast<int>(a), static_cast<int>(bj)})) continue;
        // (-1, b) marks a behavior that has its tie note when only the first one is wanted.
        if (!opt.every_tie && (seen.ties.count({-1, static_cast<int>(bj)}) || found.ties.count({-1, static_cast<int>(bj)})))
          continue;
        node cb = j < cut ? cond[bj] : mgr.from_expr(m.behaviors[bj].condition);
        if (!wins_in(i, cb)) continue;
        found.ties.insert({static_cast<int>(a), static_cast<int>(bj)});
        if (!opt.every_tie) found.ties.insert({-1, static_cast<int>(bj)});
        auto& ad = m.behaviors[a];
        auto& bd = m.behaviors[bj];
        auto d = lint_diag(m, bd.pos, severity::note, "tie",
                           fmt::format("{} and {} ({} proposition{} each) can both apply in {}; "
                                       "{} wins by its smaller number",
                                       ad.id, bd.id, ad.propositions.size(),
                                       ad.propositions.size() == 1 ? "" : "s", sd.name, ad.id),
                           bd.id);
        d.notes.push_back({ad.pos, fmt::format("{} is declared here", ad.id)});
        ds.push_back(std::move(d));
      }
    }
  } catch (const lint_bdd::budget_exceeded& e) {
    ties_complete = false;
    if (why.empty()) why = gave_up(e.what);
    out.complete = false;
  }
  // Coverage: exact when the union of the IF parts was built, else sampled.
  auto& rep = out.rep;
  bool cov_exact = false;
  node uncovered = manager::zero;
  if (have_taken) {
    try {
      uncovered = mgr.diff(feasible, taken);
      rep.feasible = mgr.count(feasible);
      rep.uncovered = mgr.count(uncovered);
      cov_exact = true;
    } catch (const lint_bdd::budget_exceeded& e) {
      if (why.empty()) why = gave_up(e.what);
      out.complete = false;
    }
  }
  if (cov_exact) {
    if (uncovered != manager::zero) cubes_of(m, mgr, feasible, uncovered, opt, rep);
    if (rep.uncovered > 0) {
      std::string examples;
      for (std::size_t k = 0; k < rep.cubes.size() && k < opt.message_cubes; ++k)
        examples += fmt::format("{}[{}]", k ? ", " : "", cube_text(rep.cubes[k]));
      if (rep.cubes.size() > opt.message_cubes || rep.truncated)
        examples += fmt::format(", ... ({}{} cubes)", rep.truncated ? "more than " : "", rep.cubes.size());
      ds.push_back(lint_diag(m, sd.pos, severity::warning, "coverage-gap",
                             fmt::format("in {}, no behavior applies in {} of {} feasible states ({}), "
                                         "so the default runs: {}",
                                         sd.name, count_to_string(rep.uncovered), count_to_string(rep.feasible),
                                         percent(rep.uncovered, rep.feasible), examples),
                             sd.name));
    }
  }
  if (out.complete && ties_complete && cov_exact) return out;

  // Gave up somewhere: uniform samples of feasible states. Each sample where a member wins
  // proves it alive; each where none applies is an uncovered state.
  std::mt19937_64 rng(opt.seed ^ (0x9E3779B97F4A7C15ull * static_cast<std::uint64_t>(set + 1)));
  std::uint64_t hits = 0, drawn = 0;
  std::vector<char> alive(ranked.size(), 0);
  for (std::size_t i = 0; i < cut; ++i) alive[i] = wins[i];
  bool feasible_empty = have_feasible && feasible == manager::zero;
  // Without the feasible set's diagram, rejection from all states (tries bounded).
  std::uint64_t tries = 0, max_tries = 1000 * static_cast<std::uint64_t>(opt.samples);
  while (drawn < opt.samples && !feasible_empty) {
    if (opt.cancel && (tries + drawn) % 256 == 0 && opt.cancel->load(std::memory_order_relaxed))
      throw lint_bdd::cancelled();
    state_vector s = 0;
    if (have_feasible) {
      s = mgr.sample(feasible, rng);
    } else {
      if (++tries > max_tries) break;
      s = m.states.size() >= 64 ? rng() : rng() & ((state_vector{1} << m.states.size()) - 1);
      if (!reference_feasible(m, s)) continue;
    }
    ++drawn;
    bool any = false;
    for (std::size_t i = 0; i < ranked.size(); ++i)
      if (m.behaviors[static_cast<std::size_t>(ranked[i])].condition.eval(s)) {
        alive[i] = 1;
        any = true;
        break;
      }
    if (!any) ++hits;
  }
  std::vector<int> undecided;
  for (std::size_t i = cut; i < ranked.size(); ++i)
    if (!alive[i]) undecided.push_back(ranked[i]);
  if (!undecided.empty() || !ties_complete) {
    std::sort(undecided.begin(), undecided.end(), [&](int x, int y) {
      return m.behaviors[static_cast<std::size_t>(x)].number < m.behaviors[static_cast<std::size_t>(y)].number;
    });
    std::string list;
    if (!undecided.empty()) {
      std::vector<int> shown(undecided.begin(), undecided.begin() + static_cast<long>(std::min<std::size_t>(undecided.size(), 8)));
      list = fmt::format("whether {}{} {} dead or unsatisfiable is not decided (no sampled state shows "
                         "{} winning)",
                         join_ids(m, shown),
                         undecided.size() > shown.size() ? fmt::format(" and {} more", undecided.size() - shown.size()) : "",
                         undecided.size() == 1 ? "is" : "are", undecided.size() == 1 ? "it" : "them");
    }
    if (!ties_complete) list += std::string(list.empty() ? "" : "; ") + "ties are not all checked";
    auto d = lint_diag(m, sd.pos, severity::note, "dead-rule",
                       fmt::format("dead-rule checks of {} not exact: the analysis gave up {}; {}", sd.name, why, list),
                       sd.name);
    d.exact = false;
    ds.push_back(std::move(d));
  }
  if (!cov_exact) {
    rep.exact = false;
    rep.gave_up = why;
    rep.cubes.clear();
    rep.cube_states.clear();
    rep.truncated = false;
    rep.uncovered = 0;
    rep.feasible_exact = have_feasible;
    rep.feasible = have_feasible ? mgr.count(feasible) : 0;
    auto est = wilson(hits, drawn);
    rep.estimate = est;
    std::string of = have_feasible ? fmt::format("of its {} feasible states", count_to_string(rep.feasible))
                                   : std::string("of its feasible states");
    std::string head = fmt::format("coverage of {} not exact: the analysis gave up {}", sd.name, why);
    diagnostic d;
    if (drawn == 0) {
      d = lint_diag(m, sd.pos, severity::note, "coverage-gap",
                    fmt::format("{}; no feasible state was found to sample", head), sd.name);
    } else if (hits > 0) {
      d = lint_diag(m, sd.pos, severity::warning, "coverage-gap",
                    fmt::format("{}; no behavior applies in about {} {} (95% interval {} to {}, from {} "
                                "uniform samples of feasible states, {} uncovered), so the default runs there",
                                head, share_text(est.share), of, share_text(est.low), share_text(est.high),
                                drawn, hits),
                    sd.name);
    } else {
      d = lint_diag(m, sd.pos, severity::note, "coverage-gap",
                    fmt::format("{}; none of {} uniform samples of feasible states is uncovered (95% "
                                "interval of the uncovered share {} to {})",
                                head, drawn, share_text(est.low), share_text(est.high)),
                    sd.name);
    }
    d.exact = false;
    d.estimate = est;
    ds.push_back(std::move(d));
  }
  return out;
}

}  // namespace

lint_work lint_work_budget(const lint_options& opt) {
  lint_work w;
  double secs = std::max(0.0, opt.budget_seconds);
  w.nodes = opt.max_nodes > 0 ? opt.max_nodes
                              : static_cast<std::size_t>(std::clamp(secs * lint_nodes_per_second, 1024.0, 8388608.0));
  w.steps = opt.max_steps > 0 ? opt.max_steps
                              : static_cast<std::uint64_t>(std::max(secs * lint_steps_per_second, 32768.0));
  w.wall_seconds = opt.wall_limit_seconds > 0 ? opt.wall_limit_seconds : 4 * secs + 2;
  return w;
}

lint_result lint_model(const model& m, const lint_options& opt) {
  using clock = std::chrono::steady_clock;
  lint_result out;
  auto& ds = out.diagnostics;
  auto work = lint_work_budget(opt);
  auto deadline = clock::now() + std::chrono::duration_cast<clock::duration>(std::chrono::duration<double>(work.wall_seconds));
  auto vars = static_cast<int>(m.states.size());
  std::vector<int> declared(m.states.size());
  for (std::size_t i = 0; i < declared.size(); ++i) declared[i] = static_cast<int>(i);
  std::vector<int> chosen;  // computed when first needed
  // One manager per variable order, kept from set to set: what one set built (the IF parts of
  // the sets it extends, the feasible states) the next finds, and memory is reused. All work
  // is counted in both, so the file's total stays within its budget.
  std::optional<manager> in_declared, in_chosen;
  auto used_nodes = [&] { return (in_declared ? in_declared->size() : 0) + (in_chosen ? in_chosen->size() : 0); };
  auto used_steps = [&] { return (in_declared ? in_declared->steps() : 0) + (in_chosen ? in_chosen->steps() : 0); };
  file_findings seen;
  for (std::size_t si = 0; si < m.sets.size(); ++si) {
    // Each set gets an equal share of the work that is left: the same on every machine.
    auto left = static_cast<std::size_t>(m.sets.size() - si);
    allowance share;
    share.nodes = (work.nodes > used_nodes() ? work.nodes - used_nodes() : 0) / left;
    share.steps = (work.steps > used_steps() ? work.steps - used_steps() : 0) / left;
    share.deadline = deadline;
    share.set_nodes = share.nodes;
    share.set_steps = share.steps;
    file_findings found;
    set_findings f;
    bool done = false;
    auto nodes0 = used_nodes();
    auto steps0 = used_steps();
    // First in the declaration order with a small node budget: files that are easy in it
    // keep their cubes (an ISOP depends on the order); the rest get the order chosen for them.
    if (opt.declared_order_nodes > 0) {
      if (!in_declared) in_declared.emplace(vars, declared);
      allowance first = share;
      first.nodes = std::min(share.nodes, opt.declared_order_nodes);
      first.steps = share.steps / 2;
      f = analyze_set(m, static_cast<int>(si), *in_declared, first, opt, seen, found);
      done = f.complete && f.rep.exact;
    }
    if (!done) {
      if (chosen.empty()) chosen = lint_variable_order(m);
      allowance second = share;
      second.nodes = share.nodes - std::min(share.nodes, used_nodes() - nodes0);
      second.steps = share.steps - std::min(share.steps, used_steps() - steps0);
      bool same = chosen == declared && in_declared;
      // Nothing left for a second attempt: the first one's partial findings stand.
      if (opt.declared_order_nodes == 0 || (second.nodes > 0 && second.steps > 0)) {
        // The same order again (the declared one was chosen) goes on in the same manager.
        if (!same && !in_chosen) in_chosen.emplace(vars, chosen);
        found = {};
        f = analyze_set(m, static_cast<int>(si), same ? *in_declared : *in_chosen, second, opt, seen, found);
      }
    }
    seen.merge(found);
    for (auto& d : f.ds) ds.push_back(std::move(d));
    out.coverage.push_back(std::move(f.rep));
  }

  // unused declarations
  std::vector<bool> state_used(m.states.size()), action_used(m.actions.size()),
      group_used(m.groups.size());
  for (auto& bd : m.behaviors) {
    for (auto& n : bd.condition.nodes)
      if (n.kind == expr::op::var && n.var >= 0 && static_cast<std::size_t>(n.var) < m.states.size())
        state_used[static_cast<std::size_t>(n.var)] = true;
    if (bd.action >= 0) action_used[static_cast<std::size_t>(bd.action)] = true;
  }
  if (m.default_action >= 0) action_used[static_cast<std::size_t>(m.default_action)] = true;
  for (auto& st : m.states)
    if (st.group >= 0) group_used[static_cast<std::size_t>(st.group)] = true;
  // T watches the `push-group` group (default `forward`), named or not
  if (int g = m.find_group(m.params.push_group); g >= 0) group_used[static_cast<std::size_t>(g)] = true;
  auto unused = [&](const std::string& what, const std::string& name, source_pos pos) {
    ds.push_back(lint_diag(m, pos, severity::warning, "unused",
                           fmt::format("{} '{}' is declared but never used", what, name), name));
  };
  for (std::size_t i = 0; i < m.groups.size(); ++i)
    if (!group_used[i]) unused("sensor group", m.groups[i].name, m.groups[i].pos);
  for (std::size_t i = 0; i < m.states.size(); ++i)
    if (!state_used[i]) unused("state", m.states[i].name, m.states[i].pos);
  for (std::size_t i = 0; i < m.actions.size(); ++i)
    if (!action_used[i]) unused("action", m.actions[i].name, m.actions[i].pos);

  // File order, like a compiler; findings without a position last.
  std::stable_sort(ds.begin(), ds.end(), [](const diagnostic& a, const diagnostic& b) {
    int la = a.pos.known() ? a.pos.line : 1 << 30, lb = b.pos.known() ? b.pos.line : 1 << 30;
    if (la != lb) return la < lb;
    return a.pos.column < b.pos.column;
  });
  return out;
}

}  // namespace sbs
