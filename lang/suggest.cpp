#include "suggest.hpp"

#include <algorithm>
#include <cctype>

#include <fmt/core.h>

namespace sbs {

namespace {
// Levenshtein distance, case-insensitive (a case slip costs nothing: `Forward` ~ `forward`).
size_t distance(std::string_view a, std::string_view b) {
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diag = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      size_t up = row[j];
      bool same = std::tolower(static_cast<unsigned char>(a[i - 1])) ==
                  std::tolower(static_cast<unsigned char>(b[j - 1]));
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (same ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}
}  // namespace

std::string nearest_name(std::string_view word, const std::vector<std::string>& candidates) {
  if (word.size() > 200) return "";
  size_t best = SIZE_MAX;
  std::string found;
  for (auto& c : candidates) {
    if (c.size() > 200) continue;
    size_t d = distance(word, c);
    if (d < best) best = d, found = c;
  }
  size_t limit = std::max<size_t>(2, word.size() / 3);
  return best <= limit && best < std::max(word.size(), found.size()) ? found : "";
}

std::string did_you_mean(std::string_view word, const std::vector<std::string>& candidates) {
  auto n = nearest_name(word, candidates);
  return n.empty() ? "" : fmt::format("; did you mean `{}`?", n);
}

}  // namespace sbs
