#include "runner.hpp"

#include <algorithm>
#include <cmath>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <thread>

#include <fmt/format.h>

#include "sim/cell_grid.hpp"
#include "sim/rng.hpp"

namespace sbs::sim {
namespace {

struct robot_slot {
  std::unique_ptr<controller> ctl;
  double start_s = 0;  ///< switched on at (placement.start_spread_s)
  std::string last_situation_name;
  /// The situation index of the last cycle (-2: none yet, or the rules changed since) and its
  /// time entry in the summary's situation_s, so that a cycle in the same situation as the
  /// last touches no string and no map.
  int last_situation = -2;
  double* situation_time = nullptr;
  std::vector<long> fired;  ///< per behavior index of the present rules; back() = default
};

void flush_fired(robot_slot& s, robot_summary& sum, const compiled_rules& rules) {
  for (size_t b = 0; b + 1 < s.fired.size(); ++b)
    if (s.fired[b]) sum.behavior_fired[rules.model.behaviors[b].id] += s.fired[b];
  if (!s.fired.empty() && s.fired.back()) sum.behavior_fired["default"] += s.fired.back();
  s.fired.assign(rules.model.behaviors.size() + 1, 0);
}

/// The robots' poses at a cycle's start and a grid of cells over them, so that "is another
/// robot within robot i's sensing reach, edge to edge" costs a few cells, not every robot
/// (swarm-10k: 10^8 pairs a cycle). The same exact test on the same poses as a scan of every
/// robot; each robot's body and reach are its own model's (a world may mix robots).
struct near_index {
  std::vector<pose> poses;        ///< per robot index, world::robot_pose
  std::vector<double> r_mm;       ///< per robot index: its body radius
  std::vector<double> reach_mm;   ///< per robot index: its robot_model::proximity_reach_mm
  std::vector<char> present;      ///< not removed
  /// The present robots by cell, cells of the largest centre-to-centre reach (2 r_max + reach_max),
  /// above scan_max robots.
  cell_grid<std::size_t> grid;
  /// Up to this many robots, the scan of them all is cheaper than the grid.
  static constexpr std::size_t scan_max = 32;

  void build(const world& w, std::size_t n) {
    poses.resize(n);
    present.resize(n);
    r_mm.resize(n);
    reach_mm.resize(n);
    double xlo = 1e300, ylo = 1e300, xhi = -1e300, yhi = -1e300, r_max = 0, reach_max = 0;
    for (std::size_t k = 0; k < n; ++k) {
      poses[k] = w.robot_pose(k);
      present[k] = w.state(k) != robot_state::removed;
      r_mm[k] = w.model(k).body_diameter_mm / 2;
      reach_mm[k] = w.model(k).proximity_reach_mm;
      if (!present[k]) continue;
      r_max = std::max(r_max, r_mm[k]);
      reach_max = std::max(reach_max, reach_mm[k]);
      xlo = std::min(xlo, poses[k].x_mm), xhi = std::max(xhi, poses[k].x_mm);
      ylo = std::min(ylo, poses[k].y_mm), yhi = std::max(yhi, poses[k].y_mm);
    }
    const double cell_mm = 2 * r_max + reach_max;
    if (n <= scan_max || !(xhi >= xlo) || !(yhi >= ylo)) return;
    // Cells of the largest reach (clamped at the edges: a robot within reach is still in one
    // of the 3 x 3 cells around), at most about 4 per robot.
    const long nx = std::max(1L, std::min(static_cast<long>((xhi - xlo) / cell_mm) + 1, 2L * static_cast<long>(n)));
    const long ny = std::max(1L, std::min(static_cast<long>((yhi - ylo) / cell_mm) + 1, 2L * static_cast<long>(n)));
    grid.reset(xlo, ylo, cell_mm, nx, ny);
    for (std::size_t k = 0; k < n; ++k)
      if (present[k]) grid.add(k, poses[k].x_mm, poses[k].y_mm);
    grid.finish();
  }

  bool close(std::size_t i, std::size_t k) const {
    const double near_mm = r_mm[i] + r_mm[k] + reach_mm[i];  // centre to centre; i observes
    const double dx = poses[k].x_mm - poses[i].x_mm, dy = poses[k].y_mm - poses[i].y_mm;
    // hypot's answer where it is certain without the call (1% either side of the line).
    const double d2 = dx * dx + dy * dy;
    if (d2 > 1.0201 * near_mm * near_mm) return false;
    if (d2 < 0.9801 * near_mm * near_mm) return true;
    return std::hypot(dx, dy) <= near_mm;
  }

  /// Another robot on the table (not removed) within robot i's reach of its body, edge to edge.
  bool any_near(std::size_t i) const {
    const std::size_t n = poses.size();
    if (n <= scan_max) {
      for (std::size_t k = 0; k < n; ++k)
        if (k != i && present[k] && close(i, k)) return true;
      return false;
    }
    const auto [x, y] = grid.cell_of(poses[i].x_mm, poses[i].y_mm);
    return grid.find_in_cells(x - 1, x + 1, y - 1, y + 1, [&](std::size_t k) { return k != i && close(i, k); });
  }
};

/// Below this many robots a cycle's work is too small to share (a hand-off costs microseconds).
constexpr std::size_t parallel_min_robots = 48;

/// Threads that run f(0..n-1) together with the caller, then return; which thread runs which
/// index is left to the scheduler (callers make the outcome independent of it).
class worker_pool {
 public:
  explicit worker_pool(int threads) {
    for (int t = 1; t < threads; ++t) workers_.emplace_back([this] { work(); });
  }
  ~worker_pool() {
    {
      std::lock_guard<std::mutex> lk(mu_);
      quit_ = true;
    }
    cv_.notify_all();
    for (auto& t : workers_) t.join();
  }
  worker_pool(const worker_pool&) = delete;
  worker_pool& operator=(const worker_pool&) = delete;
  std::size_t size() const { return workers_.size() + 1; }

  /// Runs f(i) for every i < n on the pool and the calling thread; rethrows the first
  /// exception any of them threw.
  void run(std::size_t n, const std::function<void(std::size_t)>& f) {
    {
      std::lock_guard<std::mutex> lk(mu_);
      job_ = &f;
      n_ = n;
      next_.store(0);
      busy_ = workers_.size();
      error_ = nullptr;
      ++generation_;
    }
    cv_.notify_all();
    chew();
    std::unique_lock<std::mutex> lk(mu_);
    done_cv_.wait(lk, [&] { return busy_ == 0; });
    job_ = nullptr;
    if (error_) std::rethrow_exception(error_);
  }

 private:
  static constexpr std::size_t chunk = 8;  ///< indices taken at a time

  void chew() {
    try {
      for (;;) {
        const std::size_t from = next_.fetch_add(chunk);
        if (from >= n_) break;
        const std::size_t to = std::min(n_, from + chunk);
        for (std::size_t i = from; i < to; ++i) (*job_)(i);
      }
    } catch (...) {
      std::lock_guard<std::mutex> lk(mu_);
      if (!error_) error_ = std::current_exception();
      next_.store(n_);
    }
  }

  void work() {
    std::uint64_t seen = 0;
    for (;;) {
      {
        std::unique_lock<std::mutex> lk(mu_);
        cv_.wait(lk, [&] { return quit_ || generation_ != seen; });
        if (quit_) return;
        seen = generation_;
      }
      chew();
      std::lock_guard<std::mutex> lk(mu_);
      if (--busy_ == 0) done_cv_.notify_one();
    }
  }

  std::vector<std::thread> workers_;
  std::mutex mu_;
  std::condition_variable cv_, done_cv_;
  const std::function<void(std::size_t)>* job_ = nullptr;
  std::size_t n_ = 0, busy_ = 0;
  std::atomic<std::size_t> next_{0};
  std::uint64_t generation_ = 0;
  bool quit_ = false;
  std::exception_ptr error_;
};

}  // namespace

void check_cycle(const compiled_rules& rules, const scenario& scen) {
  const double rule_s = rules.model.params.cycle_s, world_s = scen.physics.robot.control_cycle_s;
  if (std::abs(rule_s - world_s) <= 1e-6) return;
  throw cycle_mismatch(fmt::format(
      "the rules' recognizer cycle = {:g} ms, but scenario '{}' has physics.control_cycle_s = {:g} s "
      "({:g} ms): make them equal (the controller would count its durations in the wrong cycles)",
      rule_s * 1000, scen.path.empty() ? scen.name : scen.path, world_s, world_s * 1000));
}

run_result run_scenario(const compiled_rules& rules, const scenario& scen, std::uint64_t seed,
                        const run_options& options) {
  return run_scenario(std::make_shared<const compiled_rules>(rules), scen, seed, options);
}

run_result run_scenario(std::shared_ptr<const compiled_rules> rules, const scenario& scen,
                        std::uint64_t seed, const run_options& o) {
  check_cycle(*rules, scen);
  world w(scen, seed);
  run_result res;
  const double limit = o.time_limit_s > 0 ? o.time_limit_s : scen.time_limit_s;
  const double cycle = w.cycle_s();
  std::vector<robot_slot> slots;
  near_index nearby;
  std::vector<cycle_record> recs;  ///< this cycle's, per robot
  std::vector<char> ran;           ///< the robot's controller ran this cycle
  worker_pool pool(o.threads);
  // The world's own per-robot part of a cycle (the free robots' plans) on the same threads.
  if (pool.size() > 1)
    w.set_parallel_for([&pool](std::size_t n, const std::function<void(std::size_t)>& f) { pool.run(n, f); });
  // Switch-on times: their own stream, so the world's draws are the same with or without.
  rng start_rng(seed ^ 0x73746172'74757073ULL);
  auto grow = [&] {
    const std::size_t had = slots.size();
    while (slots.size() < w.robot_count()) {
      robot_slot s;
      s.ctl = std::make_unique<controller>(rules, w.model(slots.size()));
      s.start_s = w.time_s() + (scen.placement.start_spread_s > 0
                                    ? start_rng.uniform(0, scen.placement.start_spread_s) : 0.0);
      s.fired.assign(rules->model.behaviors.size() + 1, 0);
      slots.push_back(std::move(s));
      robot_summary sum;
      sum.name = w.robot_name(slots.size() - 1);
      sum.model = w.model(slots.size() - 1).name;
      sum.diameter_mm = w.model(slots.size() - 1).body_diameter_mm;
      sum.added_s = w.time_s();
      res.robots.push_back(std::move(sum));
      if (o.keep_paths) res.robot_paths.emplace_back();
    }
    // res.robots may have moved: no stale situation_time (once, not once a robot: 100,000 at the start)
    if (slots.size() != had)
      for (auto& t : slots) t.last_situation = -2;
    if (o.keep_paths)
      while (res.box_paths.size() < w.box_count()) res.box_paths.emplace_back();
  };
  grow();
  if (o.on_start) o.on_start(w);
  // Lines: observed after each step, in this thread, from the poses and the cycle's records.
  std::optional<line_finder> finder;
  std::optional<line_watch> lines;
  if (o.watch_lines) finder.emplace(scen.line), lines.emplace(scen.line);
  std::vector<std::size_t> side_pushers;
  const compiled_rules* side_push_rules = nullptr;  // the rules side_push_action was looked up in
  int side_push_action = -1;

  while (w.time_s() < limit - 1e-9) {
    if (o.stop && o.stop->load()) {
      res.interrupted = true;
      break;
    }
    if (o.reload) {
      if (auto next = o.reload()) {
        check_cycle(*next, scen);
        for (size_t i = 0; i < slots.size(); ++i) {
          flush_fired(slots[i], res.robots[i], slots[i].ctl->rules());
          slots[i].ctl->set_rules(next);
          slots[i].fired.assign(next->model.behaviors.size() + 1, 0);
          slots[i].last_situation = -2;  // the new rules may number their situations otherwise
        }
        rules = next;
      }
    }
    nearby.build(w, slots.size());
    // Each robot's cycle depends only on the world at the cycle's start (nothing moves until
    // w.step()) and on its own controller, sensor noise stream and summary: run them on any
    // number of threads, then call the hook in robot order.
    recs.resize(slots.size());
    ran.assign(slots.size(), 0);
    auto one = [&](size_t i) {
      if (w.state(i) != robot_state::active) return;
      auto& s = slots[i];
      if (w.time_s() < s.start_s - 1e-9) return;  // not switched on yet: stands still
      ran[i] = 1;
      auto& sum = res.robots[i];
      const pose where = nearby.poses[i];  // = w.robot_pose(i)
      const auto& rec = recs[i] = run_cycle(w.robot(i), *s.ctl);
      const auto& m = s.ctl->rules().model;
      sum.active_s += cycle;
      if (rec.situation != s.last_situation) {
        std::string name = rec.situation >= 0 ? m.situations[static_cast<size_t>(rec.situation)].name : "?";
        if (name != s.last_situation_name) {
          sum.changes.push_back({rec.time_s, s.last_situation_name, name});
          s.last_situation_name = name;
        }
        s.last_situation = rec.situation;
        s.situation_time = &sum.situation_s[s.last_situation_name];  // std::map: the entry stays put
      }
      *s.situation_time += cycle;
      if (rec.selected) ++s.fired[rec.behavior >= 0 ? static_cast<size_t>(rec.behavior) : s.fired.size() - 1];
      if (rec.pause) ++sum.pause_cycles;
      if (rec.wheels_still) ++sum.still_cycles;
      if (nearby.any_near(i)) {
        ++sum.near_cycles;
        if (rec.wheels_still) ++sum.near_still_cycles;
      }
      if (o.keep_paths) res.robot_paths[i].push_back({rec.time_s, where, rec.situation, rec.pause ? -2 : rec.behavior});
    };
    if (pool.size() > 1 && slots.size() >= parallel_min_robots) {
      w.prepare_reads();
      pool.run(slots.size(), one);
    } else {
      for (size_t i = 0; i < slots.size(); ++i) one(i);
    }
    if (o.on_cycle)
      for (size_t i = 0; i < slots.size(); ++i) {
        if (!ran[i]) continue;
        const sensor_frame frame = w.robot(i).read_sensors();  // this cycle's, cached: no new draw
        o.on_cycle(cycle_view{i, w.robot_name(i), recs[i], *slots[i].ctl, nearby.poses[i], frame});
      }
    if (o.keep_paths)
      for (size_t j = 0; j < w.box_count(); ++j)
        if (w.box_present(j)) res.box_paths[j].push_back({w.time_s(), w.box_pose(j), -1});
    w.step();
    ++res.cycles;
    grow();
    if (lines) {
      side_pushers.clear();
      for (size_t i = 0; i < ran.size(); ++i) {
        if (!ran[i] || !recs[i].selected) continue;
        const compiled_rules& r = slots[i].ctl->rules();
        if (&r != side_push_rules) {
          side_push_rules = &r;
          side_push_action = r.model.find_action(scen.line.side_push_action);
        }
        if (recs[i].action >= 0 && recs[i].action == side_push_action) side_pushers.push_back(i);
      }
      lines->update(w.time_s(), finder->find(w), side_pushers);
      if (o.keep_paths && !lines->counted_now().empty()) res.line_frames.push_back({w.time_s(), lines->counted_now()});
      if (o.on_lines) o.on_lines(lines->counted_now());
    }
    if (o.on_step) o.on_step(w);
    if (o.stop_at_success && w.all_boxes_at_goal()) {
      res.success = true;
      res.success_s = w.time_s();
      break;
    }
    if (o.after_step && !o.after_step(w.time_s())) {
      res.interrupted = true;
      break;
    }
  }
  for (size_t i = 0; i < slots.size(); ++i) {
    flush_fired(slots[i], res.robots[i], slots[i].ctl->rules());
    w.robot(i).stop();
    res.robots[i].on_table_at_end = w.state(i) != robot_state::removed;
  }
  res.end_s = w.time_s();
  if (lines) {
    lines->finish();
    res.lines_watched = true;
    res.line_events = lines->events();
  }
  for (size_t j = 0; j < w.box_count(); ++j) {
    if (!w.box_present(j)) continue;
    ++res.boxes_present;
    if (w.box_at_goal(j)) ++res.boxes_at_goal;
  }
  if (!res.success && res.boxes_present > 0 && res.boxes_at_goal == res.boxes_present) {
    res.success = true;
    res.success_s = res.end_s;
  }
  if (o.keep_paths)
    for (size_t j = 0; j < w.box_count(); ++j)
      if (w.box_present(j)) res.box_paths[j].push_back({w.time_s(), w.box_pose(j), -1});
  for (auto& s : rules->model.situations) res.situation_names.push_back(s.name);
  for (auto& b : rules->model.behaviors) res.behavior_ids.push_back(b.id);
  for (size_t j = 0; j < w.box_count(); ++j) res.box_sizes_mm.push_back(w.box_size_mm(j));
  return res;
}

}  // namespace sbs::sim
