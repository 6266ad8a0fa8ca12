// The emulator's protocol state machine on a fake robot, then the same over a real pty.
#include <doctest/doctest.h>

#include <fcntl.h>
#include <sys/file.h>
#include <sys/ioctl.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <thread>

#include "robot/epuck_emulator.hpp"
#include "robot/pty_server.hpp"
#include "robot/serial_dialect.hpp"
#include "robot/serial_port.hpp"
#include "robot_fake.hpp"

using namespace sbs;
using sbs::test::fake_robot;

namespace {
// The device's TIOCEXCL flag as another open of it sees it (root may open an exclusive tty).
bool exclusive_flag(const std::string& path) {
  int fd = ::open(path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  REQUIRE(fd >= 0);
  int flag = -1;
  CHECK(ioctl(fd, TIOCGEXCL, &flag) == 0);
  ::close(fd);
  return flag != 0;
}

fake_robot make_robot() {
  fake_robot r;
  r.frame.proximity = {0, 10, 20, 30, 1023, 2000, -5, 7};
  r.frame.light = {500, 480, 20, 50, 450, 400, 499, 498};
  r.frame.encoders = {-12, 345678};
  return r;
}
}  // namespace

TEST_CASE("the emulator answers each command as a Khepera does") {
  auto r = make_robot();
  khepera_emulator e(r);
  CHECK(e.receive("B\n") == "b,sbs-emulator,1\r\n");
  CHECK(e.receive("N\n") == "n,0,10,20,30,1023,1023,0,7\r\n");  // clamped to 0..1023
  CHECK(e.receive("O\n") == "o,500,480,20,50,450,400,499,498\r\n");
  CHECK(e.receive("H\n") == "h,-12,345678\r\n");
  CHECK(e.receive("D,10,-5\n") == "d\r\n");
  CHECK(r.left == 80.0);
  CHECK(r.right == -40.0);
  CHECK(e.receive("E\n") == "e,10,-5\r\n");
  CHECK(e.receive("A,3800,800,100\n") == "a\r\n");
  CHECK(e.receive("K\n") == "k,0,0,0,0,0,0\r\n");
  CHECK(e.receive("L,1,1\n") == "l\r\n");
  CHECK(e.leds()[1]);
  CHECK(e.receive("L,1,2\n") == "l\r\n");
  CHECK_FALSE(e.leds()[1]);
  CHECK(e.receive("G,0,100\n") == "g\r\n");
  CHECK(e.receive("H\n") == "h,0,100\r\n");  // counters are set, movement adds on
  r.frame.encoders = {-2, 345688};
  e.world_advanced();
  CHECK(e.receive("H\n") == "h,10,110\r\n");
  CHECK(e.protocol_errors() == 0);
}

TEST_CASE("one sensor frame per world step") {
  auto r = make_robot();
  khepera_emulator e(r);
  (void)e.receive("N\nO\nH\n");
  CHECK(r.reads == 1);
  e.world_advanced();
  (void)e.receive("N\n");
  CHECK(r.reads == 2);
}

TEST_CASE("malformed or unknown commands get z,Protocol error") {
  auto r = make_robot();
  khepera_emulator e(r);
  const char* bad[] = {"Q\n", "D,1\n", "D,200,0\n", "D,1,2,3\n", "d,1,2\n", "N,1\n", "D,a,b\n",
                       "D,,1\n", "L,2,1\n", "L,0,3\n", "C,10,10\n", "P,10,10\n", " N\n"};
  for (auto* b : bad) {
    CAPTURE(b);
    CHECK(e.receive(b) == "z,Protocol error\r\n");
  }
  CHECK(e.protocol_errors() == long(std::size(bad)));
  CHECK(r.left == 0.0);  // no bad D reached the robot
  CHECK(e.receive(std::string(300, 'N') + "\nB\n") == "z,Protocol error\r\nb,sbs-emulator,1\r\n");
}

TEST_CASE("commands end at CR, LF or CRLF, may arrive in pieces, empty lines are ignored") {
  auto r = make_robot();
  khepera_emulator e(r);
  CHECK(e.receive("\r\n\r\n") == "");
  CHECK(e.receive("B\r") == "b,sbs-emulator,1\r\n");
  CHECK(e.receive("\nB\r\n") == "b,sbs-emulator,1\r\n");
  CHECK(e.receive("D,1") == "");
  CHECK(e.receive("2,3\r") == "d\r\n");
  CHECK(r.left == 96.0);
  CHECK(e.receive("\nE\nE\r\nE\r") == "e,12,3\r\ne,12,3\r\ne,12,3\r\n");
}

TEST_CASE("the emulator serves a driver over a real pseudo-terminal, paced to the baud rate") {
  auto r = make_robot();
  khepera_emulator e(r);
  auto p = pty::open();
  CHECK(p.slave_path().rfind("/dev/pts/", 0) == 0);
  std::atomic<bool> stop{false};
  std::atomic<long> ticks{0};
  pty_server_options o;
  o.tick_s = 0.01;
  o.tick = [&] { ++ticks; };
  o.should_stop = [&] { return stop.load(); };
  o.pace_baud = 9600;
  std::thread server([&] { serve_ptys({{&p, &e}}, o); });

  auto port = serial_port::open(p.slave_path(), 9600);
  // t0 before the write: the server stamps the command when it reads it, which is after t0
  // however the threads are scheduled (t0 after the write failed once when this thread was
  // descheduled between the two).
  auto t0 = std::chrono::steady_clock::now();
  port.write_all("N\r", 30.0);  // 30 s: hang guards only, never the asserted outcome
  std::string got;
  char buf[128];
  while (got.find("\r\n") == std::string::npos) {
    auto rr = port.read_some(buf, sizeof buf, 30.0);
    REQUIRE_FALSE(rr.hangup);
    REQUIRE(rr.n > 0);
    got.append(buf, rr.n);
  }
  double waited = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  CHECK(got == "n,0,10,20,30,1023,1023,0,7\r\n");
  // 2 + 28 characters at 11 bits and 9600 baud: 34 ms of line time.
  // Only the lower bound is asserted: pacing makes the reply at least this late, and load
  // can only add to it (an upper bound would measure the machine, not the emulator).
  CHECK(waited >= 0.030);
  // The server keeps ticking while it serves: wait for ticks, not for a fixed sleep.
  for (int i = 0; i < 3000 && ticks <= 2; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  stop = true;
  server.join();
  CHECK(ticks > 2);
}

TEST_CASE("the e-puck emulator answers its sercom byte by byte") {
  test::fake_robot r;
  r.frame.proximity = {10, 11, 12, 13, 14, 15, 16, 4000};
  r.frame.light = {3900, 1, 2, 3, 4, 5, 6, 7};
  r.frame.encoders = {70000, -5};
  epuck_emulator::options o;
  o.model = test::shipped_model("e-puck");  // channels 5 6 7 0 1 2 3 4
  epuck_emulator e(r, o);
  CHECK(e.receive("V\n") == "v,Version sbs-emulator e-puck\r\n");
  // Model index i is the e-puck's IR channel[i]: index 0 (left) is IR5, index 3 is IR0.
  CHECK(e.receive("N\r\n") == "n,13,14,15,16,4000,10,11,12\r\n");
  CHECK(e.receive("o\r") == "o,3,4,5,6,7,3900,1,2\r\n");  // lower case, as the firmware takes it
  CHECK(e.receive("Q\n") == "q,4464,-5\r\n");               // 70000 wrapped to 16 bits
  CHECK(e.receive("D,500,-1000\n") == "d\r\n");
  CHECK(r.left == doctest::Approx(64.4));
  CHECK(r.right == doctest::Approx(-128.8));
  CHECK(e.receive("E\n") == "e,500,-1000\r\n");
  CHECK(e.receive("S\n") == "s\r\n");
  CHECK(r.left == 0);
  CHECK(e.speeds() == std::array<int, 2>{0, 0});
  CHECK(e.receive("L,9,1\n") == "l\r\n");
  // Everything else: the firmware's refusal.
  const std::string z = "z,Command not found\r\n";
  CHECK(e.receive("D,1001,0\n") == z);
  CHECK(e.receive("D,1\n") == z);
  CHECK(e.receive("D,a,b\n") == z);
  CHECK(e.receive("X\n") == z);
  CHECK(e.receive("H\n") == z);  // the Khepera's encoders: not an e-puck command
  CHECK(e.receive("N,1\n") == z);
  CHECK(e.receive(std::string(300, 'N') + "\n") == z);  // overlong
  CHECK(e.receive("\r\n\n") == "");                     // empty lines are ignored
  CHECK(e.refusals() == 7);
  CHECK(e.bits_per_char() == 10);
}

TEST_CASE("the serial port refuses what is not a serial line at a robot's rate") {
  CHECK_THROWS_AS(serial_port::open("/nonexistent/tty", 38400), robot_error);
  CHECK_THROWS_AS(serial_port::open("/dev/null", 38400), robot_error);  // not a terminal
  auto p = pty::open();
  CHECK_THROWS_WITH_AS(serial_port::open(p.slave_path(), 12345), doctest::Contains("baud"),
                       robot_error);
  CHECK(supported_baud(9600));
  CHECK(supported_baud(19200));
  CHECK(supported_baud(38400));
  CHECK(supported_baud(115200));  // the e-puck's
  CHECK_FALSE(supported_baud(12345));
  // Which rates a robot talks at is its dialect's.
  CHECK(dialect_baud(serial_dialect::khepera, 38400));
  CHECK_FALSE(dialect_baud(serial_dialect::khepera, 115200));
  CHECK(dialect_baud(serial_dialect::epuck, 115200));
  CHECK_FALSE(dialect_baud(serial_dialect::epuck, 38400));
  CHECK(dialect_bauds_text(serial_dialect::khepera) == "9600, 19200 or 38400");
  CHECK(dialect_bauds_text(serial_dialect::epuck) == "115200");
}

TEST_CASE("a closed master is a hang-up on the serial port") {
  auto p = pty::open();
  auto port = serial_port::open(p.slave_path(), 38400);
  p.close();
  char buf[16];
  auto r = port.read_some(buf, sizeof buf, 0.5);
  CHECK(r.hangup);
}

TEST_CASE("one driver per device: a second open is refused while the first holds it, and not after") {
  auto p = pty::open();
  {
    auto first = serial_port::open(p.slave_path(), 38400);
    CHECK(exclusive_flag(p.slave_path()));  // TIOCEXCL: other users' opens get EBUSY
    CHECK_THROWS_WITH_AS(serial_port::open(p.slave_path(), 38400),
                         (p.slave_path() + " is in use by another process").c_str(), port_busy_error);
    CHECK_THROWS_AS(serial_port::open(p.slave_path(), 115200, 1), port_busy_error);  // either dialect
  }
  // Closed: the pty lives on (the emulator holds it), so the flag had to be cleared by hand.
  CHECK_FALSE(exclusive_flag(p.slave_path()));
  auto second = serial_port::open(p.slave_path(), 38400);
  CHECK(second.fd() >= 0);
}

TEST_CASE("the emulator's pty clears the exclusive flag of a driver that died holding it") {
  auto p = pty::open();
  // A driver killed before it could clear TIOCEXCL: the flag stays, the lock goes with its fd.
  int fd = ::open(p.slave_path().c_str(), O_RDWR | O_NOCTTY | O_CLOEXEC);
  REQUIRE(fd >= 0);
  REQUIRE(flock(fd, LOCK_EX | LOCK_NB) == 0);
  REQUIRE(ioctl(fd, TIOCEXCL) == 0);
  CHECK_FALSE(p.release_stale_exclusive());  // still there: nothing stale to clear
  CHECK(exclusive_flag(p.slave_path()));
  ::close(fd);
  CHECK(exclusive_flag(p.slave_path()));
  CHECK(p.release_stale_exclusive());
  CHECK_FALSE(exclusive_flag(p.slave_path()));
  CHECK_FALSE(p.release_stale_exclusive());  // nothing left to clear
}
