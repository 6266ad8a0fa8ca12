#include "model_option.hpp"

#include <algorithm>
#include <filesystem>
#include <set>

#include <fmt/core.h>

#include "command.hpp"
#include "files.hpp"
#include "runtime/robot_model_file.hpp"
#include "sim/data_dir.hpp"

namespace sbs::cli {

namespace {
using sim::data_kind;

std::optional<robot_model> load_file(const std::string& path, int& code) {
  if (!check_input_file(path)) {
    code = exit_usage;
    return std::nullopt;
  }
  try {
    return load_robot_model(path);
  } catch (const robot_model_error& e) {
    fmt::print(stderr, "{}\n", e.what());  // FILE:LINE:COL: key 'K': ..., as scenario errors
    code = exit_failure;
    return std::nullopt;
  }
}
}  // namespace

std::optional<robot_model> load_model_option(const char* cmd, const std::string& value, int& code) {
  if (is_robot_model_path(value)) return load_file(value, code);
  const auto folders = sim::data_folders(data_kind::robots);
  if (auto file = sim::find_data_file(folders, value, data_kind::robots); !file.empty()) return load_file(file.string(), code);
  if (auto m = sim::find_robot_model(value)) return m;  // no file of that name: a built-in model
  fmt::print(stderr, "sbs {}: --model: no robot model '{}' (give a model's name or a .toml file); {}\n", cmd, value,
             sim::looked_in(folders, value + ".toml", data_kind::robots));
  code = exit_usage;
  return std::nullopt;
}

std::vector<robot_model> shipped_models(int& code) {
  // Every name the search knows: each robots/*.toml of its folders and the built-in models;
  // a name found twice is the first folder's, as --model NAME would take it.
  std::set<std::string> names;
  std::error_code ec;
  for (auto& f : sim::data_folders(data_kind::robots))
    for (auto& e : std::filesystem::directory_iterator(f.dir, ec))
      if (e.path().extension() == ".toml") names.insert(e.path().stem().string());
  for (auto& m : sim::built_in_models()) names.insert(std::string(m.name));
  std::vector<robot_model> out;
  for (auto& name : names) {
    try {
      if (auto m = sim::find_robot_model(name)) out.push_back(std::move(*m));
    } catch (const robot_model_error& e) {
      fmt::print(stderr, "{}\n", e.what());
      code = exit_failure;
    }
  }
  return out;
}

}  // namespace sbs::cli
