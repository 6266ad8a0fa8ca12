#include "batch_signals.hpp"

#include <sys/wait.h>
#include <cerrno>
#include <unistd.h>

#include "lab/batch_stop.hpp"

namespace sbs::cli {
namespace {
extern "C" void raise_batch_stop(int) { sbs::sim::batch_stop_flag().store(true); }
}  // namespace

batch_signal_guard::batch_signal_guard() {
  sim::batch_stop_flag().store(false);
  old_int_ = std::signal(SIGINT, raise_batch_stop);
  old_term_ = std::signal(SIGTERM, raise_batch_stop);
}

batch_signal_guard::~batch_signal_guard() {
  std::signal(SIGINT, old_int_);
  std::signal(SIGTERM, old_term_);
}

int run_stoppable_command(const std::string& cmd, double grace_s) {
  const pid_t pid = ::fork();
  if (pid < 0) return -1;
  if (pid == 0) {
    ::setpgid(0, 0);
    std::signal(SIGINT, SIG_DFL);
    std::signal(SIGTERM, SIG_DFL);
    ::execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  ::setpgid(pid, pid);  // also here: the group exists before a signal could be forwarded to it
  int status = 0;
  for (;;) {
    const pid_t got = ::waitpid(pid, &status, WNOHANG);
    if (got == pid) return status;
    if (got < 0 && errno != EINTR) return -1;
    if (sim::batch_stop_flag().load()) break;
    ::usleep(20000);
  }
  // Stopped: the command and everything it started (its shards) end with us.
  ::kill(-pid, SIGTERM);
  for (int i = 0; i < static_cast<int>(grace_s * 50); ++i) {
    if (::waitpid(pid, &status, WNOHANG) == pid) throw sim::batch_interrupted();
    ::usleep(20000);
  }
  ::kill(-pid, SIGKILL);
  ::waitpid(pid, &status, 0);
  throw sim::batch_interrupted();
}

}  // namespace sbs::cli
