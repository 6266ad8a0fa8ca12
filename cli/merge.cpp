// `sbs merge PART.json... [--json OUT]`: joins the JSON parts of a sharded `sbs experiment`
// into the table (and JSON) that one unsharded run gives.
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

namespace sbs::cli {
namespace {

struct merge_options {
  std::vector<std::string> parts;
  std::string json;
};

/// "missing shards 1/4 and 2/4 (...)": the shards that no part holds, by K/N, and how to
/// run only them (the parts carry N and the K they hold).
std::string missing_shards_message(const sim::experiment_data& merged) {
  const int n = merged.config.shard_count;
  std::vector<int> missing;
  for (int k = 0; k < n; ++k)
    if (std::find(merged.shards.begin(), merged.shards.end(), k) == merged.shards.end())
      missing.push_back(k);
  std::string list, ids;
  for (std::size_t i = 0; i < missing.size(); ++i) {
    list += i == 0 ? "" : i + 1 == missing.size() ? " and " : ", ";
    list += fmt::format("{}/{}", missing[i], n);
    ids += fmt::format("{}{}", i ? "," : "", missing[i]);
  }
  return fmt::format("missing shard{} {} of the batch ({} of {} given): run only {} again "
                     "(sbs experiment ... --shard K/{}; a Slurm array: sbatch --array={} with the "
                     "same script) and merge all parts",
                     missing.size() == 1 ? "" : "s", list, merged.shards.size(), n,
                     missing.size() == 1 ? "it" : "them", n, ids);
}

int run_merge(const merge_options& o) {
  std::vector<sim::experiment_data> parts;
  for (const auto& p : o.parts)
    if (!check_input_file(p)) return exit_usage;
  std::unique_ptr<output_file> json_out;
  if (!o.json.empty() && !(json_out = open_output("merge", o.json))) return exit_usage;
  try {
    for (const auto& p : o.parts) {
      std::string why;
      auto text = read_whole_file(p, why, max_results_bytes);
      if (!text) {
        fmt::print(stderr, "sbs merge: cannot read '{}': {}\n", p, why);
        return exit_usage;
      }
      parts.push_back(sim::parse_json_text(*text, p));
    }
    auto merged = sim::merge(parts, o.parts);
    fmt::print("{}", sim::format_table(merged));
    if (json_out) {
      json_out->stream() << sim::to_json_text(merged);
      if (!commit_output("merge", *json_out)) return exit_failure;
    }
    if (!merged.shards.empty()) {
      fmt::print(stderr, "sbs merge: {}\n", missing_shards_message(merged));
      return exit_failure;
    }
  } catch (const sim::experiment_error& e) {
    fmt::print(stderr, "sbs merge: {}\n", e.what());
    return exit_failure;
  }
  return exit_ok;
}

const command_registration merge_command{"merge", [](CLI::App& app, int& result) {
  auto* cmd = app.add_subcommand("merge", "join the JSON parts of a sharded experiment into one table");
  auto o = std::make_shared<merge_options>();
  cmd->add_option("PART", o->parts, "JSON files written by sbs experiment --shard K/N --json")
      ->required();
  add_output_option(cmd, "--json", o->json, "write the merged results as JSON");
  register_input(cmd, "PART", &o->parts, "the part");
  cmd->callback([&result, o, cmd] { result = refuse_overwriting_inputs(cmd) ? run_merge(*o) : exit_usage; });
}};

}  // namespace
}  // namespace sbs::cli
