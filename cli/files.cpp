#include "files.hpp"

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
#include "sim/data_dir.hpp"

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
using sim::data_kind;

bool exists(const std::string& path) {
  std::error_code ec;
  return fs::exists(path, ec);
}
}  // namespace

std::string resolve_scenario(const std::string& scen) {
  if (exists(scen)) return scen;
  auto p = sim::find_data_file(sim::data_folders(data_kind::scenarios), scen, data_kind::scenarios);
  return p.empty() ? scen : p.string();
}

std::string scenario_search_note(const std::string& scen) {
  if (exists(scen) || scen.empty() || scen.find("..") != std::string::npos || fs::path(scen).is_absolute()) return "";
  std::string file;
  for (char c : scen) file.push_back(static_cast<char>(std::tolower(static_cast<unsigned char>(c))));
  if (fs::path(file).extension() != ".toml") file += ".toml";
  return fmt::format("note: `{}` is not a file, nor a shipped scenario; {}\n",
                     scen, sim::looked_in(sim::data_folders(data_kind::scenarios), file, data_kind::scenarios));
}

std::string find_scenario_dir(const std::string& given) {
  const auto folders = sim::data_folders(data_kind::scenarios);
  if (!given.empty()) {  // a folder, else a shipped one's name ("e-puck")
    std::error_code ec;
    if (fs::is_directory(given, ec)) return given;
    return sim::find_data_subfolder(folders, given).string();
  }
  for (auto& f : folders)
    if (exists((f.dir / "s1.toml").string())) return f.dir.string();
  return "";
}

std::string scenario_dir_note(const std::string& cmd, const std::string& given) {
  const auto folders = sim::data_folders(data_kind::scenarios);
  if (given.empty())
    return fmt::format("sbs {}: no scenarios: {}\n", cmd, sim::looked_in(folders, "s1.toml", data_kind::scenarios));
  if (given.find("..") != std::string::npos || fs::path(given).is_absolute())
    return fmt::format("sbs {}: --scenarios: `{}` is not a folder\n", cmd, given);
  return fmt::format("sbs {}: --scenarios: `{}` is not a folder, nor a shipped one; {}\n", cmd, given,
                     sim::looked_in(folders, given + "/", data_kind::scenarios));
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
