#include "compare.hpp"

#include <map>

#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include "lang/seconds.hpp"
#include "lab/experiment_report.hpp"

namespace sbs::sim {
namespace {

std::string pct(double x) { return fmt::format("{:.1f}%", 100 * x); }
std::string signed_pct(double x) { return fmt::format("{:+.1f}", 100 * x); }

std::optional<double> median_success(const std::vector<const trial_result*>& v) {
  std::vector<double> t;
  for (auto* r : v)
    if (r->success) t.push_back(r->success_s);
  if (t.empty()) return std::nullopt;
  return median(t);
}

}  // namespace

comparison compare_batches(const experiment_data& a, const experiment_data& b) {
  const auto& ca = a.config;
  const auto& cb = b.config;
  auto differ = [&](const std::string& what) {
    return experiment_error(fmt::format("{} and {} do not run on the same worlds: {} differ",
                                        ca.rules_file, cb.rules_file, what));
  };
  if (ca.seed != cb.seed) throw differ("the seeds");
  if (ca.trials != cb.trials) throw differ("the trial counts");
  if (ca.time_limit_s != cb.time_limit_s) throw differ("the time limits");
  if (ca.situations != cb.situations || ca.transitions != cb.transitions) throw differ("the situations");
  if (a.shards != b.shards || (!a.shards.empty() && ca.shard_count != cb.shard_count))
    throw differ("the shards");
  if (const auto why = first_physics_difference(a.physics, b.physics); !why.empty())
    throw differ(fmt::format("the physics ({})", why));
  comparison c;
  c.physics = a.physics;
  c.a_file = ca.rules_file;
  c.b_file = cb.rules_file;
  c.a_rules_hash = ca.rules_hash;
  c.b_rules_hash = cb.rules_hash;
  c.seed = ca.seed;
  c.trials = ca.trials;
  c.shards = a.shards;
  c.shard_count = ca.shard_count;
  c.time_limit = time_limit_text(ca.time_limit_s, ca.situations, a.time_limits_s);
  c.time_limit_s = common_limit_s(ca.time_limit_s, a.time_limits_s);
  c.time_limit_source = ca.time_limit_s > 0 ? "--time" : a.time_limits_s.empty() ? "" : "scenario";
  c.notes = a.notes;

  std::map<std::pair<std::string, int>, const trial_result*> by_key;
  for (const auto& t : b.trials) by_key[{t.situation, t.index}] = &t;
  for (const auto& name : ca.situations) {
    compared_situation s;
    s.name = name;
    std::vector<const trial_result*> as, bs;
    for (const auto& ta : a.trials) {
      if (ta.situation != name) continue;
      auto it = by_key.find({ta.situation, ta.index});
      if (it == by_key.end())
        throw differ(fmt::format("the trials ({} trial {} is missing in {})", name, ta.index, cb.rules_file));
      const auto& tb = *it->second;
      if (ta.seed != tb.seed || ta.world != tb.world)
        throw experiment_error(fmt::format(
            "{} trial {} (seed {}): the world differs between {} and {} (start poses or boxes); "
            "the world must not depend on the rules",
            name, ta.index, ta.seed, ca.rules_file, cb.rules_file));
      as.push_back(&ta);
      bs.push_back(&tb);
      if (ta.success && tb.success) ++s.counts.both;
      else if (ta.success) ++s.counts.a_only;
      else if (tb.success) ++s.counts.b_only;
      else ++s.counts.neither;
    }
    if (as.empty()) continue;
    s.difference = paired_difference(s.counts);
    std::tie(s.low, s.high) = newcombe_paired_interval(s.counts);
    s.p_value = mcnemar_exact_p(s.counts.a_only, s.counts.b_only);
    s.verdict = paired_verdict(s.counts);
    s.a_median_s = median_success(as);
    s.b_median_s = median_success(bs);
    c.situations.push_back(std::move(s));
  }
  for (const auto& ta : a.transitions)
    for (const auto& tb : b.transitions) {
      if (ta.from != tb.from || ta.to != tb.to) continue;
      if (ta.seed != tb.seed || ta.world != tb.world)
        throw experiment_error(fmt::format(
            "change {}->{} (seed {}): the world differs between {} and {}; the world must not "
            "depend on the rules", ta.from, ta.to, ta.seed, ca.rules_file, cb.rules_file));
      c.changes.push_back({ta.from, ta.to, ta.recognized, tb.recognized, ta.seconds, tb.seconds});
      auto& k = c.change_counts;
      if (ta.recognized && tb.recognized) ++k.both;
      else if (ta.recognized) ++k.a_only;
      else if (tb.recognized) ++k.b_only;
      else ++k.neither;
    }
  return c;
}

std::string format_comparison(const comparison& c) {
  std::string o = fmt::format("A {}\nB {}\nseed {}   {} trials per situation, the same worlds for A and B   {}\n",
                              c.a_file, c.b_file, c.seed, c.trials, c.time_limit);
  if (!c.shards.empty()) {
    std::string list;
    for (int k : c.shards) list += (list.empty() ? "" : ",") + std::to_string(k);
    o += fmt::format("INCOMPLETE: shards {} of {} only\n", list, c.shard_count);
  }
  if (!c.situations.empty()) {
    o += fmt::format("\n{:<9} {:>6} {:>13} {:>13} {:>8} {:<17} {:>9}  {:<15} {}\n", "situation",
                     "trials", "A successes", "B successes", "B - A", "95% interval", "p", "median s A / B",
                     "verdict");
    o += fmt::format("{:<9} {:>6} {:>13} {:>13} {:>8} {:<17} {:>9}  {:<15}\n", "", "", "", "",
                     "points", "(Newcombe paired)", "(McNemar)", "");
    for (const auto& s : c.situations) {
      auto med = [](const std::optional<double>& m) { return m ? fmt::format("{:.0f}", *m) : std::string("-"); };
      o += fmt::format("{:<9} {:>6} {:>13} {:>13} {:>8} {:<17} {:>9.4g}  {:<15} {}\n", s.name,
                       s.counts.n(),
                       fmt::format("{} ({})", s.counts.a_successes(), pct(double(s.counts.a_successes()) / s.counts.n())),
                       fmt::format("{} ({})", s.counts.b_successes(), pct(double(s.counts.b_successes()) / s.counts.n())),
                       signed_pct(s.difference),
                       fmt::format("[{}, {}]", signed_pct(s.low), signed_pct(s.high)), s.p_value,
                       med(s.a_median_s) + " / " + med(s.b_median_s), s.verdict);
    }
    for (const auto& s : c.situations)  // a 0% the scenario's physics decided, not the rules
      if (c.notes.count(s.name)) o += fmt::format("{}: {}\n", s.name, c.notes.at(s.name));
    o += "\ntrials by outcome (both / only A / only B / neither succeeded):";
    for (const auto& s : c.situations)
      o += fmt::format("  {} {}/{}/{}/{}", s.name, s.counts.both, s.counts.a_only, s.counts.b_only,
                       s.counts.neither);
    o += "\n";
  }
  if (!c.changes.empty()) {
    const auto& k = c.change_counts;
    o += fmt::format("\nchanges recognized by every robot: A {} of {}, B {} of {} (both {}, only A {}, "
                     "only B {}, neither {})\n", k.a_successes(), k.n(), k.b_successes(), k.n(),
                     k.both, k.a_only, k.b_only, k.neither);
    std::string only_a, only_b;
    for (const auto& ch : c.changes) {
      if (ch.a && !ch.b) only_a += " " + ch.from + "->" + ch.to;
      if (ch.b && !ch.a) only_b += " " + ch.from + "->" + ch.to;
    }
    if (!only_a.empty()) o += "  recognized only with A:" + only_a + "\n";
    if (!only_b.empty()) o += "  recognized only with B:" + only_b + "\n";
  }
  return o;
}

std::string comparison_json(const comparison& c) {
  using nlohmann::json;
  auto side = [](int successes, int n, const std::optional<double>& m) {
    return json{{"successes", successes},
                {"success_rate", n ? double(successes) / n : 0.0},
                {"median_time_to_success_s", m ? json(exact_seconds(*m)) : json(nullptr)}};
  };
  json sits = json::array();
  for (const auto& s : c.situations)
    sits.push_back({{"name", s.name},
                    {"trials", s.counts.n()},
                    {"a", side(s.counts.a_successes(), s.counts.n(), s.a_median_s)},
                    {"b", side(s.counts.b_successes(), s.counts.n(), s.b_median_s)},
                    {"both", s.counts.both},
                    {"a_only", s.counts.a_only},
                    {"b_only", s.counts.b_only},
                    {"neither", s.counts.neither},
                    {"difference", s.difference},
                    {"interval", {s.low, s.high}},
                    {"p_value", s.p_value},
                    {"verdict", s.verdict}});
  json changes = json::array();
  for (const auto& ch : c.changes)
    changes.push_back({{"from", ch.from},
                       {"to", ch.to},
                       {"a", {{"recognized", ch.a}, {"seconds", ch.a ? json(exact_seconds(ch.a_s)) : json(nullptr)}}},
                       {"b", {{"recognized", ch.b}, {"seconds", ch.b ? json(exact_seconds(ch.b_s)) : json(nullptr)}}}});
  const auto& k = c.change_counts;
  json j = {{"a_rules", c.a_file},
            {"b_rules", c.b_file},
            {"seed", c.seed},
            {"trials_per_situation", c.trials},
            {"time_limit_s", c.time_limit_s ? json(exact_seconds(*c.time_limit_s)) : json(nullptr)},
            {"situations", sits},
            {"changes", changes},
            {"changes_recognized", {{"a", k.a_successes()}, {"b", k.b_successes()}, {"of", k.n()},
                                    {"both", k.both}, {"a_only", k.a_only}, {"b_only", k.b_only},
                                    {"neither", k.neither}}}};
  if (!c.a_rules_hash.empty()) j["a_rules_hash"] = c.a_rules_hash;
  if (!c.b_rules_hash.empty()) j["b_rules_hash"] = c.b_rules_hash;
  if (!c.physics.empty()) j["physics"] = json::parse(c.physics);
  if (!c.time_limit_source.empty()) j["time_limit_source"] = c.time_limit_source;
  for (auto& s : j["situations"])
    if (c.notes.count(s["name"])) s["note"] = c.notes.at(s["name"]);
  if (!c.shards.empty()) j["shard"] = {{"count", c.shard_count}, {"held", c.shards}};
  return j.dump(2) + "\n";
}

}  // namespace sbs::sim
