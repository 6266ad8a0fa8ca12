#pragma once
// A robot model as data: robots/NAME.toml -> sbs::robot_model, so a new robot is a file, not
// a fork. Every key is checked (unknown keys refused, ranges, the 8 mounts, the curves) and an
// error names FILE:LINE:COL and the key, as scenario files do. The format: docs/robots.md.
#include <filesystem>
#include <stdexcept>
#include <string>

#include "runtime/robot_model.hpp"

namespace sbs {

/// A bad robot model file. what() reads "FILE:LINE:COL: key 'body.diameter_mm': message".
class robot_model_error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Reads and checks a robot model file (at most 8 MiB, like a scenario). Throws
/// robot_model_error naming the file, the place and the key.
robot_model load_robot_model(const std::string& path);

/// The same from text; `file` names it in messages.
robot_model parse_robot_model(const std::string& text, const std::string& file);

/// Whether a `--model` value or a scenario's `model` is a file's path (it has a '/' or ends in
/// ".toml"), not a model's name ("khepera", "e-puck": found by name, sim/data_dir.hpp).
bool is_robot_model_path(const std::string& name_or_path);

}  // namespace sbs
