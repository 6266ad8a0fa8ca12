#pragma once
// One static trial's record in a results JSON (`trial_results` of sbs experiment and sbs
// sweep): written and read in one place, so both commands' records are the same shape.
#include <string>

#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include "lab/experiment.hpp"
#include "lab/experiment_report.hpp"

namespace sbs::sim {

/// The value of `key` in the object `j`; throws experiment_error "FILE: missing key 'KEY'" or
/// "... has the wrong type".
template <class T>
T json_key(const nlohmann::json& j, const char* key, const std::string& file) {
  if (!j.is_object() || !j.contains(key)) throw experiment_error(fmt::format("{}: missing key '{}'", file, key));
  try {
    return j.at(key).get<T>();
  } catch (const nlohmann::json::exception&) {
    throw experiment_error(fmt::format("{}: key '{}' has the wrong type", file, key));
  }
}

/// The trial as an object: situation, index, seed, success, the times (s), fired, world, with
/// `lines` its line counts, and `changes` (each robot's situation changes) when it has them.
nlohmann::json trial_to_json(const trial_result& t, bool lines);
/// Reads an object written by trial_to_json (`lines`: it must carry the line counts); throws
/// experiment_error naming the trial and robot for a `changes` entry it cannot read.
trial_result trial_from_json(const nlohmann::json& j, const std::string& file, bool lines);

}  // namespace sbs::sim
