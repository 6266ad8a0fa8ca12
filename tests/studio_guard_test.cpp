// The studio's server against clients that misbehave, over raw sockets to 127.0.0.1 only: a
// body too large however it is sent, a body for a path that does not exist, a port that is
// taken, a Host given twice, media types, speeds out of range, clients that send their
// request a byte at a time. Every loop is bounded and every wait polls for a condition with a
// generous bound: no verdict depends on timing.
#include <doctest/doctest.h>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <string>
#include <thread>
#include <vector>

#include "studio_fixture.hpp"

using namespace sbs::test;

namespace {

using clock_type = std::chrono::steady_clock;

// A TCP connection to 127.0.0.1:port, from `source` (another loopback address stands for
// another client).
// `connected` false when it could not connect (asserted by the main thread's users only:
// the slow clients' threads just try again).
struct raw_connection {
  int fd = -1;
  bool connected = false;
  raw_connection(int port, const char* source = "127.0.0.1", bool must = true) {
    fd = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
    sockaddr_in from{};
    from.sin_family = AF_INET;
    ::inet_pton(AF_INET, source, &from.sin_addr);
    sockaddr_in to{};
    to.sin_family = AF_INET;
    to.sin_port = htons(static_cast<uint16_t>(port));
    to.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    connected = fd >= 0 && ::bind(fd, reinterpret_cast<sockaddr*>(&from), sizeof from) == 0 &&
                ::connect(fd, reinterpret_cast<sockaddr*>(&to), sizeof to) == 0;
    if (must) REQUIRE(connected);
  }
  ~raw_connection() { ::close(fd); }
  bool send_all(const std::string& s) {
    for (size_t done = 0; done < s.size();) {
      ssize_t n = ::send(fd, s.data() + done, s.size() - done, MSG_NOSIGNAL);
      if (n <= 0) return false;
      done += static_cast<size_t>(n);
    }
    return true;
  }
  // What the server sent until it closed (or `seconds` passed, a bound for a loaded machine).
  std::string read_until_closed(double seconds = 60) {
    std::string got;
    auto end = clock_type::now() + std::chrono::duration<double>(seconds);
    while (clock_type::now() < end) {
      pollfd p{fd, POLLIN, 0};
      if (::poll(&p, 1, 100) <= 0) continue;
      char buf[4096];
      ssize_t n = ::recv(fd, buf, sizeof buf, 0);
      if (n <= 0) break;
      got.append(buf, static_cast<size_t>(n));
    }
    return got;
  }
};

std::string head(const studio_fixture& f, const std::string& method, const std::string& path,
                 const std::string& more = "") {
  return method + " " + path + " HTTP/1.1\r\nHost: 127.0.0.1:" + std::to_string(f.server->port()) + "\r\n" + more +
         "\r\n";
}

int status_of(const std::string& response) {
  if (response.rfind("HTTP/1.1 ", 0) != 0) return -1;
  return std::stoi(response.substr(9, 3));
}

}  // namespace

TEST_CASE("a path that does not exist is answered 404 before any of its body is read") {
  studio_fixture f;
  // The bodies are announced and never sent: an answer proves nothing of them was awaited.
  raw_connection chunked(f.server->port());
  REQUIRE(chunked.send_all(head(f, "POST", "/nowhere", "Transfer-Encoding: chunked\r\nContent-Type: application/json\r\n")));
  CHECK(status_of(chunked.read_until_closed()) == 404);
  raw_connection sized(f.server->port());
  REQUIRE(sized.send_all(head(f, "POST", "/api/state", "Content-Length: 100000000\r\n")));
  CHECK(status_of(sized.read_until_closed()) == 404);
  // A client that asks first (curl does) is not invited to send the body.
  raw_connection asks(f.server->port());
  REQUIRE(asks.send_all(head(f, "POST", "/nowhere", "Content-Length: 100000000\r\nExpect: 100-continue\r\n")));
  CHECK(status_of(asks.read_until_closed()) == 404);
  raw_connection asks_big(f.server->port());
  REQUIRE(asks_big.send_all(head(f, "POST", "/api/control",
                                 "Content-Length: 100000000\r\nContent-Type: application/json\r\nExpect: 100-continue\r\n")));
  CHECK(status_of(asks_big.read_until_closed()) == 413);
}

TEST_CASE("the 64 KiB body limit holds for chunked bodies and announced lengths alike") {
  studio_fixture f;
  // One chunk of 1 MiB announced, 64 KiB + 1 byte of it sent: the server must stop there.
  raw_connection one_chunk(f.server->port());
  REQUIRE(one_chunk.send_all(head(f, "POST", "/api/control", "Transfer-Encoding: chunked\r\nContent-Type: application/json\r\n") +
                             "100000\r\n" + std::string(64 * 1024 + 1, ' ')));
  auto r = one_chunk.read_until_closed();
  CHECK(status_of(r) == 413);
  CHECK(r.find("64 KiB") != std::string::npos);
  // Many small chunks, over the limit together, the end never sent.
  raw_connection many(f.server->port());
  std::string chunks;
  for (int i = 0; i < 65; ++i) chunks += "400\r\n" + std::string(1024, ' ') + "\r\n";
  REQUIRE(many.send_all(head(f, "POST", "/api/control", "Transfer-Encoding: chunked\r\nContent-Type: application/json\r\n") + chunks));
  CHECK(status_of(many.read_until_closed()) == 413);
  // A length over the limit is refused on the head alone.
  raw_connection sized(f.server->port());
  REQUIRE(sized.send_all(head(f, "POST", "/api/control", "Content-Length: 100000000\r\nContent-Type: application/json\r\n")));
  CHECK(status_of(sized.read_until_closed()) == 413);
  // A small chunked command is obeyed.
  raw_connection good(f.server->port());
  std::string cmd = R"({"command":"pause"})";
  char size[16];
  std::snprintf(size, sizeof size, "%zx", cmd.size());
  REQUIRE(good.send_all(head(f, "POST", "/api/control", "Transfer-Encoding: chunked\r\nContent-Type: application/json\r\n") +
                        size + "\r\n" + cmd + "\r\n0\r\n\r\n"));
  CHECK(status_of(good.read_until_closed()) == 200);
  CHECK(f.state()["running"] == false);
  // Bodies where none belongs, and two lengths.
  raw_connection get_body(f.server->port());
  REQUIRE(get_body.send_all(head(f, "GET", "/api/state", "Transfer-Encoding: chunked\r\n")));
  CHECK(status_of(get_body.read_until_closed()) == 400);
  raw_connection two(f.server->port());
  REQUIRE(two.send_all(head(f, "POST", "/api/control", "Content-Length: 2\r\nContent-Length: 200\r\nContent-Type: application/json\r\n")));
  CHECK(status_of(two.read_until_closed()) == 400);
}

TEST_CASE("a taken port is not shared: the second server fails to bind") {
  studio_fixture f;
  sbs::studio::server_options o{"127.0.0.1", f.server->port()};
  sbs::studio::server second(*f.session, o);
  CHECK_THROWS_WITH_AS(second.start(), doctest::Contains("taken"), std::runtime_error);
  // `sbs studio` on it: exit 2 with the reason (bounded: were it to serve, it would be killed).
  std::string cmd = "timeout -s KILL 60 " + SBS_BINARY_DIR + "/sbs studio " + SBS_SOURCE_DIR +
                    "/rules/yamada-saito.sbs --port " + std::to_string(f.server->port()) + " >/dev/null 2>" + f.dir +
                    "/err.txt";
  int status = std::system(cmd.c_str());
  CHECK((WIFEXITED(status) && WEXITSTATUS(status) == 2));
  CHECK(read_all(f.dir + "/err.txt").find("the port is taken") != std::string::npos);
  CHECK(f.state()["rules"]["version"] == 1);  // the first one still answers
}

TEST_CASE("Host given twice is refused; Content-Type is a media type") {
  studio_fixture f;
  const std::string self = "127.0.0.1:" + std::to_string(f.server->port());
  raw_connection twice(f.server->port());
  REQUIRE(twice.send_all("GET /api/state HTTP/1.1\r\nHost: " + self + "\r\nHost: evil.example\r\n\r\n"));
  CHECK(status_of(twice.read_until_closed()) == 400);
  auto post = [&](const std::string& type) {
    auto r = f.client->Post("/api/control", R"({"command":"resume"})", type.c_str());
    REQUIRE(r);
    return r->status;
  };
  CHECK(post("application/json") == 200);
  CHECK(post("Application/JSON") == 200);
  CHECK(post("application/json; charset=utf-8") == 200);
  CHECK(post(" application/json ;charset=UTF-8") == 200);
  CHECK(post("application/jsonx") == 415);
  CHECK(post("application/json-seq") == 415);
  CHECK(post("text/plain") == 415);
  CHECK(post("") == 415);
}

TEST_CASE("Host is compared without case; a malformed header name is refused") {
  studio_fixture f;
  const std::string port = std::to_string(f.server->port());
  auto status_for = [&](const std::string& host_line) {
    raw_connection c(f.server->port());
    REQUIRE(c.send_all("GET /api/state HTTP/1.1\r\n" + host_line + "\r\n\r\n"));
    return status_of(c.read_until_closed());
  };
  CHECK(status_for("Host: 127.0.0.1:" + port) == 200);
  CHECK(status_for("Host: LOCALHOST:" + port) == 200);
  CHECK(status_for("host: LocalHost:" + port) == 200);
  CHECK(status_for("Host: evil.example:" + port) == 403);
  CHECK(status_for("Host: localhost:" + port + "0") == 403);
  // A space before the colon: not a header named Host, and not one to guess at.
  CHECK(status_for("Host : 127.0.0.1:" + port) == 400);
  CHECK(status_for("Host : evil.example") == 400);
  CHECK(status_for("Host: 127.0.0.1:" + port + "\r\nX-Bad : 1") == 400);
  CHECK(status_for("Host: 127.0.0.1:" + port + "\r\nX(Bad): 1") == 400);
  raw_connection c(f.server->port());
  REQUIRE(c.send_all("GET /api/state HTTP/1.1\r\nHost : 127.0.0.1:" + port + "\r\n\r\n"));
  CHECK(c.read_until_closed().find("malformed header name 'Host '") != std::string::npos);
  // Origin is compared without case too.
  auto r = f.client->Post("/api/control", {{"Origin", "http://LOCALHOST:" + port}}, R"({"command":"resume"})",
                          "application/json");
  REQUIRE(r);
  CHECK(r->status == 200);
}

TEST_CASE("only loopback is listened on: --host 0.0.0.0 is refused with the reason, exit 2") {
  for (const char* ok : {"127.0.0.1", "127.1.2.3", "::1", "localhost", "LocalHost"}) {
    CAPTURE(ok);
    CHECK(sbs::studio::host_refusal(ok).empty());
  }
  for (const char* no : {"0.0.0.0", "::", "192.168.1.10", "10.0.0.1", "example.com", "128.0.0.1"}) {
    CAPTURE(no);
    CHECK(sbs::studio::host_refusal(no).find("is not a loopback address") != std::string::npos);
  }
  studio_fixture f;
  sbs::studio::server any(*f.session, {"0.0.0.0", 0});
  CHECK_THROWS_WITH_AS(any.start(), doctest::Contains("not a loopback address"), std::runtime_error);
  std::string cmd = "timeout -s KILL 60 " + SBS_BINARY_DIR + "/sbs studio " + SBS_SOURCE_DIR +
                    "/rules/yamada-saito.sbs --host 0.0.0.0 --port 0 >" + f.dir + "/out.txt 2>" + f.dir + "/err.txt";
  int status = std::system(cmd.c_str());
  CHECK((WIFEXITED(status) && WEXITSTATUS(status) == 2));
  CHECK(read_all(f.dir + "/out.txt").empty());  // no address printed
  CHECK(read_all(f.dir + "/err.txt").find("sbs studio: --host: '0.0.0.0' is not a loopback address") == 0);
}

TEST_CASE("speed: 0 or from 0.1 to 1000; anything else refused with the value and the range") {
  studio_fixture f;
  for (double ok : {0.0, 0.1, 1.0, 1000.0}) {
    auto r = f.control({{"command", "speed"}, {"value", ok}});
    CHECK(r["speed"].get<double>() == ok);
  }
  for (double bad : {1e-300, 1e-10, 0.05, -1.0, 1000.5, 1e308}) {
    CAPTURE(bad);
    auto r = f.control({{"command", "speed"}, {"value", bad}}, 400);
    auto message = r["error"].get<std::string>();
    CHECK(message.find("0 (as fast as it goes) or from 0.1 to 1000") != std::string::npos);
    CHECK(message.find(json(bad).dump()) != std::string::npos);
    CHECK(message.size() < 120);  // never a 309-digit number
  }
  CHECK(f.state()["speed"] == 1000);
}

TEST_CASE("a client that sends its request a byte at a time is cut off") {
  studio_fixture f;
  raw_connection slow(f.server->port());
  REQUIRE(slow.send_all("GET /api/state HTTP/1.1\r\nX-Slow: "));
  bool cut_off = false;
  // Bounded: 600 bytes, one each 100 ms; the server's deadline for a whole request is 5 s.
  for (int i = 0; i < 600 && !cut_off; ++i) {
    cut_off = !slow.send_all("a");
    pollfd p{slow.fd, POLLIN, 0};
    if (::poll(&p, 1, 100) > 0) {
      char c;
      cut_off = ::recv(slow.fd, &c, 1, MSG_DONTWAIT) <= 0 || cut_off;
    }
  }
  CHECK(cut_off);
}

TEST_CASE("one address gets so many connections at once; the next one is answered 503") {
  studio_fixture f("s3", 1, {}, [](sbs::studio::server_options& o) {
    o.per_client = 3;
    o.request_s = 600;  // the three stay open while the fourth comes
  });
  std::vector<std::unique_ptr<raw_connection>> held;
  for (int i = 0; i < 4; ++i) held.push_back(std::make_unique<raw_connection>(f.server->port(), "127.0.0.2"));
  // One of the four (whichever the server took up last) is refused at once.
  std::atomic<bool> refused{false};
  std::vector<std::thread> readers;
  for (auto& c : held)
    readers.emplace_back([&refused, &c] {
      if (status_of(c->read_until_closed(60)) == 503) refused = true;
    });
  REQUIRE(eventually([&] { return refused.load(); }, 60));
  for (auto& c : held) ::shutdown(c->fd, SHUT_RDWR);  // ends the readers
  for (auto& t : readers) t.join();
  CHECK(f.state()["rules"]["version"] == 1);  // another address is served
}

TEST_CASE("thirty slow clients on one address: a page on another is still served") {
  studio_fixture f;
  std::atomic<bool> done{false};
  std::atomic<int> connections{0};
  // Slow-loris from 127.0.0.2: each sends a head a byte every 200 ms, reconnecting when cut off;
  // bounded by 60 s in all.
  std::vector<std::thread> slow;
  for (int i = 0; i < 30; ++i)
    slow.emplace_back([&] {
      auto end = clock_type::now() + std::chrono::seconds(60);
      while (!done && clock_type::now() < end) {
        if (connections.load() >= 30) std::this_thread::sleep_for(std::chrono::milliseconds(200));
        raw_connection c(f.server->port(), "127.0.0.2", false);
        if (!c.connected) {
          std::this_thread::sleep_for(std::chrono::milliseconds(200));
          continue;
        }
        ++connections;
        bool open = c.send_all("GET /api/state HTTP/1.1\r\nX-Slow: ");
        while (open && !done && clock_type::now() < end) {
          std::this_thread::sleep_for(std::chrono::milliseconds(200));
          open = c.send_all("a");
          pollfd p{c.fd, POLLIN, 0};
          char ch;
          if (open && ::poll(&p, 1, 0) > 0 && ::recv(c.fd, &ch, 1, MSG_DONTWAIT) <= 0) open = false;
        }
      }
    });
  REQUIRE(eventually([&] { return connections.load() >= 30; }, 60));
  httplib::Client page("127.0.0.1", f.server->port());
  page.set_read_timeout(20, 0);  // less than the 60 s the slow clients keep going
  page.set_connection_timeout(20, 0);
  int served = 0;
  for (int i = 0; i < 5; ++i) {
    auto r = page.Get("/api/state");
    served += r && r->status == 200;
  }
  done = true;
  for (auto& t : slow) t.join();
  CHECK(served == 5);
}
