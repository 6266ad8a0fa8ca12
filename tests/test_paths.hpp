// Where the tests find the source tree and the build tree. The paths are compiled into one
// small file (test_paths.cpp) instead of every suite, so a second checkout's build reuses the
// compiler cache for the suites themselves.
#pragma once
#include <filesystem>
#include <string>

namespace sbs_test {
/// The project's source directory (absolute path).
const std::string& source_dir();
/// The build directory that holds the `sbs` executable (absolute path).
const std::string& binary_dir();
/// The whole file at `path`, bytes as they are; throws std::runtime_error naming the path when
/// it cannot be read (so two missing outputs never compare equal).
std::string read_file(const std::string& path);
/// What one `sbs` command gave: its exit code (-1 when a signal ended it), stdout and stderr.
struct cli_result {
  int code = -1;
  std::string out, err;
};
/// Runs `BINARY/sbs ARGS` through the shell as a user does (stdin from /dev/null, killed after
/// 120 s: a hang is exit 137, never a suite that waits for ever), its output in files of
/// `scratch`; `before` is shell text run first (a FIFO's writer).
cli_result run_cli(const std::string& args, const std::filesystem::path& scratch, const std::string& before = "");
/// The same with another `sbs` executable (a copy of the build's, elsewhere).
cli_result run_cli_at(const std::filesystem::path& sbs, const std::string& args, const std::filesystem::path& scratch,
                      const std::string& before = "");
/// A scratch folder of this test process, TMP/NAME_PID (two runs of a suite may share /tmp):
/// emptied now and removed when the process exits.
std::filesystem::path make_scratch_dir(const std::string& name);
}  // namespace sbs_test

#define SBS_SOURCE_DIR (::sbs_test::source_dir())
#define SBS_BINARY_DIR (::sbs_test::binary_dir())
