// Simulator speed, as users get it: the shipped rule files (rules/*.sbs) run by
// sim::run_scenario (what `sbs run` and `sbs experiment` call) on the shipped scenarios, s3.toml
// (the paper's table, 4 Kheperas and a heavy box, 3600 simulated s) and swarm-400.toml (400
// Kheperas on an 11 m x 9 m table, 120 s); then, as a second line, a synthetic wander (every
// robot reads all its sensors every cycle, turns from what its front sees and drifts toward the
// light) on the same worlds; then Enki (Debian's libenki, its Khepera model) on the same arenas
// with the same wander, so that the sbs / Enki ratio comes from one run on one machine.
// Prints simulated seconds per wall second and per CPU second of this process (median of N
// seeds). --curve adds the scaling curve: robot-seconds simulated per CPU second and per wall
// second at n = 4, 40, 400, 4000, 10000, 100000 robots at swarm-400's density, for the wander,
// Enki's wander and the paper's rules (seed 1, one run a point); --curve-svg FILE also draws it
// (view/scaling_svg.hpp). Each point stops at --point-budget CPU s (60); a size whose one
// cycle would take longer, going by the line's smaller sizes, is not run and is marked so.
//
//   bench_sim_bench [--seconds S] [--repeats N] [--threads N] [--hashes] [--box2d] [--curve]
//                   [--curve-svg FILE] [--point-budget S] [--no-enki]
//                   [--only rules|wander|enki|curve] [SCENARIO.toml ...]
// --seconds overrides every line's simulated time (the curve's too); --threads is
// run_options::threads (sensor threads; the same hashes for any count); --hashes prints each
// seed's final world::state_hash(), to check that a change kept the trajectories bit for bit.
// --box2d times each b2World::Step of the rules' runs (sim/box2d_step_timer.hpp) and prints
// its share of the run's wall time and of its CPU time, and the share of the robot-cycles moved
// outside the solver (physics.robots_outside_solver). --only curve runs the curve alone.
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "bench/number_arg.hpp"
#include "cli/build_commit.hpp"
#include "lang/compile.hpp"
#include "sim/rng.hpp"
#include "sim/box2d_step_timer.hpp"
#include "sim/runner.hpp"
#include "sim/world.hpp"
#include "view/scaling_svg.hpp"

#if SBS_HAVE_ENKI
#include <enki/PhysicalEngine.h>
#include <enki/robots/khepera/Khepera.h>
#endif

using namespace sbs::sim;
using clock_type = std::chrono::steady_clock;

namespace {

struct figures {
  double sim_s = 0;     ///< simulated time
  double wall_s = 0;    ///< wall time of the run
  double cpu_s = 0;     ///< CPU time of this process during the run (all threads)
  std::uint64_t hash = 0;
  double box2d_s = -1;      ///< wall time inside b2World::Step (--box2d), else -1
  double box2d_cpu_s = -1;  ///< CPU time of the process inside b2World::Step (--box2d), else -1
  double free_share = -1;   ///< share of the robot-cycles moved outside Box2D's solver (--box2d)
  double ratio() const { return sim_s / wall_s; }
  double cpu_ratio() const { return sim_s / cpu_s; }
};

double cpu_now() {
  timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

/// Times `body` (which returns the simulated time and the final hash).
figures timed(const std::function<std::pair<double, std::uint64_t>()>& body) {
  const auto t0 = clock_type::now();
  const double c0 = cpu_now();
  auto [sim, hash] = body();
  figures f;
  f.sim_s = sim;
  f.wall_s = std::chrono::duration<double>(clock_type::now() - t0).count();
  f.cpu_s = cpu_now() - c0;
  f.hash = hash;
  return f;
}

/// Whether a run that started at CPU time `c0` and has done `cycles` cycles would pass
/// `budget_s` of CPU with one more like them (0: no budget; the first cycle always runs).
bool over_budget(double c0, double budget_s, long cycles) {
  if (budget_s <= 0 || cycles == 0) return false;
  const double used = cpu_now() - c0;
  return used + used / static_cast<double>(cycles) > budget_s;
}

/// The shipped rules on a scenario, as `sbs run` runs them (also after success, so every seed
/// simulates the same time), ending after the cycle that used `budget_s` of CPU (0: none).
figures run_rules(const std::shared_ptr<const sbs::compiled_rules>& rules, const scenario& s, double seconds,
                  std::uint64_t seed, int threads, bool time_box2d = false, double budget_s = 0) {
  std::uint64_t hash = 0;
  std::size_t free_cycles = 0, robot_cycles = 0;
  std::optional<sbs::sim::box2d_step_timer> box2d;
  if (time_box2d) box2d.emplace();
  const double c0 = cpu_now();
  figures f = timed([&] {
    run_options o;
    o.time_limit_s = seconds;
    o.stop_at_success = false;
    o.threads = threads;
    o.on_step = [&](world& w) {
      hash = w.state_hash();
      free_cycles = w.free_robot_cycles(), robot_cycles += w.robot_count();
    };
    long cycles = 0;
    if (budget_s > 0) o.after_step = [&](double) { return !over_budget(c0, budget_s, ++cycles); };
    auto r = run_scenario(rules, s, seed, o);
    return std::pair{r.end_s, hash};
  });
  if (box2d) {
    f.box2d_s = box2d->seconds(), f.box2d_cpu_s = box2d->cpu_seconds();
    f.free_share = robot_cycles > 0 ? static_cast<double>(free_cycles) / static_cast<double>(robot_cycles) : 0;
  }
  return f;
}

/// The synthetic wander, on the sbs world alone (no runtime), ending after the cycle that
/// used `budget_s` of CPU (0: none).
figures run_wander(const scenario& s, double seconds, std::uint64_t seed, double budget_s = 0) {
  world w(s, seed);
  std::uint64_t sink = 0;
  const int cycles = static_cast<int>(std::lround(seconds / w.cycle_s()));
  std::vector<sbs::sensor_frame> frames;  // reused: the bench's own allocations stay out of the figure
  const double c0 = cpu_now();
  figures f = timed([&] {
    for (int c = 0; c < cycles && !over_budget(c0, budget_s, c); ++c) {
      frames.clear();
      for (std::size_t i = 0; i < w.robot_count(); ++i) frames.push_back(w.robot(i).read_sensors());
      for (std::size_t i = 0; i < w.robot_count(); ++i) {
        const auto& fr = frames[i];
        sink += static_cast<std::uint64_t>(fr.proximity[2] + fr.light[2]);
        const int left = fr.proximity[0] + fr.proximity[1] + fr.proximity[2];
        const int right = fr.proximity[3] + fr.proximity[4] + fr.proximity[5];
        if (left + right > 600)
          w.robot(i).set_wheel_speeds(left > right ? 80 : -80, left > right ? -80 : 80);
        else  // toward the brighter side (lower reading)
          w.robot(i).set_wheel_speeds(fr.light[0] < fr.light[5] ? 100 : 130, fr.light[0] < fr.light[5] ? 130 : 100);
      }
      w.step();
    }
    return std::pair{w.time_s(), w.state_hash()};
  });
  if (sink == 42) fmt::print("");  // keep the reads
  return f;
}

#if SBS_HAVE_ENKI
/// The same arena in Enki (cm): square walls, the scenario's robots as Enki Kheperas and its
/// boxes as rectangles of their size and mass, random poses with the same clearances (drawn by
/// our generator: Enki has no placement), and the same wander at the same 100 ms cycle. Enki
/// has no light sensor: the wander's drift toward the light uses the lamp's bearing from the
/// robot's pose. Enki's IR response peaks near 3731 (Khepera.cpp); scaled to 0..1023 for the
/// same threshold. physicsOversampling = the Box2D steps sbs takes a cycle (control_cycle_s /
/// step_s), so both engines step contacts equally often.
figures run_enki(const scenario& s, double seconds, std::uint64_t seed, unsigned oversampling, double budget_s = 0) {
  const double W = s.arena.width_mm / 10, H = s.arena.height_mm / 10;
  Enki::World world(W, H);
  world.setRandomSeed(static_cast<unsigned long>(seed));
  rng place(seed ^ 0x656e6b69ULL);
  struct placed { double x, y, r; };
  std::vector<placed> taken;
  const double clear = s.placement.clearance_mm / 10, wall = s.placement.wall_clearance_mm / 10;
  auto spot = [&](double r) {
    for (int a = 0; a < 100000; ++a) {
      const double x = place.uniform(wall + r, W - wall - r), y = place.uniform(wall + r, H - wall - r);
      bool ok = true;
      for (auto& t : taken)
        if ((t.x - x) * (t.x - x) + (t.y - y) * (t.y - y) < (t.r + r + clear) * (t.r + r + clear)) { ok = false; break; }
      if (ok) { taken.push_back({x, y, r}); return std::pair{x, y}; }
    }
    return std::pair{W / 2, H / 2};
  };
  const auto& p = s.physics;
  for (auto& b : s.boxes) {
    const bool heavy = b.kind == box_kind::heavy;
    const double sx = (heavy ? p.heavy_box_size_x_mm : p.light_box_size_x_mm) / 10;
    const double sy = (heavy ? p.heavy_box_size_y_mm : p.light_box_size_y_mm) / 10;
    auto* o = new Enki::PhysicalObject;
    o->setRectangular(sx, sy, 5, (heavy ? p.heavy_box_mass_g : p.light_box_mass_g) / 1000);
    auto [x, y] = spot(0.5 * std::hypot(sx, sy));
    o->pos = Enki::Point(x, y);
    world.addObject(o);
  }
  std::vector<Enki::Khepera*> robots;
  for (std::size_t i = 0; i < s.robots.size(); ++i) {
    auto* k = new Enki::Khepera;
    auto [x, y] = spot(p.robot.body_radius_mm() / 10);
    k->pos = Enki::Point(x, y);
    k->angle = place.uniform(-M_PI, M_PI);
    world.addObject(k);
    robots.push_back(k);
  }
  const double lx = s.lamp.x_mm / 10, ly = s.lamp.y_mm / 10;
  const int cycles = static_cast<int>(std::lround(seconds / 0.1));
  double sink = 0;
  int done = 0;
  const double c0 = cpu_now();
  figures f = timed([&] {
    for (; done < cycles && !over_budget(c0, budget_s, done); ++done) {
      for (auto* k : robots) {
        const double ir[6] = {k->infraredSensor0.getValue(), k->infraredSensor1.getValue(),
                              k->infraredSensor2.getValue(), k->infraredSensor3.getValue(),
                              k->infraredSensor4.getValue(), k->infraredSensor5.getValue()};
        const double back = k->infraredSensor6.getValue() + k->infraredSensor7.getValue();
        sink += back;
        const double scale = 1023.0 / 3731;
        const double left = (ir[0] + ir[1] + ir[2]) * scale, right = (ir[3] + ir[4] + ir[5]) * scale;
        if (left + right > 600) {
          k->leftSpeed = left > right ? 8 : -8;
          k->rightSpeed = left > right ? -8 : 8;
        } else {  // toward the lamp: is it to the left of the heading?
          const double cross = std::cos(k->angle) * (ly - k->pos.y) - std::sin(k->angle) * (lx - k->pos.x);
          k->leftSpeed = cross > 0 ? 10 : 13;
          k->rightSpeed = cross > 0 ? 13 : 10;
        }
      }
      world.step(0.1, oversampling);
    }
    return std::pair{done * 0.1, static_cast<std::uint64_t>(sink)};
  });
  return f;
}
#endif

/// swarm-400 scaled to n robots at the same density: lengths times sqrt(n / 400), boxes n/10
/// light and n/20 heavy (swarm-10k.toml is this at n = 10000).
scenario at_density(const scenario& swarm400, int n) {
  scenario s = swarm400;
  const double f = std::sqrt(n / 400.0);
  s.name = fmt::format("density-{}", n);
  s.arena.width_mm *= f;
  s.arena.height_mm *= f;
  s.lamp.x_mm = s.arena.width_mm + (swarm400.lamp.x_mm - swarm400.arena.width_mm) * f;
  s.lamp.y_mm *= f;
  for (auto& d : s.physics.robot.light_curve.distance_mm) d *= f;
  s.placement.box_goal_clearance_mm *= f;
  s.robots.assign(static_cast<std::size_t>(n), robot_spec{});
  for (int i = 0; i < n; ++i) s.robots[static_cast<std::size_t>(i)].name = fmt::format("r{}", i + 1);
  s.boxes.clear();
  const int light = static_cast<int>(std::lround(n / 10.0)), heavy = static_cast<int>(std::lround(n / 20.0));
  for (int i = 0; i < light + heavy; ++i) {
    box_spec b;
    b.name = fmt::format("b{}", i + 1);
    b.kind = i < light ? box_kind::light : box_kind::heavy;
    s.boxes.push_back(b);
  }
  return s;
}

struct line_stats {
  double wall_med = 0, cpu_med = 0, lo = 0, hi = 0;
  double box2d_share = -1;      ///< median share of the wall time inside b2World::Step (--box2d)
  double box2d_cpu_share = -1;  ///< median share of the CPU time inside b2World::Step (--box2d)
  double free_share = -1;       ///< median share of the robot-cycles outside the solver (--box2d)
  double wall_s = 0, cpu_s = 0;  ///< median wall and CPU time of a run, s
  std::size_t n = 0;
};

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

line_stats stats(std::vector<figures> fs) {
  line_stats st;
  std::vector<double> wall, cpu;
  for (auto& f : fs) wall.push_back(f.ratio()), cpu.push_back(f.cpu_ratio());
  std::sort(wall.begin(), wall.end());
  std::sort(cpu.begin(), cpu.end());
  st.n = fs.size();
  st.wall_med = wall[wall.size() / 2];
  st.cpu_med = cpu[cpu.size() / 2];
  st.lo = wall.front();
  st.hi = wall.back();
  std::vector<double> wall_s, cpu_s, share, cpu_share, free;
  for (auto& f : fs) {
    wall_s.push_back(f.wall_s), cpu_s.push_back(f.cpu_s);
    share.push_back(f.box2d_s / f.wall_s), cpu_share.push_back(f.box2d_cpu_s / f.cpu_s);
    free.push_back(f.free_share);
  }
  st.wall_s = median(wall_s), st.cpu_s = median(cpu_s);
  if (fs.front().box2d_s >= 0)
    st.box2d_share = median(share), st.box2d_cpu_share = median(cpu_share), st.free_share = median(free);
  return st;
}

void print_line(const std::string& what, const std::string& scen, std::size_t robots, double secs, const line_stats& st) {
  fmt::print("{:<22} {:<12} {:>6} {:>7.0f} {:>12.1f}x {:>11.1f}x   (median of {}, wall {:.1f}-{:.1f})\n", what, scen,
             robots, secs, st.wall_med, st.cpu_med, st.n, st.lo, st.hi);
  if (st.box2d_share >= 0)
    fmt::print("{:<22} {:<12} in Box2D's b2World::Step: {:.0f}% of the wall time ({:.3g} s of {:.3g} s a run), "
               "{:.0f}% of the CPU time ({:.3g} s of {:.3g} s; one cycle in {} sampled); "
               "robot-cycles outside the solver: {:.0f}%\n",
               "", scen, 100 * st.box2d_share, st.box2d_share * st.wall_s, st.wall_s, 100 * st.box2d_cpu_share,
               st.box2d_cpu_share * st.cpu_s, st.cpu_s, box2d_step_timer::cpu_stride, 100 * st.free_share);
}

std::shared_ptr<const sbs::compiled_rules> load_rules(const std::string& path) {
  auto out = sbs::compile_file(path);
  if (!out.rules) {
    fmt::print(stderr, "bench_sim_bench: {} does not compile\n", path);
    std::exit(2);
  }
  return std::make_shared<const sbs::compiled_rules>(std::move(*out.rules));
}

/// `n` with thousands separators, for the curve's text.
std::string grouped(double n) {
  const std::string d = fmt::format("{:.0f}", n);
  std::string out;
  for (std::size_t i = 0; i < d.size(); ++i) {
    if (i > 0 && (d.size() - i) % 3 == 0) out += ',';
    out += d[i];
  }
  return out;
}

/// One line of the scaling curve: how to run it at a size, and what each size gave.
struct curve_line {
  std::string name;  ///< the legend's and the table's name
  std::function<figures(const scenario&, double seconds, double budget_s)> run;
  struct point {
    int robots = 0;
    double target_s = 0;  ///< the simulated time asked for
    std::optional<figures> f;
    std::string missing;  ///< why not run
  };
  std::vector<point> points;
};

/// Whether one cycle at `n` robots would take over `budget_s` of CPU, going by the line's
/// measured sizes: the last one's CPU per cycle grown by the power of n between the last two
/// (at least 1, and 2 when only one size is measured); the reason when it would, else "".
/// (A run stops before the cycle that would pass its budget, so each point's CPU stays near
/// the budget and the whole curve bounded.)
std::string too_slow(const curve_line& l, int n, double cycle_s, double budget_s) {
  std::vector<const curve_line::point*> done;
  for (auto& p : l.points)
    if (p.f && p.f->sim_s > 0) done.push_back(&p);
  if (done.empty()) return "";
  auto per_cycle = [&](const curve_line::point* p) { return p->f->cpu_s / (p->f->sim_s / cycle_s); };
  const auto* last = done.back();
  double power = 2;
  std::string grown = "n^2";
  if (done.size() >= 2) {
    const auto* before = done[done.size() - 2];
    power = std::max(1.0, std::log(per_cycle(last) / per_cycle(before)) / std::log(double(last->robots) / before->robots));
    grown = fmt::format("n^{:.2f}, its growth from {}", power, grouped(before->robots));
  }
  const double predicted = per_cycle(last) * std::pow(double(n) / last->robots, power);
  if (predicted <= budget_s) return "";
  return fmt::format("a {:g} ms cycle took {:.3g} s of CPU at {} robots; at {}, about {} s here, over a point's {:g} s budget",
                     1000 * cycle_s, per_cycle(last), grouped(last->robots), grown, grouped(predicted), budget_s);
}

/// The scaling curve: each size in turn, each line at it (so that the lines see the machine
/// alike), printed as it goes; drawn into `svg_path` unless empty. Returns the exit code.
int run_curve(std::vector<curve_line>& lines, const std::vector<std::pair<int, scenario>>& sizes, double seconds, double budget_s,
              int threads, const std::string& command, const std::string& svg_path) {
  // 100,000 robot-seconds a point (1 to 3 s of CPU for sbs up to 10,000 robots: a load that
  // moves by the minute averages out), at least 1 s (10 cycles).
  auto target = [&](int n) { return seconds > 0 ? seconds : std::max(1.0, 100000.0 / n); };
  fmt::print("\nscaling: robot-seconds simulated per CPU second and per wall second (swarm-400's density, seed 1, one run a point, "
             "{} thread(s) for the rules, a point stops after {:g} s of CPU)\n",
             threads, budget_s);
  fmt::print("{:<30} {:>7} {:>8} {:>8} {:>8} {:>14} {:>15}\n", "line", "robots", "sim s", "CPU s", "wall s", "robot-s/CPU s",
             "robot-s/wall s");
  for (const auto& [n, s] : sizes)
    for (auto& l : lines) {
      curve_line::point p;
      p.robots = n;
      p.target_s = target(n);
      p.missing = too_slow(l, n, s.physics.robot.control_cycle_s, budget_s);
      if (p.missing.empty()) p.f = l.run(s, p.target_s, budget_s);
      if (p.f) {
        const auto& f = *p.f;
        fmt::print("{:<30} {:>7} {:>8g} {:>8.2f} {:>8.2f} {:>14.0f} {:>15.0f}{}\n", l.name, n, std::round(f.sim_s * 10) / 10, f.cpu_s, f.wall_s,
                   n * f.cpu_ratio(), n * f.ratio(),
                   f.sim_s < p.target_s - 1e-9 ? fmt::format("   (of {:g} s: the budget ran out)", p.target_s) : "");
      } else {
        fmt::print("{:<30} {:>7} not measured: {}\n", l.name, n, p.missing);
      }
      std::fflush(stdout);  // a row as it is measured: the curve takes minutes
      l.points.push_back(std::move(p));
    }
  if (svg_path.empty()) return 0;

  sbs::sim::scaling_figure fig;
  fig.title = "Simulator speed against the number of robots (robot-seconds simulated per CPU second)";
  fig.y_label = "robot-seconds simulated per CPU second";
  std::vector<std::string> cut;
  for (const auto& l : lines) {
    sbs::sim::scaling_series ser{l.name, {}};
    for (const auto& p : l.points) {
      ser.points.push_back({p.robots, p.f && p.f->sim_s > 0 ? p.robots * p.f->cpu_ratio() : -1.0, p.missing});
      if (p.f && p.f->sim_s < p.target_s - 1e-9) cut.push_back(fmt::format("{} {:.3g} s at {}", l.name, p.f->sim_s, grouped(p.robots)));
    }
    fig.series.push_back(std::move(ser));
  }
  std::string targets;
  for (const auto& [n, s] : sizes)
    targets += fmt::format("{}{} at {}", targets.empty() ? "" : ", ", target(n) >= 1000 ? grouped(target(n)) : fmt::format("{:g}", target(n)),
                           grouped(n));
  fig.caption = {
      fmt::format("Measured by {} (sbs commit {}).", command, sbs::build_commit),
      fmt::format("Simulated seconds per point: {};", targets),
      cut.empty() ? fmt::format("no point reached the {:g} s of CPU a point may take.", budget_s)
                  : fmt::format("a point stops after {:g} s of CPU: {}.", budget_s, fmt::join(cut, ", ")),
      "swarm-400's density (s3.toml at 4 robots), seed 1, one run a point; CPU time of the whole process, steadier than",
      fmt::format("wall time on a shared machine; the wander and Enki on one thread, the rules on {}.", threads),
  };
  std::ofstream out(svg_path);
  if (out) sbs::sim::write_scaling_svg(out, fig);
  out.close();
  if (!out) {
    fmt::print(stderr, "bench_sim_bench: --curve-svg: cannot write '{}'\n", svg_path);
    return 1;
  }
  fmt::print("wrote {}\n", svg_path);
  return 0;
}


}  // namespace

int main(int argc, char** argv) {
  double seconds = 0, point_budget_s = 60;
  int repeats = 3, threads = 1;
  bool hashes = false, curve = false, enki = true, time_box2d = false;
  std::string only, curve_svg;
  std::vector<std::string> files;
  std::string command = "bench_sim_bench";  // the curve's caption: as typed, the program's path left out
  for (int i = 1; i < argc; ++i) command += std::string(" ") + argv[i];
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    if (a == "--seconds")
      seconds = sbs::bench::number_arg("bench_sim_bench", i, argc, argv, 0.1, 1e7, false);
    else if (a == "--repeats")
      repeats = static_cast<int>(sbs::bench::number_arg("bench_sim_bench", i, argc, argv, 1, 1000, true));
    else if (a == "--threads")
      threads = static_cast<int>(sbs::bench::number_arg("bench_sim_bench", i, argc, argv, 1, 256, true));
    else if (a == "--point-budget")
      point_budget_s = sbs::bench::number_arg("bench_sim_bench", i, argc, argv, 1, 1e5, false);
    else if (a == "--box2d")
      time_box2d = true;
    else if (a == "--hashes")
      hashes = true;
    else if (a == "--curve")
      curve = true;
    else if (a == "--curve-svg") {
      if (i + 1 >= argc || argv[i + 1][0] == '\0') {
        fmt::print(stderr, "bench_sim_bench: --curve-svg needs a file\n");
        return 2;
      }
      curve_svg = argv[++i];
      curve = true;
    } else if (a == "--no-enki")
      enki = false;
    else if (a == "--only") {
      if (i + 1 >= argc) {
        fmt::print(stderr, "bench_sim_bench: --only needs one of rules, wander, enki, curve\n");
        return 2;
      }
      only = argv[++i];
      if (only != "rules" && only != "wander" && only != "enki" && only != "curve") {
        fmt::print(stderr, "bench_sim_bench: --only '{}': expected rules, wander, enki or curve\n", only);
        return 2;
      }
      if (only == "curve") curve = true;
    } else if (!a.empty() && a[0] == '-') {
      fmt::print(stderr, "bench_sim_bench: unknown option '{}'\n", a);
      return 2;
    } else
      files.push_back(a);
  }
  const std::string root = SBS_BENCH_SOURCE_DIR;  // the source tree (bench/CMakeLists.txt)
  if (files.empty()) files = {root + "/sim/scenarios/s3.toml", root + "/sim/scenarios/swarm-400.toml"};
  std::vector<scenario> scens;
  for (auto& f : files) {
    try {
      scens.push_back(load_scenario(f));
    } catch (const scenario_error& e) {
      fmt::print(stderr, "{}\n", e.what());
      return 2;
    }
  }
  // What users run: s3 for an hour, swarm-400 for two minutes (issue 19's command lines).
  auto secs_for = [&](const scenario& s) { return seconds > 0 ? seconds : (s.robots.size() > 50 ? 120.0 : 3600.0); };
  std::vector<std::string> rule_files;
  for (auto& e : std::filesystem::directory_iterator(root + "/rules"))
    if (e.path().extension() == ".sbs") rule_files.push_back(e.path().string());
  std::sort(rule_files.begin(), rule_files.end());
  const std::string scen_dir = root + "/sim/scenarios/";
  if (!curve_svg.empty()) {
    // Found before any work: a figure never replaces an input, and its directory exists.
    std::vector<std::string> inputs = files;
    inputs.insert(inputs.end(), rule_files.begin(), rule_files.end());
    for (const char* f : {"s3.toml", "swarm-400.toml", "swarm-10k.toml", "swarm-100k.toml"}) inputs.push_back(scen_dir + f);
    std::error_code ec;
    for (const auto& in : inputs)
      if (std::filesystem::equivalent(curve_svg, in, ec)) {
        fmt::print(stderr, "bench_sim_bench: --curve-svg '{}' is an input ({}): not overwritten\n", curve_svg, in);
        return 2;
      }
    const auto dir = std::filesystem::absolute(curve_svg).parent_path();
    if (!std::filesystem::is_directory(dir, ec)) {
      fmt::print(stderr, "bench_sim_bench: --curve-svg '{}': no directory '{}'\n", curve_svg, dir.string());
      return 2;
    }
  }

  if (only != "curve")
    fmt::print("{:<22} {:<12} {:>6} {:>7} {:>13} {:>12}\n", "what", "scenario", "robots", "sim s", "sim s/wall s",
               "sim s/CPU s");
  for (std::size_t k = 0; k < scens.size() && only != "curve"; ++k) {
    const auto& s = scens[k];
    const double secs = secs_for(s);
    if (only.empty() || only == "rules")
      for (auto& rf : rule_files) {
        auto rules = load_rules(rf);
        try {
          check_cycle(*rules, s);
        } catch (const cycle_mismatch&) {
          continue;
        }
        std::vector<figures> fs;
        for (int r = 0; r < repeats; ++r)
          fs.push_back(run_rules(rules, s, secs, 1 + static_cast<std::uint64_t>(r), threads, time_box2d));
        if (hashes)
          for (int r = 0; r < repeats; ++r)
            fmt::print("  {} {} seed {} hash {:016x}\n", std::filesystem::path(rf).filename().string(), s.name, r + 1,
                       fs[static_cast<std::size_t>(r)].hash);
        print_line(std::filesystem::path(rf).filename().string(), s.name, s.robots.size(), secs, stats(fs));
      }
    if (only.empty() || only == "wander" || only == "enki") {
      // The wander and Enki's take turns, seed by seed, so that each pair of runs sees the
      // machine in the same state (a shared core's speed moves by a third from minute to
      // minute); the ratio is the median of the pairs' ratios.
#if SBS_HAVE_ENKI
      const bool with_enki = enki && (only.empty() || only == "enki");
#else
      const bool with_enki = false;
#endif
      // Enki is slower per robot at 400: a shorter run gives the same ratio.
      const double esecs = seconds > 0 ? seconds : (s.robots.size() > 50 ? 30.0 : 600.0);
      std::vector<figures> fs, es;
      std::vector<double> pairs;
      for (int r = 0; r < repeats; ++r) {
        fs.push_back(run_wander(s, secs, 1 + static_cast<std::uint64_t>(r)));
#if SBS_HAVE_ENKI
        if (with_enki) {
          es.push_back(run_enki(s, esecs, 1 + static_cast<std::uint64_t>(r),
                                static_cast<unsigned>(s.physics.steps_per_cycle())));
          pairs.push_back(fs.back().cpu_ratio() / es.back().cpu_ratio());
        }
#endif
      }
      if (hashes)
        for (int r = 0; r < repeats; ++r)
          fmt::print("  wander {} seed {} hash {:016x}\n", s.name, r + 1, fs[static_cast<std::size_t>(r)].hash);
      const auto st = stats(fs);
      print_line("wander (synthetic)", s.name, s.robots.size(), secs, st);
      if (with_enki) {
        print_line("Enki wander", s.name, s.robots.size(), esecs, stats(es));
        std::sort(pairs.begin(), pairs.end());
        const double mid = pairs.size() % 2 ? pairs[pairs.size() / 2]
                                            : 0.5 * (pairs[pairs.size() / 2 - 1] + pairs[pairs.size() / 2]);
        fmt::print("{:<22} {:<12} sbs wander / Enki wander = {:.2f} (per CPU s; median of {} pairs run in turn, {:.2f}-{:.2f})\n",
                   "", s.name, mid, pairs.size(), pairs.front(), pairs.back());
      }
    }
#if !SBS_HAVE_ENKI
    if (enki && k == 0) fmt::print("(no Enki: libenki-dev was not found when this was built)\n");
#endif
  }

  if (curve) {
    // The paper's rules, the wander and Enki's at swarm-400's density; n = 4 is s3.toml itself
    // (the paper's table holds 4 robots at that density: 0.2475 m^2 each).
    auto rules = load_rules(root + "/rules/yamada-saito.sbs");
    const scenario swarm = load_scenario(scen_dir + "swarm-400.toml");
    std::vector<std::pair<int, scenario>> sizes;
    for (int n : {4, 40, 400, 4000, 10000, 100000})
      sizes.emplace_back(n, n == 4        ? load_scenario(scen_dir + "s3.toml")
                            : n == 10000  ? load_scenario(scen_dir + "swarm-10k.toml")
                            : n == 100000 ? load_scenario(scen_dir + "swarm-100k.toml")
                                          : at_density(swarm, n));
    std::vector<curve_line> lines;
    lines.push_back({"sbs, the wander", [](const scenario& s, double secs, double budget) { return run_wander(s, secs, 1, budget); }, {}});
#if SBS_HAVE_ENKI
    if (enki)
      lines.push_back({"Enki, the same wander",
                       [](const scenario& s, double secs, double budget) {
                         return run_enki(s, secs, 1, static_cast<unsigned>(s.physics.steps_per_cycle()), budget);
                       },
                       {}});
#endif
    lines.push_back({"sbs, rules/yamada-saito.sbs",
                     [&](const scenario& s, double secs, double budget) { return run_rules(rules, s, secs, 1, threads, false, budget); },
                     {}});
    return run_curve(lines, sizes, seconds, point_budget_s, threads, command, curve_svg);
  }
  return 0;
}
