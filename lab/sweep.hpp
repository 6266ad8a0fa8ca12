#pragma once
// `sbs sweep`: one batch over a grid of worlds. Each --vary KEY=VALUES is an axis of [physics]
// values; a point is one value of every axis. Every point runs every file on the same worlds:
// trial i of a situation has the seed derive_seed(seed, situation, i) at every point and for
// every file, as in sbs experiment and sbs compare, so points and files are paired. A point's
// scenario is the situation's file with --physics and the point's values set in one call, as
// `sbs experiment --physics ... --physics KEY=V` sets them, so one point is that experiment.
// The batch is a flat list of runs; a shard holds whole worlds (every file's run of a world),
// so a part's files stay paired and parts merge into exactly the unsharded batch.
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "lab/compare.hpp"
#include "lab/experiment.hpp"
#include "lab/experiment_report.hpp"

namespace sbs::sim {

/// A bad --vary or grid (unknown key, bad list or range, a value a key refuses, too many
/// points): wrong usage, found before any run. what() names the flag and the key.
class sweep_usage_error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Grids larger than this many points are refused unless a larger limit is given.
inline constexpr std::size_t default_max_points = 10000;

/// One varied [physics] key and its values, in the order given.
struct sweep_axis {
  std::string key;                   ///< "heavy_box_mass_g"
  std::vector<std::string> texts;    ///< each value as set (TOML number text: "100", "0.025")
  std::vector<double> values;        ///< the same as numbers, in the key's unit
};

/// Parses "KEY=VALUES": KEY a [physics] key taking a number, VALUES a list "100,150,200" or a
/// range "lo:hi:n" (n >= 2 values, both ends included, evenly spaced, each rounded to 12
/// significant digits). Throws sweep_usage_error naming --vary, the key and, for an unknown
/// key, the nearest known one. Values are checked against the key's range when applied.
sweep_axis parse_vary(const std::string& text);

/// What a sweep is. Same config => same runs and seeds.
struct sweep_config {
  std::vector<std::string> rules_files;   ///< the .sbs files, as given; the first is the reference
  std::vector<std::string> rules_hashes;  ///< rules_hash() of each file's text
  std::vector<sweep_axis> axes;           ///< --vary, in order: the first varies slowest
  std::vector<physics_override> physics;  ///< --physics, set before each point's values
  std::vector<std::string> situations{"S1", "S2", "S3", "S4"};
  int trials = 30;                        ///< trials per situation, point and file
  std::uint64_t seed = 1;                 ///< base seed
  double time_limit_s = 0;                ///< per trial, simulated s; 0 = the scenario's
  std::string scenario_dir;               ///< folder with s1.toml .. s4.toml
  int shard_index = 0, shard_count = 1;   ///< run worlds w with w % count == index
};

/// Points in the grid: the product of the axes' sizes (saturating at SIZE_MAX).
std::size_t point_count(const sweep_config& c);
/// Point p's index in each axis (the last axis varies fastest).
std::vector<std::size_t> point_indices(const sweep_config& c, std::size_t p);
/// Point p's overrides: --physics, then one per axis (KEY=value), as one --physics list.
std::vector<physics_override> point_overrides(const sweep_config& c, std::size_t p);
/// Throws sweep_usage_error when the grid has more than `max_points` points or an axis a
/// key given twice (in two --vary, or in --vary and --physics).
void check_grid(const sweep_config& c, std::size_t max_points);

/// One run of the sweep: a world (point, situation, trial) and a file.
struct sweep_task {
  std::size_t point = 0, file = 0;
  std::string situation;
  int index = 0;
  std::size_t world = 0;   ///< the world's place in the whole sweep (the shard key)
};
/// The whole sweep's runs, in order: points, situations, trials, files (every shard's).
std::vector<sweep_task> sweep_tasks(const sweep_config& c);
/// The runs of the config's shard.
std::vector<sweep_task> sweep_shard_tasks(const sweep_config& c);

/// One run's result.
struct sweep_trial {
  std::size_t point = 0, file = 0;
  trial_result trial;
};

/// A sweep's results (one shard's, or merged), runs in task order.
struct sweep_data {
  sweep_config config;
  /// Per point, the physics in effect (sim::physics_json, the same for every situation).
  std::vector<std::string> point_physics;
  std::string line;                 ///< the [line] keys of the scenarios (sim::line_json)
  std::vector<sweep_trial> trials;
  std::vector<int> shards;          ///< shards held (sorted); empty when complete
  /// Per situation, the time limit its trials ran with, simulated s: --time, else its
  /// scenario's (empty in results written before it was recorded).
  std::map<std::string, double> time_limits_s;
};

/// Progress: points whose runs (of this shard) are all done, of all points; runs done, of all.
using sweep_progress = std::function<void(std::size_t points_done, std::size_t points, std::size_t runs_done,
                                          std::size_t runs)>;

/// The situations' scenarios, read once (without overrides); throws scenario_error for a
/// missing or bad file.
std::map<std::string, scenario> load_sweep_scenarios(const sweep_config& c);
/// Every point's physics (physics_json), the points' values applied to `scenarios`: throws
/// sweep_usage_error with the key's own message for a value it refuses, and scenario_error
/// when a point's situations differ in physics or their [line] keys differ. `line` gets the
/// [line] keys. Runs nothing.
std::vector<std::string> sweep_point_physics(const sweep_config& c, const std::map<std::string, scenario>& scenarios,
                                             std::string& line);

/// Runs the config's shard on `threads` workers (0 = all cores); `rules` one per file.
/// Every point is checked (sweep_point_physics) before the first run. A stop (Ctrl-C)
/// throws batch_interrupted.
sweep_data run_sweep(const std::vector<std::shared_ptr<const compiled_rules>>& rules, const sweep_config& c,
                     unsigned threads, const sweep_progress& progress = {});

/// One point and file as an experiment batch (its trials, the point's physics, no shards):
/// what `sbs experiment --physics ...` on the same worlds gives (of the trials held).
experiment_data point_batch(const sweep_data& d, std::size_t point, std::size_t file);

/// One point, file and situation: its statistics, and for a file after the first its paired
/// comparison with the first file on the same worlds (as `sbs compare FIRST FILE` gives).
struct sweep_cell {
  std::size_t point = 0, file = 0;
  situation_summary stats;                      ///< trials, successes, Wilson interval, median s
  std::optional<compared_situation> vs_first;   ///< B = this file, A = the first file
};
/// Every cell with trials, in order: points, situations, files.
std::vector<sweep_cell> sweep_statistics(const sweep_data& d);

/// Joins the parts of one sharded sweep (the same header, no shard twice, each part's runs
/// checked against its header): the unsharded sweep when every shard is there, else the
/// shards held. Throws experiment_error naming the part. `names` name the parts.
sweep_data merge_sweeps(const std::vector<sweep_data>& parts, const std::vector<std::string>& names);

/// Throws experiment_error "NAME: point 3 A S1 trial 2: WHY" unless `d` holds exactly the runs
/// of its shards, each once, with the seeds of its header and times a run can give.
void check_sweep_records(const sweep_data& d, const std::string& name);

/// "A", "B", ...: the label of file `i` in tables and figures (the first is the reference).
std::string file_label(std::size_t i);

}  // namespace sbs::sim
