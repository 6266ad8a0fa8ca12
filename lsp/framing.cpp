#include "framing.hpp"

#include <errno.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <chrono>

namespace sbs::lsp {

namespace {
constexpr std::size_t max_header = 8192;  ///< a real header is ~30 bytes
constexpr std::string_view sync_word = "Content-Length:";
}  // namespace

bool frame_reader::fill() {
  if (eof_) return false;
  if (pos_ > (1u << 20) && pos_ * 2 > buf_.size()) {
    buf_.erase(0, pos_);
    pos_ = 0;
  }
  char chunk[1 << 16];
  while (true) {
    ssize_t n = ::read(fd_, chunk, sizeof chunk);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      eof_ = true;
      return false;
    }
    buf_.append(chunk, static_cast<std::size_t>(n));
    return true;
  }
}

void frame_reader::resync() {
  // Skip at least one byte, then up to the next "Content-Length:".
  ++pos_;
  while (true) {
    auto at = buf_.find(sync_word, pos_);
    if (at != std::string::npos) {
      pos_ = at;
      return;
    }
    // keep a tail that may be the start of the word
    if (buf_.size() > pos_ + sync_word.size()) pos_ = buf_.size() - sync_word.size();
    if (!fill()) {
      pos_ = buf_.size();
      return;
    }
  }
}

frame_reader::result frame_reader::next(std::string& body) {
  // Header block: up to an empty line (CRLF CRLF; a bare LF is accepted too).
  std::size_t end = std::string::npos, body_start = 0;
  while (true) {
    auto crlf = buf_.find("\r\n\r\n", pos_);
    auto lf = buf_.find("\n\n", pos_);
    if (crlf != std::string::npos && (lf == std::string::npos || crlf < lf)) {
      end = crlf;
      body_start = crlf + 4;
    } else if (lf != std::string::npos) {
      end = lf;
      body_start = lf + 2;
    }
    if (end != std::string::npos && end - pos_ <= max_header) break;
    if (buf_.size() - pos_ > max_header) {
      body = "header too long";
      resync();
      return result::broken;
    }
    if (!fill()) {
      // Blank bytes before the end are not a frame.
      bool blank = std::all_of(buf_.begin() + static_cast<long>(pos_), buf_.end(),
                               [](char c) { return std::isspace(static_cast<unsigned char>(c)); });
      if (!blank) body = "input ended inside a frame";
      return blank ? result::eof : (pos_ = buf_.size(), result::broken);
    }
  }
  std::string header = buf_.substr(pos_, end - pos_);
  // Leading blank lines between frames are tolerated.
  std::size_t length = 0;
  bool have_length = false, bad = false;
  std::size_t at = 0;
  while (at <= header.size()) {
    auto nl = header.find('\n', at);
    std::string line = header.substr(at, nl == std::string::npos ? std::string::npos : nl - at);
    at = nl == std::string::npos ? header.size() + 1 : nl + 1;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    auto colon = line.find(':');
    if (colon == std::string::npos) {
      bad = true;
      break;
    }
    std::string name = line.substr(0, colon);
    std::transform(name.begin(), name.end(), name.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    std::string value = line.substr(colon + 1);
    value.erase(0, value.find_first_not_of(" \t"));
    while (!value.empty() && (value.back() == ' ' || value.back() == '\t')) value.pop_back();
    if (name == "content-length") {
      if (value.empty() || value.size() > 18 ||
          !std::all_of(value.begin(), value.end(), [](unsigned char c) { return std::isdigit(c); })) {
        bad = true;
        break;
      }
      length = std::stoull(value);
      have_length = true;
    }
  }
  if (bad || !have_length) {
    body = bad ? "malformed header line" : "no Content-Length header";
    resync();
    return result::broken;
  }
  if (length > max_body_) {
    // Refused unread: waiting for (or discarding) the announced bytes would silence the
    // server. Reading goes on after the header: a body that does come is not a header, so it
    // is skipped up to the next `Content-Length:` as after a broken header.
    body = "a frame of " + std::to_string(length) + " bytes is over the limit of " + std::to_string(max_body_) +
           " bytes";
    pos_ = body_start;
    return result::too_large;
  }
  pos_ = body_start;
  if (buf_.capacity() < pos_ + length) buf_.reserve(pos_ + length + (1 << 16));
  while (buf_.size() - pos_ < length)
    if (!fill()) {
      pos_ = buf_.size();
      body = "input ended inside a frame";
      return result::broken;
    }
  body.assign(buf_, pos_, length);
  pos_ += length;
  if (pos_ == buf_.size()) {
    buf_.clear();
    pos_ = 0;
  }
  return result::frame;
}

frame_writer::frame_writer(int fd, std::size_t capacity)
    : fd_(fd), capacity_(std::max<std::size_t>(capacity, 1)), thread_([this] { run(); }) {}

frame_writer::~frame_writer() {
  {
    std::lock_guard lk(mu_);
    stop_ = true;
  }
  cv_.notify_all();
  if (thread_.joinable()) thread_.join();
}

void frame_writer::send(std::string message) {
  std::unique_lock lk(mu_);
  cv_.wait(lk, [&] { return queue_.size() < capacity_ || stop_ || broken_; });
  if (stop_ || broken_) return;
  queue_.push_back(std::move(message));
  cv_.notify_all();
}

void frame_writer::publish(const std::string& key, std::string message) {
  std::lock_guard lk(mu_);
  if (stop_ || broken_) return;
  if (!pending_.count(key)) pending_order_.push_back(key);
  pending_[key] = std::move(message);
  cv_.notify_all();
}

bool frame_writer::write_all(const std::string& frame) {
  std::size_t done = 0;
  while (done < frame.size()) {
    ssize_t n = ::write(fd_, frame.data() + done, frame.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    done += static_cast<std::size_t>(n);
  }
  return true;
}

void frame_writer::run() {
  std::unique_lock lk(mu_);
  while (true) {
    cv_.wait(lk, [&] { return stop_ || !queue_.empty() || !pending_order_.empty(); });
    if (stop_ || broken_) break;
    std::string msg;
    // Responses first, in order; a pending publication goes out between them.
    if (!queue_.empty()) {
      msg = std::move(queue_.front());
      queue_.pop_front();
    } else {
      auto key = pending_order_.front();
      pending_order_.pop_front();
      msg = std::move(pending_[key]);
      pending_.erase(key);
    }
    writing_ = true;
    cv_.notify_all();
    lk.unlock();
    std::string frame = "Content-Length: " + std::to_string(msg.size()) + "\r\n\r\n";
    frame += msg;
    bool ok = write_all(frame);
    lk.lock();
    writing_ = false;
    if (!ok) {
      broken_ = true;  // the client is gone: drop everything from now on
      queue_.clear();
      pending_.clear();
      pending_order_.clear();
    }
    cv_.notify_all();
  }
}

bool frame_writer::drain_and_stop(double timeout_s) {
  std::unique_lock lk(mu_);
  bool done = cv_.wait_for(lk, std::chrono::duration<double>(timeout_s), [&] {
    return broken_ || (queue_.empty() && pending_order_.empty() && !writing_);
  });
  stop_ = true;
  cv_.notify_all();
  lk.unlock();
  if (done) {
    if (thread_.joinable()) thread_.join();
  } else if (thread_.joinable()) {
    thread_.detach();  // blocked in write() on a client that never reads: leave it to exit
  }
  return done;
}

}  // namespace sbs::lsp
