// Simulator speed: simulated seconds per wall second on one core, for the paper's arena with
// 4 Kheperas (sim/scenarios/s3.toml) and for 400 (swarm-400.toml), at 10 Hz sensing/control.
// Each robot runs a small reactive wander (read all sensors, turn from what the front sees,
// drift toward the light), so sensors, servos and contacts all cost what they cost in a run.
// Prints the median of several runs and the split physics / sensors.
//
//   bench_sim_bench [--seconds S] [--repeats N] [--hashes] [SCENARIO.toml ...]
// --hashes also prints each seed's final world::state_hash(), to check that a change kept the
// trajectories bit for bit.
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <cstdlib>
#include <string>
#include <vector>

#include "sim/world.hpp"

using namespace sbs::sim;
using clock_type = std::chrono::steady_clock;

namespace {

struct figures {
  double ratio;         ///< simulated s / wall s
  double cpu_ratio;     ///< simulated s / CPU s of this process (what an idle core would give)
  double sensor_share;  ///< share of wall time in read_sensors
  std::uint64_t hash;   ///< world::state_hash() at the end (same build, same seed: same hash)
};

double cpu_now() {
  timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

figures run(const scenario& s, double seconds, std::uint64_t seed) {
  world w(s, seed);
  double sensor_s = 0;
  std::uint64_t sink = 0;
  const auto t0 = clock_type::now();
  const double c0 = cpu_now();
  const int cycles = static_cast<int>(seconds / w.cycle_s());
  std::vector<sbs::sensor_frame> frames;  // reused: the bench's own allocations stay out of the figure
  for (int c = 0; c < cycles; ++c) {
    const auto a = clock_type::now();
    frames.clear();
    for (std::size_t i = 0; i < w.robot_count(); ++i) frames.push_back(w.robot(i).read_sensors());
    sensor_s += std::chrono::duration<double>(clock_type::now() - a).count();
    for (std::size_t i = 0; i < w.robot_count(); ++i) {
      const auto& f = frames[i];
      sink += static_cast<std::uint64_t>(f.proximity[2] + f.light[2]);
      const int left = f.proximity[0] + f.proximity[1] + f.proximity[2];
      const int right = f.proximity[3] + f.proximity[4] + f.proximity[5];
      if (left + right > 600)
        w.robot(i).set_wheel_speeds(left > right ? 80 : -80, left > right ? -80 : 80);
      else  // toward the brighter side (lower reading)
        w.robot(i).set_wheel_speeds(f.light[0] < f.light[5] ? 100 : 130, f.light[0] < f.light[5] ? 130 : 100);
    }
    w.step();
  }
  const double wall = std::chrono::duration<double>(clock_type::now() - t0).count();
  const double cpu = cpu_now() - c0;
  if (sink == 42) fmt::print("");  // keep the reads
  return {w.time_s() / wall, w.time_s() / cpu, sensor_s / wall, w.state_hash()};
}

}  // namespace

int main(int argc, char** argv) {
  double seconds = 0;
  int repeats = 5;
  bool hashes = false;
  std::vector<std::string> files;
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    if (a == "--seconds" && i + 1 < argc)
      seconds = std::atof(argv[++i]);
    else if (a == "--repeats" && i + 1 < argc)
      repeats = std::max(1, std::atoi(argv[++i]));
    else if (a == "--hashes")
      hashes = true;
    else
      files.push_back(a);
  }
  if (files.empty()) {
    // The scenarios beside this source file (bench/../sim/scenarios).
    std::string dir = __FILE__;
    dir = dir.substr(0, dir.find_last_of('/')) + "/../sim/scenarios";
    files = {dir + "/s3.toml", dir + "/swarm-400.toml"};
  }
  fmt::print("{:<16} {:>7} {:>9} {:>14} {:>13} {:>9}\n", "scenario", "robots", "sim s", "sim s/wall s",
             "sim s/CPU s", "sensors");
  for (auto& f : files) {
    scenario s;
    try {
      s = load_scenario(f);
    } catch (const scenario_error& e) {
      fmt::print(stderr, "{}\n", e.what());
      return 2;
    }
    // Long enough to be measurable, short enough to keep a run quick.
    const double secs = seconds > 0 ? seconds : (s.robots.size() > 50 ? 60 : 3600);
    std::vector<figures> fs;
    for (int r = 0; r < repeats; ++r) fs.push_back(run(s, secs, 1 + static_cast<std::uint64_t>(r)));
    if (hashes)  // in seed order: compare builds to see whether trajectories changed
      for (int r = 0; r < repeats; ++r) fmt::print("{} seed {} hash {:016x}\n", s.name, r + 1, fs[static_cast<std::size_t>(r)].hash);
    std::sort(fs.begin(), fs.end(), [](auto& a, auto& b) { return a.ratio < b.ratio; });
    const auto& med = fs[fs.size() / 2];
    std::vector<double> cpu;
    for (auto& x : fs) cpu.push_back(x.cpu_ratio);
    std::sort(cpu.begin(), cpu.end());
    fmt::print("{:<16} {:>7} {:>9.0f} {:>13.1f}x {:>12.1f}x {:>8.0f}%   (median of {}, wall range {:.1f}-{:.1f})\n",
               s.name, s.robots.size(), secs, med.ratio, cpu[cpu.size() / 2], 100 * med.sensor_share, fs.size(),
               fs.front().ratio, fs.back().ratio);
  }
  return 0;
}
