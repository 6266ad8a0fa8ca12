#pragma once
// The options of `sbs run` (docs/commands.md), shared by the simulator path (cli/run.cpp) and the serial
// robot path (cli/run_robot.cpp, run_on_robot()).
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "sim/scenario.hpp"

namespace sbs::cli {

struct run_options {
  std::string rules_file;           ///< FILE: the .sbs rules
  // simulator
  std::string scenario;             ///< --scenario SCEN: a scenario TOML file
  std::optional<std::uint64_t> seed;  ///< --seed N; default: the scenario's seed
  double time_s = 0;                ///< --time SECONDS: run length; 0 = the scenario's limit
                                    ///< (on a robot: 0 = until Ctrl-C)
  std::string trace;                ///< --trace CSV: per robot per cycle trace ("" = none)
  std::string svg;                  ///< --svg SVG: trajectory plot ("" = none)
  double svg_window_s = 0;          ///< --window S: the plot's last S seconds in full, s; 0 = fade with age
  std::string replay;               ///< --html HTML: a replay a browser plays ("" = none)
  bool watch = false;               ///< --watch: reload FILE when it changes
  unsigned jobs = 0;                ///< --jobs N: sensor/controller threads; 0 = all cores
  bool verbose = false;             ///< --verbose: the summary per robot, however many
  std::vector<sim::physics_override> physics;  ///< --physics KEY=VALUE, set in the scenario
  // serial robot
  std::string robot;                ///< --robot DEVICE, e.g. /dev/ttyUSB0 or a pty of `sbs emulate`
  int baud = 0;                     ///< --baud B: one of the model's dialect's; 0 = the model's own
  std::string model = "khepera";    ///< --model NAME|FILE: the robot model (robots/NAME.toml)
  /// --time-scale X: robot time runs X times faster than the wall clock (cycle / X, frame
  /// times * X), to pair with `sbs emulate --clock X`; 1 on a real robot.
  double time_scale = 1;
};

/// `sbs run FILE --robot DEVICE [--model M] [--baud B] [--time S] [--trace CSV] [--watch]`: runs
/// the rules on a real Khepera or e-puck (cli/run_robot.cpp). Returns the exit code (docs/commands.md).
int run_on_robot(const run_options& options);

}  // namespace sbs::cli
