#pragma once
// JSON-RPC's base protocol: `Content-Length: N\r\n\r\n` then N bytes of JSON. The reader
// resynchronizes on the next `Content-Length:` after a broken header; the writer is a bounded
// queue drained by its own thread, so a client that stops reading blocks the server's reader
// (back-pressure) instead of growing memory without bound.
#include <condition_variable>
#include <cstddef>
#include <deque>
#include <map>
#include <mutex>
#include <string>
#include <thread>

namespace sbs::lsp {

/// Reads frames from a file descriptor.
class frame_reader {
 public:
  /// `max_body`: a frame announcing more bytes than this is refused at once, unread.
  frame_reader(int fd, std::size_t max_body) : fd_(fd), max_body_(max_body) {}
  enum class result { frame, broken, too_large, eof };
  /// The next frame's body in `body`; `broken` (with the reason in `body`) when a header was
  /// malformed: it was skipped and the next call reads on; `too_large` (the reason in `body`)
  /// when a header announced more than `max_body`: its bytes are not awaited, the input is
  /// read on from the next `Content-Length:`, as after a broken header.
  result next(std::string& body);

 private:
  bool fill();  ///< reads more bytes; false at end of input
  void resync();
  int fd_;
  std::size_t max_body_;
  std::string buf_;
  std::size_t pos_ = 0;
  bool eof_ = false;
};

/// Writes frames to a file descriptor from its own thread. At most `capacity` messages wait;
/// send() blocks beyond that. Diagnostics are coalesced: one pending publication per document,
/// the newest replacing the older, so they never block and never pile up.
class frame_writer {
 public:
  frame_writer(int fd, std::size_t capacity);
  ~frame_writer();
  frame_writer(const frame_writer&) = delete;
  frame_writer& operator=(const frame_writer&) = delete;
  /// Queues one message (a JSON text); blocks while the queue is full.
  void send(std::string message);
  /// Queues the publication for `key`, replacing one not yet written.
  void publish(const std::string& key, std::string message);
  /// Waits up to `timeout_s` for everything queued to be written; true when it was. After it,
  /// nothing more is written.
  bool drain_and_stop(double timeout_s);

 private:
  void run();
  bool write_all(const std::string& frame);
  int fd_;
  std::size_t capacity_;
  std::mutex mu_;
  std::condition_variable cv_;
  std::deque<std::string> queue_;
  std::map<std::string, std::string> pending_;  ///< key -> newest publication
  std::deque<std::string> pending_order_;
  bool writing_ = false, stop_ = false, broken_ = false;
  std::thread thread_;
};

}  // namespace sbs::lsp
