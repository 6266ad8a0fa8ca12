// An output never overwrites an input (cli/overwrite_guard.hpp).
#include "overwrite_guard.hpp"

#include <sys/stat.h>

#include <cerrno>
#include <map>
#include <optional>

#include <fmt/core.h>

#include "files.hpp"
#include "lab/experiment.hpp"
#include "runtime/robot_model_file.hpp"
#include "sim/data_dir.hpp"
#include "sim/scenario.hpp"

namespace sbs::cli {

namespace {

namespace fs = std::filesystem;

struct input_entry {
  std::string name;
  const std::string* one = nullptr;
  const std::vector<std::string>* many = nullptr;
  std::string what;
  input_kind kind = input_kind::file;
};

struct output_entry {
  std::string flag;
  const std::string* target = nullptr;
  std::function<bool(const fs::path&)> writes;  ///< set for a folder
};

struct registry {
  std::vector<input_entry> inputs;
  std::vector<output_entry> outputs;
};

std::map<const CLI::App*, registry>& registries() {
  static std::map<const CLI::App*, registry> r;
  return r;
}

/// Which file a path is: a regular file by (st_dev, st_ino) (stat follows symlinks); a path
/// with nothing there by its normalized absolute form. Anything else (a device, a FIFO, a
/// folder) is compared with nothing: it is written in place or refused by the writer.
struct identity {
  bool regular = false, missing = false;
  dev_t dev{};
  ino_t ino{};
  fs::path norm;
};

identity identify(const std::string& path) {
  identity id;
  std::error_code ec;
  fs::path abs = fs::absolute(path, ec);
  if (ec) abs = path;
  id.norm = fs::weakly_canonical(abs, ec);
  if (ec) id.norm = abs.lexically_normal();
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0) {
    id.regular = S_ISREG(st.st_mode);
    id.dev = st.st_dev;
    id.ino = st.st_ino;
  } else {
    id.missing = errno == ENOENT;
  }
  return id;
}

bool same_file(const identity& a, const identity& b) {
  if (a.regular && b.regular) return a.dev == b.dev && a.ino == b.ino;
  return a.missing && b.missing && a.norm == b.norm;
}

/// One file an input flag names, and how a message says what it is.
struct input_file {
  std::string path, description;
  identity id;
};

bool is_regular(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

/// The files a scenario reads: itself, its includes, its robot models. Loaded only when it is
/// a regular file (a FIFO's open would wait), quietly: its errors are the command's to report.
std::vector<std::string> scenario_files(const std::string& path) {
  if (!is_regular(path)) return {path};
  try {
    return sim::load_scenario(path).files;
  } catch (const std::exception&) {
    return {path};
  }
}

void expand(const input_entry& e, const std::string& value, std::vector<input_file>& out) {
  if (e.kind == input_kind::file) {
    if (!value.empty()) out.push_back({value, fmt::format("{} {}", e.what, e.name), identify(value)});
    return;
  }
  if (e.kind == input_kind::robot_model) {
    if (value.empty()) return;
    // A file, or a name the one search finds (a built-in model has no file to overwrite).
    const std::string path = is_robot_model_path(value)
                                 ? value
                                 : sim::find_data_file(sim::data_folders(sim::data_kind::robots), value,
                                                       sim::data_kind::robots).string();
    if (!path.empty()) out.push_back({path, fmt::format("{} {}", e.what, e.name), identify(path)});
    return;
  }
  if (e.kind == input_kind::scenario) {
    if (value.empty()) return;
    const std::string path = resolve_scenario(value);
    auto files = scenario_files(path);
    for (std::size_t i = 0; i < files.size(); ++i)
      out.push_back({files[i],
                     i == 0 ? fmt::format("{} {}", e.what, e.name)
                            : fmt::format("a file {} {} reads (an include or a robot model of `{}`)", e.what, e.name, path),
                     identify(files[i])});
    return;
  }
  // A batch's folder: the scenarios of the four situations and the twelve changes.
  const std::string dir = find_scenario_dir(value);
  const std::string where = value.empty() ? fmt::format("the scenario folder `{}` (--scenarios)", dir)
                                          : fmt::format("{} `{}`", e.name, dir);
  std::vector<std::string> tasks;
  for (const char* s : {"S1", "S2", "S3", "S4"}) tasks.push_back(sim::situation_scenario_path(dir, s));
  for (const auto& [from, to] : sim::all_transitions()) tasks.push_back(sim::transition_scenario_path(dir, from, to));
  for (const auto& t : tasks) {
    if (!is_regular(t)) continue;
    for (const auto& f : scenario_files(t))
      out.push_back({f, fmt::format("a file {} reads from {}", e.what, where), identify(f)});
  }
}

/// `p` relative to `dir` when it lies inside it, else nullopt.
std::optional<fs::path> inside(const fs::path& p, const fs::path& dir) {
  auto rel = p.lexically_relative(dir);
  if (rel.empty() || *rel.begin() == ".." || rel == ".") return std::nullopt;
  return rel;
}

}  // namespace

void register_input(const CLI::App* cmd, const std::string& name, const std::string* target, const std::string& what,
                    input_kind kind) {
  registries()[cmd].inputs.push_back({name, target, nullptr, what, kind});
}

void register_input(const CLI::App* cmd, const std::string& name, const std::vector<std::string>* targets,
                    const std::string& what, input_kind kind) {
  registries()[cmd].inputs.push_back({name, nullptr, targets, what, kind});
}

void register_output(const CLI::App* cmd, const std::string& flag, const std::string* target) {
  registries()[cmd].outputs.push_back({flag, target, {}});
}

void register_output_dir(const CLI::App* cmd, const std::string& flag, const std::string* target,
                         std::function<bool(const fs::path&)> writes) {
  auto& outs = registries()[cmd].outputs;
  for (auto& o : outs)
    if (o.flag == flag) {
      o.target = target;
      o.writes = std::move(writes);
      return;
    }
  outs.push_back({flag, target, std::move(writes)});
}

bool refuse_overwriting_inputs(const CLI::App* cmd) {
  auto found = registries().find(cmd);
  if (found == registries().end()) return true;
  const registry& r = found->second;
  const std::string name = cmd->get_name();
  std::vector<input_file> inputs;
  for (const auto& e : r.inputs) {
    if (e.one) expand(e, *e.one, inputs);
    if (e.many)
      for (const auto& v : *e.many) expand(e, v, inputs);
  }
  auto overwrite = [&](const std::string& flag, const std::string& shown, const input_file& in) {
    fmt::print(stderr, "sbs {}: error: {}: `{}` is {}; refusing to overwrite an input\n", name, flag, shown,
               in.description);
    return false;
  };
  auto twice = [&](const std::string& flag, const std::string& shown, const std::string& other) {
    fmt::print(stderr, "sbs {}: error: {}: `{}` is also the output {}; refusing to write two outputs to one file\n", name,
               flag, shown, other);
    return false;
  };
  struct file_output {
    std::string flag, path;
    identity id;
  };
  std::vector<file_output> files;
  for (const auto& o : r.outputs) {
    if (o.writes || o.target->empty()) continue;
    file_output f{o.flag, *o.target, identify(*o.target)};
    for (const auto& in : inputs)
      if (same_file(f.id, in.id)) return overwrite(f.flag, f.path, in);
    for (const auto& prev : files)
      if (same_file(f.id, prev.id)) return twice(f.flag, f.path, prev.flag);
    files.push_back(std::move(f));
  }
  // A folder: the files it would write that are there now (through a symlink or a hard link
  // too), and the inputs and outputs whose path lies in it under a name it writes.
  for (const auto& o : r.outputs) {
    if (!o.writes || o.target->empty()) continue;
    const identity dir = identify(*o.target);
    std::error_code ec;
    if (fs::is_directory(*o.target, ec)) {
      long seen = 0;
      for (auto it = fs::recursive_directory_iterator(*o.target, fs::directory_options::skip_permission_denied, ec);
           !ec && it != fs::recursive_directory_iterator() && ++seen < 100000; it.increment(ec)) {
        if (it.depth() >= 1) it.disable_recursion_pending();  // man1/sbs.1 is the deepest name
        auto rel = it->path().lexically_relative(*o.target);
        if (!o.writes(rel)) continue;
        const identity id = identify(it->path().string());
        for (const auto& in : inputs)
          if (same_file(id, in.id)) return overwrite(o.flag, it->path().string(), in);
        for (const auto& f : files)
          if (same_file(id, f.id)) return twice(o.flag, it->path().string(), f.flag);
      }
    }
    for (const auto& in : inputs)
      if (auto rel = inside(in.id.norm, dir.norm); rel && o.writes(*rel))
        return overwrite(o.flag, (fs::path(*o.target) / *rel).string(), in);
    for (const auto& f : files)
      if (auto rel = inside(f.id.norm, dir.norm); rel && o.writes(*rel))
        return twice(o.flag, (fs::path(*o.target) / *rel).string(), f.flag);
  }
  return true;
}

}  // namespace sbs::cli
