#include "experiment.hpp"

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cmath>
#include <exception>
#include <mutex>
#include <numbers>
#include <thread>

#include <fmt/format.h>

#include "batch_stop.hpp"
#include "scenario_bounds.hpp"
#include "lang/seconds.hpp"
#include "sim/rng.hpp"

namespace sbs::sim {
namespace {

std::string lower(std::string s) {
  for (auto& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::string join_dir(const std::string& dir, const std::string& file) {
  if (dir.empty()) return file;
  return dir.back() == '/' ? dir + file : dir + "/" + file;
}

// Robot v's situation change at this cycle: the world is still at the cycle's start, so the
// other robots' and the boxes' poses are the ones its controller decided from.
trial_change change_at(const world& w, const cycle_view& v) {
  const auto& m = v.ctl.rules().model;
  trial_change c;
  c.time_s = exact_seconds(v.record.time_s);
  c.to = v.record.situation >= 0 ? m.situations[static_cast<std::size_t>(v.record.situation)].name : "?";
  for (std::size_t o = 0; o < w.robot_count(); ++o) {
    if (o == v.robot || w.state(o) == robot_state::removed) continue;
    const pose p = w.robot_pose(o);
    const double d = std::hypot(p.x_mm - v.where.x_mm, p.y_mm - v.where.y_mm);
    if (c.near_mm < 0 || d < c.near_mm) c.near_mm = d;
  }
  if (c.near_mm >= 0) c.near_mm = std::round(c.near_mm);
  // The box it pushes: the nearest outline within its proximity sensors' reach of its body.
  const double radius = w.model(v.robot).body_diameter_mm / 2;
  double best = w.model(v.robot).proximity_reach_mm;
  for (std::size_t j = 0; j < w.box_count(); ++j) {
    if (!w.box_present(j)) continue;
    // The robot's centre in the box's frame, then its distance to the box's outline.
    const pose b = w.box_pose(j);
    const auto size = w.box_size_mm(j);
    const double a = b.heading_deg * std::numbers::pi / 180, dx = v.where.x_mm - b.x_mm, dy = v.where.y_mm - b.y_mm;
    const double lx = std::cos(a) * dx + std::sin(a) * dy, ly = -std::sin(a) * dx + std::cos(a) * dy;
    const double gap = std::hypot(std::max(0.0, std::abs(lx) - size[0] / 2), std::max(0.0, std::abs(ly) - size[1] / 2)) - radius;
    if (gap <= best) {
      best = gap;
      c.box = w.kind(j) == box_kind::heavy ? 2 : 1;
    }
  }
  return c;
}

}  // namespace

std::string rules_hash(std::string_view text) { return fmt::format("{:016x}", fnv1a(text)); }

std::vector<std::pair<std::string, std::string>> all_transitions() {
  std::vector<std::pair<std::string, std::string>> out;
  const char* s[] = {"S1", "S2", "S3", "S4"};
  for (auto* a : s)
    for (auto* b : s)
      if (std::string(a) != b) out.emplace_back(a, b);
  return out;
}

std::uint64_t derive_seed(std::uint64_t base, const std::string& name, int index) {
  const std::uint64_t h = fnv1a(name);
  // Chained, not a XOR of three mixes: splitmix64(base) ^ splitmix64(index + 1) was symmetric,
  // so (seed a, trial b - 1) and (seed b, trial a - 1) were one world, and trial a - 1 of every
  // seed a the same world. Now two worlds coincide only if the chained words differ by less
  // than the trial count: about trials / 2^64.
  return splitmix64_of(splitmix64_of(splitmix64_of(base) ^ h) + static_cast<std::uint64_t>(index));
}

std::pair<double, double> wilson_interval(int k, int n) {
  if (n <= 0) return {0, 1};
  const double z = 1.959963984540054, p = double(k) / n, z2 = z * z;
  const double centre = (p + z2 / (2 * n)) / (1 + z2 / n);
  const double half = z * std::sqrt(p * (1 - p) / n + z2 / (4.0 * n * n)) / (1 + z2 / n);
  // At k = 0 or k = n one bound is exactly 0 or 1; rounding would leave it a hair inside.
  return {k == 0 ? 0.0 : std::max(0.0, centre - half), k == n ? 1.0 : std::min(1.0, centre + half)};
}

std::vector<experiment_task> batch_tasks(const experiment_config& c) {
  std::vector<experiment_task> out;
  for (const auto& s : c.situations)
    for (int i = 0; i < c.trials; ++i) {
      experiment_task t;
      t.situation = s;
      t.index = i;
      t.global = out.size();
      out.push_back(t);
    }
  if (c.transitions)
    for (auto& [a, b] : all_transitions()) {
      experiment_task t;
      t.is_transition = true;
      t.from = a;
      t.to = b;
      t.situation = a + "-to-" + b;
      t.global = out.size();
      out.push_back(t);
    }
  return out;
}

std::vector<experiment_task> shard_tasks(const experiment_config& c) {
  std::vector<experiment_task> out;
  const std::size_t n = static_cast<std::size_t>(std::max(1, c.shard_count));
  const std::size_t k = static_cast<std::size_t>(std::max(0, c.shard_index));
  for (auto& t : batch_tasks(c))
    if (t.global % n == k) out.push_back(t);
  return out;
}

void parallel_for(std::size_t count, unsigned threads, const std::function<void(std::size_t)>& job,
                  const std::function<void(std::size_t, std::size_t)>& progress) {
  if (threads == 0) threads = std::max(1u, std::thread::hardware_concurrency());
  threads = static_cast<unsigned>(std::min<std::size_t>(threads, std::max<std::size_t>(count, 1)));
  std::atomic<std::size_t> next{0};
  std::atomic<bool> failed{false};
  std::size_t done = 0;
  std::mutex m;
  std::exception_ptr error;
  auto worker = [&] {
    for (;;) {
      if (failed.load() || batch_stop_flag().load()) return;
      std::size_t i = next.fetch_add(1);
      if (i >= count) return;
      try {
        job(i);
      } catch (...) {
        std::lock_guard<std::mutex> lock(m);
        if (!error) error = std::current_exception();
        failed.store(true);
        return;
      }
      std::lock_guard<std::mutex> lock(m);
      ++done;
      if (progress) progress(done, count);
    }
  };
  if (threads <= 1) {
    worker();
  } else {
    std::vector<std::thread> pool;
    for (unsigned t = 0; t < threads; ++t) pool.emplace_back(worker);
    for (auto& t : pool) t.join();
  }
  // A stopped batch's last runs were cut short: none of its results may be used.
  throw_if_stopped();
  if (error) std::rethrow_exception(error);
}

std::string rule_situation(const model& m, const std::string& paper) {
  static const std::pair<const char*, std::pair<bool, bool>> by_mt[] = {
      {"S1", {false, true}}, {"S2", {true, true}}, {"S3", {true, false}}, {"S4", {false, false}}};
  for (auto& [name, mt] : by_mt)
    if (paper == name) {
      int i = m.situation_of(mt.first, mt.second);
      return i >= 0 ? m.situations[static_cast<std::size_t>(i)].name : paper;
    }
  return paper;
}

trial_result summarize_trial(const run_result& r, const std::string& situation, int index,
                             std::uint64_t seed, const std::string& rule_situation) {
  trial_result t;
  t.situation = situation;
  t.index = index;
  t.seed = seed;
  t.success = r.success;
  // Times as written (lang/seconds.hpp): a sum of cycles is the decimal it means, here and in
  // a merge that reads them back, so both compute the same shares and medians.
  t.success_s = r.success && r.success_s ? exact_seconds(*r.success_s) : -1;
  t.end_s = exact_seconds(r.end_s);
  for (const auto& rb : r.robots) {
    t.robot_s += rb.active_s;
    auto it = rb.situation_s.find(rule_situation.empty() ? situation : rule_situation);
    if (it != rb.situation_s.end()) t.true_s += it->second;
    for (const auto& [id, n] : rb.behavior_fired) t.fired[id] += n;
  }
  for (const auto& e : r.line_events) {
    ++t.line_events;
    t.line_side_push += e.side_push;
    t.line_s += e.end_s - e.start_s;
  }
  t.robot_s = exact_seconds(t.robot_s), t.true_s = exact_seconds(t.true_s), t.line_s = exact_seconds(t.line_s);
  return t;
}

std::uint64_t world_fingerprint(const world& w) {
  std::uint64_t h = fnv_offset_basis;
  auto mix = [&](double v) { h = fnv1a(std::string_view(reinterpret_cast<const char*>(&v), sizeof v), h); };
  for (std::size_t i = 0; i < w.robot_count(); ++i) {
    const pose p = w.robot_pose(i);
    mix(p.x_mm), mix(p.y_mm), mix(p.heading_deg);
  }
  for (std::size_t j = 0; j < w.box_count(); ++j) {
    if (!w.box_present(j)) continue;
    const pose p = w.box_pose(j);
    const auto size = w.box_size_mm(j);
    mix(p.x_mm), mix(p.y_mm), mix(p.heading_deg), mix(size[0]), mix(size[1]);
  }
  return h;
}

trial_result run_trial(const compiled_rules& rules, const scenario& scen,
                       const std::string& situation, int index, std::uint64_t base_seed,
                       double time_limit_s, const run_options& extra, bool coverage, bool history) {
  const std::uint64_t seed = derive_seed(base_seed, situation, index);
  run_options o = extra;
  if (!o.stop) o.stop = &batch_stop_flag();
  o.time_limit_s = time_limit_s;
  o.stop_at_success = true;
  o.watch_lines = true;  // the paper's worlds have a few robots: the watch costs nothing to speak of
  std::uint64_t fingerprint = 0;
  const world* started = nullptr;  // lives through the run; read in on_cycle, before the step
  o.on_start = [&, chained = extra.on_start](const world& w) {
    fingerprint = world_fingerprint(w);
    started = &w;
    if (chained) chained(w);
  };
  // One counter for the run: every robot-cycle, pauses included, as `sbs run --trace` rows.
  coverage_counter counter;
  std::map<std::string, std::vector<trial_change>> changes;
  std::vector<int> last_situation;  // per robot index; -2 before its first cycle
  if (coverage || history)
    o.on_cycle = [&, chained = extra.on_cycle](const cycle_view& v) {
      if (coverage) counter.count(v.record.situation, v.record.states);
      if (history) {
        if (v.robot >= last_situation.size()) last_situation.resize(v.robot + 1, -2);
        if (v.record.situation != last_situation[v.robot] && started) {
          last_situation[v.robot] = v.record.situation;
          changes[v.name].push_back(change_at(*started, v));
        }
      }
      if (chained) chained(v);
    };
  auto t = summarize_trial(run_scenario(rules, scen, seed, o), situation, index, seed,
                           rule_situation(rules.model, situation));
  t.world = fingerprint;
  if (coverage) t.coverage = counter.named(rules);
  t.changes = std::move(changes);
  return t;
}

transition_result run_transition(const compiled_rules& rules, const scenario& scen,
                                 const std::string& from, const std::string& to,
                                 std::uint64_t base_seed) {
  transition_result t;
  t.from = from;
  t.to = to;
  t.scenario = lower(from) + "-to-" + lower(to);
  t.seed = derive_seed(base_seed, from + "-to-" + to, 0);
  t.change_s = scen.events.empty() ? 0 : scen.events.front().time_s;
  const int target = rules.model.find_situation(rule_situation(rules.model, to));

  // Per robot index: seen on the table after the change, and when it first was in `to`.
  std::vector<char> present;
  std::vector<double> when;
  std::vector<std::string> names;
  std::vector<char> was_already;
  double last_cycle_s = -1;
  run_options o;
  o.stop = &batch_stop_flag();
  o.stop_at_success = false;
  o.on_cycle = [&](const cycle_view& v) {
    // Events at change_s fire in the step that follows the cycles read at change_s: a robot
    // removed by them still runs that cycle. Only cycles after it count.
    if (v.record.time_s <= t.change_s + 1e-9) return;
    if (v.robot >= present.size()) {
      present.resize(v.robot + 1, 0);
      when.resize(v.robot + 1, -1);
      names.resize(v.robot + 1);
      was_already.resize(v.robot + 1, 0);
    }
    if (!present[v.robot]) was_already[v.robot] = v.record.situation == target && target >= 0;
    present[v.robot] = 1;
    names[v.robot] = v.name;
    last_cycle_s = v.record.time_s;
    if (when[v.robot] < 0 && v.record.situation == target && target >= 0)
      when[v.robot] = v.record.time_s - t.change_s;
  };
  // A robot removed at the change runs no cycle after it: only cycles after the change mark
  // robots present. Stop one cycle after everyone present recognized `to`.
  o.after_step = [&](double now) {
    if (last_cycle_s < t.change_s || now < t.change_s + 2 * scen.physics.robot.control_cycle_s)
      return true;
    for (std::size_t i = 0; i < present.size(); ++i)
      if (present[i] && when[i] < 0) return true;
    return false;
  };
  o.on_start = [&](const world& w) { t.world = world_fingerprint(w); };
  run_scenario(rules, scen, t.seed, o);
  bool any = false, all = true;
  double worst = 0;
  for (std::size_t i = 0; i < present.size(); ++i) {
    if (!present[i]) continue;
    any = true;
    if (when[i] >= 0) when[i] = exact_seconds(when[i]);
    t.robot_seconds[names[i]] = when[i];
    if (was_already[i]) t.already.push_back(names[i]);
    if (when[i] < 0) all = false;
    else worst = std::max(worst, when[i]);
  }
  t.recognized = any && all;
  t.seconds = t.recognized ? worst : -1;
  return t;
}

std::string situation_scenario_path(const std::string& dir, const std::string& situation) {
  return join_dir(dir, lower(situation) + ".toml");
}

std::string transition_scenario_path(const std::string& dir, const std::string& from,
                                     const std::string& to) {
  return join_dir(dir, lower(from) + "-to-" + lower(to) + ".toml");
}

std::map<std::string, std::vector<behavior_ref>> behaviors_by_situation(const compiled_rules& r) {
  std::map<std::string, std::vector<behavior_ref>> out;
  // Keyed by the paper's names (S1..S4) where the file's situation is one of them by (M, T).
  auto paper_name = [&](const std::string& file_name) {
    for (const char* p : {"S1", "S2", "S3", "S4"})
      if (rule_situation(r.model, p) == file_name) return std::string(p);
    return file_name;
  };
  for (const auto& s : r.model.situations) {
    auto& v = out[paper_name(s.name)];
    if (s.set < 0) continue;
    std::vector<int> members = r.model.sets[static_cast<std::size_t>(s.set)].members;
    std::sort(members.begin(), members.end(), [&](int a, int b) {
      return r.model.behaviors[static_cast<std::size_t>(a)].number <
             r.model.behaviors[static_cast<std::size_t>(b)].number;
    });
    for (int b : members) {
      const auto& d = r.model.behaviors[static_cast<std::size_t>(b)];
      v.push_back({d.id, d.pos.line});
    }
  }
  return out;
}

scenario load_task_scenario(const std::string& dir, const std::vector<physics_override>& physics,
                            const std::string& situation, const std::string& from, const std::string& to) {
  scenario s = load_scenario(from.empty() ? situation_scenario_path(dir, situation) : transition_scenario_path(dir, from, to));
  apply_physics_overrides(s, physics);
  return s;
}

experiment_data run_experiment(std::shared_ptr<const compiled_rules> rules,
                               const experiment_config& c, unsigned threads,
                               const std::function<void(std::size_t, std::size_t)>& progress) {
  experiment_data d;
  d.config = c;
  d.set_behaviors = behaviors_by_situation(*rules);
  if (c.shard_count > 1) d.shards = {c.shard_index};
  const auto tasks = shard_tasks(c);

  // Scenarios are loaded once, before any thread starts (a bad file fails the whole batch).
  std::map<std::string, scenario> scenarios;
  for (const auto& t : tasks) {
    if (scenarios.count(t.situation)) continue;
    if (c.loaded && !t.is_transition && c.loaded->count(t.situation)) scenarios[t.situation] = c.loaded->at(t.situation);
    else scenarios[t.situation] = load_task_scenario(c.scenario_dir, c.physics_overrides, t.situation, t.from, t.to);
    const std::string physics = physics_json(scenarios[t.situation].physics);
    const std::string line = line_json(scenarios[t.situation].line);
    if (d.line.empty()) d.line = line;
    if (line != d.line)
      throw scenario_error(fmt::format("{}: its [line] keys differ from the batch's other scenarios' ({} against {})",
                                       scenarios[t.situation].path, line, d.line));
    if (d.physics.empty()) d.physics = physics;
    if (physics != d.physics)
      throw scenario_error(fmt::format("{}: its physics differ from the batch's other scenarios' ({})",
                                         scenarios[t.situation].path, first_physics_difference(d.physics, physics)));
  }
  if (d.physics.empty()) d.physics = physics_json(
        load_task_scenario(c.scenario_dir, c.physics_overrides, c.situations.empty() ? "S1" : c.situations.front()).physics);
  // Every static situation's limit and what its physics rule out, whichever shard this is.
  for (const auto& s : c.situations) {
    const auto it = scenarios.find(s);
    const scenario scen = it != scenarios.end() ? it->second : load_task_scenario(c.scenario_dir, c.physics_overrides, s);
    d.time_limits_s[s] = c.time_limit_s > 0 ? c.time_limit_s : scen.time_limit_s;
    if (auto note = cannot_succeed_note(scen)) d.notes[s] = *note;
  }

  std::vector<trial_result> trials(tasks.size());
  std::vector<transition_result> changes(tasks.size());
  parallel_for(
      tasks.size(), threads,
      [&](std::size_t i) {
        const auto& t = tasks[i];
        const auto& scen = scenarios.at(t.situation);
        if (t.is_transition)
          changes[i] = run_transition(*rules, scen, t.from, t.to, c.seed);
        else
          trials[i] = run_trial(*rules, scen, t.situation, t.index, c.seed, c.time_limit_s, {},
                                c.coverage, true);
      },
      progress);
  for (std::size_t i = 0; i < tasks.size(); ++i) {
    if (tasks[i].is_transition) d.transitions.push_back(std::move(changes[i]));
    else {
      d.coverage.add(trials[i].coverage);
      trials[i].coverage = {};
      d.trials.push_back(std::move(trials[i]));
    }
  }
  return d;
}

}  // namespace sbs::sim
