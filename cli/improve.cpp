// `sbs improve FILE [--situation S|all] [--budget RUNS] [--seed N] [--jobs N] [--out NEW.sbs]
// [--json REPORT] [--keep-conditions | --own-set] [--held-out N] [--time S] [--scenarios DIR] [--block N]
// [--candidates N] [--dispatch CMD --shards N --work-dir DIR]` (docs/evidence.md): a racing search
// for a better rule file, then a held-out comparison with FILE (lab/improve.hpp).
// `sbs improve --run-batch BATCH [--shard K/N] [--jobs N]` runs one shard of one racing step on
// another machine (a Slurm array task, a GNU parallel job; docs/experiments.md).
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <regex>
#include <sstream>

#include <fmt/core.h>

#include "batch_signals.hpp"
#include "command.hpp"
#include "diagnostics_output.hpp"
#include "files.hpp"
#include "overwrite_guard.hpp"
#include "lang/file_reader.hpp"
#include "number_options.hpp"
#include "physics_option.hpp"
#include "lab/batch_stop.hpp"
#include "lab/experiment.hpp"
#include "lab/experiment_report.hpp"
#include "lab/improve.hpp"
#include "sim/scenario.hpp"

namespace sbs::cli {
namespace {

namespace fs = std::filesystem;

struct improve_options {
  std::string file, situation = "all", out, json, scenarios, dispatch, work_dir, run_batch;
  long budget = 2000;
  std::uint64_t seed = 1;
  unsigned jobs = 0;
  bool keep_conditions = false, own_set = false;
  int held_out = 100, block = 0, candidates = 0, shards = 0;
  int shard_index = 0, shard_count = 1;
  bool shard_given = false;
  double time_s = 0;
  std::vector<sim::physics_override> physics;
};

/// A batch or outcome file, read bounded (lang/file_reader.hpp).
std::optional<std::string> read_text(const std::string& path) {
  std::string why;
  return read_whole_file(path, why, max_results_bytes);
}

/// Where shard K of batch BATCH writes its outcomes: BATCH without ".json", then ".K.json".
std::string outcome_path(const std::string& batch, int k) {
  std::string stem = batch;
  if (stem.size() > 5 && stem.compare(stem.size() - 5, 5, ".json") == 0) stem.resize(stem.size() - 5);
  return fmt::format("{}.{}.json", stem, k);
}

/// `--run-batch`: one shard of one racing step.
int run_batch_command(const improve_options& o) {
  auto text = read_text(o.run_batch);
  if (!text) {
    fmt::print(stderr, "sbs improve: error: cannot read `{}`\n", o.run_batch);
    return exit_usage;
  }
  const std::string out_path = o.out.empty() ? outcome_path(o.run_batch, o.shard_index) : o.out;
  batch_signal_guard signals;  // before the output: Ctrl-C drops its temporary
  auto out = open_output("improve", out_path);
  if (!out) return exit_usage;
  try {
    auto b = sim::batch_from_json(*text, o.run_batch);
    auto outcomes = sim::run_batch_shard(b, o.jobs, o.shard_index, o.shard_count);
    out->stream() << sim::outcomes_to_json(b, outcomes, o.shard_index, o.shard_count);
  } catch (const std::exception& e) {
    fmt::print(stderr, "sbs improve: {}\n", e.what());
    return exit_failure;
  }
  return commit_output("improve", *out) ? exit_ok : exit_failure;
}

/// A batch runner that writes each batch to the work folder, runs the dispatch command (which
/// must run every shard and return when they are done) and reads the shards' outcomes.
sim::batch_runner dispatcher(const improve_options& o) {
  auto count = std::make_shared<int>(0);
  return [o, count](const sim::improve_batch& b) {
    const std::string path = (fs::path(o.work_dir) / fmt::format("batch-{:05d}.json", ++*count)).string();
    for (int k = 0; k < o.shards; ++k) fs::remove(outcome_path(path, k));
    write_output_file(path, sim::batch_to_json(b));
    std::string cmd = o.dispatch;
    for (auto [key, value] : {std::pair<std::string, std::string>{"{batch}", path}, {"{shards}", std::to_string(o.shards)}})
      for (std::size_t at = cmd.find(key); at != std::string::npos; at = cmd.find(key, at + value.size()))
        cmd.replace(at, key.size(), value);
    // Ctrl-C or SIGTERM while it runs ends the command's whole group and the search.
    const int rc = run_stoppable_command(cmd);
    // A command ended by SIGINT or SIGTERM from elsewhere is a user's stop too.
    if (rc != -1 && WIFSIGNALED(rc) && (WTERMSIG(rc) == SIGINT || WTERMSIG(rc) == SIGTERM)) throw sim::batch_interrupted();
    sim::throw_if_stopped();
    if (rc != 0) {
      const std::string how = rc == -1             ? "could not be started"
                              : WIFEXITED(rc)      ? fmt::format("exited with status {}", WEXITSTATUS(rc))
                              : WIFSIGNALED(rc)    ? fmt::format("was killed by signal {}", WTERMSIG(rc))
                                                   : fmt::format("ended with wait status {}", rc);
      throw sim::experiment_error(fmt::format("--dispatch: the command {}: {}", how, cmd));
    }
    std::vector<std::optional<sim::batch_outcome>> slots(b.tasks.size());
    for (int k = 0; k < o.shards; ++k) {
      const std::string file = outcome_path(path, k);
      auto text = read_text(file);
      if (!text)
        throw sim::experiment_error(fmt::format(
            "--dispatch: shard {}/{} wrote no outcomes: `{}` is missing (did the command run every shard, "
            "and wait for them?)", k, o.shards, file));
      sim::outcomes_from_json(*text, file, b, k, o.shards, slots);
    }
    std::vector<sim::batch_outcome> out;
    for (std::size_t j = 0; j < slots.size(); ++j) {
      if (!slots[j]) throw sim::experiment_error(fmt::format("--dispatch: task {} of `{}` has no outcome", j, path));
      out.push_back(std::move(*slots[j]));
    }
    return out;
  };
}

int run_improve_command(const improve_options& o) {
  if (!o.run_batch.empty()) return run_batch_command(o);
  if (o.file.empty()) {
    fmt::print(stderr, "sbs improve: error: FILE is required (or --run-batch BATCH)\n");
    return exit_usage;
  }
  if (o.shard_given) {
    fmt::print(stderr, "sbs improve: error: --shard K/N goes with --run-batch (a worker's share of one batch)\n");
    return exit_usage;
  }
  if (!o.dispatch.empty()) {
    if (o.work_dir.empty() || o.shards < 1) {
      fmt::print(stderr, "sbs improve: error: --dispatch needs --work-dir DIR (on a file system every shard "
                         "sees) and --shards N\n");
      return exit_usage;
    }
    for (char ch : o.work_dir)
      if (!(std::isalnum(static_cast<unsigned char>(ch)) || ch == '/' || ch == '.' || ch == '_' || ch == '-')) {
        fmt::print(stderr, "sbs improve: error: --work-dir `{}`: use letters, digits and / . _ - only (the "
                           "path goes into the --dispatch command unquoted)\n", o.work_dir);
        return exit_usage;
      }
    std::error_code ec;
    fs::create_directories(o.work_dir, ec);
    if (ec) {
      fmt::print(stderr, "sbs improve: error: cannot create `{}`: {}\n", o.work_dir, ec.message());
      return exit_usage;
    }
  } else if (o.shards || !o.work_dir.empty()) {
    fmt::print(stderr, "sbs improve: error: --shards and --work-dir go with --dispatch CMD\n");
    return exit_usage;
  }
  if (o.keep_conditions && o.own_set) {
    fmt::print(stderr, "sbs improve: error: --keep-conditions (numbers only) and --own-set (no numbers) leave nothing to edit\n");
    return exit_usage;
  }
  if (!check_input_file(o.file)) return exit_usage;
  int code = exit_failure;
  auto compiled = compile_and_report(o.file, &code);
  if (!compiled) return code;
  sim::improve_config c;
  c.rules_file = o.file;
  c.text = *read_text(o.file);
  if (o.situation != "all") c.situations = {o.situation};
  else c.situations = {"S1", "S2", "S3", "S4"};
  for (const auto& s : c.situations)
    if (compiled->model.find_situation(sim::rule_situation(compiled->model, s)) < 0) {
      fmt::print(stderr, "sbs improve: {} declares no situation {}\n", o.file, s);
      return exit_failure;
    }
  if (!physics_fits("improve", batch_scenario_files(find_scenario_dir(o.scenarios), c.situations, false), o.physics,
                    *compiled))
    return exit_usage;
  c.budget = o.budget;
  c.seed = o.seed;
  c.keep_conditions = o.keep_conditions;
  c.own_set = o.own_set;
  c.held_out_trials = o.held_out;
  c.time_limit_s = o.time_s;
  c.scenario_dir = find_scenario_dir(o.scenarios);
  if (c.scenario_dir.empty()) {  // missing input: before any work
    fmt::print(stderr, "{}", scenario_dir_note("improve", o.scenarios));
    return exit_usage;
  }
  c.physics_overrides = o.physics;
  c.block = o.block;
  c.candidates = o.candidates;
  const auto plan = sim::plan_search(c);
  if (c.budget < plan.smallest_budget) {
    fmt::print(stderr,
               "sbs improve: error: --budget {}: too small; this search needs at least {} runs (a baseline "
               "block of {} trials per situation, then two candidates on {} blocks)\n",
               c.budget, plan.smallest_budget, plan.block, c.min_blocks);
    return exit_usage;
  }
  // Outputs are opened before the search: a bad path is refused before the runs. Ctrl-C and
  // SIGTERM stop the search and drop the temporaries (batch_signals.hpp): the guard comes first.
  batch_signal_guard signals;
  std::unique_ptr<output_file> out, json;
  if (!o.out.empty() && !(out = open_output("improve", o.out))) return exit_usage;
  if (!o.json.empty() && !(json = open_output("improve", o.json))) return exit_usage;

  const bool tty = isatty(STDERR_FILENO);
  sim::improve_result r;
  try {
    auto runner = o.dispatch.empty()
                      ? sim::batch_runner([jobs = o.jobs](const sim::improve_batch& b) { return sim::run_batch_local(b, jobs); })
                      : dispatcher(o);
    if (tty) fmt::print(stderr, "sbs improve: searching ({} runs)...", c.budget);
    r = sim::run_improve(c, runner, o.jobs, [&](const sim::improve_progress& p) {
      if (tty)
        fmt::print(stderr, "\rround {}: {} candidates left, best {}/{} so far, {}/{} runs   ", p.round, p.left,
                   p.best_successes, p.trials, p.runs, p.budget);
    });
    if (tty) fmt::print(stderr, "\n");
  } catch (const sim::improve_error& e) {
    if (tty) fmt::print(stderr, "\n");
    fmt::print(stderr, "sbs improve: error: {}\n", e.what());
    return exit_failure;
  } catch (const std::exception& e) {
    if (tty) fmt::print(stderr, "\n");
    fmt::print(stderr, "sbs improve: {}\n", e.what());
    return exit_failure;
  }
  fmt::print("{}", sim::format_improve(r));
  if (out) {
    out->stream() << r.winner_text;
    if (!commit_output("improve", *out)) return exit_failure;
    fmt::print("new file: {}\n", o.out);
  }
  if (json) {
    json->stream() << sim::improve_json(r);
    if (!commit_output("improve", *json)) return exit_failure;
  }
  return exit_ok;
}

const command_registration improve_command{"improve", [](CLI::App& app, int& result) {
  auto* cmd = app.add_subcommand("improve", "search for a better rule file: edits raced on paired trials, then a held-out comparison");
  cmd->footer(  // the page's DESCRIPTION, EXAMPLES, OUTPUT and FILES (cli/docgen.cpp)
      "Searches for a better rule file: it makes edits to FILE (numbers of the recognizer and thresholds, actions, new behaviors for coverage gaps), races the candidates against the incumbent on paired trials and keeps an edit only when it wins; when the budget of runs is spent it compares the best file found with FILE on held-out worlds (seeds the search never used), and writes the new file only if that comparison says it is better. The search is deterministic for a seed, for any --jobs; --dispatch runs its batches on other machines. docs/evidence.md.\n"
      "Examples:\n"
      "A small search on S1 (40 runs, then 10 held-out trials), writing what it finds:\n"
      "  sbs improve rules/yamada-saito.sbs --situation S1 --budget 40 --held-out 10 --out better.sbs\n"
      "Output:\n"
      "The plan (situations, budget, seed, kinds of edits), a table of the rounds (candidates, blocks and runs used, runs left, the best candidate's and the incumbent's successes, the round's result), the edits of the best file found, the held-out comparison as sbs compare prints it, and the result: the new file kept, or \"nothing to keep: FILE stays as it is\".\n"
      "Files:\n"
      "--out: the improved file, FILE's text and comments with each edit marked by a comment (FILE itself when nothing won).\n"
      "--json: the report (rounds, edits, the held-out comparison).");
  auto o = std::make_shared<improve_options>();
  cmd->add_option("FILE", o->file, ".sbs rules to improve");
  cmd->add_option("--situation", o->situation, "S1, S2, S3, S4 or all: the situations the search is judged on (default all)")
      ->check(CLI::IsMember({"S1", "S2", "S3", "S4", "all"}));
  add_integer_option(cmd, "--budget", o->budget, 1, 100000000, "simulated runs the search may use (default 2000; the held-out test comes on top)");
  add_seed_option(cmd, "--seed", o->seed, "base seed of the search's trials, its mutations and the held-out trials (default 1)");
  add_jobs_option(cmd, o->jobs, "parallel runs (default 0: all cores); the result is the same for any");
  add_output_option(cmd, "--out", o->out, "write the new file here (FILE's comments kept, each edit marked)");
  add_output_option(cmd, "--json", o->json, "write the report as JSON");
  cmd->add_flag("--keep-conditions", o->keep_conditions, "change numbers only: how far FILE's own IF parts go");
  cmd->add_flag("--own-set", o->own_set, "edit only the sets the searched situations activate (add behaviors, change their actions; no numbers)");
  add_integer_option(cmd, "--held-out", o->held_out, 1, 100000, "trials per situation of the held-out comparison (default 100)");
  add_time_option(cmd, o->time_s, "time limit per trial, simulated s, greater than 0 (default: the scenario's)");
  add_physics_option(cmd, o->physics);
  cmd->add_option("--scenarios", o->scenarios,
                  "folder of s1.toml .. s4-to-s3.toml, or a shipped one's name (e-puck) (default: the shipped ones)");
  add_integer_option(cmd, "--block", o->block, 1, 100000, "trials per situation a racing step runs (default: from the budget, 2-10)");
  add_integer_option(cmd, "--candidates", o->candidates, 2, 1000, "candidates per round, incumbent included (default: from the budget, 2-8)");
  cmd->add_option("--dispatch", o->dispatch,
                  "run each racing step's batch with this shell command, which must run shards 0..N-1 of {batch} "
                  "(`sbs improve --run-batch {batch} --shard K/{shards}`) and return when all are done (default: every run here)");
  add_integer_option(cmd, "--shards", o->shards, 1, 100000, "N: the shards the --dispatch command runs (no default: needed with --dispatch)");
  add_output_option(cmd, "--work-dir", o->work_dir, "folder for the batches and outcomes of --dispatch (one every shard sees)", "DIR");
  cmd->add_option("--run-batch", o->run_batch, "worker: run one shard of a batch written by --dispatch; outcomes go to "
                                               "BATCH's name with .K.json (or --out) (default: none, the search itself)")
      ->check(CLI::ExistingFile);
  add_shard_option(cmd, o->shard_index, o->shard_count,
                   "K/N, with --run-batch: run only the batch's tasks j with j % N == K", &o->shard_given);
  register_input(cmd, "FILE", &o->file, "the rule file");
  register_input(cmd, "--run-batch", &o->run_batch, "the batch");
  register_input(cmd, "--scenarios", &o->scenarios, "the search", input_kind::scenario_dir);
  register_output_dir(cmd, "--work-dir", &o->work_dir, [](const fs::path& name) {  // batch-NNNNN[.K].json
    static const std::regex written(R"(batch-[0-9]{5,}(\.[0-9]+)?\.json)");
    return std::regex_match(name.string(), written);
  });
  cmd->callback([&result, o, cmd] { result = refuse_overwriting_inputs(cmd) ? run_improve_command(*o) : exit_usage; });
}};

}  // namespace
}  // namespace sbs::cli
