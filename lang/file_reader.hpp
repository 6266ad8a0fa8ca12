#pragma once
// The one file reader of the project: rule files, scenarios, experiment results, traces all
// come in through here, so a directory, an unreadable file or an oversized one gets the same
// reason, and no input is read without a limit, whatever kind of file it is (a FIFO fed by
// `yes`, /dev/zero, a file that grows while it is read).
#include <cstddef>
#include <optional>
#include <string>

namespace sbs {

/// The limits of the readers, by kind of input (a rule file is a few KB).
inline constexpr std::size_t max_rules_bytes = std::size_t{8} << 20;      ///< .sbs files
inline constexpr std::size_t max_scenario_bytes = std::size_t{8} << 20;   ///< scenario TOML
inline constexpr std::size_t max_results_bytes = std::size_t{256} << 20;  ///< JSON parts, traces

struct read_options {
  std::size_t max_bytes = max_rules_bytes;
  /// Refuse anything but a regular file without waiting on it ("not a regular file"): a FIFO
  /// is opened non-blocking and closed unread. For a watcher that must never block.
  bool regular_only = false;
};

/// The whole file, bytes as they are; nullopt and the reason in `error` ("is a directory",
/// the OS's "No such file or directory", "file too large: ...") when it cannot be read.
/// At most `max_bytes` + 1 bytes are ever read: a larger regular file is refused by its size,
/// any other input as soon as it passes the limit.
std::optional<std::string> read_whole_file(const std::string& path, std::string& error,
                                           const read_options& options);
inline std::optional<std::string> read_whole_file(const std::string& path, std::string& error,
                                                  std::size_t max_bytes) {
  return read_whole_file(path, error, read_options{max_bytes, false});
}

}  // namespace sbs
