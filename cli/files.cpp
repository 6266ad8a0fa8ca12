#include "files.hpp"

#include "data_dir.hpp"
#include "overwrite_guard.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <vector>

#include <fmt/core.h>

#include "lang/diagnostic_printer.hpp"

namespace sbs::cli {

namespace fs = std::filesystem;

bool check_input_file(const std::string& path) {
  std::string reason;
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) {
    reason = std::strerror(errno);
  } else if (S_ISDIR(st.st_mode)) {
    reason = "is a directory";
  } else if (!S_ISREG(st.st_mode)) {
    // Not opened: a FIFO's open waits for a writer, and closing it would end that writer.
    if (::access(path.c_str(), R_OK) != 0) reason = std::strerror(errno);
  } else {
    int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) reason = std::strerror(errno);
    else ::close(fd);
  }
  if (reason.empty()) return true;
  diagnostics ds;
  ds.push_back({path, {}, severity::error, "file", fmt::format("cannot read `{}`: {}", path, reason), path, {}});
  fmt::print(stderr, "{}", format_diagnostics(ds, ""));
  return false;
}

namespace {
/// Where shipped scenario names are looked up: $SBS_SCENARIOS, ./sim/scenarios, then the
/// shipped folder (data_dir.hpp: a clone's sim/scenarios or share/sbs/scenarios).
std::vector<fs::path> scenario_dirs() {
  std::vector<fs::path> dirs;
  if (const char* env = std::getenv("SBS_SCENARIOS"); env && *env) dirs.emplace_back(env);
  dirs.emplace_back("sim/scenarios");
  dirs.push_back(shipped_data().scenarios);
  return dirs;
}
}  // namespace

std::string resolve_scenario(const std::string& scen) {
  std::error_code ec;
  if (fs::exists(scen, ec)) return scen;
  if (scen.find('/') != std::string::npos) return scen;
  std::string lower;
  for (char c : scen) lower.push_back(static_cast<char>(std::tolower(static_cast<unsigned char>(c))));
  for (auto& d : scenario_dirs())
    for (const auto& name : {lower + ".toml", lower})
      if (fs::is_regular_file(d / name, ec)) return (d / name).string();
  return scen;
}

std::string scenario_search_note(const std::string& scen) {
  std::error_code ec;
  if (scen.find('/') != std::string::npos || fs::exists(scen, ec)) return "";
  std::string lower, dirs;
  for (char c : scen) lower.push_back(static_cast<char>(std::tolower(static_cast<unsigned char>(c))));
  for (auto& d : scenario_dirs()) dirs += (dirs.empty() ? "" : ", ") + fmt::format("`{}`", d.string());
  return fmt::format("note: `{}` is not a file, nor a shipped scenario; looked for `{}.toml` in {} "
                     "($SBS_SCENARIOS names a folder of scenarios; $SBS_DATA_DIR one with scenarios/ and rules/)\n",
                     scen, lower, dirs);
}

std::string find_scenario_dir(const std::string& given) {
  if (!given.empty()) return given;
  std::error_code ec;
  for (auto& d : scenario_dirs())
    if (fs::exists(d / "s1.toml", ec)) return d.string();
  return shipped_data().scenarios.string();
}

std::unique_ptr<output_file> open_output(const std::string& cmd, const std::string& path) {
  try {
    return std::make_unique<output_file>(path);
  } catch (const output_error& e) {
    fmt::print(stderr, "sbs {}: error: {}\n", cmd, e.what());
    return nullptr;
  }
}

bool commit_output(const std::string& cmd, output_file& f) {
  try {
    f.commit();
    return true;
  } catch (const output_error& e) {
    fmt::print(stderr, "sbs {}: error: {}\n", cmd, e.what());
    return false;
  }
}

CLI::Option* add_output_option(CLI::App* cmd, const std::string& flag, std::string& target, const std::string& help,
                               const std::string& type_name) {
  const std::string what = type_name == "DIR" ? "a folder name" : "a file name";
  if (type_name == "DIR") register_output_dir(cmd, flag, &target, [](const fs::path&) { return true; });
  else register_output(cmd, flag, &target);
  return cmd
      ->add_option_function<std::string>(
          flag,
          [flag, what, &target](const std::string& s) {
            if (s.empty()) throw CLI::ValidationError(flag, "needs " + what + ", got ''");
            // Every output is a file: `-` is not standard output (give /dev/stdout), nor a
            // file named `-` written by surprise.
            if (s == "-")
              throw CLI::ValidationError(flag, "needs " + what + ", got '-' (outputs are files, not standard "
                                         "output: give /dev/stdout, or ./- for a file named '-')");
            target = s;
          },
          help)
      ->type_name(type_name);
}

}  // namespace sbs::cli
