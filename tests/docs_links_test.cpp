// The repository stands alone: no file refers to the project's private contracts outside it
// (only script/ tools that run checks may), every relative link and image of README.md,
// CHANGELOG.md, docs/ and rules/ names a file that exists, and so does every docs/NAME.md
// a source file or doc names. Anchors (`#section`) are not checked: a section may be renamed.
#include <doctest/doctest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

/// Folders that are not the repository's own text: git's, builds, packages, a demo's output.
bool skipped_dir(const fs::path& p) {
  const std::string n = p.filename().string();
  return n == ".git" || n.rfind("build", 0) == 0 || n == "node_modules" || n == "results";
}

/// Every file of the source tree, its path relative to the tree, outside skipped folders.
std::vector<fs::path> tree_files() {
  std::vector<fs::path> out;
  const fs::path root(SBS_SOURCE_DIR);
  for (auto it = fs::recursive_directory_iterator(root); it != fs::recursive_directory_iterator(); ++it) {
    if (it->is_directory() && skipped_dir(it->path())) {
      it.disable_recursion_pending();
      continue;
    }
    if (it->is_regular_file()) out.push_back(fs::relative(it->path(), root));
  }
  std::sort(out.begin(), out.end());
  return out;
}

bool is_binary(const std::string& text) { return text.find('\0', 0) != std::string::npos; }

/// The markdown files whose links are checked.
bool is_doc(const fs::path& rel) {
  const std::string s = rel.generic_string();
  if (rel.extension() != ".md") return false;
  return s == "README.md" || s == "CHANGELOG.md" || s.rfind("docs/", 0) == 0 || s.rfind("rules/", 0) == 0;
}

/// The link targets of one markdown line, outside inline code.
std::vector<std::string> link_targets(std::string line) {
  static const std::regex code("(`+)[^`]*?\\1"), link("!?\\[[^\\]]*\\]\\(\\s*<?([^)\\s>]+)>?(\\s+\"[^\"]*\")?\\s*\\)");
  line = std::regex_replace(line, code, "");
  std::vector<std::string> out;
  for (std::sregex_iterator m(line.begin(), line.end(), link), end; m != end; ++m) out.push_back((*m)[1].str());
  return out;
}

/// Why `target`, linked from the doc `rel`, is broken, or "" when it names a file that exists.
std::string broken(const fs::path& rel, std::string target) {
  if (target.rfind("http://", 0) == 0 || target.rfind("https://", 0) == 0 || target.rfind("mailto:", 0) == 0 ||
      target.rfind('#', 0) == 0)
    return "";
  if (auto hash = target.find('#'); hash != std::string::npos) target.resize(hash);
  if (target.rfind('/', 0) == 0) return "an absolute path: links are relative to the file";
  const fs::path p = fs::path(SBS_SOURCE_DIR) / rel.parent_path() / target;
  return fs::exists(p) ? "" : "no such file";
}

// The findings, one a line in the failure's message: none expected.
void check_none(const std::vector<std::string>& found) {
  std::string list;
  for (auto& f : found) list += f + "\n";
  CAPTURE(list);
  CHECK(found.empty());
}

}  // namespace

TEST_CASE("no file refers to the contracts outside the repository, except script/ tools") {
  // Spelt in pieces, so that this file does not name them itself.
  const std::vector<std::string> needles{std::string("..") + "/shared", std::string("shared") + "/spec"};
  std::size_t scanned = 0;
  std::vector<std::string> found;
  for (auto& rel : tree_files()) {
    if (rel.generic_string().rfind("script/", 0) == 0) continue;
    const std::string text = slurp(fs::path(SBS_SOURCE_DIR) / rel);
    if (is_binary(text)) continue;
    ++scanned;
    auto lines = lines_of(text);
    for (std::size_t i = 0; i < lines.size(); ++i)
      for (auto& n : needles)
        if (lines[i].find(n) != std::string::npos) found.push_back(rel.generic_string() + ":" + std::to_string(i + 1) + ": " + lines[i]);
  }
  CHECK(scanned > 100);  // the tree was found
  check_none(found);
}

TEST_CASE("every relative link and image in README.md, CHANGELOG.md, docs/ and rules/ names a file that exists") {
  std::size_t links = 0;
  std::vector<std::string> bad;
  for (auto& rel : tree_files()) {
    if (!is_doc(rel)) continue;
    auto lines = lines_of(slurp(fs::path(SBS_SOURCE_DIR) / rel));
    bool fenced = false;
    for (std::size_t i = 0; i < lines.size(); ++i) {
      if (lines[i].rfind("```", 0) == 0) fenced = !fenced;
      if (fenced) continue;
      for (auto& t : link_targets(lines[i])) {
        ++links;
        if (auto why = broken(rel, t); !why.empty())
          bad.push_back(rel.generic_string() + ":" + std::to_string(i + 1) + ": (" + t + "): " + why);
      }
    }
  }
  CHECK(links > 50);  // the docs were read
  check_none(bad);
}

TEST_CASE("every docs/NAME.md that a source file or a doc names exists") {
  static const std::regex named("(^|[^A-Za-z0-9_./-])docs/([A-Za-z0-9_-]+\\.md)");
  std::size_t mentions = 0;
  std::vector<std::string> bad;
  for (auto& rel : tree_files()) {
    if (rel == fs::path("tests/docs_links_test.cpp")) continue;  // its examples name pages on purpose
    const std::string text = slurp(fs::path(SBS_SOURCE_DIR) / rel);
    if (is_binary(text)) continue;
    auto lines = lines_of(text);
    for (std::size_t i = 0; i < lines.size(); ++i)
      for (std::sregex_iterator m(lines[i].begin(), lines[i].end(), named), end; m != end; ++m) {
        ++mentions;
        if (!fs::exists(fs::path(SBS_SOURCE_DIR) / "docs" / (*m)[2].str()))
          bad.push_back(rel.generic_string() + ":" + std::to_string(i + 1) + ": docs/" + (*m)[2].str());
      }
  }
  CHECK(mentions > 50);
  check_none(bad);
}

TEST_CASE("the link reader: links and images outside code, anchors dropped, absolute paths refused") {
  CHECK(link_targets("see [a](docs/a.md) and ![pic](img/p.png \"title\")") ==
        std::vector<std::string>{"docs/a.md", "img/p.png"});
  CHECK(link_targets("`[not](a link)` but [one](x.md#part)") == std::vector<std::string>{"x.md#part"});
  CHECK(broken("docs/x.md", "https://example.org/") == "");
  CHECK(broken("docs/x.md", "#local") == "");
  CHECK(broken("docs/x.md", "tutorial.md#where-next") == "");
  CHECK(broken("docs/x.md", "../README.md") == "");
  CHECK(broken("docs/x.md", "no-such-page.md") == "no such file");
  CHECK(broken("README.md", "/etc/passwd") != "");
}
