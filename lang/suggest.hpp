#pragma once
// "did you mean ...": the nearest known name to a misspelt one.
#include <string>
#include <string_view>
#include <vector>

namespace sbs {

/// The candidate nearest to `word` by edit distance, if near enough to be a likely typo
/// (at most 2 edits, or a third of the word's length for long words); "" when none is.
std::string nearest_name(std::string_view word, const std::vector<std::string>& candidates);

/// "; did you mean `forward-object`?" or "" (ready to append to a message).
std::string did_you_mean(std::string_view word, const std::vector<std::string>& candidates);

}  // namespace sbs
