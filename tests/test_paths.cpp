#include "test_paths.hpp"

#include <fstream>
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
}  // namespace sbs_test
