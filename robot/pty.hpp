#pragma once
// A pseudo-terminal pair for the emulator (and for fake robots in tests): the master side is
// the robot's end of the cable, the slave path (/dev/pts/N) is what a driver opens.
#include <string>

namespace sbs {

/// An open pseudo-terminal: a raw, non-blocking master, plus a slave fd held open by us so
/// that the master never sees a hang-up while drivers come and go. Move-only; closes both.
class pty {
 public:
  /// posix_openpt + grantpt + unlockpt + ptsname, raw 8N2 mode. Throws std::runtime_error.
  static pty open();
  pty(pty&&) noexcept;
  pty& operator=(pty&&) noexcept;
  pty(const pty&) = delete;
  pty& operator=(const pty&) = delete;
  ~pty();

  /// The master fd (non-blocking): read commands from it, write replies to it.
  int master() const { return master_; }
  /// The device a driver opens, e.g. "/dev/pts/3".
  const std::string& slave_path() const { return path_; }
  /// Closes the master (a hang-up as the driver sees it) and our slave fd.
  void close();

 private:
  pty() = default;
  int master_ = -1;
  int slave_ = -1;
  std::string path_;
};

}  // namespace sbs
