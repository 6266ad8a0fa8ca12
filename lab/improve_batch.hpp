#pragma once
// One racing step of `sbs improve` as a batch of independent runs: candidate rule files and
// the (candidate, situation, trial) tasks to run them on. A batch runs on local threads, or is
// written to a file that `sbs improve --run-batch BATCH --shard K/N` runs elsewhere (a Slurm
// array task, a GNU parallel job); the shards' outcome files are read back in task order.
// Task j belongs to shard j % N, and a run depends on its task alone, so any split gives the
// same outcomes.
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "lang/compile.hpp"
#include "lang/run_coverage.hpp"
#include "sim/scenario.hpp"

namespace sbs::sim {

/// One run: candidate `candidate` on trial `index` of `situation` (seed derive_seed(base, ...)).
struct batch_task {
  int candidate = 0;
  std::string situation;  ///< "S1".."S4"
  int index = 0;
};

/// A batch of runs.
struct improve_batch {
  std::string rules_file;             ///< the searched file's name (diagnostics of candidates)
  std::vector<std::string> texts;     ///< each candidate's .sbs text
  /// Each candidate compiled (filled by the driver, or by batch_from_json); not serialized.
  std::vector<std::shared_ptr<const compiled_rules>> rules;
  std::vector<batch_task> tasks;
  std::uint64_t base_seed = 0;        ///< trial seeds derive from it
  double time_limit_s = 0;            ///< per run, simulated s; 0 = the scenario's
  std::string scenario_dir;
  std::vector<physics_override> physics_overrides;  ///< --physics, set in every scenario
  /// The scenarios by situation as the search loaded them at its start (overrides applied), so
  /// that an edit of a file during a search changes none of its batches; not serialized: a
  /// worker (`--run-batch`) loads them from scenario_dir. Null: load them.
  std::shared_ptr<const std::map<std::string, scenario>> loaded;
};

/// What one run gave.
struct batch_outcome {
  bool success = false;
  double success_s = -1;     ///< simulated s; -1 without success
  std::uint64_t seed = 0;    ///< the trial's world seed
  run_coverage coverage;     ///< robot-cycles per set and state
};

/// Runs a batch, outcomes in task order.
using batch_runner = std::function<std::vector<batch_outcome>(const improve_batch&)>;

/// Runs the tasks j with j % shard_count == shard_index on `jobs` threads (0 = all cores);
/// the other slots stay empty. Throws scenario_error for a bad scenario.
std::vector<std::optional<batch_outcome>> run_batch_shard(const improve_batch& b, unsigned jobs,
                                                          int shard_index = 0, int shard_count = 1);
/// The whole batch on local threads.
std::vector<batch_outcome> run_batch_local(const improve_batch& b, unsigned jobs);

/// The batch as a file for workers (JSON, with a fingerprint of its contents).
std::string batch_to_json(const improve_batch& b);
/// Reads batch_to_json's document and compiles its candidates; throws experiment_error naming
/// `file` on anything wrong.
improve_batch batch_from_json(const std::string& text, const std::string& file);
/// Fingerprint of a batch's contents (FNV-1a of its JSON without the fingerprint).
std::uint64_t batch_fingerprint(const improve_batch& b);

/// One shard's outcomes as a file.
std::string outcomes_to_json(const improve_batch& b, const std::vector<std::optional<batch_outcome>>& outcomes,
                             int shard_index, int shard_count);
/// Reads a shard's outcome file into `into` (sized to the batch's tasks); throws
/// experiment_error naming `file` when it is not for this batch or not this shard's.
void outcomes_from_json(const std::string& text, const std::string& file, const improve_batch& b,
                        int shard_index, int shard_count, std::vector<std::optional<batch_outcome>>& into);

}  // namespace sbs::sim
