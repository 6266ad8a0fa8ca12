#pragma once
// One behavior set's compiled table as JSON, the shape of `sbs table --format json`'s `sets`
// (docs/commands.md): name, description, extends, form, size, members in precedence order,
// rows (conditions -> behavior -> action, with the feasible states in each), truncated.
#include <nlohmann/json.hpp>

#include "compile.hpp"

namespace sbs {

/// Set `set` (an index of rules.model.sets) as above.
nlohmann::json set_table_json(const compiled_rules& rules, int set);

}  // namespace sbs
