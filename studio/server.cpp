#include "server.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>

#include <cctype>
#include <chrono>
#include <stdexcept>

#include <fmt/core.h>
#include <httplib.h>

#include "studio/guarded_http.hpp"
#include "studio/page.hpp"

namespace sbs::studio {
namespace {

using nlohmann::json;

void send_json(httplib::Response& res, const std::string& body, int status = 200) {
  res.status = status;
  res.set_header("Cache-Control", "no-store");
  res.set_content(body, "application/json");
}

void send_error(httplib::Response& res, int status, const std::string& message) {
  send_json(res, json{{"error", message}}.dump(), status);
}

std::string host_with_port(const std::string& host, int port) {
  bool v6 = host.find(':') != std::string::npos;
  return fmt::format("{}{}{}:{}", v6 ? "[" : "", host, v6 ? "]" : "", port);
}

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::string trim(const std::string& s) {
  auto a = s.find_first_not_of(" \t"), b = s.find_last_not_of(" \t");
  return a == std::string::npos ? "" : s.substr(a, b - a + 1);
}

// A header's name is a token (RFC 9110): no space, no colon, no control. "Host : x" names a
// header "Host " that an intermediary may read as Host: such a head is refused whole.
bool is_token(const std::string& name) {
  static const std::string extra = "!#$%&'*+-.^_`|~";
  if (name.empty()) return false;
  for (unsigned char c : name)
    if (!std::isalnum(c) && extra.find(static_cast<char>(c)) == std::string::npos) return false;
  return true;
}

// A Content-Type is a media type: type/subtype, case-insensitive, then parameters.
bool is_json_media_type(const std::string& content_type) {
  return lower(trim(content_type.substr(0, content_type.find(';')))) == "application/json";
}

// The routes, by method: anything else is 404 before a byte of its body is read.
bool known_route(const std::string& method, const std::string& path) {
  if (method == "GET" || method == "HEAD")
    return path == "/" || path == "/api/state" || path == "/api/events" || path == "/api/explain" ||
           path == "/api/scenarios";
  return method == "POST" && path == "/api/control";
}

// Whether the body may be read, judged on the head alone: 0 when it may, else the status
// (with `why`). A POST's body is sized by Content-Length or sent chunked (then counted while
// it is read); nothing else carries a body.
int body_framing(const httplib::Request& req, std::size_t max_bytes, std::string& why) {
  const auto lengths = req.get_header_value_count("Content-Length");
  const auto encodings = req.get_header_value_count("Transfer-Encoding");
  if (lengths > 1 || encodings > 1 || (lengths && encodings)) {
    why = "one Content-Length or one Transfer-Encoding, not both or twice";
    return 400;
  }
  if (encodings && lower(trim(req.get_header_value("Transfer-Encoding"))) != "chunked") {
    why = "the only transfer encoding understood is chunked";
    return 501;
  }
  std::uint64_t length = 0;
  if (lengths) {
    auto text = trim(req.get_header_value("Content-Length"));
    if (text.empty() || text.size() > 19 || text.find_first_not_of("0123456789") != std::string::npos) {
      why = "Content-Length must be a number";
      return 400;
    }
    length = std::stoull(text);
  }
  if (req.method != "POST") {
    if (encodings || length > 0) {
      why = req.method + " requests carry no body";
      return 400;
    }
    return 0;
  }
  if (!lengths && !encodings) {
    why = "give Content-Length (or send the body chunked)";
    return 411;
  }
  if (length > max_bytes) {
    why = fmt::format("the body is larger than {} KiB", max_bytes / 1024);
    return 413;
  }
  return 0;
}

// The page runs inline scripts and styles and talks to its own origin only.
constexpr const char* page_policy =
    "default-src 'none'; script-src 'unsafe-inline'; style-src 'unsafe-inline'; connect-src 'self'; "
    "img-src 'self' data:; base-uri 'none'; form-action 'none'; frame-ancestors 'none'";

}  // namespace

std::string host_refusal(const std::string& host) {
  in_addr v4{};
  in6_addr v6{};
  if (lower(host) == "localhost" || (::inet_pton(AF_INET, host.c_str(), &v4) == 1 && (ntohl(v4.s_addr) >> 24) == 127) ||
      (::inet_pton(AF_INET6, host.c_str(), &v6) == 1 && IN6_IS_ADDR_LOOPBACK(&v6)))
    return "";
  return fmt::format("'{}' is not a loopback address: the studio listens on this machine only (127.0.0.1, ::1 or "
                     "localhost) and answers requests for its own address only, so a page on another machine could "
                     "not use it; to open it from elsewhere, forward a port (ssh -L 8765:127.0.0.1:8765 THIS-MACHINE)",
                     host);
}

server::server(session& s, server_options o)
    : session_(s),
      o_(std::move(o)),
      http_(std::make_unique<guarded_http_server>(connection_limits{o_.request_s, 5, o_.per_client})) {}

server::~server() { stop(); }

std::string server::url() const { return fmt::format("http://{}/", host_with_port(o_.host, port_)); }

// Host names are case-insensitive (RFC 9110 4.2.3), so `LOCALHOST:PORT` is this server too.
bool server::host_allowed(const std::string& h) const {
  const auto seen = lower(h);
  return seen == lower(host_with_port(o_.host, port_)) || seen == fmt::format("localhost:{}", port_);
}

bool server::origin_allowed(const std::string& origin) const {
  const auto seen = lower(origin);
  return seen == "http://" + lower(host_with_port(o_.host, port_)) || seen == fmt::format("http://localhost:{}", port_);
}

bool server::judge_head(const httplib::Request& req, httplib::Response& res) const {
  for (const auto& [name, value] : req.headers)
    if (!is_token(name)) {
      std::string shown;  // printable ASCII only: the name may be any bytes
      for (unsigned char c : name.substr(0, 40)) shown += c >= 0x20 && c < 0x7f ? static_cast<char>(c) : '?';
      send_error(res, 400, fmt::format("malformed header name '{}': a name is letters, digits and !#$%&'*+-.^_`|~, "
                                       "with no space before its colon", shown));
      return true;
    }
  if (req.get_header_value_count("Host") > 1) {
    send_error(res, 400, "more than one Host header");
    return true;
  }
  if (!host_allowed(req.get_header_value("Host"))) {
    send_error(res, 403, "this server answers to its own address only (Host: " + host_with_port(o_.host, port_) + ")");
    return true;
  }
  if (req.has_header("Origin") && !origin_allowed(req.get_header_value("Origin"))) {
    send_error(res, 403, "requests from another site are refused");
    return true;
  }
  if (!known_route(req.method, req.path)) {
    res.status = 404;  // the error handler says which paths exist
    return true;
  }
  std::string why;
  if (int status = body_framing(req, o_.max_body_bytes, why)) {
    send_error(res, status, why);
    return true;
  }
  if (req.method == "POST" && !is_json_media_type(req.get_header_value("Content-Type"))) {
    send_error(res, 415, "send the command as application/json");
    return true;
  }
  return false;
}

void server::routes() {
  auto& h = *http_;
  const int threads = o_.threads;
  h.new_task_queue = [threads] { return new httplib::ThreadPool(static_cast<size_t>(threads)); };
  h.set_payload_max_length(o_.max_body_bytes);
  // Reads and writes are guarded_http_server's: the request's deadline, a 5 s write timeout
  // (a client that stops reading is dropped; the run never waits for it).

  // Everything that can be judged on the head is judged here, before any body is read.
  h.set_pre_routing_handler([this](const httplib::Request& req, httplib::Response& res) {
    return judge_head(req, res) ? httplib::Server::HandlerResponse::Handled : httplib::Server::HandlerResponse::Unhandled;
  });
  // `Expect: 100-continue`: a head that will be refused is refused instead of inviting the body.
  h.set_expect_100_continue_handler([this](const httplib::Request& req, httplib::Response& res) {
    return judge_head(req, res) ? res.status : 100;
  });
  h.set_error_handler(httplib::Server::HandlerWithResponse([this](const httplib::Request&, httplib::Response& res) {
    if (!res.body.empty()) return httplib::Server::HandlerResponse::Unhandled;
    const std::string what = res.status == 404 ? "no such path: the studio serves /, /api/state, /api/events, "
                                           "/api/explain, /api/control and /api/scenarios"
                       : res.status == 413 ? fmt::format("the body is larger than {} KiB", o_.max_body_bytes / 1024)
                                           : "bad request";
    send_error(res, res.status, what);
    return httplib::Server::HandlerResponse::Handled;
  }));

  h.Get("/", [this](const httplib::Request&, httplib::Response& res) {
    session_.page_seen();  // the run starts when its first page opens
    res.set_header("Cache-Control", "no-store");
    res.set_header("Content-Security-Policy", page_policy);
    res.set_header("X-Content-Type-Options", "nosniff");
    res.set_content(page_html(), "text/html; charset=utf-8");
  });
  h.Get("/api/state", [this](const httplib::Request&, httplib::Response& res) {
    send_json(res, session_.latest()->json());
  });
  h.Get("/api/scenarios", [this](const httplib::Request&, httplib::Response& res) {
    json names = json::array();
    for (auto& e : session_.scenarios()) names.push_back(e.name);
    send_json(res, names.dump());
  });
  h.Get("/api/explain", [this](const httplib::Request& req, httplib::Response& res) {
    if (!req.has_param("robot")) return send_error(res, 400, "give ?robot=NAME");
    auto name = req.get_param_value("robot");
    auto snap = session_.latest();
    bool known = false;
    for (auto& r : snap->data().robots) known |= r.name == name;
    if (!known) return send_error(res, 404, fmt::format("no robot '{}' on the table", name));
    auto j = explain_robot(*snap, name);
    if (j.is_null()) return send_error(res, 409, fmt::format("robot '{}' has not decided anything yet", name));
    send_json(res, j.dump());
  });
  auto control = [this](const std::string& text, httplib::Response& res) {
    json body = json::parse(text, nullptr, false);
    if (body.is_discarded()) return send_error(res, 400, "the body is not JSON");
    auto r = session_.control(body);
    if (r.status != 200) return send_error(res, r.status, r.error);
    send_json(res, r.state->json());
  };
  // The body is read here, counted as it comes: a chunked body stops at the limit too.
  h.Post("/api/control", [this, control](const httplib::Request&, httplib::Response& res,
                                         const httplib::ContentReader& read) {
    std::string body;
    bool too_large = false;
    bool whole = read([&](const char* data, size_t n) {
      if (body.size() + n > o_.max_body_bytes) {
        too_large = true;  // stop reading: the rest is never taken in
        return false;
      }
      body.append(data, n);
      return true;
    });
    if (too_large) return send_error(res, 413, fmt::format("the body is larger than {} KiB", o_.max_body_bytes / 1024));
    if (!whole) return send_error(res, 400, "the body did not arrive whole");
    control(body, res);
  });
  h.Post("/api/control", [control](const httplib::Request& req, httplib::Response& res) { control(req.body, res); });
  h.Get("/api/events", [this](const httplib::Request&, httplib::Response& res) {
    if (streams_.fetch_add(1) >= o_.max_streams) {
      --streams_;
      return send_error(res, 503, fmt::format("at most {} pages at once", o_.max_streams));
    }
    session_.page_seen();
    res.set_header("Cache-Control", "no-store");
    struct stream {
      std::uint64_t seq = 0, rules = ~std::uint64_t{0};
      std::chrono::steady_clock::time_point last{};
    };
    auto st = std::make_shared<stream>();
    const auto gap = std::chrono::duration_cast<std::chrono::steady_clock::duration>(
        std::chrono::duration<double>(1.0 / o_.events_hz));
    res.set_chunked_content_provider(
        "text/event-stream",
        [this, st, gap](size_t, httplib::DataSink& sink) {
          if (stopping_ || session_.stopped()) {
            sink.done();
            return true;
          }
          // At most events_hz a second: a client gets the newest picture, never a queue.
          auto wait = st->last + gap - std::chrono::steady_clock::now();
          if (wait > std::chrono::steady_clock::duration::zero()) std::this_thread::sleep_for(wait);
          auto snap = session_.wait_newer(st->seq, std::chrono::seconds(1));
          std::string out;
          auto rules_events = session_.rules_events();
          if (rules_events != st->rules && snap->data().rules) {
            st->rules = rules_events;
            out += "event: rules\ndata: " + snapshot::rules_json(*snap->data().rules).dump() + "\n\n";
          }
          if (snap->data().seq > st->seq || st->seq == 0) {
            st->seq = std::max<std::uint64_t>(snap->data().seq, 1);
            out += "event: state\ndata: " + snap->json() + "\n\n";
          }
          if (out.empty()) out = ": idle\n\n";  // finds a client that went away
          st->last = std::chrono::steady_clock::now();
          return sink.write(out.data(), out.size());
        },
        [this](bool) { --streams_; });
  });
}

int server::start() {
  if (auto why = host_refusal(o_.host); !why.empty()) throw std::runtime_error(why);
  routes();
  if (o_.port == 0) {
    port_ = http_->bind_to_any_port(o_.host);
    if (port_ <= 0) throw std::runtime_error(fmt::format("cannot listen on {} (any port)", o_.host));
  } else {
    if (!http_->bind_to_port(o_.host, o_.port))
      throw std::runtime_error(fmt::format("cannot listen on {}: the port is taken or the address is not this machine's",
                                           host_with_port(o_.host, o_.port)));
    port_ = o_.port;
  }
  thread_ = std::thread([this] { http_->listen_after_bind(); });
  return port_;
}

void server::stop() {
  stopping_ = true;
  if (http_) http_->stop();
  if (thread_.joinable()) thread_.join();
}

}  // namespace sbs::studio
