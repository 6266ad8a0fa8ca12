// `sbs check FILE... [--model NAME|FILE]`: parse and compile each file; print every diagnostic,
// and what each proximity threshold written in mm becomes on the robot model (each shipped
// one without --model).
#include <algorithm>

#include "command.hpp"
#include "diagnostics_output.hpp"
#include "model_option.hpp"
#include "runtime/robot_fit.hpp"

namespace {
struct check_args {
  std::vector<std::string> files;
  std::string model;  ///< --model; empty = every shipped model
};

const sbs::cli::command_registration check_command{"check", [](CLI::App& app, int& result) {
  auto* cmd = app.add_subcommand("check", "parse and compile .sbs files; print diagnostics");
  cmd->footer(  // the page's DESCRIPTION, EXAMPLES, OUTPUT and FILES (cli/docgen.cpp)
      "Parses each FILE and compiles its behavior sets, as every command does before it uses a file, and prints nothing when all is well. A problem is a diagnostic on standard error in GCC's form, FILE:LINE:COL: SEVERITY: MESSAGE [code], with the source line and a caret under the column; every error of every file is reported in one run (the codes: sbs(5), \"Diagnostics\"). A proximity threshold written in mm (object-threshold 20 mm) becomes a raw reading through a robot model's curve: without --model each shipped model is tried and a level beyond one's range is a warning; with --model it is an error. sbs lint goes further: dead rules, coverage gaps, ties.\n"
      "Examples:\n"
      "Check the paper's rules (the Khepera and the e-puck):\n"
      "  sbs check rules/yamada-saito.sbs\n"
      "A file whose thresholds are in mm, on the e-puck (the notes give each one's raw reading):\n"
      "  sbs check --model e-puck rules/experiments/yamada-saito-portable.sbs\n"
      "Output:\n"
      "Nothing on standard output. On standard error the diagnostics, and a note per threshold written in mm with the raw reading it is on the robot model; exit 0 when no file has errors (warnings are allowed), 1 when one has, 2 when one cannot be read.");
  auto a = std::make_shared<check_args>();
  cmd->add_option("FILE", a->files, ".sbs files")->required();
  cmd->add_option("--model", a->model,
                  "robot model (robots/NAME.toml or a .toml file) for thresholds given in mm; "
                  "default: each shipped model");
  cmd->callback([&result, a] {
    // 2 if a file or the model could not be read (usage), else 1 if one has errors.
    result = sbs::cli::exit_ok;
    std::vector<sbs::robot_model> robots;
    if (!a->model.empty()) {
      int code = sbs::cli::exit_ok;
      auto m = sbs::cli::load_model_option("check", a->model, code);
      if (!m) {
        result = code;
        return;
      }
      robots.push_back(std::move(*m));
    } else {
      robots = sbs::cli::shipped_models(result);
    }
    // Beyond the curve: an error on the model the user named, a warning on a shipped one
    // tried for them (the file may be meant for another robot).
    const auto beyond = a->model.empty() ? sbs::severity::warning : sbs::severity::error;
    for (auto& f : a->files) {
      int code = sbs::cli::exit_ok;
      std::string text;
      auto rules = sbs::cli::compile_and_report(f, &code, &text);
      if (!rules) {
        result = std::max(result, code);
        continue;
      }
      for (auto& robot : robots) {
        auto ds = sbs::threshold_diagnostics(rules->model, robot, true, beyond);
        auto readings = sbs::reading_diagnostics(rules->model, robot, text);  // levels no reading reaches
        ds.insert(ds.end(), readings.begin(), readings.end());
        sbs::cli::report(ds, text);
        if (sbs::has_errors(ds)) result = std::max<int>(result, sbs::cli::exit_failure);
      }
    }
  });
}};
}  // namespace
