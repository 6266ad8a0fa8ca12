// The one search for scenarios, rule files and robot models by name (data_dir.hpp).
#include "sim/data_dir.hpp"

#include <algorithm>
#include <cctype>
#include <cstdlib>

#include <fmt/format.h>

#include "runtime/robot_model_file.hpp"

namespace sbs::embedded {  // cmake/embed.cmake: robots/*.toml as they were at build time
extern const std::string_view khepera_toml;
extern const std::string_view e_puck_toml;
}  // namespace sbs::embedded

namespace sbs::sim {
namespace built_in_paths {  // data_dir_paths.cpp
extern const char clone_dir[];
extern const char configured_share[];
}  // namespace built_in_paths

namespace fs = std::filesystem;

namespace {
constexpr const char* above_scenario = "above the scenario";

/// A compiled-in path without its mark: "sbs-clone-dir=/src/sbs" -> "/src/sbs".
fs::path after_mark(const char* marked) {
  const std::string_view s(marked);
  return fs::path(std::string(s.substr(s.find('=') + 1)));
}

/// KIND's folder in a data folder laid out as share/sbs is: scenarios/, rules/, robots/.
fs::path in_share(const fs::path& root, data_kind kind) {
  switch (kind) {
    case data_kind::scenarios: return root / "scenarios";
    case data_kind::rules: return root / "rules";
    case data_kind::robots: break;
  }
  return root / "robots";
}

/// The same in a clone, whose scenarios are in sim/scenarios/.
fs::path in_clone(const fs::path& root, data_kind kind) {
  return kind == data_kind::scenarios ? root / "sim/scenarios" : in_share(root, kind);
}

bool is_dir(const fs::path& p) {
  std::error_code ec;
  return fs::is_directory(p, ec);
}

/// A name, not a path: no `..`, not absolute, not empty (a name never leaves its folders).
bool plain_name(const std::string& name) {
  return !name.empty() && name.find("..") == std::string::npos && !fs::path(name).is_absolute();
}

const char* extension(data_kind kind) { return kind == data_kind::rules ? ".sbs" : ".toml"; }
}  // namespace

std::vector<data_folder> data_folders(data_kind kind, const fs::path& scenario_dir) {
  std::vector<data_folder> out;
  auto add = [&out](fs::path dir, std::string why) {
    dir = dir.lexically_normal();
    if (dir.has_parent_path() && dir.filename().empty()) dir = dir.parent_path();  // "a/b/" -> "a/b"
    for (auto& f : out)
      if (f.dir == dir) return;  // one folder named twice (the prefix installed in is the one configured)
    out.push_back({std::move(dir), std::move(why)});
  };
  if (kind == data_kind::robots && !scenario_dir.empty()) {
    std::error_code ec;
    fs::path d = fs::absolute(scenario_dir, ec);
    if (ec) d = scenario_dir;
    d = d.lexically_normal();
    if (d.has_parent_path() && d.filename().empty()) d = d.parent_path();
    add(d / "robots", "the scenario's folder");
    while (d.has_parent_path() && d != d.parent_path()) {
      d = d.parent_path();
      add(d / "robots", above_scenario);
    }
  }
  if (const char* env = std::getenv("SBS_SCENARIOS"); kind == data_kind::scenarios && env && *env)
    add(env, "$SBS_SCENARIOS");
  if (const char* env = std::getenv("SBS_DATA_DIR"); env && *env) add(in_share(env, kind), "$SBS_DATA_DIR");
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec && exe.parent_path().filename() == "bin")  // PREFIX/bin/sbs: relocatable
    add(in_share(exe.parent_path().parent_path() / "share/sbs", kind), "the prefix sbs is installed in");
  add(in_clone(after_mark(built_in_paths::clone_dir), kind), "the clone sbs was built from");
  add(in_share(after_mark(built_in_paths::configured_share), kind), "the prefix configured at build time");
  // The .deb installs under /usr whatever the prefix it was configured with; without /proc (a
  // bare chroot) only this finds its files.
  if (is_dir("/usr/share/sbs")) add(in_share("/usr/share/sbs", kind), "Debian's");
  return out;
}

fs::path find_data_file(const std::vector<data_folder>& folders, const std::string& name, data_kind kind) {
  if (!plain_name(name)) return {};
  std::vector<std::string> names{name};
  if (kind == data_kind::scenarios) {  // "S1" is s1.toml
    std::string lower;
    for (char c : name) lower.push_back(static_cast<char>(std::tolower(static_cast<unsigned char>(c))));
    if (lower != name) names.push_back(lower);
  }
  std::error_code ec;
  for (auto& f : folders)
    for (auto& n : names) {
      fs::path p = f.dir / n;
      if (p.extension() != extension(kind)) p += extension(kind);
      if (fs::is_regular_file(p, ec)) return p;
    }
  return {};
}

fs::path find_data_subfolder(const std::vector<data_folder>& folders, const std::string& name) {
  if (!plain_name(name)) return {};
  for (auto& f : folders)
    if (is_dir(f.dir / name)) return f.dir / name;
  return {};
}

const std::vector<built_in_model>& built_in_models() {
  static const std::vector<built_in_model> models{{"e-puck", embedded::e_puck_toml}, {"khepera", embedded::khepera_toml}};
  return models;
}

std::optional<robot_model> find_robot_model(const std::string& name, const fs::path& scenario_dir) {
  const fs::path file = find_data_file(data_folders(data_kind::robots, scenario_dir), name, data_kind::robots);
  if (!file.empty()) return load_robot_model(file.string());
  for (auto& m : built_in_models())
    if (m.name == name) return parse_robot_model(std::string(m.text), fmt::format("robots/{}.toml (built into sbs)", m.name));
  return std::nullopt;
}

std::string looked_in(const std::vector<data_folder>& folders, const std::string& file, data_kind kind) {
  std::string out = fmt::format("looked for `{}` in:", file);
  for (auto& f : folders) {
    if (f.why == above_scenario) continue;  // said once, on the scenario's own folder's line
    const bool first = f.why == "the scenario's folder";
    out += fmt::format("\n  `{}` ({}{}){}", f.dir.string(), f.why, is_dir(f.dir) ? "" : "; no such folder",
                       first ? ", then robots/ in each folder above it" : "");
  }
  if (kind == data_kind::robots) {
    std::string names;
    for (auto& m : built_in_models()) names += fmt::format("{}{}", names.empty() ? "" : ", ", m.name);
    out += fmt::format("\n  and among the robot models built into sbs: {}", names);
  }
  return out;
}

}  // namespace sbs::sim
