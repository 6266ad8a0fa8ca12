#pragma once
// A pseudo-terminal pair for the emulator (and for fake robots in tests): the master side is
// the robot's end of the cable, the slave path (/dev/pts/N) is what a driver opens.
#include <cstddef>
#include <string>

namespace sbs {

/// Makes room for `n` pseudo-terminals of this process (two fds each): raises the soft limit on
/// open files up to the hard one when it is short. Throws std::runtime_error saying which limit
/// is too low, and how to raise it: the open files (`ulimit -n`) or the system's pseudo-terminals
/// (/proc/sys/kernel/pty/max, less those in use).
void reserve_ptys(std::size_t n);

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
  /// Clears a TIOCEXCL that no driver holds any more, and says whether it did. Our slave fd keeps
  /// the terminal alive, so the flag a driver set outlives it when it dies without clearing it
  /// (SIGKILL), and would refuse every later driver that is not root. A driver holds the device's
  /// lock while it is there (serial_port::open), so: flag set and lock free = stale. Our slave fd
  /// itself never takes the lock or sets the flag, or no driver could get in.
  bool release_stale_exclusive();

 private:
  pty() = default;
  int master_ = -1;
  int slave_ = -1;
  std::string path_;
};

}  // namespace sbs
