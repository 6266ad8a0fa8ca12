#pragma once
// Test helper: a child process (posix_spawn) with pipes on stdin, stdout and stderr, lines read
// with timeouts, and a wait with a deadline (then SIGKILL) so that a test never hangs.
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <optional>
#include <string>
#include <thread>
#include <vector>

extern char** environ;

namespace sbs::test {

class child {
 public:
  explicit child(std::vector<std::string> argv) {
    int in[2], out[2], err[2];
    if (pipe2(in, O_CLOEXEC) || pipe2(out, O_CLOEXEC) || pipe2(err, O_CLOEXEC)) return;
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_adddup2(&fa, in[0], 0);
    posix_spawn_file_actions_adddup2(&fa, out[1], 1);
    posix_spawn_file_actions_adddup2(&fa, err[1], 2);
    std::vector<char*> args;
    for (auto& a : argv) args.push_back(a.data());
    args.push_back(nullptr);
    if (posix_spawn(&pid_, args[0], &fa, nullptr, args.data(), environ) != 0) pid_ = -1;
    posix_spawn_file_actions_destroy(&fa);
    ::close(in[0]);
    ::close(out[1]);
    ::close(err[1]);
    in_ = in[1];
    out_ = out[0];
    err_ = err[0];
  }
  ~child() {
    if (pid_ > 0 && !status_) {
      ::kill(pid_, SIGKILL);
      int st;
      waitpid(pid_, &st, 0);
    }
    for (int fd : {in_, out_, err_})
      if (fd >= 0) ::close(fd);
  }
  bool started() const { return pid_ > 0; }
  void close_stdin() {
    if (in_ >= 0) ::close(in_);
    in_ = -1;
  }
  void signal(int sig) { ::kill(pid_, sig); }
  /// Next line of stdout within `timeout_s` (also collects stderr meanwhile).
  std::optional<std::string> out_line(double timeout_s) { return line(out_buf_, timeout_s, true); }
  /// Waits until stderr contains `text`; true if it did within `timeout_s`.
  bool wait_err(const std::string& text, double timeout_s) {
    auto end = now() + timeout_s;
    while (err_text_.find(text) == std::string::npos) {
      if (now() > end || !pump(std::max(0.0, end - now()))) return err_text_.find(text) != std::string::npos;
    }
    return true;
  }
  /// Waits for the exit (SIGKILL after `timeout_s`); returns the wait status.
  int wait(double timeout_s) {
    auto end = now() + timeout_s;
    while (!status_) {
      int st = 0;
      if (waitpid(pid_, &st, WNOHANG) == pid_) {
        status_ = st;
        break;
      }
      if (now() > end) {
        ::kill(pid_, SIGKILL);
        waitpid(pid_, &st, 0);
        status_ = st;
        killed_ = true;
        break;
      }
      pump(0.01);
    }
    while (pump(0.0)) {
    }
    return *status_;
  }
  bool killed() const { return killed_; }
  /// Everything written to stderr so far.
  const std::string& err() const { return err_text_; }

 private:
  static double now() {
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
  }
  // Reads what is available on stdout/stderr within timeout; false on EOF of both or nothing.
  bool pump(double timeout_s) {
    pollfd p[2] = {{out_, POLLIN, 0}, {err_, POLLIN, 0}};
    int r = ::poll(p, 2, static_cast<int>(timeout_s * 1000));
    if (r <= 0) return false;
    char buf[4096];
    bool any = false;
    if (p[0].revents & (POLLIN | POLLHUP)) {
      ssize_t n = ::read(out_, buf, sizeof buf);
      if (n > 0) out_buf_.append(buf, std::size_t(n)), any = true;
    }
    if (p[1].revents & (POLLIN | POLLHUP)) {
      ssize_t n = ::read(err_, buf, sizeof buf);
      if (n > 0) err_text_.append(buf, std::size_t(n)), any = true;
    }
    return any;
  }
  std::optional<std::string> line(std::string& buf, double timeout_s, bool) {
    auto end = now() + timeout_s;
    for (;;) {
      auto nl = buf.find('\n');
      if (nl != std::string::npos) {
        std::string l = buf.substr(0, nl);
        buf.erase(0, nl + 1);
        return l;
      }
      if (now() > end) return std::nullopt;
      pump(std::min(0.05, std::max(0.0, end - now())));
    }
  }

  pid_t pid_ = -1;
  int in_ = -1, out_ = -1, err_ = -1;
  std::string out_buf_, err_text_;
  std::optional<int> status_;
  bool killed_ = false;
};

}  // namespace sbs::test
