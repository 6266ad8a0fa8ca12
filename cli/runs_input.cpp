#include "runs_input.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "lab/experiment.hpp"
#include "lab/trial_json.hpp"
#include "lang/file_reader.hpp"

namespace sbs::cli {

namespace {

// The files `--runs` names: each file as given, each folder's .csv and .json files by name.
bool expand_folders(const std::string& cmd, const std::vector<std::string>& given, std::vector<std::string>& files) {
  namespace fs = std::filesystem;
  for (const auto& g : given) {
    std::error_code ec;
    if (!fs::is_directory(g, ec)) {
      files.push_back(g);
      continue;
    }
    std::vector<std::string> inside;
    for (const auto& e : fs::directory_iterator(g, ec)) {
      const auto ext = e.path().extension().string();
      if (e.is_regular_file(ec) && (ext == ".csv" || ext == ".json")) inside.push_back(e.path().string());
    }
    if (ec) {
      fmt::print(stderr, "sbs {}: error: --runs: cannot read folder '{}': {}\n", cmd, g, ec.message());
      return false;
    }
    if (inside.empty()) {
      fmt::print(stderr, "sbs {}: error: --runs: folder '{}' holds no trace (.csv) and no results (.json)\n", cmd, g);
      return false;
    }
    std::sort(inside.begin(), inside.end());
    files.insert(files.end(), inside.begin(), inside.end());
  }
  return true;
}

// Each static trial's situation changes in results `j` (file `f`) as one history per trial,
// appended to `traces`. Results written before the histories were kept give none: a note says
// so (their coverage still counts). False, with the message printed, on a record it cannot read.
bool add_histories(const std::string& cmd, const nlohmann::json& j, const compiled_rules& rules, const std::string& f,
                   std::vector<run_trace>& traces) {
  const auto& m = rules.model;
  std::size_t found = 0;
  try {
    const bool lines = j.contains("lines_counted") && j["lines_counted"] == true;
    for (const auto& record : sim::json_key<nlohmann::json>(j, "trial_results", f)) {
      const auto t = sim::trial_from_json(record, f, lines);
      if (t.changes.empty()) continue;
      run_trace tr;
      tr.file = fmt::format("{} {} #{}", f, t.situation, t.index);
      tr.history = true;
      for (const auto& [robot, changes] : t.changes) {
        tr.robots.push_back(robot);
        auto& cycles = tr.cycles.emplace_back();
        for (const auto& c : changes) {
          trace_cycle q;
          q.time_s = c.time_s;
          q.situation = m.find_situation(c.to);
          if (q.situation < 0 && c.to != "?")
            throw sim::experiment_error(fmt::format("{}: trial {} #{}: robot {}'s situation '{}' is not one of {}'s", f,
                                                    t.situation, t.index, robot, c.to, m.file));
          set_inputs_from_situation(m, q);
          q.near_mm = c.near_mm;
          q.box = c.box;
          cycles.push_back(q);
        }
      }
      traces.push_back(std::move(tr));
      ++found;
    }
  } catch (const sim::experiment_error& e) {
    fmt::print(stderr, "sbs {}: error: --runs: {}\n", cmd, e.what());
    return false;
  }
  if (found == 0)
    fmt::print(stderr, "sbs {}: note: --runs: '{}' holds no situation changes (results written before they were "
                       "kept): its coverage counts, but no flapping can be read from it\n", cmd, f);
  return true;
}

}  // namespace

bool load_runs(const std::string& cmd, const std::vector<std::string>& given, const compiled_rules& rules,
               const std::string& source, run_coverage& out, std::vector<run_trace>* traces) {
  std::vector<std::string> files;
  if (!expand_folders(cmd, given, files)) return false;
  for (const auto& f : files) {
    std::string why;
    auto read = read_whole_file(f, why, max_results_bytes);
    if (!read) {
      fmt::print(stderr, "sbs {}: error: --runs: cannot read '{}': {}\n", cmd, f, why);
      return false;
    }
    const std::string text = std::move(*read);
    try {
      auto first = text.find_first_not_of(" \t\r\n");
      if (first != std::string::npos && text[first] == '{') {
        auto j = nlohmann::json::parse(text);
        if (!j.contains("coverage")) {
          fmt::print(stderr, "sbs {}: error: --runs: '{}' has no 'coverage' (written with "
                             "--no-coverage, or not by sbs experiment)\n", cmd, f);
          return false;
        }
        // Results of another file (or of this one before an edit) would count states it never met.
        if (j.contains("rules_hash") && j["rules_hash"] != sim::rules_hash(source)) {
          fmt::print(stderr, "sbs {}: error: --runs: '{}' is a run of other rules (its rules_hash {} is not {}'s, {})\n",
                     cmd, f, j["rules_hash"].dump(), rules.model.file, sim::rules_hash(source));
          return false;
        }
        auto c = coverage_from_json(j["coverage"], f);
        long cycles = 0;
        for (const auto& [set, states] : c.sets) cycles += c.set_cycles(set);
        if (cycles == 0) {
          fmt::print(stderr, "sbs {}: error: --runs: '{}': an empty run: no robot-cycle to count\n", cmd, f);
          return false;
        }
        out.add(c);
        if (traces && !add_histories(cmd, j, rules, f, *traces)) return false;
      } else {
        out.add(coverage_from_trace(text, rules, f));
        if (traces) traces->push_back(read_run_trace(text, rules, f));
      }
    } catch (const nlohmann::json::exception& e) {
      fmt::print(stderr, "sbs {}: error: --runs: '{}' is not JSON: {}\n", cmd, f, e.what());
      return false;
    } catch (const coverage_error& e) {
      fmt::print(stderr, "sbs {}: error: --runs: {}\n", cmd, e.what());
      return false;
    }
  }
  return true;
}

}  // namespace sbs::cli
