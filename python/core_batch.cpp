// sbs.experiment, sbs.compare and sbs.sweep: the batches `sbs experiment`, `sbs compare` and
// `sbs sweep` run, on the same libraries, giving the JSON, CSV and table text those write. An
// output file asked for is opened before the batch and committed after it: a batch stopped
// by Ctrl-C leaves none (lang/output_file.hpp).
#include <memory>

#include <fmt/core.h>
#include <pybind11/stl.h>

#include "core.hpp"
#include "interruptible.hpp"
#include "lab/batch_stop.hpp"
#include "lab/compare.hpp"
#include "lab/experiment.hpp"
#include "lab/experiment_report.hpp"
#include "lab/sweep.hpp"
#include "lab/sweep_report.hpp"
#include "lang/output_file.hpp"
#include "view/sweep_svg.hpp"

namespace sbs::py {
namespace py = pybind11;

namespace {
using physics_list = std::vector<std::pair<std::string, std::string>>;
using outputs = std::map<std::string, std::string>;  // "json", "csv", "svg" -> path

/// The texts a batch gives back: "json", "csv", "table" (and "svg" for a sweep).
using texts = std::map<std::string, std::string>;

std::unique_ptr<output_file> open_if(const outputs& o, const char* what) {
  auto it = o.find(what);
  return it == o.end() || it->second.empty() ? nullptr : std::make_unique<output_file>(it->second);
}

void commit(std::unique_ptr<output_file>& f, const std::string& text) {
  if (!f) return;
  f->stream() << text;
  f->commit();
}

void check_situations(const rules_handle& r, const std::vector<std::string>& situations) {
  for (const auto& s : situations)
    if (r.rules->model.find_situation(sim::rule_situation(r.rules->model, s)) < 0)  // by its (M, T) condition
      throw py::value_error(fmt::format("{} declares no situation {}", r.path, s));
}

/// The batch of experiment and compare, as their flags set it.
sim::experiment_config batch_config(const std::string& situation, int trials, std::uint64_t seed, double time_s,
                                    const std::string& scenarios, const physics_list& physics, const char* cmd) {
  if (situation != "all" && situation != "S1" && situation != "S2" && situation != "S3" && situation != "S4")
    throw py::value_error(fmt::format("situation='{}': give S1, S2, S3, S4 or all", situation));
  if (trials < 1) throw py::value_error(fmt::format("trials={}: give at least 1", trials));
  sim::experiment_config c;
  c.seed = seed;
  c.trials = trials;
  c.time_limit_s = time_s;
  c.scenario_dir = batch_scenario_dir(scenarios, cmd);
  c.physics_overrides = physics_overrides(physics);
  if (situation != "all") {
    c.situations = {situation};
    c.transitions = false;
  }
  return c;
}

sim::experiment_data run_batch(const rules_handle& r, sim::experiment_config c, unsigned jobs) {
  check_situations(r, c.situations);
  c.rules_file = r.path;
  c.rules_hash = sim::rules_hash(r.source);
  sim::experiment_data d;
  auto& stop = sim::batch_stop_flag();
  stop.store(false);
  run_interruptible([&] { d = sim::run_experiment(r.rules, c, jobs); }, stop);
  return d;
}

texts experiment(const rules_handle& r, const std::string& situation, int trials, std::uint64_t seed, unsigned jobs,
                 double time_s, const std::string& scenarios, const physics_list& physics, bool coverage,
                 const outputs& out) {
  auto c = batch_config(situation, trials, seed, time_s, scenarios, physics, "experiment");
  c.coverage = coverage;
  auto json = open_if(out, "json"), csv = open_if(out, "csv");  // a bad path is refused before the runs
  auto d = run_batch(r, c, jobs);
  texts t{{"json", sim::to_json_text(d)}, {"csv", sim::trials_csv(d)}, {"table", sim::format_table(d)}};
  commit(json, t["json"]);
  commit(csv, t["csv"]);
  return t;
}

texts compare(const rules_handle& a, const rules_handle& b, const std::string& situation, int trials,
              std::uint64_t seed, unsigned jobs, double time_s, const std::string& scenarios,
              const physics_list& physics, const outputs& out) {
  auto c = batch_config(situation, trials, seed, time_s, scenarios, physics, "compare");
  c.coverage = false;  // not reported here; the paired outcomes are
  check_situations(a, c.situations);
  check_situations(b, c.situations);
  auto json = open_if(out, "json"), csv = open_if(out, "csv");
  auto da = run_batch(a, c, jobs), db = run_batch(b, c, jobs);
  auto cmp = sim::compare_batches(da, db);
  texts t{{"json", sim::comparison_json(cmp)},
          {"csv", sim::trials_csv(da, "A") + sim::trials_csv(db, "B", false)},
          {"table", sim::format_comparison(cmp)}};
  commit(json, t["json"]);
  commit(csv, t["csv"]);
  return t;
}

texts sweep(const std::vector<rules_handle>& files, const std::vector<std::string>& vary, const physics_list& physics,
            const std::string& situation, int trials, std::uint64_t seed, unsigned jobs, double time_s,
            const std::string& scenarios, std::size_t max_points, const outputs& out) {
  if (situation != "all" && situation != "S1" && situation != "S2" && situation != "S3" && situation != "S4")
    throw py::value_error(fmt::format("situation='{}': give S1, S2, S3, S4 or all", situation));
  if (trials < 1) throw py::value_error(fmt::format("trials={}: give at least 1", trials));
  if (files.empty()) throw py::value_error("give at least one rule file");
  sim::sweep_config c;
  std::vector<std::shared_ptr<const compiled_rules>> rules;
  try {
    for (const auto& v : vary) c.axes.push_back(sim::parse_vary(v));
    c.physics = physics_overrides(physics);
    c.trials = trials;
    c.seed = seed;
    c.time_limit_s = time_s;
    c.scenario_dir = batch_scenario_dir(scenarios, "sweep");
    if (situation != "all") c.situations = {situation};
    for (const auto& f : files) {
      check_situations(f, c.situations);
      c.rules_files.push_back(f.path);
      c.rules_hashes.push_back(sim::rules_hash(f.source));
      rules.push_back(f.rules);
    }
    sim::check_grid(c, max_points > 0 ? max_points : sim::default_max_points);
    std::string line;
    sim::sweep_point_physics(c, sim::load_sweep_scenarios(c), line);  // every point's values, before any run
  } catch (const sim::sweep_usage_error& e) {
    throw py::value_error(e.what());
  }
  auto svg_problem = out.count("svg") && !out.at("svg").empty() ? sim::sweep_svg_problem(c) : std::string();
  if (!svg_problem.empty()) throw py::value_error("svg: " + svg_problem);
  auto json = open_if(out, "json"), csv = open_if(out, "csv"), svg = open_if(out, "svg");
  sim::sweep_data d;
  auto& stop = sim::batch_stop_flag();
  stop.store(false);
  run_interruptible([&] { d = sim::run_sweep(rules, c, jobs); }, stop);
  texts t{{"json", sim::sweep_json(d)}, {"csv", sim::sweep_csv(d)}, {"table", sim::format_sweep(d)}};
  commit(json, t["json"]);
  commit(csv, t["csv"]);
  if (svg) {
    sim::write_sweep_svg(svg->stream(), d);
    svg->commit();
  }
  return t;
}
}  // namespace

void register_batch(py::module_& m) {
  m.def("experiment", &experiment);
  m.def("compare", &compare);
  m.def("sweep", &sweep);
}

}  // namespace sbs::py
