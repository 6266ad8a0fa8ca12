#pragma once
// Every name of a .sbs file where it is written: declarations and uses, with their kind, from
// the syntax tree alone (no resolution needed, so it works on a file with errors). The editor
// queries (definition, references, rename, hover) are look-ups in this index.
#include <string>
#include <string_view>
#include <vector>

#include "ast.hpp"

namespace sbs {

/// What a name names. Each kind is its own namespace (a state and an action may share a name).
enum class name_kind { group, state, action, set, situation, behavior, parameter };

/// "state", "action", "sensor group", ...
std::string_view name_kind_text(name_kind k);

/// One place a name is written.
struct name_occurrence {
  name_kind kind = name_kind::state;
  std::string name;
  source_pos pos;            ///< the first byte of the name (1-based line, byte column)
  bool declaration = false;  ///< where it is defined (else a use)
  /// Byte column just past the name (names are single-line tokens).
  int end_column() const { return pos.column + static_cast<int>(name.size()); }
};

/// The names of one file, in file order.
struct name_index {
  std::vector<name_occurrence> occurrences;

  /// The occurrence whose name covers (line, byte column), or nullptr. The column just past a
  /// name counts too, so a cursor at the end of a word finds it.
  const name_occurrence* at(int line, int column) const;
  /// The first declaration of (kind, name), or nullptr.
  const name_occurrence* declaration_of(name_kind kind, std::string_view name) const;
  /// Every occurrence of (kind, name), declarations included, in file order.
  std::vector<const name_occurrence*> occurrences_of(name_kind kind, std::string_view name) const;
  /// The declared names of one kind, in file order, each once.
  std::vector<std::string> declared(name_kind kind) const;
};

/// Indexes every name of `file`: groups, states, actions, sets, situations, behavior IDs and
/// recognizer parameters, declared and used (percepts' groups and `push-group`'s, IF parts and
/// `never`, `then` and `default`, `extends` and `->`, `initial`).
name_index index_names(const ast::file& file);

/// True when `text` is an identifier of docs/language.md and not a keyword.
bool is_identifier(std::string_view text);

/// The keywords of docs/language.md (not usable as names).
const std::vector<std::string>& keywords();

}  // namespace sbs
