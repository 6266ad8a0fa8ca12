#include "sweep_report.hpp"

#include <algorithm>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "lab/experiment_report.hpp"
#include "lab/trial_json.hpp"
#include "lang/seconds.hpp"
#include "sim/physics_keys.hpp"

namespace sbs::sim {
namespace {

using nlohmann::json;

std::string pct(double x) { return fmt::format("{:.1f}%", 100 * x); }
std::string signed_pct(double x) { return fmt::format("{:+.1f}", 100 * x); }
json opt(const std::optional<double>& v) { return v ? json(exact_seconds(*v)) : json(nullptr); }  // a time

/// "heavy_box_mass_g (g)": a key with its unit, as axes and headers show it.
std::string key_with_unit(const std::string& key) {
  const std::string unit = physics_key_unit(key);
  return unit.empty() ? key : fmt::format("{} ({})", key, unit);
}

/// A field with a comma, a quote or a line break quoted, its quotes doubled (RFC 4180).
std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\r\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

}  // namespace

std::string format_sweep(const sweep_data& d) {
  const auto& c = d.config;
  std::string o = "sweep of";
  for (std::size_t f = 0; f < c.rules_files.size(); ++f)
    o += fmt::format("{}{} {} (rules_hash {})\n", f ? "         " : " ", file_label(f), c.rules_files[f],
                     f < c.rules_hashes.size() ? c.rules_hashes[f] : "-");
  o += fmt::format("seed {}   {} trials per situation, point and file: the same worlds at every point{}   {}\n",
                   c.seed, c.trials, c.rules_files.size() > 1 ? " and for every file" : "",
                   time_limit_text(c.time_limit_s, c.situations, d.time_limits_s));
  for (const auto& a : c.axes) {
    std::string values;
    for (const auto& t : a.texts) values += (values.empty() ? "" : ", ") + t;
    o += fmt::format("varied {}: {}\n", key_with_unit(a.key), values);
  }
  for (const auto& p : c.physics) o += fmt::format("set {}={}\n", p.key, p.value);
  if (!d.shards.empty()) {
    std::string list;
    for (int k : d.shards) list += (list.empty() ? "" : ",") + std::to_string(k);
    o += fmt::format("INCOMPLETE: shards {} of {} only\n", list, c.shard_count);
  }
  const bool paired = c.rules_files.size() > 1;
  std::vector<std::size_t> widths;
  o += "\n";
  for (const auto& a : c.axes) {
    std::size_t w = a.key.size();
    for (const auto& t : a.texts) w = std::max(w, t.size());
    widths.push_back(w);
    o += fmt::format("{:>{}}  ", a.key, w);
  }
  o += fmt::format("{:<9} {:<4} {:>6} {:>7} {:>7}  {:<15} {:>8}", "situation", "file", "trials", "success", "rate",
                   "95% interval", "median s");
  if (paired) o += fmt::format("  {:>7} {:<17} {:>9}", "vs A", "95% interval", "p");
  o += "\n";
  for (std::size_t a = 0; a < c.axes.size(); ++a) o += fmt::format("{:>{}}  ", "", widths[a]);
  o += fmt::format("{:<9} {:<4} {:>6} {:>7} {:>7}  {:<15} {:>8}", "", "", "", "", "", "(Wilson)", "");
  if (paired) o += fmt::format("  {:>7} {:<17} {:>9}", "points", "(Newcombe paired)", "(McNemar)");
  o += "\n";
  for (const auto& cell : sweep_statistics(d)) {
    const auto at = point_indices(c, cell.point);
    for (std::size_t a = 0; a < c.axes.size(); ++a) o += fmt::format("{:>{}}  ", c.axes[a].texts[at[a]], widths[a]);
    const auto& s = cell.stats;
    o += fmt::format("{:<9} {:<4} {:>6} {:>7} {:>7}  {:<15} {:>8}", s.name, file_label(cell.file), s.trials, s.successes,
                     pct(s.success_rate), fmt::format("{} - {}", pct(s.ci_low), pct(s.ci_high)),
                     s.median_s ? fmt::format("{:.1f}", *s.median_s) : std::string("-"));
    if (cell.vs_first) {
      const auto& v = *cell.vs_first;
      o += fmt::format("  {:>7} {:<17} {:>9.4g}", signed_pct(v.difference),
                       fmt::format("[{}, {}]", signed_pct(v.low), signed_pct(v.high)), v.p_value);
    }
    o += "\n";
  }
  return o;
}

std::string sweep_json(const sweep_data& d) {
  const auto& c = d.config;
  json j;
  json axes = json::array();
  for (const auto& a : c.axes) axes.push_back({{"key", a.key}, {"unit", physics_key_unit(a.key)}, {"values", a.values}});
  j["sweep"] = {{"axes", axes}, {"points", point_count(c)}};
  json files = json::array();
  for (std::size_t f = 0; f < c.rules_files.size(); ++f)
    files.push_back({{"label", file_label(f)}, {"rules", c.rules_files[f]}, {"rules_hash", c.rules_hashes.at(f)}});
  j["files"] = files;
  json set = json::array();
  for (const auto& p : c.physics) set.push_back({{"key", p.key}, {"value", p.value}});
  j["physics_set"] = set;
  j["seed"] = c.seed;
  json seeds = json::object();
  for (const auto& s : c.situations) {
    json v = json::array();
    for (int i = 0; i < c.trials; ++i) v.push_back(derive_seed(c.seed, s, i));
    seeds[s] = v;
  }
  j["trial_seeds"] = seeds;
  j["trials_per_situation"] = c.trials;
  // The limit used and where it came from; per situation in time_limits_s (older results: 0 = the scenario's).
  if (const auto one = common_limit_s(c.time_limit_s, d.time_limits_s)) j["time_limit_s"] = exact_seconds(*one);
  else j["time_limit_s"] = d.time_limits_s.empty() ? json(c.time_limit_s) : json(nullptr);
  if (c.time_limit_s > 0 || !d.time_limits_s.empty()) j["time_limit_source"] = c.time_limit_s > 0 ? "--time" : "scenario";
  if (!d.time_limits_s.empty()) {
    j["time_limits_s"] = json::object();
    for (const auto& [s, v] : d.time_limits_s) j["time_limits_s"][s] = exact_seconds(v);
  }
  j["situation_list"] = c.situations;
  if (!d.line.empty()) j["line"] = json::parse(d.line);

  const auto cells = sweep_statistics(d);
  std::vector<std::vector<const sweep_cell*>> by_point(point_count(c));  // one pass, not one per point
  for (const auto& cell : cells) by_point[cell.point].push_back(&cell);
  json points = json::array();
  for (std::size_t p = 0; p < point_count(c); ++p) {
    json values = json::object();
    const auto at = point_indices(c, p);
    for (std::size_t a = 0; a < c.axes.size(); ++a) values[c.axes[a].key] = c.axes[a].values[at[a]];
    json pt = {{"point", p}, {"values", values}, {"physics", json::parse(d.point_physics.at(p))}};
    json sits = json::array();
    for (const auto& s : c.situations) {
      json per_file = json::array(), pairs = json::array();
      for (const auto* at_point : by_point[p]) {
        const auto& cell = *at_point;
        if (cell.stats.name != s) continue;
        const auto& st = cell.stats;
        per_file.push_back({{"file", file_label(cell.file)},
                            {"trials", st.trials},
                            {"successes", st.successes},
                            {"success_rate", st.success_rate},
                            {"success_interval_95", {st.ci_low, st.ci_high}},
                            {"median_time_to_success_s", opt(st.median_s)}});
        if (cell.vs_first) {
          const auto& v = *cell.vs_first;
          pairs.push_back({{"file", file_label(cell.file)},
                           {"against", file_label(0)},
                           {"trials", v.counts.n()},
                           {"both", v.counts.both},
                           {"a_only", v.counts.a_only},
                           {"b_only", v.counts.b_only},
                           {"neither", v.counts.neither},
                           {"difference", v.difference},
                           {"interval", {v.low, v.high}},
                           {"p_value", v.p_value},
                           {"verdict", v.verdict}});
        }
      }
      if (per_file.empty()) continue;
      json entry = {{"name", s}, {"files", per_file}};
      if (c.rules_files.size() > 1) entry["paired"] = pairs;
      sits.push_back(entry);
    }
    pt["situations"] = sits;
    points.push_back(pt);
  }
  j["points"] = points;
  json trials = json::array();
  for (const auto& t : d.trials) {
    json r = trial_to_json(t.trial, true);
    r["point"] = t.point;
    r["file"] = t.file;
    trials.push_back(r);
  }
  j["trial_results"] = trials;
  if (!d.shards.empty()) j["shard"] = {{"count", c.shard_count}, {"held", d.shards}};
  return j.dump(2) + "\n";
}

std::string sweep_csv(const sweep_data& d) {
  const auto& c = d.config;
  std::string o = "point";
  for (const auto& a : c.axes) o += ",physics." + a.key;
  o += ",file,rules,rules_hash,situation,trials,successes,success_rate,success_low,success_high,median_success_s,"
       "both,a_only,b_only,neither,difference,difference_low,difference_high,p_value\n";
  for (const auto& cell : sweep_statistics(d)) {
    const auto at = point_indices(c, cell.point);
    o += fmt::format("{}", cell.point);
    for (std::size_t a = 0; a < c.axes.size(); ++a) o += "," + c.axes[a].texts[at[a]];
    const auto& s = cell.stats;
    o += fmt::format(",{},{},{},{},{},{},{},{},{},{}", file_label(cell.file), csv_field(c.rules_files[cell.file]),
                     csv_field(c.rules_hashes.at(cell.file)), csv_field(s.name), s.trials, s.successes, s.success_rate,
                     s.ci_low, s.ci_high, s.median_s ? fmt::format("{}", *s.median_s) : std::string());
    if (cell.vs_first) {
      const auto& v = *cell.vs_first;
      o += fmt::format(",{},{},{},{},{},{},{},{}", v.counts.both, v.counts.a_only, v.counts.b_only, v.counts.neither,
                       v.difference, v.low, v.high, v.p_value);
    } else {
      o += ",,,,,,,,";
    }
    o += "\n";
  }
  return o;
}

bool is_sweep_json(const std::string& text) {
  const json j = json::parse(text, nullptr, false);
  return j.is_object() && j.contains("sweep");
}

sweep_data parse_sweep_json(const std::string& text, const std::string& file) {
  json j;
  try {
    j = json::parse(text);
  } catch (const json::parse_error& e) {
    throw experiment_error(fmt::format("{}: not JSON: {}", file, e.what()));
  }
  if (!j.is_object() || !j.contains("sweep")) throw experiment_error(file + ": not a sweep result object");
  sweep_data d;
  auto& c = d.config;
  const json grid = json_key<json>(j, "sweep", file);
  for (const auto& a : json_key<json>(grid, "axes", file)) {
    sweep_axis axis;
    axis.key = json_key<std::string>(a, "key", file);
    axis.values = json_key<std::vector<double>>(a, "values", file);
    if (axis.values.empty()) throw experiment_error(fmt::format("{}: the axis '{}' has no values", file, axis.key));
    for (double v : axis.values) axis.texts.push_back(fmt::format("{}", v));  // as parse_vary writes them
    c.axes.push_back(std::move(axis));
  }
  if (c.axes.empty()) throw experiment_error(file + ": the sweep has no axes");
  for (const auto& f : json_key<json>(j, "files", file)) {
    c.rules_files.push_back(json_key<std::string>(f, "rules", file));
    c.rules_hashes.push_back(json_key<std::string>(f, "rules_hash", file));
  }
  if (c.rules_files.empty()) throw experiment_error(file + ": the sweep has no files");
  for (const auto& p : json_key<json>(j, "physics_set", file))
    c.physics.push_back({json_key<std::string>(p, "key", file), json_key<std::string>(p, "value", file)});
  c.seed = json_key<std::uint64_t>(j, "seed", file);
  c.trials = json_key<int>(j, "trials_per_situation", file);
  if (c.trials < 1) throw experiment_error(file + ": trials_per_situation must be at least 1");
  if (j.contains("time_limit_source")) {  // "--time": time_limit_s is the flag's; "scenario": each scenario's
    const auto source = json_key<std::string>(j, "time_limit_source", file);
    if (source != "--time" && source != "scenario")
      throw experiment_error(fmt::format("{}: 'time_limit_source' is '{}', not '--time' or 'scenario'", file, source));
    c.time_limit_s = source == "--time" ? json_key<double>(j, "time_limit_s", file) : 0;
  } else {
    c.time_limit_s = json_key<double>(j, "time_limit_s", file);
  }
  if (j.contains("time_limits_s")) d.time_limits_s = json_key<std::map<std::string, double>>(j, "time_limits_s", file);
  c.situations = json_key<std::vector<std::string>>(j, "situation_list", file);
  if (j.contains("line")) d.line = json_key<json>(j, "line", file).dump();
  const std::size_t points = point_count(c);
  const json pts = json_key<json>(j, "points", file);
  if (!pts.is_array() || pts.size() != points)
    throw experiment_error(fmt::format("{}: 'points' must list the grid's {} points", file, points));
  for (const auto& p : pts) d.point_physics.push_back(json_key<json>(p, "physics", file).dump());
  for (const auto& t : json_key<json>(j, "trial_results", file)) {
    sweep_trial r;
    r.point = json_key<std::size_t>(t, "point", file);
    r.file = json_key<std::size_t>(t, "file", file);
    r.trial = trial_from_json(t, file, true);
    d.trials.push_back(std::move(r));
  }
  if (j.contains("shard")) {
    const json s = j["shard"];
    c.shard_count = json_key<int>(s, "count", file);
    d.shards = json_key<std::vector<int>>(s, "held", file);
    if (c.shard_count < 1) throw experiment_error(file + ": shard count must be at least 1");
    for (int k : d.shards)
      if (k < 0 || k >= c.shard_count)
        throw experiment_error(fmt::format("{}: shard {} outside 0..{}", file, k, c.shard_count - 1));
    std::sort(d.shards.begin(), d.shards.end());
  }
  return d;
}

}  // namespace sbs::sim
