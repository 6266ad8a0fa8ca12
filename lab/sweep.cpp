#include "sweep.hpp"

#include <algorithm>
#include <atomic>
#include <charconv>
#include <cmath>
#include <limits>
#include <map>
#include <set>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "lab/part_records.hpp"
#include "lang/suggest.hpp"
#include "sim/physics_keys.hpp"

namespace sbs::sim {
namespace {

[[noreturn]] void refuse(const std::string& text, const std::string& why) {
  throw sweep_usage_error(fmt::format("--vary {}: {}", text, why));
}

/// A whole finite number, as from_chars reads it ("1e3", "-0.5"); nullopt otherwise.
std::optional<double> number(const std::string& s) {
  double v = 0;
  auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (s.empty() || ec != std::errc{} || end != s.data() + s.size() || !std::isfinite(v)) return std::nullopt;
  return v;
}

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::size_t at = 0;
  for (std::size_t k; (k = s.find(sep, at)) != std::string::npos; at = k + 1) out.push_back(s.substr(at, k - at));
  out.push_back(s.substr(at));
  return out;
}

std::size_t situation_index(const sweep_config& c, const std::string& s) {
  auto it = std::find(c.situations.begin(), c.situations.end(), s);
  return it == c.situations.end() ? c.situations.size() : static_cast<std::size_t>(it - c.situations.begin());
}

/// "step_s=0.025, heavy_box_mass_g=80": a point in words.
std::string point_words(const sweep_config& c, std::size_t p) {
  const auto at = point_indices(c, p);
  std::string o;
  for (std::size_t a = 0; a < c.axes.size(); ++a)
    o += fmt::format("{}{}={}", a ? ", " : "", c.axes[a].key, c.axes[a].texts[at[a]]);
  return o;
}

std::string record_key(const sweep_config& c, const sweep_trial& t) {
  return fmt::format("point {} ({}) file {} {} trial {}", t.point, point_words(c, t.point), file_label(t.file),
                     t.trial.situation, t.trial.index);
}

/// Every run of one point and file, grouped in one pass (the statistics read them per pair).
std::vector<std::vector<const trial_result*>> by_point_and_file(const sweep_data& d) {
  const std::size_t files = d.config.rules_files.size();
  std::vector<std::vector<const trial_result*>> out(point_count(d.config) * files);
  for (const auto& t : d.trials) out[t.point * files + t.file].push_back(&t.trial);
  return out;
}

experiment_data batch_of(const sweep_data& d, std::size_t point, std::size_t file,
                         const std::vector<const trial_result*>& trials) {
  const auto& c = d.config;
  experiment_data b;
  b.config.rules_file = c.rules_files[file];
  b.config.rules_hash = file < c.rules_hashes.size() ? c.rules_hashes[file] : "";
  b.config.seed = c.seed;
  b.config.trials = c.trials;
  b.config.situations = c.situations;
  b.config.transitions = false;
  b.config.time_limit_s = c.time_limit_s;
  b.config.scenario_dir = c.scenario_dir;
  b.config.coverage = false;
  b.config.physics_overrides = point_overrides(c, point);
  b.physics = point < d.point_physics.size() ? d.point_physics[point] : "";
  b.line = d.line;
  for (auto* t : trials) b.trials.push_back(*t);
  return b;
}

}  // namespace

std::string file_label(std::size_t i) {
  return i < 26 ? std::string(1, static_cast<char>('A' + i)) : fmt::format("F{}", i + 1);
}

sweep_axis parse_vary(const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == text.size())
    throw sweep_usage_error(fmt::format(
        "--vary: expected KEY=VALUES (a list such as 100,150,200 or a range lo:hi:n), got '{}'", text));
  sweep_axis a;
  a.key = text.substr(0, eq);
  const std::string values = text.substr(eq + 1);
  const auto keys = physics_key_list();
  if (std::find(keys.begin(), keys.end(), a.key) == keys.end()) {
    const std::string near = nearest_name(a.key, keys);
    refuse(text, near.empty() ? fmt::format("unknown [physics] key '{}' (the keys: {}; docs/simulator.md)", a.key,
                                            fmt::join(keys, ", "))
                              : fmt::format("unknown [physics] key '{}'; did you mean `{}`?", a.key, near));
  }
  if (physics_key_is_list(a.key))
    refuse(text, fmt::format("'{}' is a curve (a list of numbers); a sweep varies keys that take one number", a.key));
  if (values.find(':') != std::string::npos) {
    const auto parts = split(values, ':');
    if (parts.size() != 3) refuse(text, fmt::format("a range is lo:hi:n, got '{}'", values));
    const auto lo = number(parts[0]), hi = number(parts[1]);
    if (!lo) refuse(text, fmt::format("range start '{}' is not a number", parts[0]));
    if (!hi) refuse(text, fmt::format("range end '{}' is not a number", parts[1]));
    long long n = 0;
    auto [end, ec] = std::from_chars(parts[2].data(), parts[2].data() + parts[2].size(), n);
    if (parts[2].empty() || ec != std::errc{} || end != parts[2].data() + parts[2].size() || n < 2 || n > 1000000)
      refuse(text, fmt::format("the count n of lo:hi:n must be a whole number from 2 to 1000000, got '{}'", parts[2]));
    if (*lo == *hi) refuse(text, fmt::format("the range's ends are equal ({}); one value is a list of one", *lo));
    for (long long i = 0; i < n; ++i) {
      const double v = i + 1 == n ? *hi : *lo + (*hi - *lo) * static_cast<double>(i) / static_cast<double>(n - 1);
      // 12 digits: 0.1:0.3:3 gives 0.2, not 0.20000000000000001; the value set is the one shown.
      const double shown = *number(fmt::format("{:.12g}", v));
      a.values.push_back(shown);
    }
  } else {
    for (const auto& item : split(values, ',')) {
      const auto v = number(item);
      if (!v) refuse(text, fmt::format("'{}' is not a number (a list is 100,150,200; a range lo:hi:n)", item));
      a.values.push_back(*v);
    }
  }
  std::set<double> seen;
  for (double v : a.values) {
    if (!seen.insert(v).second) refuse(text, fmt::format("the value {} comes twice", v));
    a.texts.push_back(fmt::format("{}", v));  // the shortest text that reads back as v: TOML reads it
  }
  return a;
}

std::size_t point_count(const sweep_config& c) {
  std::size_t n = 1;
  for (const auto& a : c.axes) {
    if (a.values.empty()) return 0;
    if (n > std::numeric_limits<std::size_t>::max() / a.values.size()) return std::numeric_limits<std::size_t>::max();
    n *= a.values.size();
  }
  return n;
}

std::vector<std::size_t> point_indices(const sweep_config& c, std::size_t p) {
  std::vector<std::size_t> at(c.axes.size());
  for (std::size_t a = c.axes.size(); a-- > 0;) {
    at[a] = p % c.axes[a].values.size();
    p /= c.axes[a].values.size();
  }
  return at;
}

std::vector<physics_override> point_overrides(const sweep_config& c, std::size_t p) {
  auto out = c.physics;
  const auto at = point_indices(c, p);
  for (std::size_t a = 0; a < c.axes.size(); ++a) out.push_back({c.axes[a].key, c.axes[a].texts[at[a]]});
  return out;
}

void check_grid(const sweep_config& c, std::size_t max_points) {
  if (c.axes.empty()) throw sweep_usage_error("--vary: give at least one KEY=VALUES");
  std::set<std::string> keys;
  for (const auto& a : c.axes)
    if (!keys.insert(a.key).second)
      throw sweep_usage_error(fmt::format("--vary {}: the key is varied twice; give its values in one --vary", a.key));
  for (const auto& o : c.physics)
    if (keys.count(o.key))
      throw sweep_usage_error(fmt::format("--physics {}={}: the key is also varied (--vary {}); give one of them",
                                          o.key, o.value, o.key));
  const std::size_t n = point_count(c);
  if (n > max_points) {
    std::string sizes;
    for (const auto& a : c.axes) sizes += fmt::format("{}{}", sizes.empty() ? "" : " x ", a.values.size());
    throw sweep_usage_error(fmt::format("--vary: the grid has {} points ({}), more than {}; give --max-points {} to run "
                                        "it, or fewer values", n, sizes, max_points, n));
  }
}

std::vector<sweep_task> sweep_shard_tasks(const sweep_config& c) {
  std::vector<sweep_task> out;
  const std::size_t count = static_cast<std::size_t>(std::max(1, c.shard_count));
  const std::size_t k = static_cast<std::size_t>(std::max(0, c.shard_index));
  const std::size_t points = point_count(c), files = c.rules_files.size();
  std::size_t world = 0;
  for (std::size_t p = 0; p < points; ++p)
    for (const auto& s : c.situations)
      for (int i = 0; i < c.trials; ++i, ++world) {
        if (world % count != k) continue;
        for (std::size_t f = 0; f < files; ++f) out.push_back({p, f, s, i, world});
      }
  return out;
}

std::vector<sweep_task> sweep_tasks(const sweep_config& c) {
  auto whole = c;
  whole.shard_index = 0;
  whole.shard_count = 1;
  return sweep_shard_tasks(whole);
}

std::map<std::string, scenario> load_sweep_scenarios(const sweep_config& c) {
  std::map<std::string, scenario> out;
  for (const auto& s : c.situations) out[s] = load_scenario(situation_scenario_path(c.scenario_dir, s));
  return out;
}

std::vector<std::string> sweep_point_physics(const sweep_config& c, const std::map<std::string, scenario>& scenarios,
                                             std::string& line) {
  std::vector<std::string> out;
  line.clear();
  for (const auto& s : c.situations) {
    const std::string l = line_json(scenarios.at(s).line);
    if (line.empty()) line = l;
    if (l != line)
      throw scenario_error(fmt::format("{}: its [line] keys differ from the sweep's other scenarios' ({} against {})",
                                       scenarios.at(s).path, l, line));
  }
  const std::size_t points = point_count(c);
  for (std::size_t p = 0; p < points; ++p) {
    const auto overrides = point_overrides(c, p);
    std::string physics;
    for (const auto& s : c.situations) {
      scenario copy = scenarios.at(s);
      try {
        apply_physics_overrides(copy, overrides);
      } catch (const scenario_error& e) {
        // The key's own message; it names the flag as --physics: a varied key's is --vary.
        std::string why = e.what();
        for (const auto& a : c.axes)
          if (why.rfind("--physics " + a.key + "=", 0) == 0) {
            throw sweep_usage_error("--vary " + why.substr(std::string("--physics ").size()));
          }
        throw sweep_usage_error(fmt::format("at the point {} ({}): {}", point_words(c, p), copy.path, why));
      }
      const std::string pj = physics_json(copy.physics);
      if (physics.empty()) physics = pj;
      if (pj != physics)
        throw scenario_error(fmt::format("{}: at the point {} its physics differ from the sweep's other scenarios' ({})",
                                         copy.path, point_words(c, p), first_physics_difference(physics, pj)));
    }
    out.push_back(physics);
  }
  return out;
}

sweep_data run_sweep(const std::vector<std::shared_ptr<const compiled_rules>>& rules, const sweep_config& c,
                     unsigned threads, const sweep_progress& progress) {
  sweep_data d;
  d.config = c;
  if (c.shard_count > 1) d.shards = {c.shard_index};
  const auto scenarios = load_sweep_scenarios(c);
  d.point_physics = sweep_point_physics(c, scenarios, d.line);
  for (const auto& s : c.situations) d.time_limits_s[s] = c.time_limit_s > 0 ? c.time_limit_s : scenarios.at(s).time_limit_s;
  const auto tasks = sweep_shard_tasks(c);

  // Per point, its runs in this shard not yet done: a point is done when its count reaches 0.
  const std::size_t points = point_count(c);
  std::vector<std::atomic<std::size_t>> left(points);
  for (const auto& t : tasks) left[t.point].fetch_add(1, std::memory_order_relaxed);
  std::size_t points_here = 0;
  for (std::size_t p = 0; p < points; ++p) points_here += left[p].load() > 0;
  std::atomic<std::size_t> points_done{0};

  std::vector<trial_result> results(tasks.size());
  parallel_for(
      tasks.size(), threads,
      [&](std::size_t i) {
        const auto& t = tasks[i];
        scenario scen = scenarios.at(t.situation);
        apply_physics_overrides(scen, point_overrides(c, t.point));  // checked above: cannot throw
        results[i] = run_trial(*rules.at(t.file), scen, t.situation, t.index, c.seed, c.time_limit_s, {}, false, true);
        if (left[t.point].fetch_sub(1) == 1) points_done.fetch_add(1);
      },
      [&](std::size_t done, std::size_t count) {
        if (progress) progress(points_done.load(), points_here, done, count);
      });
  d.trials.reserve(tasks.size());
  for (std::size_t i = 0; i < tasks.size(); ++i) d.trials.push_back({tasks[i].point, tasks[i].file, std::move(results[i])});
  return d;
}

experiment_data point_batch(const sweep_data& d, std::size_t point, std::size_t file) {
  std::vector<const trial_result*> trials;
  for (const auto& t : d.trials)
    if (t.point == point && t.file == file) trials.push_back(&t.trial);
  return batch_of(d, point, file, trials);
}

std::vector<sweep_cell> sweep_statistics(const sweep_data& d) {
  const auto& c = d.config;
  const std::size_t files = c.rules_files.size(), points = point_count(c);
  const auto groups = by_point_and_file(d);
  std::vector<sweep_cell> out;
  for (std::size_t p = 0; p < points; ++p) {
    std::vector<experiment_data> batches;
    std::vector<std::vector<situation_summary>> sums;
    std::vector<comparison> vs;
    for (std::size_t f = 0; f < files; ++f) {
      batches.push_back(batch_of(d, p, f, groups[p * files + f]));
      sums.push_back(summarize(batches.back()));
      if (f > 0) vs.push_back(compare_batches(batches[0], batches[f]));
    }
    for (const auto& s : c.situations)
      for (std::size_t f = 0; f < files; ++f) {
        auto it = std::find_if(sums[f].begin(), sums[f].end(), [&](auto& x) { return x.name == s; });
        if (it == sums[f].end()) continue;
        sweep_cell cell{p, f, *it, std::nullopt};
        if (f > 0)
          for (const auto& cs : vs[f - 1].situations)
            if (cs.name == s) cell.vs_first = cs;
        out.push_back(std::move(cell));
      }
  }
  return out;
}

void check_sweep_records(const sweep_data& d, const std::string& name) {
  const auto& c = d.config;
  const std::set<int> held(d.shards.begin(), d.shards.end());
  const std::size_t count = static_cast<std::size_t>(std::max(1, c.shard_count));
  const std::size_t points = point_count(c), files = c.rules_files.size(), sits = c.situations.size();
  const std::size_t trials = static_cast<std::size_t>(std::max(0, c.trials));
  auto mine = [&](std::size_t world) { return held.empty() || held.count(static_cast<int>(world % count)) > 0; };
  std::set<std::pair<std::size_t, std::size_t>> seen;  // (world, file)
  for (const auto& t : d.trials) {
    auto bad = [&](const std::string& why) {
      return experiment_error(fmt::format("{}: {}: {}", name, t.point < points ? record_key(c, t) : fmt::format("point {}", t.point), why));
    };
    if (t.point >= points) throw bad(fmt::format("no such point (the grid has {})", points));
    if (t.file >= files) throw bad(fmt::format("no such file (the sweep has {})", files));
    const std::size_t s = situation_index(c, t.trial.situation);
    if (s >= sits) throw bad(fmt::format("not a situation of the sweep ({})", fmt::join(c.situations, ", ")));
    if (t.trial.index < 0 || static_cast<std::size_t>(t.trial.index) >= trials)
      throw bad(fmt::format("no such trial ({} per situation)", c.trials));
    const std::size_t world = (t.point * sits + s) * trials + static_cast<std::size_t>(t.trial.index);
    if (!mine(world))
      throw bad(fmt::format("belongs to shard {} of {}, which this part does not hold", world % count, count));
    if (!seen.insert({world, t.file}).second) throw bad("given twice");
    if (t.trial.seed != derive_seed(c.seed, t.trial.situation, t.trial.index))
      throw bad(fmt::format("seed {} is not this trial's ({})", t.trial.seed, derive_seed(c.seed, t.trial.situation, t.trial.index)));
    if (const auto why = trial_record_problem(t.trial, c.time_limit_s, true); !why.empty()) throw bad(why);
  }
  for (std::size_t w = 0; w < points * sits * trials; ++w) {
    if (!mine(w)) continue;
    for (std::size_t f = 0; f < files; ++f)
      if (!seen.count({w, f})) {
        sweep_trial t{w / (sits * trials), f, {}};
        t.trial.situation = c.situations[(w / trials) % sits];
        t.trial.index = static_cast<int>(w % trials);
        throw experiment_error(fmt::format("{}: {}: missing (the part holds its shard; was it cut short or edited?)",
                                           name, record_key(c, t)));
      }
  }
}

sweep_data merge_sweeps(const std::vector<sweep_data>& parts, const std::vector<std::string>& names) {
  if (parts.empty()) throw experiment_error("nothing to merge");
  auto name = [&](std::size_t i) { return i < names.size() ? names[i] : fmt::format("part {}", i + 1); };
  sweep_data out;
  out.config = parts[0].config;
  out.point_physics = parts[0].point_physics;
  out.line = parts[0].line;
  out.time_limits_s = parts[0].time_limits_s;
  std::set<int> held;
  bool complete = false;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    const auto& a = parts[0].config;
    const auto& b = parts[i].config;
    auto differs = [&](const char* what) {
      throw experiment_error(fmt::format("{}: {} differs from {}'s; parts of one sweep must share files, grid, "
                                         "physics, seed, trials, situations and shard count", name(i), what, name(0)));
    };
    if (a.rules_hashes != b.rules_hashes) differs("the rules' contents (rules_hash)");
    if (a.rules_files.size() != b.rules_files.size()) differs("the file list");
    if (a.axes.size() != b.axes.size()) differs("the grid");
    for (std::size_t k = 0; k < a.axes.size(); ++k)
      if (a.axes[k].key != b.axes[k].key || a.axes[k].texts != b.axes[k].texts) differs("the grid");
    if (a.physics.size() != b.physics.size()) differs("--physics");
    for (std::size_t k = 0; k < a.physics.size(); ++k)
      if (a.physics[k].key != b.physics[k].key || a.physics[k].value != b.physics[k].value) differs("--physics");
    if (parts[i].point_physics != out.point_physics) differs("the physics at the points");
    if (parts[i].line != out.line) differs("the [line] keys");
    if (a.seed != b.seed) differs("the seed");
    if (a.trials != b.trials) differs("the trial count");
    if (a.time_limit_s != b.time_limit_s) differs("the time limit");
    if (a.situations != b.situations) differs("the situation list");
    if (parts[i].shards.empty()) {
      complete = true;
      if (parts.size() > 1)
        throw experiment_error(fmt::format("{}: a complete (unsharded) sweep cannot be merged with other parts", name(i)));
    } else {
      if (a.shard_count != b.shard_count) differs("the shard count");
      for (int k : parts[i].shards)
        if (!held.insert(k).second) throw experiment_error(fmt::format("{}: shard {} of {} is given twice", name(i), k, b.shard_count));
    }
  }
  for (std::size_t i = 0; i < parts.size(); ++i) check_sweep_records(parts[i], name(i));
  for (const auto& p : parts) out.trials.insert(out.trials.end(), p.trials.begin(), p.trials.end());
  const auto& c = out.config;
  std::sort(out.trials.begin(), out.trials.end(), [&](const sweep_trial& x, const sweep_trial& y) {
    const auto kx = std::make_tuple(x.point, situation_index(c, x.trial.situation), x.trial.index, x.file);
    const auto ky = std::make_tuple(y.point, situation_index(c, y.trial.situation), y.trial.index, y.file);
    return kx < ky;
  });
  if (!complete && static_cast<int>(held.size()) == c.shard_count) {
    out.shards.clear();
    out.config.shard_count = 1;
    out.config.shard_index = 0;
  } else if (!complete) {
    out.shards.assign(held.begin(), held.end());
  }
  return out;
}

}  // namespace sbs::sim
