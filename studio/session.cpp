#include "session.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include <malloc.h>

#include <fmt/core.h>

#include "lang/diagnostic_printer.hpp"
#include "lang/lint.hpp"
#include "lang/lint_report.hpp"
#include "sim/runner.hpp"
#include "sim/scenario.hpp"
#include "sim/world.hpp"
#include "studio/save_watcher.hpp"

namespace sbs::studio {

namespace {

using clock = std::chrono::steady_clock;
namespace fs = std::filesystem;

// The lint summary of the rules in use: coverage per set and the dead rules.
nlohmann::json lint_summary(const model& m) {
  auto r = lint_model(m);
  nlohmann::json coverage = nlohmann::json::array(), dead = nlohmann::json::array();
  for (auto& c : r.coverage)
    coverage.push_back({{"set", c.set}, {"feasible", count_json(c.feasible)}, {"uncovered", count_json(c.uncovered)}});
  for (auto& d : r.diagnostics)
    if (d.code == "dead-rule") dead.push_back({{"subject", d.subject}, {"line", d.pos.line}, {"message", d.message}});
  return {{"coverage", coverage}, {"dead", dead}};
}

std::shared_ptr<rules_status> make_status(const std::string& file, const compile_output& out,
                                          const std::string& text) {
  auto s = std::make_shared<rules_status>();
  s->file = file;
  for (auto& d : out.diagnostics)
    s->diagnostics.push_back({{"line", d.pos.line}, {"column", d.pos.column}, {"severity", severity_name(d.severity)},
                              {"code", d.code}, {"message", d.message}});
  s->diagnostics_text = format_diagnostics(out.diagnostics, text);
  s->refused = !out.rules;
  return s;
}

arena_view arena_of(const sim::scenario& s) {
  return {s.arena.width_mm, s.arena.height_mm, s.lamp.x_mm, s.lamp.y_mm, s.physics.robot.body_diameter_mm,
          s.physics.robot.control_cycle_s, s.time_limit_s};
}

const char* status_name(sim::robot_state s) {
  return s == sim::robot_state::active ? "active" : s == sim::robot_state::broken ? "broken" : "removed";
}

// Robots' poses and boxes from the world; the decisions come from `views` (on_cycle), when
// each box reached the goal from `arrived_s` (on_step).
void fill_world(snapshot_data& d, const sim::world& w, std::vector<robot_view>& views,
                const std::vector<double>& arrived_s) {
  if (views.size() < w.robot_count()) views.resize(w.robot_count());
  d.robots.clear();
  for (size_t i = 0; i < w.robot_count(); ++i) {
    auto& v = views[i];
    v.name = w.robot_name(i);
    v.diameter_mm = w.model(i).body_diameter_mm;
    auto p = w.robot_pose(i);
    v.x_mm = p.x_mm, v.y_mm = p.y_mm, v.heading_deg = p.heading_deg;
    v.status = status_name(w.state(i));
    if (v.status == std::string("active") && !v.decided) v.status = "off";
    if (w.state(i) == sim::robot_state::removed) continue;
    d.robots.push_back(v);
  }
  d.boxes.clear();
  for (size_t j = 0; j < w.box_count(); ++j) {
    if (!w.box_present(j)) continue;
    auto p = w.box_pose(j);
    auto size = w.box_size_mm(j);
    d.boxes.push_back({w.box_name(j), p.x_mm, p.y_mm, p.heading_deg, size[0], size[1], w.box_at_goal(j),
                       j < arrived_s.size() ? arrived_s[j] : -1, sim::to_string(w.kind(j))});
  }
}

// The save's text compiled, or the `[file]` diagnostic when it could not be read.
compile_output compile_save(const std::string& file, const rules_save& save) {
  if (save.text) return compile_source(*save.text, file);
  compile_output out;
  out.diagnostics.push_back({file, {}, severity::error, "file",
                             fmt::format("cannot read `{}`: {}", file, save.error), file, {}});
  return out;
}

}  // namespace

bool speed_allowed(double v) { return v == 0 || (v >= min_speed && v <= max_speed); }

std::string speed_range_text() { return fmt::format("0 (as fast as it goes) or from {} to {}", min_speed, max_speed); }

std::vector<scenario_entry> list_scenarios(const std::string& dir) {
  std::vector<scenario_entry> out;
  std::error_code ec;
  if (dir.empty() || !fs::is_directory(dir, ec)) return out;
  for (auto it = fs::recursive_directory_iterator(dir, ec); !ec && it != fs::recursive_directory_iterator(); it.increment(ec)) {
    if (!it->is_regular_file() || it->path().extension() != ".toml") continue;
    try {
      auto s = sim::load_scenario(it->path().string());
      if (s.robots.empty()) continue;  // base files that others include
    } catch (const std::exception&) {
      continue;
    }
    auto rel = fs::relative(it->path(), dir, ec);
    rel.replace_extension();
    out.push_back({rel.generic_string(), it->path().string()});
  }
  std::sort(out.begin(), out.end(), [](auto& a, auto& b) { return a.name < b.name; });
  return out;
}

session::session(session_options o) : o_(std::move(o)) {
  if (!speed_allowed(o_.speed))
    throw session_error(fmt::format("speed must be {}, got {}\n", speed_range_text(), o_.speed));
  watch_ = std::make_unique<save_watcher>(o_.rules_file, o_.reload_quiet_s);
  auto save = save_watcher::read_now(o_.rules_file);
  const std::string text = save.text.value_or("");
  auto out = compile_save(o_.rules_file, save);
  if (!out.rules) throw session_error(format_diagnostics(out.diagnostics, text));
  auto status = make_status(o_.rules_file, out, text);
  status->version = 1;
  status->lint = lint_summary(out.rules->model);
  status_ = std::move(status);
  rules_ = std::make_shared<const compiled_rules>(std::move(*out.rules));
  speed_ = o_.speed;
  sim::scenario first;
  try {
    first = sim::load_scenario(o_.scenario);
    sim::apply_physics_overrides(first, o_.physics);
  } catch (const std::exception& e) {
    throw session_error(e.what());
  }
  std::error_code ec;
  auto canonical = fs::weakly_canonical(o_.scenario, ec);
  bool listed = false;
  for (auto& e : o_.scenarios) listed |= fs::weakly_canonical(e.path, ec) == canonical;
  if (!listed) o_.scenarios.insert(o_.scenarios.begin(), {fs::path(o_.scenario).stem().string(), o_.scenario});
  snapshot_data d;
  d.arena = arena_of(first);
  d.loading = true, d.running = false;  // until the run thread's first picture
  for (auto& e : o_.scenarios)
    if (e.path == o_.scenario) d.scenario = e.name;
  d.rules = status_;
  d.seed = o_.seed.value_or(first.seed);
  d.speed = speed_;
  latest_ = std::make_shared<const snapshot>(std::move(d));
}

session::~session() { stop(); }

void session::start() {
  if (thread_.joinable()) return;
  thread_ = std::thread([this] { thread_main(); });
}

void session::stop() {
  {
    std::lock_guard lock(m_);
    quit_ = true;
    end_run_ = true;
  }
  wake_.notify_all();
  published_.notify_all();
  if (thread_.joinable()) thread_.join();
}

std::shared_ptr<const compiled_rules> session::rules() const {
  std::lock_guard lock(m_);
  return rules_;
}

std::shared_ptr<const snapshot> session::latest() const {
  std::lock_guard lock(m_);
  return latest_;
}

std::shared_ptr<const snapshot> session::wait_newer(std::uint64_t seq, std::chrono::milliseconds timeout) const {
  std::unique_lock lock(m_);
  published_.wait_for(lock, timeout, [&] { return quit_.load() || latest_->data().seq > seq; });
  return latest_;
}

void session::publish(snapshot_data d) {
  {
    std::lock_guard lock(m_);
    publish_locked(std::move(d));
  }
  published_.notify_all();
}

void session::publish_locked(snapshot_data d) {
  if (d.run < run_) return;  // a picture of a run that a restart has ended
  d.seq = ++seq_;
  d.speed = speed_;
  d.waiting_for_page = o_.wait_for_page && !page_seen_;
  d.running = !paused_ && !d.finished && !d.loading && !d.waiting_for_page;
  d.rules = status_;
  latest_ = std::make_shared<const snapshot>(std::move(d));
}

bool session::poll_rules(bool force) {
  auto now = clock::now();
  if (!force && now - last_poll_ < std::chrono::duration<double>(o_.reload_poll_s)) return false;
  last_poll_ = now;
  auto save = watch_->poll(now);
  if (!save) return false;
  const std::string text = save->text.value_or("");
  auto out = compile_save(o_.rules_file, *save);  // the bytes read once: checked and run
  auto status = make_status(o_.rules_file, out, text);
  status->gone = save->gone;
  std::shared_ptr<const compiled_rules> next;
  if (out.rules) {
    status->lint = lint_summary(out.rules->model);
    next = std::make_shared<const compiled_rules>(std::move(*out.rules));
  }
  snapshot_data again;
  {
    std::lock_guard lock(m_);
    status->version = status_->version + (next ? 1 : 0);
    if (!next) status->lint = status_->lint;  // the rules in use did not change
    status_ = status;
    if (next) rules_ = pending_ = next;
    again = latest_->data();
  }
  if (o_.log)
    o_.log(next         ? fmt::format("reloaded {} (rules version {})", o_.rules_file, status->version)
           : save->gone ? fmt::format("{} is gone; the previous rules keep running until it is back", o_.rules_file)
                        : fmt::format("{} has errors; the previous rules keep running\n{}", o_.rules_file,
                                      status->diagnostics_text));
  ++rules_events_;
  publish(std::move(again));  // the same moment, with the new rules status
  return true;
}

std::shared_ptr<const snapshot> session::wait_for(std::uint64_t, const std::function<bool(const snapshot&)>& done) {
  std::unique_lock lock(m_);
  // Bounded: a run thread that cannot get there (the time limit) answers what there is.
  published_.wait_for(lock, std::chrono::seconds(10), [&] { return quit_.load() || done(*latest_); });
  return latest_;
}

void session::page_seen() {
  {
    std::lock_guard lock(m_);
    if (page_seen_) return;
    page_seen_ = true;
    publish_locked(latest_->data());  // the same moment, no longer waiting
  }
  wake_.notify_all();
  published_.notify_all();
}

control_result session::control(const nlohmann::json& body) {
  page_seen();  // a script that controls the run is its page
  control_result r;
  if (!body.is_object() || !body.contains("command") || !body["command"].is_string()) {
    r.status = 400;
    r.error = "the body must be a JSON object with a \"command\" string";
    return r;
  }
  std::string cmd = body["command"];
  const nlohmann::json value = body.contains("value") ? body["value"] : nlohmann::json();
  std::uint64_t seq0;
  long cycle0, run0;
  bool was_paused;
  {
    std::lock_guard lock(m_);
    seq0 = latest_->data().seq;
    cycle0 = latest_->data().cycle;
    run0 = run_;
    was_paused = paused_;
    if (cmd == "pause") {
      paused_ = true;
    } else if (cmd == "resume") {
      paused_ = false;
    } else if (cmd == "step") {
      if (!paused_) paused_ = true;
      else ++steps_;
    } else if (cmd == "speed") {
      if (!value.is_number() || !speed_allowed(value.get<double>())) {
        r.status = 400;
        r.error = fmt::format("speed: \"value\" must be {}, got {}", speed_range_text(), value.dump());
        return r;
      }
      speed_ = value.get<double>();
      speed_changed_ = true;
    } else if (cmd == "restart") {
      std::string name = latest_->data().scenario;
      std::uint64_t seed = latest_->data().seed;
      if (!value.is_null() && !value.is_object()) {
        r.status = 400;
        r.error = "restart: \"value\" must be an object {\"seed\": N, \"scenario\": \"NAME\"}";
        return r;
      }
      if (value.is_object() && value.contains("seed")) {
        if (!value["seed"].is_number_unsigned()) {
          r.status = 400;
          r.error = "restart: \"seed\" must be a whole number >= 0";
          return r;
        }
        seed = value["seed"].get<std::uint64_t>();
      }
      if (value.is_object() && value.contains("scenario")) {
        if (!value["scenario"].is_string()) {
          r.status = 400;
          r.error = "restart: \"scenario\" must be a name from /api/scenarios";
          return r;
        }
        name = value["scenario"];
        bool known = false;
        for (auto& e : o_.scenarios) known |= e.name == name;
        if (!known) {
          r.status = 400;
          r.error = fmt::format("restart: no scenario '{}' (GET /api/scenarios lists them)", name);
          return r;
        }
      }
      restart_ = std::make_pair(name, seed);
      end_run_ = true;
      paused_ = false;  // a restart runs: the person asked for a new run, not a paused one
      // Answered at once: the run thread ends the present run and builds the new world (a
      // swarm's takes seconds); until its first picture the page shows this one, loading.
      const auto& now = latest_->data();
      snapshot_data d;  // not a copy of the present one: a swarm's robots are MBs
      d.run = ++run_;
      d.scenario = name, d.seed = seed, d.loading = true;
      d.arena = now.arena, d.situations = now.situations, d.sets = now.sets;
      publish_locked(std::move(d));
      r.state = latest_;
    } else {
      r.status = 400;
      r.error = fmt::format("unknown command '{}': pause, resume, step, speed or restart", cmd);
      return r;
    }
  }
  wake_.notify_all();
  if (cmd == "restart") {  // answered with the loading picture; no cycle to wait for
    published_.notify_all();
    return r;
  }
  if (cmd == "speed" || cmd == "resume") publish(latest()->data());  // the same moment, new controls
  if (cmd == "step" && was_paused)  // the next cycle's picture (or the end, or a restart)
    r.state = wait_for(seq0, [&](const snapshot& s) {
      return s.data().cycle > cycle0 || s.data().finished || s.data().run != run0 || s.data().loading;
    });
  else if (cmd == "step" || cmd == "pause")  // running: it pauses first
    r.state = wait_for(seq0, [&](const snapshot& s) { return !s.data().running; });
  else
    r.state = wait_for(seq0, [&](const snapshot& s) { return s.data().seq > seq0; });
  return r;
}

void session::thread_main() {
  std::string name = o_.scenarios.front().name, path = o_.scenarios.front().path;
  std::uint64_t seed = latest_->data().seed;
  long run = 0;
  for (auto& e : o_.scenarios)
    if (e.path == o_.scenario) name = e.name, path = e.path;
  while (!quit_) {
    run_once(path, name, seed, run);
    // The world is gone: give its memory back (a swarm's is hundreds of MB, which the
    // allocator would otherwise keep for the process's life).
    ::malloc_trim(0);
    // The run is over (time limit) or a restart was asked for: wait for one.
    std::unique_lock lock(m_);
    while (!quit_ && !restart_) {
      wake_.wait_for(lock, std::chrono::milliseconds(100));
      lock.unlock();
      poll_rules(false);
      lock.lock();
    }
    if (quit_) break;
    std::tie(name, seed) = *restart_;
    for (auto& e : o_.scenarios)
      if (e.name == name) path = e.path;
    restart_.reset();
    end_run_ = false;
    run = run_;  // the restart's number (control() counted it)
  }
}

void session::run_once(const std::string& path, const std::string& name, std::uint64_t seed, long run) {
  // A run that cannot start or go on: logged, and the page told (no longer loading).
  auto failed = [&](const std::string& why) {
    if (o_.log) o_.log(why);
    snapshot_data d = latest()->data();
    if (d.run != run) return;
    d.loading = false, d.finished = true, d.error = why;
    publish(std::move(d));
  };
  sim::scenario scen;
  if (!stat_signature(path).regular) {  // a FIFO put in its place would block the run thread
    failed(fmt::format("{}: not a regular file; the run is not started", path));
    return;
  }
  try {
    scen = sim::load_scenario(path);
    sim::apply_physics_overrides(scen, o_.physics);
  } catch (const std::exception& e) {
    failed(e.what());
    return;
  }
  snapshot_data base;
  base.run = run;
  base.scenario = name;
  base.seed = seed;
  base.arena = arena_of(scen);
  std::vector<robot_view> views;
  std::vector<double> arrived_s;  // per box, when it first reached the goal, s (-1 not yet)
  std::shared_ptr<const compiled_rules> rules;
  {
    std::lock_guard lock(m_);
    rules = rules_;
    pending_.reset();
  }
  auto names_of = [&](snapshot_data& d, const compiled_rules& r) {
    d.situations.clear(), d.sets.clear();
    for (auto& s : r.model.situations) d.situations.push_back(s.name);
    for (auto& s : r.model.sets) d.sets.push_back(s.name);
  };
  names_of(base, *rules);

  const double cycle_s = scen.physics.robot.control_cycle_s;
  const auto publish_every = std::chrono::duration_cast<clock::duration>(std::chrono::duration<double>(1.0 / o_.publish_hz));
  auto next_publish = clock::now();
  bool capture = false;
  long cycle = 0, captured_cycle = 0;
  double t_now = 0;
  auto wall_anchor = clock::now();
  double sim_anchor = 0;
  double speed_in_force = -1;

  sim::run_options ro;
  ro.time_limit_s = scen.time_limit_s;
  ro.stop_at_success = false;  // keep going: the page shows what the robots do next
  ro.stop = &end_run_;
  ro.watch_lines = true;  // the page marks lines of robots while they hold
  std::optional<clock::time_point> trim_at;  // when to give freed memory back once more
  ro.on_start = [&](const sim::world& w) {  // the picture at time 0 (and the end of loading)
    snapshot_data d = base;
    fill_world(d, w, views, arrived_s);
    publish(std::move(d));
    // The last run's pictures, which request threads may have held until now, are gone too;
    // and once more a little later, for what they freed after that.
    ::malloc_trim(0);
    trim_at = clock::now() + std::chrono::seconds(2);
  };
  std::vector<sim::line_chain> lines_now;  // the counted lines of the last captured boundary
  ro.on_lines = [&](const std::vector<sim::line_chain>& now) {
    if (capture) lines_now = now;
  };
  // At every boundary: rules, controls, pacing. The only place the run thread ever waits.
  ro.reload = [&]() -> std::shared_ptr<const compiled_rules> {
    poll_rules(false);
    if (trim_at && clock::now() >= *trim_at) {
      ::malloc_trim(0);
      trim_at.reset();
    }
    std::unique_lock lock(m_);
    for (;;) {
      if (end_run_) break;
      if (o_.wait_for_page && !page_seen_) {  // at 0 s until someone looks
        wake_.wait_for(lock, std::chrono::milliseconds(100));
        lock.unlock();
        poll_rules(false);
        lock.lock();
        speed_in_force = -1;  // the pacing starts when the run does
        continue;
      }
      if (paused_) {
        if (captured_cycle != cycle) break;  // let one captured cycle run, so the picture is now
        if (latest_->data().running && latest_->data().cycle == cycle) {
          auto d = latest_->data();  // the picture is this moment's: say it is paused
          lock.unlock();
          publish(std::move(d));
          lock.lock();
          continue;
        }
        if (steps_ > 0) {
          --steps_;
          break;
        }
        wake_.wait_for(lock, std::chrono::milliseconds(100));
        lock.unlock();
        poll_rules(false);
        lock.lock();
        speed_in_force = -1;  // re-anchor the pacing after a pause
        continue;
      }
      if (speed_ != speed_in_force || speed_changed_) {
        speed_in_force = speed_, speed_changed_ = false;
        wall_anchor = clock::now(), sim_anchor = t_now;
      }
      if (speed_ <= 0) break;
      auto target = wall_anchor + std::chrono::duration_cast<clock::duration>(
                                      std::chrono::duration<double>((t_now - sim_anchor) / speed_));
      auto now = clock::now();
      if (now >= target) {
        if (now - target > std::chrono::milliseconds(500)) wall_anchor = now, sim_anchor = t_now;  // too slow: no catching up
        break;
      }
      wake_.wait_until(lock, target);
    }
    auto now = clock::now();
    capture = paused_ || now >= next_publish || t_now + 1.5 * cycle_s >= scen.time_limit_s;
    if (capture) next_publish = now + publish_every;
    return std::exchange(pending_, nullptr);
  };
  ro.on_cycle = [&](const sim::cycle_view& v) {
    if (!capture) return;
    if (views.size() <= v.robot) views.resize(v.robot + 1);
    auto& r = views[v.robot];
    r.decided = true;
    r.decided_s = v.record.time_s;
    r.situation = v.record.situation;
    r.behavior = v.record.behavior;
    r.action = v.record.action;
    r.pause = v.record.pause;
    r.states = v.record.states;
    r.proximity = v.frame.proximity;
    r.light = v.frame.light;
    r.recognizer = v.ctl.situation_recognizer().state();
    r.command_mm_s = {v.record.command.left_mm_s, v.record.command.right_mm_s};
    r.rules = v.ctl.rules_ptr();
    r.sensors = v.ctl.body().sensors;
    r.object_threshold = v.ctl.params().object_threshold;
    r.presence_threshold = v.ctl.params().presence_threshold;
    r.light_dark = v.ctl.body().light_dark_reading;
    r.reading_max = v.ctl.body().ir_reading_max;
  };
  ro.on_step = [&](sim::world& w) {
    ++cycle;
    total_cycles_.fetch_add(1, std::memory_order_relaxed);
    t_now = w.time_s();
    if (arrived_s.size() < w.box_count()) arrived_s.resize(w.box_count(), -1);
    for (std::size_t j = 0; j < w.box_count(); ++j)  // every cycle: the arrival is to the cycle
      if (arrived_s[j] < 0 && w.box_present(j) && w.box_at_goal(j)) arrived_s[j] = t_now;
    if (!capture) return;
    captured_cycle = cycle;
    snapshot_data d = base;
    d.cycle = cycle;
    d.time_s = t_now;
    if (!views.empty() && views.front().rules) names_of(d, *views.front().rules);
    fill_world(d, w, views, arrived_s);
    for (const auto& c : lines_now) {
      line_view l{w.box_name(c.box), {}};
      for (std::size_t r : c.robots) l.robots.push_back(w.robot_name(r));
      d.lines.push_back(std::move(l));
    }
    publish(std::move(d));
  };
  ro.after_step = [&](double) { return !end_run_.load(std::memory_order_relaxed); };
  try {
    sim::run_scenario(rules, scen, seed, ro);
  } catch (const std::exception& e) {
    failed(fmt::format("the run stopped: {}", e.what()));
    return;
  }
  if (!end_run_) {  // the time limit: the last picture, finished
    snapshot_data d = latest()->data();
    d.finished = true;
    if (d.run == run) publish(std::move(d));
  }
}

}  // namespace sbs::studio
