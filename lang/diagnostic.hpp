#pragma once
// Diagnostics: what check and lint say about a file. Printed GCC style by diagnostic_printer.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "source.hpp"

namespace sbs {

enum class severity { error, warning, note };

/// A note attached to a diagnostic ("first defined here", "taken by B-18").
struct diagnostic_note {
  source_pos pos;       ///< may be unknown
  std::string message;
};

/// What a finding that is not exact rests on: lint's analysis of a set passed its budget and
/// the share comes from uniform samples of feasible states (docs/lint.md, "Budget").
struct diagnostic_estimate {
  double share = 0;             ///< hits / samples
  double low = 0, high = 0;     ///< 95% interval of the share (Wilson)
  std::uint64_t samples = 0;    ///< feasible states drawn
  std::uint64_t hits = 0;       ///< of those, states with the property
};

/// One finding. `code` is the bracketed code of docs/language.md: syntax, unknown-name, duplicate,
/// unit, cycle, situation-gap, situation-overlap, unsatisfiable, dead-rule, coverage-gap,
/// unused, tie.
struct diagnostic {
  std::string file;
  source_pos pos;
  sbs::severity severity = severity::error;
  std::string code;
  std::string message;
  std::string subject;                 ///< behavior ID or name the finding is about
  std::vector<diagnostic_note> notes;  ///< related places, printed under the finding
  bool exact = true;                   ///< false: lint gave up on the analysis behind it
  std::optional<diagnostic_estimate> estimate = std::nullopt;  ///< the sampled share, when not exact
};

using diagnostics = std::vector<diagnostic>;

inline bool has_errors(const diagnostics& ds) {
  for (auto& d : ds)
    if (d.severity == severity::error) return true;
  return false;
}

}  // namespace sbs
