// sbs.check and sbs.lint: the diagnostics `sbs check --format json` and `sbs lint --format json`
// write, as JSON text (python/sbs/__init__.py makes them objects).
#include <fmt/core.h>
#include <nlohmann/json.hpp>
#include <pybind11/stl.h>

#include "check_file.hpp"
#include "core.hpp"
#include "model_option.hpp"
#include "lang/diagnostic_json.hpp"
#include "lang/lint.hpp"
#include "lang/lint_report.hpp"
#include "runtime/robot_fit.hpp"
#include "runtime/robot_model_file.hpp"
#include "sim/data_dir.hpp"

namespace sbs::py {
namespace {
namespace py = pybind11;

// model=NAME|FILE as the commands' --model: a file, else a shipped model's name.
robot_model named_model(const std::string& value) {
  try {
    if (is_robot_model_path(value)) return load_robot_model(value);
    const auto folders = sim::data_folders(sim::data_kind::robots);
    if (auto file = sim::find_data_file(folders, value, sim::data_kind::robots); !file.empty())
      return load_robot_model(file.string());
    if (auto m = sim::find_robot_model(value)) return *m;
    throw py::value_error(fmt::format("model='{}': no robot model of that name (give a model's name or a .toml "
                                      "file); {}", value, sim::looked_in(folders, value + ".toml", sim::data_kind::robots)));
  } catch (const robot_model_error& e) {
    throw scenario_failure(e.what());
  }
}

std::string diagnostics_text(const diagnostics& ds, const std::string& file) {
  nlohmann::json out = nlohmann::json::array();
  for (auto& d : ds) out.push_back(diagnostic_json(d, file));
  return nlohmann::json{{"diagnostics", out}}.dump();
}

// `sbs check`: the compiler's findings, then each robot model's (each shipped one without a model).
std::string check(const compile_output& out, const std::string& file, const std::string& text, const std::string& model) {
  std::vector<robot_model> robots;
  int code = 0;
  if (model.empty()) robots = cli::shipped_models(code);
  else robots.push_back(named_model(model));
  const auto beyond = model.empty() ? severity::warning : severity::error;
  return diagnostics_text(cli::check_compiled(out, text, robots, beyond).found, file);
}

// `sbs lint`: check, then the analyses, with the robot's limits (the Khepera by default).
std::string lint(const std::string& text, const std::string& file, const std::string& model, std::size_t max_cubes,
                 double budget) {
  robot_model robot = model.empty() ? robot_model{} : named_model(model);
  lint_options opt;
  opt.max_cubes = max_cubes;
  opt.budget_seconds = budget;
  opt.extra_checks = [&](const sbs::model& m) {
    auto ds = threshold_diagnostics(m, robot, false, severity::error);
    auto speeds = speed_diagnostics(m, robot);
    ds.insert(ds.end(), speeds.begin(), speeds.end());
    auto readings = reading_diagnostics(m, robot, text);
    ds.insert(ds.end(), readings.begin(), readings.end());
    return ds;
  };
  nlohmann::json diagnostics = nlohmann::json::array(), coverage = nlohmann::json::array();
  lint_result r;
  {
    py::gil_scoped_release no_gil;  // the analyses may take seconds
    r = lint_source(text, file, opt);
  }
  append_lint_json(r, file, diagnostics, coverage);
  return nlohmann::json{{"diagnostics", diagnostics}, {"coverage", coverage}}.dump();
}

// A file that cannot be read: the `[file]` diagnostic, as `sbs lint --format json` gives it.
std::optional<std::string> read_or_report(const std::string& path, std::string& json) {
  std::string error;
  auto text = read_source_file(path, error);
  if (!text)
    json = nlohmann::json{{"diagnostics", {{{"file", path}, {"line", 0}, {"column", 0}, {"severity", "error"},
                                            {"code", "file"}, {"message", fmt::format("cannot read `{}`: {}", path, error)},
                                            {"subject", path}}}}}.dump();
  return text;
}
}  // namespace

void register_diagnostics(py::module_& m) {
  m.def("check_file", [](const std::string& path, const std::string& model) {
    std::string text;
    auto out = compile_file(path, text);
    return check(out, path, text, model);
  });
  m.def("check_text", [](const std::string& text, const std::string& name, const std::string& model) {
    return check(compile_source(text, name), name, text, model);
  });
  m.def("lint_file", [](const std::string& path, const std::string& model, std::size_t max_cubes, double budget) {
    std::string json;
    auto text = read_or_report(path, json);
    return text ? lint(*text, path, model, max_cubes, budget) : json;
  });
  m.def("lint_text", [](const std::string& text, const std::string& name, const std::string& model,
                        std::size_t max_cubes, double budget) { return lint(text, name, model, max_cubes, budget); });
  m.def("default_lint_budget", [] { return lint_options{}.budget_seconds; });
}

}  // namespace sbs::py
