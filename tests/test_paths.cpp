#include "test_paths.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <mutex>
#include <vector>
#include <sstream>
#include <stdexcept>

namespace sbs_test {
const std::string& source_dir() {
  static const std::string dir = SBS_TEST_SOURCE_DIR;
  return dir;
}
const std::string& binary_dir() {
  static const std::string dir = SBS_TEST_BINARY_DIR;
  return dir;
}
std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + path);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}
cli_result run_cli(const std::string& args, const std::filesystem::path& scratch, const std::string& before) {
  return run_cli_at(binary_dir() + "/sbs", args, scratch, before);
}
cli_result run_cli_at(const std::filesystem::path& sbs, const std::string& args, const std::filesystem::path& scratch,
                      const std::string& before) {
  const auto out = scratch / "stdout.txt", err = scratch / "stderr.txt";
  const std::string cmd = before + "timeout -s KILL 120 " + sbs.string() + " " + args + " </dev/null >" +
                          out.string() + " 2>" + err.string();
  const int status = std::system(cmd.c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, read_file(out.string()), read_file(err.string())};
}
std::filesystem::path make_scratch_dir(const std::string& name) {
  namespace fs = std::filesystem;
  static std::mutex m;
  static std::vector<fs::path> made;  // removed at exit, in one handler
  const fs::path d = fs::temp_directory_path() / (name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  std::lock_guard<std::mutex> lock(m);
  if (made.empty()) std::atexit([] { for (auto& p : made) fs::remove_all(p); });
  made.push_back(d);
  return d;
}
}  // namespace sbs_test
