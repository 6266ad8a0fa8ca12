// `sbs check FILE... [--model NAME|FILE] [--format text|json]`: parse and compile each file; print
// every diagnostic, and what each proximity threshold written in mm becomes on the robot model
// (each shipped one without --model); text to stderr, json to stdout.
#include <algorithm>

#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include "check_file.hpp"
#include "command.hpp"
#include "diagnostics_output.hpp"
#include "model_option.hpp"
#include "lang/diagnostic_json.hpp"

namespace {
struct check_args {
  std::vector<std::string> files;
  std::string model;  ///< --model; empty = every shipped model
  std::string format = "text";  ///< --format: text (stderr) or json (stdout)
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
  cmd->add_option("--format", a->format, "text (stderr; the default) or json (stdout)")->check(CLI::IsMember({"text", "json"}));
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
    nlohmann::json out = nlohmann::json::array();
    for (auto& f : a->files) {
      std::string text;
      auto c = sbs::cli::check_compiled(sbs::compile_file(f, text), text, robots, beyond);
      if (a->format == "json")
        for (auto& d : c.found) out.push_back(sbs::diagnostic_json(d, f));
      else
        sbs::cli::report(c.found, text);
      if (c.unreadable) result = std::max<int>(result, sbs::cli::exit_usage);
      else if (sbs::has_errors(c.found)) result = std::max<int>(result, sbs::cli::exit_failure);
    }
    if (a->format == "json") fmt::print("{}\n", nlohmann::json{{"diagnostics", out}}.dump(2));
  });
}};
}  // namespace
