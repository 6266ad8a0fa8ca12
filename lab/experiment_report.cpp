#include "experiment_report.hpp"

#include "part_records.hpp"
#include "trial_json.hpp"

#include <algorithm>
#include <set>

#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include "lang/csv.hpp"
#include "lang/seconds.hpp"

namespace sbs::sim {
namespace {

using nlohmann::json;

std::string pct(double x) { return fmt::format("{:.1f}%", 100 * x); }

int situation_rank(const experiment_config& c, const std::string& s) {
  auto it = std::find(c.situations.begin(), c.situations.end(), s);
  return it == c.situations.end() ? 1 << 20 : static_cast<int>(it - c.situations.begin());
}

int transition_rank(const transition_result& t) {
  auto all = all_transitions();
  for (std::size_t i = 0; i < all.size(); ++i)
    if (all[i].first == t.from && all[i].second == t.to) return static_cast<int>(i);
  return 1 << 20;
}

/// A time as every file writes it (lang/seconds.hpp), or null.
json opt_seconds(const std::optional<double>& v) { return v ? json(exact_seconds(*v)) : json(nullptr); }

template <class T>
T get(const json& j, const char* key, const std::string& file) {
  return json_key<T>(j, key, file);
}

}  // namespace

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : (v[n / 2 - 1] + v[n / 2]) / 2;
}

std::vector<situation_summary> summarize(const experiment_data& d) {
  std::vector<situation_summary> out;
  for (const auto& name : d.config.situations) {
    situation_summary s;
    s.name = name;
    std::vector<double> times;
    double robot_s = 0, true_s = 0;
    for (const auto& t : d.trials) {
      if (t.situation != name) continue;
      ++s.trials;
      if (t.success) {
        ++s.successes;
        times.push_back(t.success_s);
      }
      robot_s += t.robot_s;
      true_s += t.true_s;
      for (const auto& [id, n] : t.fired) s.fired[id] += n;
      s.line_events += t.line_events;
      s.line_side_push += t.line_side_push;
      s.trials_with_line += t.line_events > 0;
      s.line_s += t.line_s;
    }
    if (s.trials == 0) continue;
    s.success_rate = double(s.successes) / s.trials;
    std::tie(s.ci_low, s.ci_high) = wilson_interval(s.successes, s.trials);
    if (!times.empty()) {
      s.median_s = median(times);
      s.min_s = *std::min_element(times.begin(), times.end());
      s.max_s = *std::max_element(times.begin(), times.end());
    }
    s.true_share = robot_s > 0 ? true_s / robot_s : 0;
    auto it = d.set_behaviors.find(name);
    if (it != d.set_behaviors.end())
      for (const auto& b : it->second)
        if (!s.fired.count(b.id) || s.fired.at(b.id) == 0) s.never_fired.push_back(b);
    out.push_back(std::move(s));
  }
  return out;
}

std::optional<double> common_limit_s(double flag_s, const std::map<std::string, double>& limits_s) {
  if (flag_s > 0) return flag_s;
  if (limits_s.empty()) return std::nullopt;
  const double first = limits_s.begin()->second;
  for (const auto& [s, v] : limits_s)
    if (v != first) return std::nullopt;
  return first;
}

std::string time_limit_text(double flag_s, const std::vector<std::string>& situations,
                            const std::map<std::string, double>& limits_s) {
  if (flag_s > 0) return fmt::format("time limit {} s (--time)", seconds_text(flag_s));
  if (limits_s.empty()) return "time limit of the scenario";
  if (auto one = common_limit_s(flag_s, limits_s)) return fmt::format("time limit {} s (the scenario's)", seconds_text(*one));
  std::string list;
  for (const auto& s : situations)
    if (limits_s.count(s)) list += fmt::format("{}{} {} s", list.empty() ? "" : ", ", s, seconds_text(limits_s.at(s)));
  return "time limits " + list + " (the scenarios')";
}

std::string format_table(const experiment_data& d) {
  const auto& c = d.config;
  std::string o;
  o += fmt::format("rules {}   seed {}   {} trials per situation   {}\n", c.rules_file, c.seed, c.trials,
                   time_limit_text(c.time_limit_s, c.situations, d.time_limits_s));
  if (!d.shards.empty()) {
    std::string list;
    for (int k : d.shards) list += (list.empty() ? "" : ",") + std::to_string(k);
    o += fmt::format("INCOMPLETE: shards {} of {} only\n", list, c.shard_count);
  }
  const auto sums = summarize(d);
  if (!sums.empty()) {
    // One header line; what the last two columns mean is said under the table.
    o += fmt::format("\n{:<9} {:>6} {:>7} {:>7}  {:<15} {:<26} {:>12}\n", "situation", "trials",
                     "success", "rate", "95% Wilson", "to success s: median", "in true sit.");
    for (const auto& s : sums) {
      std::string t = s.median_s ? fmt::format("{:.1f} [{:.1f} - {:.1f}]", *s.median_s, *s.min_s,
                                               *s.max_s)
                                 : std::string("-");
      o += fmt::format("{:<9} {:>6} {:>7} {:>7}  {:<15} {:<26} {:>12}\n", s.name, s.trials,
                       s.successes, pct(s.success_rate),
                       fmt::format("{} - {}", pct(s.ci_low), pct(s.ci_high)), t,
                       pct(s.true_share));
    }
    o += "(to success s: simulated s over the successful trials, median [min - max]; in true sit.: the\n"
         "share of robot-time spent in the scenario's own situation)\n";
    for (const auto& s : sums)  // a 0% the scenario's physics decided, not the rules
      if (d.notes.count(s.name)) o += fmt::format("{}: {}\n", s.name, d.notes.at(s.name));
    o += "\nbehaviors fired (selections summed over the trials; 'never' lists the situation's\n"
         "set members that were never selected, with their line in the rules file)\n";
    for (const auto& s : sums) {
      std::string line;
      std::vector<std::pair<std::string, long>> v(s.fired.begin(), s.fired.end());
      std::sort(v.begin(), v.end(), [&](auto& a, auto& b) {
        auto num = [](const std::string& id) {
          auto p = id.find_last_of('-');
          return p == std::string::npos ? 1 << 20 : std::atoi(id.c_str() + p + 1);
        };
        return num(a.first) != num(b.first) ? num(a.first) < num(b.first) : a.first < b.first;
      });
      // Wrapped at 100 columns under the situation's name: a swarm fires twenty behaviors.
      const std::string lead = fmt::format("  {}:", s.name);
      std::size_t width = lead.size();
      for (auto& [id, n] : v) {
        std::string item = fmt::format(" {} {}", id, n);
        if (width + item.size() > 100) line += "\n" + std::string(lead.size(), ' '), width = lead.size();
        line += item, width += item.size();
      }
      o += lead + (line.empty() ? " none" : line) + "\n";
      if (!s.never_fired.empty()) {
        std::string nv;
        for (const auto& b : s.never_fired) nv += fmt::format(" {} (line {})", b.id, b.line);
        o += fmt::format("  {} never:{}\n", s.name, nv);
      }
    }
  }
  long line_events = 0;
  for (const auto& s : sums) line_events += s.line_events;
  if (!sums.empty() && d.lines_counted && line_events == 0)  // a column of zeros says less
    o += "\nlines of robots (a head pushing a box, robots queued behind it): none formed in any trial\n";
  if (!sums.empty() && d.lines_counted && line_events > 0) {
    o += "\nlines of robots (a head pushing a box, robots queued behind it: docs/simulator.md)\n";
    for (const auto& s : sums)
      o += fmt::format("  {}: {} line events in {} of {} trials, {} followed by a side-push; lines held {:.1f} s\n",
                       s.name, s.line_events, s.trials_with_line, s.trials, s.line_side_push, s.line_s);
  }
  if (!d.coverage.empty()) {
    o += "\nruntime coverage (robot-cycles of the static trials per set; 'default' = in states where\n"
         "no behavior applies; `sbs lint FILE --runs` ranks those gaps)\n";
    for (const auto& [set, states] : d.coverage.sets) {
      long all = 0, def = 0;
      for (const auto& [key, cell] : states) {
        all += cell.cycles;
        if (cell.winner.empty()) def += cell.cycles;
      }
      o += fmt::format("  {}: {} cycles in {} states, default {} ({})\n", set, all, states.size(),
                       def, pct(all ? double(def) / all : 0));
    }
  }
  if (!d.transitions.empty()) {
    o += fmt::format("\n{:<10} {:>8}  {:<10} {:>12}  {}\n", "change", "at s", "recognized",
                     "slowest s", "per robot s");
    int ok = 0;
    for (const auto& t : d.transitions) {
      std::string per;
      for (const auto& [name, s] : t.robot_seconds) {
        bool before = std::find(t.already.begin(), t.already.end(), name) != t.already.end();
        per += s < 0 ? fmt::format(" {} never", name)
                     : fmt::format(" {} {:.1f}{}", name, s, before ? "*" : "");
      }
      o += fmt::format("{:<10} {:>8g}  {:<10} {:>12}  {}\n", t.from + "->" + t.to, t.change_s,
                       t.recognized ? "yes" : "NO",
                       t.recognized ? fmt::format("{:.1f}", t.seconds) : std::string("-"),
                       per.empty() ? std::string(" (no robot)") : per.substr(1));
      ok += t.recognized;
    }
    o += fmt::format("changes recognized by every robot: {} of {}   (* = already in the new "
                     "situation when the change came)\n", ok, d.transitions.size());
  }
  return o;
}

std::string first_physics_difference(const std::string& a, const std::string& b) {
  if (a == b) return "";
  if (a.empty() || b.empty()) return "one has no physics record";
  const json ja = json::parse(a), jb = json::parse(b);
  for (const auto& [k, v] : ja.items())
    if (!jb.contains(k) || jb[k] != v)
      return fmt::format("key '{}': {} vs {}", k, v.dump(), jb.contains(k) ? jb[k].dump() : "missing");
  for (const auto& [k, v] : jb.items())
    if (!ja.contains(k)) return fmt::format("key '{}': missing vs {}", k, v.dump());
  return "";
}

std::string to_json_text(const experiment_data& d) {
  json j;
  const auto& c = d.config;
  j["rules"] = c.rules_file;
  if (!c.rules_hash.empty()) j["rules_hash"] = c.rules_hash;
  if (!d.physics.empty()) j["physics"] = json::parse(d.physics);
  if (!d.line.empty()) j["line"] = json::parse(d.line);
  j["seed"] = c.seed;
  j["trials_per_situation"] = c.trials;
  // The limit used, with where it came from (results before this wrote 0 for the scenario's).
  if (const auto one = common_limit_s(c.time_limit_s, d.time_limits_s)) j["time_limit_s"] = exact_seconds(*one);
  else j["time_limit_s"] = d.time_limits_s.empty() ? json(exact_seconds(c.time_limit_s)) : json(nullptr);
  if (c.time_limit_s > 0 || !d.time_limits_s.empty()) j["time_limit_source"] = c.time_limit_s > 0 ? "--time" : "scenario";
  // Per situation, whether or not this part ran its trials (a shard may hold none of them).
  if (!d.time_limits_s.empty()) {
    j["time_limits_s"] = json::object();
    for (const auto& [s, v] : d.time_limits_s) j["time_limits_s"][s] = exact_seconds(v);
  }
  if (!d.notes.empty()) j["notes"] = d.notes;
  j["situation_list"] = c.situations;
  j["with_transitions"] = c.transitions;
  json sits = json::array();
  for (const auto& s : summarize(d)) {
    json never = json::array();
    for (const auto& b : s.never_fired) never.push_back({{"id", b.id}, {"line", b.line}});
    sits.push_back({{"name", s.name},
                    {"trials", s.trials},
                    {"successes", s.successes},
                    {"success_rate", s.success_rate},
                    {"success_interval_95", {s.ci_low, s.ci_high}},
                    {"time_to_success_s",
                     {{"median", opt_seconds(s.median_s)}, {"min", opt_seconds(s.min_s)}, {"max", opt_seconds(s.max_s)}}},
                    {"true_situation_share", s.true_share},
                    {"behaviors_fired", s.fired},
                    {"never_fired", never}});
    if (d.lines_counted)
      sits.back().update({{"line_events", s.line_events},
                          {"trials_with_line", s.trials_with_line},
                          {"line_side_push", s.line_side_push},
                          {"line_s", exact_seconds(s.line_s)}});
  }
  j["situations"] = sits;
  json tr = json::array();
  for (const auto& t : d.transitions)
    tr.push_back({{"from", t.from},
                  {"to", t.to},
                  {"recognized", t.recognized},
                  {"seconds", t.recognized ? json(exact_seconds(t.seconds)) : json(nullptr)},
                  {"scenario", t.scenario},
                  {"seed", t.seed},
                  {"change_s", exact_seconds(t.change_s)},
                  {"robot_seconds", t.robot_seconds},
                  {"already_in_target", t.already},
                  {"world", t.world}});
  j["transitions"] = tr;
  json trials = json::array();
  for (const auto& t : d.trials) trials.push_back(trial_to_json(t, d.lines_counted));
  j["trial_results"] = trials;
  if (d.lines_counted) j["lines_counted"] = true;
  if (c.coverage) j["coverage"] = coverage_to_json(d.coverage);
  json sb = json::object();
  for (const auto& [s, v] : d.set_behaviors) {
    json a = json::array();
    for (const auto& b : v) a.push_back({{"id", b.id}, {"line", b.line}});
    sb[s] = a;
  }
  j["set_behaviors"] = sb;
  if (!d.shards.empty()) j["shard"] = {{"count", c.shard_count}, {"held", d.shards}};
  return j.dump(2) + "\n";
}

std::string trials_csv(const experiment_data& d, const std::string& label, bool header) {
  // The physics' scalar keys, in the JSON's order (curves are lists: not a column).
  std::vector<std::pair<std::string, std::string>> physics;
  const json in_effect = d.physics.empty() ? json::object() : json::parse(d.physics);
  for (const auto& [k, v] : in_effect.items())
    if (v.is_number() || v.is_boolean()) physics.emplace_back(k, v.dump());
  // A field with a comma, a quote or a line break is quoted, its quotes doubled (RFC 4180).
  const auto field = [](const std::string& s) { return csv_field(s); };
  std::string o;
  if (header) {
    if (!label.empty()) o += "file,";
    o += "rules_hash,situation,index,seed,world,success,success_s,end_s,robot_s,true_s,true_share";
    if (d.lines_counted) o += ",line_events,line_side_push,line_s";
    for (const auto& [k, v] : physics) o += ",physics." + k;
    o += "\n";
  }
  for (const auto& t : d.trials) {
    if (!label.empty()) o += field(label) + ",";
    o += fmt::format("{},{},{},{},{},{},{},{},{},{},{}", field(d.config.rules_hash), field(t.situation), t.index,
                     t.seed, t.world, t.success ? "true" : "false",
                     t.success ? seconds_text(t.success_s) : std::string(), seconds_text(t.end_s),
                     seconds_text(t.robot_s), seconds_text(t.true_s),
                     t.robot_s > 0 ? fmt::format("{}", t.true_s / t.robot_s) : std::string());
    if (d.lines_counted) o += fmt::format(",{},{},{}", t.line_events, t.line_side_push, seconds_text(t.line_s));
    for (const auto& [k, v] : physics) o += "," + v;
    o += "\n";
  }
  return o;
}

experiment_data parse_json_text(const std::string& text, const std::string& file) {
  json j;
  try {
    j = json::parse(text);
  } catch (const json::parse_error& e) {
    throw experiment_error(fmt::format("{}: not JSON: {}", file, e.what()));
  }
  if (!j.is_object()) throw experiment_error(file + ": not an experiment result object");
  experiment_data d;
  auto& c = d.config;
  c.rules_file = get<std::string>(j, "rules", file);
  if (j.contains("rules_hash")) c.rules_hash = get<std::string>(j, "rules_hash", file);
  c.seed = get<std::uint64_t>(j, "seed", file);
  c.trials = get<int>(j, "trials_per_situation", file);
  // time_limit_source: "--time" (time_limit_s is the flag's), "scenario" (each scenario's,
  // listed per situation); without it time_limit_s is the flag's, 0 for the scenario's.
  if (j.contains("time_limit_source")) {
    const auto source = get<std::string>(j, "time_limit_source", file);
    if (source != "--time" && source != "scenario")
      throw experiment_error(fmt::format("{}: 'time_limit_source' is '{}', not '--time' or 'scenario'", file, source));
    c.time_limit_s = source == "--time" ? get<double>(j, "time_limit_s", file) : 0;
  } else {
    c.time_limit_s = get<double>(j, "time_limit_s", file);
  }
  if (j.contains("time_limits_s")) d.time_limits_s = get<std::map<std::string, double>>(j, "time_limits_s", file);
  if (j.contains("notes")) d.notes = get<std::map<std::string, std::string>>(j, "notes", file);
  c.situations = get<std::vector<std::string>>(j, "situation_list", file);
  c.transitions = get<bool>(j, "with_transitions", file);
  if (j.contains("physics")) {
    if (!j["physics"].is_object()) throw experiment_error(file + ": 'physics' is not an object");
    d.physics = j["physics"].dump();
  }
  if (j.contains("line")) {
    if (!j["line"].is_object()) throw experiment_error(file + ": 'line' is not an object");
    d.line = j["line"].dump();
  }
  // Results written before lines were counted have no `lines_counted`: they read as such.
  d.lines_counted = j.contains("lines_counted") && get<bool>(j, "lines_counted", file);
  for (const auto& t : get<json>(j, "trial_results", file)) d.trials.push_back(trial_from_json(t, file, d.lines_counted));
  for (const auto& t : get<json>(j, "transitions", file)) {
    transition_result r;
    r.from = get<std::string>(t, "from", file);
    r.to = get<std::string>(t, "to", file);
    r.recognized = get<bool>(t, "recognized", file);
    r.seconds = r.recognized ? get<double>(t, "seconds", file) : -1;
    r.scenario = get<std::string>(t, "scenario", file);
    r.seed = get<std::uint64_t>(t, "seed", file);
    r.change_s = get<double>(t, "change_s", file);
    r.robot_seconds = get<std::map<std::string, double>>(t, "robot_seconds", file);
    r.already = get<std::vector<std::string>>(t, "already_in_target", file);
    if (t.contains("world")) r.world = get<std::uint64_t>(t, "world", file);
    d.transitions.push_back(std::move(r));
  }
  c.coverage = j.contains("coverage");
  if (c.coverage) {
    try {
      d.coverage = coverage_from_json(j["coverage"], file);
    } catch (const coverage_error& e) {
      throw experiment_error(e.what());
    }
  }
  const json sets = get<json>(j, "set_behaviors", file);  // items() must not outlive it
  if (!sets.is_object()) throw experiment_error(file + ": 'set_behaviors' is not an object");
  for (const auto& [s, v] : sets.items())
    for (const auto& b : v)
      d.set_behaviors[s].push_back({get<std::string>(b, "id", file), get<int>(b, "line", file)});
  if (j.contains("shard")) {
    const auto& s = j["shard"];
    c.shard_count = get<int>(s, "count", file);
    d.shards = get<std::vector<int>>(s, "held", file);
    if (c.shard_count < 1) throw experiment_error(file + ": shard count must be at least 1");
    for (int k : d.shards)
      if (k < 0 || k >= c.shard_count)
        throw experiment_error(fmt::format("{}: shard {} outside 0..{}", file, k, c.shard_count - 1));
  }
  return d;
}

experiment_data merge(const std::vector<experiment_data>& parts,
                      const std::vector<std::string>& names) {
  if (parts.empty()) throw experiment_error("nothing to merge");
  auto name = [&](std::size_t i) { return i < names.size() ? names[i] : fmt::format("part {}", i + 1); };
  experiment_data out;
  out.config = parts[0].config;
  out.physics = parts[0].physics;
  out.line = parts[0].line;
  out.time_limits_s = parts[0].time_limits_s;  // from the same scenarios: the physics agree
  out.notes = parts[0].notes;
  out.coverage = parts[0].coverage;
  out.set_behaviors = parts[0].set_behaviors;
  out.lines_counted = parts[0].lines_counted;
  std::set<int> held;
  int complete_part_index = -1;
  bool complete_part = false;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    const auto& a = out.config;
    const auto& b = parts[i].config;
    auto differs = [&](const char* what) {
      throw experiment_error(fmt::format("{}: {} differs from {}'s; parts of one batch must share "
                                         "rules, seed, trials, situations and shard count",
                                         name(i), what, name(0)));
    };
    // The rules' contents decide, not their path; results without a hash fall back to the path.
    if (!a.rules_hash.empty() && !b.rules_hash.empty()) {
      if (a.rules_hash != b.rules_hash) differs("the rules' contents (rules_hash)");
    } else if (a.rules_hash != b.rules_hash) {
      differs("the rules' record (one part has a rules_hash, the other none)");
    } else if (a.rules_file != b.rules_file) {
      differs("the rules file");
    }
    if (a.seed != b.seed) differs("the seed");
    if (a.trials != b.trials) differs("the trial count");
    if (a.time_limit_s != b.time_limit_s) differs("the time limit");
    if (a.situations != b.situations || a.transitions != b.transitions) differs("the situation list");
    if (parts[i].set_behaviors != out.set_behaviors) differs("the rules' behaviors");
    if (a.coverage != b.coverage) differs("the coverage counting (--no-coverage)");
    if (parts[i].lines_counted != out.lines_counted) {
      const std::string with = parts[i].lines_counted ? name(i) : name(0), without = parts[i].lines_counted ? name(0) : name(i);
      throw experiment_error(fmt::format("{}: its trials have no line counts (line_events), {}'s have: it was written "
                                         "before lines were counted; run it again to merge it with newer parts",
                                         without, with));
    }
    // Line counts made with other [line] keys are counts of another thing.
    if (!parts[0].line.empty() && !parts[i].line.empty() && json::parse(parts[0].line) != json::parse(parts[i].line))
      throw experiment_error(fmt::format("{}: its [line] keys differ from {}'s ({} against {}); parts of one batch must "
                                         "share them", name(i), name(0), json::parse(parts[i].line).dump(),
                                         json::parse(parts[0].line).dump()));
    if (const auto why = first_physics_difference(parts[0].physics, parts[i].physics); !why.empty())
      throw experiment_error(fmt::format("{}: its physics differ from {}'s ({}); parts of one batch must share "
                                         "their physics", name(i), name(0), why));
    if (i > 0) out.coverage.add(parts[i].coverage);
    if (parts[i].shards.empty()) {
      complete_part = true;
      if (complete_part_index < 0) complete_part_index = static_cast<int>(i);
    } else {
      if (b.shard_count != a.shard_count) differs("the shard count");
      for (int k : parts[i].shards)
        if (!held.insert(k).second)
          throw experiment_error(fmt::format("{}: shard {} of {} is given twice", name(i), k,
                                             b.shard_count));
    }
    out.trials.insert(out.trials.end(), parts[i].trials.begin(), parts[i].trials.end());
    out.transitions.insert(out.transitions.end(), parts[i].transitions.begin(),
                           parts[i].transitions.end());
  }
  if (complete_part && parts.size() > 1)
    throw experiment_error(fmt::format("{}: a complete (unsharded) result cannot be merged with other parts",
                                       name(static_cast<std::size_t>(complete_part_index))));
  // Each part's records against its header: the runs of its shards, each once, with times a
  // run can give (lab/part_records.hpp).
  for (std::size_t i = 0; i < parts.size(); ++i) check_part_records(parts[i], name(i));
  const auto& c = out.config;
  std::stable_sort(out.trials.begin(), out.trials.end(), [&](auto& x, auto& y) {
    int rx = situation_rank(c, x.situation), ry = situation_rank(c, y.situation);
    return rx != ry ? rx < ry : x.index < y.index;
  });
  std::stable_sort(out.transitions.begin(), out.transitions.end(),
                   [](auto& x, auto& y) { return transition_rank(x) < transition_rank(y); });
  if (!complete_part && static_cast<int>(held.size()) == c.shard_count) {
    out.shards.clear();
    out.config.shard_count = 1;
    out.config.shard_index = 0;
  } else if (!complete_part) {
    out.shards.assign(held.begin(), held.end());
  }
  return out;
}

}  // namespace sbs::sim
