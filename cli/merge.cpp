// `sbs merge PART.json... [--json OUT] [--svg OUT]`: joins the JSON parts of a sharded `sbs
// experiment` (or `sbs sweep`) into the table (and JSON; a sweep's figure) that one unsharded
// run gives.
#include <algorithm>
#include <fstream>
#include <memory>
#include <sstream>

#include <fmt/core.h>

#include "command.hpp"
#include "files.hpp"
#include "overwrite_guard.hpp"
#include "lang/file_reader.hpp"
#include "lab/experiment_report.hpp"
#include "lab/sweep_report.hpp"
#include "view/sweep_svg.hpp"

namespace sbs::cli {
namespace {

struct merge_options {
  std::vector<std::string> parts;
  std::string json, svg;
};

/// "missing shards 1/4 and 2/4 (...)": the shards that no part holds, by K/N, and how to
/// run only them (the parts carry N and the K they hold).
std::string missing_shards_message(int n, const std::vector<int>& held, const std::string& command = "experiment") {
  std::vector<int> missing;
  for (int k = 0; k < n; ++k)
    if (std::find(held.begin(), held.end(), k) == held.end())
      missing.push_back(k);
  std::string list, ids;
  for (std::size_t i = 0; i < missing.size(); ++i) {
    list += i == 0 ? "" : i + 1 == missing.size() ? " and " : ", ";
    list += fmt::format("{}/{}", missing[i], n);
    ids += fmt::format("{}{}", i ? "," : "", missing[i]);
  }
  return fmt::format("missing shard{} {} of the batch ({} of {} given): run only {} again "
                     "(sbs {} ... --shard K/{}; a Slurm array: sbatch --array={} with the "
                     "same script) and merge all parts",
                     missing.size() == 1 ? "" : "s", list, held.size(), n,
                     missing.size() == 1 ? "it" : "them", command, n, ids);
}

/// The parts of a sharded `sbs sweep` (lab/sweep.hpp): the same shape of work as below.
int merge_sweep_parts(const merge_options& o, const std::vector<std::string>& texts, output_file* json_out,
                      output_file* svg_out) {
  std::vector<sim::sweep_data> parts;
  for (std::size_t i = 0; i < texts.size(); ++i) {
    if (!sim::is_sweep_json(texts[i]))
      throw sim::experiment_error(fmt::format("{}: not a sweep's part, but {} is: parts of one sweep only", o.parts[i],
                                              o.parts[0]));
    parts.push_back(sim::parse_sweep_json(texts[i], o.parts[i]));
  }
  auto merged = sim::merge_sweeps(parts, o.parts);
  if (svg_out)
    if (const auto why = sim::sweep_svg_problem(merged.config); !why.empty()) {
      fmt::print(stderr, "sbs merge: error: --svg: {}\n", why);
      return exit_usage;
    }
  fmt::print("{}", sim::format_sweep(merged));
  if (json_out) {
    json_out->stream() << sim::sweep_json(merged);
    if (!commit_output("merge", *json_out)) return exit_failure;
  }
  if (svg_out) {
    sim::write_sweep_svg(svg_out->stream(), merged);
    if (!commit_output("merge", *svg_out)) return exit_failure;
  }
  if (!merged.shards.empty()) {
    fmt::print(stderr, "sbs merge: {}\n", missing_shards_message(merged.config.shard_count, merged.shards, "sweep"));
    return exit_failure;
  }
  return exit_ok;
}

int run_merge(const merge_options& o) {
  std::vector<sim::experiment_data> parts;
  for (const auto& p : o.parts)
    if (!check_input_file(p)) return exit_usage;
  std::unique_ptr<output_file> json_out;
  if (!o.json.empty() && !(json_out = open_output("merge", o.json))) return exit_usage;
  std::unique_ptr<output_file> svg_out;
  if (!o.svg.empty() && !(svg_out = open_output("merge", o.svg))) return exit_usage;
  try {
    std::vector<std::string> texts;
    for (const auto& p : o.parts) {
      std::string why;
      auto text = read_whole_file(p, why, max_results_bytes);
      if (!text) {
        fmt::print(stderr, "sbs merge: cannot read '{}': {}\n", p, why);
        return exit_usage;
      }
      texts.push_back(std::move(*text));
    }
    if (sim::is_sweep_json(texts.front())) return merge_sweep_parts(o, texts, json_out.get(), svg_out.get());
    if (svg_out) {
      fmt::print(stderr, "sbs merge: error: --svg draws a sweep's figure; {} is an experiment's part\n", o.parts.front());
      return exit_usage;
    }
    for (std::size_t i = 0; i < texts.size(); ++i) parts.push_back(sim::parse_json_text(texts[i], o.parts[i]));
    auto merged = sim::merge(parts, o.parts);
    fmt::print("{}", sim::format_table(merged));
    if (json_out) {
      json_out->stream() << sim::to_json_text(merged);
      if (!commit_output("merge", *json_out)) return exit_failure;
    }
    if (!merged.shards.empty()) {
      fmt::print(stderr, "sbs merge: {}\n", missing_shards_message(merged.config.shard_count, merged.shards));
      return exit_failure;
    }
  } catch (const sim::experiment_error& e) {
    fmt::print(stderr, "sbs merge: {}\n", e.what());
    return exit_failure;
  }
  return exit_ok;
}

const command_registration merge_command{"merge", [](CLI::App& app, int& result) {
  auto* cmd = app.add_subcommand("merge", "join the JSON parts of a sharded experiment (or sweep) into one table");
  cmd->footer(  // the page's DESCRIPTION, EXAMPLES, OUTPUT and FILES (cli/docgen.cpp)
      "Joins the JSON parts of a batch split with --shard K/N (sbs experiment or sbs sweep run on several machines, each with the same seed, trials and files) into the one batch an unsplit run would have given: every statistic is computed again from the trials, so the table and the JSON are those of the unsplit run. A part from another batch (other rules, seed, trials, physics or line keys) is refused, naming it; missing shards are named, with the command that runs them.\n"
      "Examples:\n"
      "An S1 batch in two halves, joined:\n"
      "  sbs experiment rules/yamada-saito.sbs --situation S1 --trials 6 --shard 0/2 --json part0.json\n"
      "  sbs experiment rules/yamada-saito.sbs --situation S1 --trials 6 --shard 1/2 --json part1.json\n"
      "  sbs merge part0.json part1.json --json s1.json\n"
      "Output:\n"
      "The table sbs experiment (or sbs sweep) prints for the whole batch.\n"
      "Files:\n"
      "--json: the whole batch's JSON, as the unsplit command writes it.\n"
      "--svg: a sweep's figure, as sbs sweep --svg draws it.");
  auto o = std::make_shared<merge_options>();
  cmd->add_option("PART", o->parts, "JSON files written by sbs experiment (or sbs sweep) --shard K/N --json")
      ->required();
  add_output_option(cmd, "--json", o->json, "write the merged results as JSON");
  add_output_option(cmd, "--svg", o->svg, "draw a sweep's figure, as sbs sweep --svg does (a sweep's parts only)");
  register_input(cmd, "PART", &o->parts, "the part");
  cmd->callback([&result, o, cmd] { result = refuse_overwriting_inputs(cmd) ? run_merge(*o) : exit_usage; });
}};

}  // namespace
}  // namespace sbs::cli
