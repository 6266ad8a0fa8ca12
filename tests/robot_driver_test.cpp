// The serial driver over real pseudo-terminals: against the emulator, and against a
// misbehaving Khepera that garbles, answers the wrong command, goes silent or hangs up; and
// the same driver speaking the e-puck's dialect from its model.
#include <doctest/doctest.h>

#include <algorithm>
#include <chrono>

#include "lang/compile.hpp"
#include "robot/serial_robot.hpp"
#include "robot_fake.hpp"
#include "runtime/controller.hpp"

using namespace sbs;
using sbs::test::scripted_khepera;

namespace {
double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}
long count_of(const std::vector<std::string>& cmds, const std::string& c) {
  return static_cast<long>(std::count(cmds.begin(), cmds.end(), c));
}
serial_robot connect(const scripted_khepera& k, serial_robot_options o = {}) {
  return serial_robot(serial_port::open(k.path(), 38400), o);
}
}  // namespace

TEST_CASE("handshake, sensors and speeds against a well-behaved Khepera") {
  scripted_khepera k;
  auto r = connect(k);
  r.handshake();
  CHECK(r.version().bios == "sbs-emulator");
  auto f = r.read_sensors();
  CHECK(f.proximity == k.robot().frame.proximity);
  CHECK(f.light == k.robot().frame.light);
  CHECK(f.encoders == k.robot().frame.encoders);
  r.set_wheel_speeds(100, -1000);  // 12.5 -> 13 units; -125 units
  CHECK(k.last_d() == "D,13,-125");
  r.set_wheel_speeds(5000, 0);
  CHECK(k.last_d() == "D,127,0");
  CHECK_FALSE(r.stop_checked());
  CHECK(k.last_d() == "D,0,0");
  CHECK(r.stats().retries == 0);
  CHECK(r.stats().exchanges == 7);
  auto cmds = k.commands();
  REQUIRE(cmds.size() >= 4);
  CHECK(cmds[0] == "B");
  CHECK(cmds[1] == "N");
  CHECK(cmds[2] == "O");
  CHECK(cmds[3] == "H");
}

TEST_CASE("handshake, sensors and speeds against a well-behaved e-puck, from its model alone") {
  const robot_model m = sbs::test::shipped_model("e-puck");
  scripted_khepera k({}, -1, {}, m);
  k.robot().frame.encoders = {-12, 345678};  // the e-puck's counters wrap at 16 bits
  serial_robot_options o;
  o.model = m;
  serial_robot r(serial_port::open(k.path(), 115200, 1), o);
  r.handshake();
  CHECK(r.version().bios == "Version sbs-emulator e-puck");
  auto f = r.read_sensors();
  // Through the e-puck's own numbering and back: the frame in the model's order.
  CHECK(f.proximity == k.robot().frame.proximity);
  CHECK(f.light == k.robot().frame.light);
  // The first reading starts the count at the 16-bit value (its wraps: epuck::step_counter).
  CHECK(f.encoders[0] == -12);
  CHECK(f.encoders[1] == static_cast<std::int16_t>(345678 & 0xffff));
  r.set_wheel_speeds(64.4, -300);  // 500 steps/s; -300 mm/s saturates at -1000
  CHECK(k.last_d() == "D,500,-1000");
  CHECK_FALSE(r.stop_checked());
  CHECK(k.last_d() == "D,0,0");
  CHECK(r.stats().retries == 0);
  auto cmds = k.commands();
  REQUIRE(cmds.size() >= 4);
  CHECK(cmds[0] == "V");
  CHECK(cmds[1] == "N");
  CHECK(cmds[2] == "O");
  CHECK(cmds[3] == "Q");
}

TEST_CASE("an e-puck's wrong letter, refusal and garbage are retried, then the right reply taken") {
  const robot_model m = sbs::test::shipped_model("e-puck");
  scripted_khepera k(
      [](const std::string& line, int i) -> std::optional<std::string> {
        if (line == "Q" && i < 6) return i % 2 ? "z,Command not found\r\n" : "n,0,0,0,0,0,0,0,0\r\n";
        if (line == "N" && i < 3) return "\x01\x02junk\r\n";
        return std::nullopt;
      },
      -1, {}, m);
  serial_robot_options o;
  o.model = m;
  o.retries = 5;
  serial_robot r(serial_port::open(k.path(), 115200, 1), o);
  auto f = r.read_sensors();
  CHECK(f.proximity == k.robot().frame.proximity);
  CHECK(r.stats().retries > 0);
  CHECK(r.stats().resyncs > 0);
}

TEST_CASE("junk on the line before the handshake is flushed") {
  scripted_khepera k({}, -1, "garbage\r\nn,1,2\r\n\x01\x02");
  auto r = connect(k);
  r.handshake();
  CHECK(r.read_sensors().encoders == k.robot().frame.encoders);
}

TEST_CASE("light every other cycle when asked") {
  scripted_khepera k;
  serial_robot_options o;
  o.light_every = 2;
  auto r = connect(k, o);
  for (int i = 0; i < 4; ++i) CHECK(r.read_sensors().light == k.robot().frame.light);
  int lights = 0;
  for (auto& c : k.commands()) lights += c == "O";
  CHECK(lights == 2);
  CHECK(recommended_light_every(38400, 0.1) == 1);
  CHECK(recommended_light_every(19200, 0.1) == 1);
  CHECK(recommended_light_every(9600, 0.1) == 3);
}

TEST_CASE("a reply to another command is resynchronised and the command resent") {
  // The first N gets an H reply (as if a late reply were still on the line).
  scripted_khepera k([](const std::string& line, int) -> std::optional<std::string> {
    static bool done = false;
    if (line == "N" && !done) {
      done = true;
      return "h,1,2\r\n";
    }
    return std::nullopt;
  });
  auto r = connect(k);
  auto f = r.read_sensors();
  CHECK(f.proximity == k.robot().frame.proximity);
  CHECK(r.stats().resyncs == 1);
  CHECK(r.stats().retries == 1);
}

TEST_CASE("garbled replies: a clear error after the retries, then the motors stop") {
  scripted_khepera k([](const std::string& line, int) -> std::optional<std::string> {
    if (line == "N") return "n,1,2,3\x7f,4\r\n";
    return std::nullopt;
  });
  auto r = connect(k);
  r.set_wheel_speeds(80, 80);
  CHECK(k.last_d() == "D,10,10");
  std::string msg;
  try {
    r.read_sensors();
  } catch (const robot_error& e) {
    msg = e.what();
  }
  CAPTURE(msg);
  CHECK(msg.find("command N") != std::string::npos);
  CHECK(msg.find("4 attempts") != std::string::npos);
  CHECK(msg.find("n,1,2,3\\x7f,4") != std::string::npos);  // what came back
  CHECK(msg.find("expected 8 values") != std::string::npos);
  CHECK(msg.find(" ms") != std::string::npos);                // how long it waited
  CHECK_FALSE(r.stop_checked());
  CHECK(k.last_d() == "D,0,0");
}

TEST_CASE("a reply that never comes is reported after a bounded number of timeouts, and D,0,0 is still sent") {
  scripted_khepera k([](const std::string& line, int) -> std::optional<std::string> {
    if (line == "H" || line == "D,0,0") return std::string();  // silence
    return std::nullopt;
  });
  auto r = connect(k);
  r.set_wheel_speeds(40, 40);
  auto t0 = std::chrono::steady_clock::now();
  std::string msg;
  try {
    r.read_sensors();
  } catch (const robot_error& e) {
    msg = e.what();
  }
  double waited = seconds_since(t0);
  CAPTURE(msg);
  CHECK(msg.find("command H") != std::string::npos);
  CHECK(msg.find("no reply") != std::string::npos);
  // Bounded, counted not timed (a loaded machine makes it slower, never different): H was
  // tried retries + 1 = 4 times, each ending in a timeout, then the driver gave up.
  CHECK(r.stats().timeouts == 4);
  CHECK(r.stats().retries == 3);
  CHECK(count_of(k.commands(), "H") == 4);
  CHECK(waited > 3 * r.timeout_s());  // a lower bound: it did wait out each timeout; load only adds
  auto stop_error = r.stop_checked();  // the robot is silent: D,0,0 unacknowledged
  REQUIRE(stop_error);
  CHECK(stop_error->find("command D,0,0") != std::string::npos);
  CHECK(k.last_d() == "D,0,0");  // but it went out on the line
}

TEST_CASE("a hang-up mid-run is an error naming the line, with no crash") {
  scripted_khepera k({}, 5);  // closes after 5 commands: N O H D N
  auto r = connect(k);
  r.read_sensors();
  r.set_wheel_speeds(80, 80);
  std::string msg;
  try {
    for (int i = 0; i < 3; ++i) r.read_sensors();
  } catch (const robot_error& e) {
    msg = e.what();
  }
  CAPTURE(msg);
  CHECK(msg.find("hung up") != std::string::npos);
  CHECK(r.hung_up());
  CHECK(r.stop_checked());  // nothing can be sent; reported, not thrown
  CHECK_THROWS_AS(r.set_wheel_speeds(0, 0), robot_error);
}

TEST_CASE("no Khepera on the line: the handshake says so") {
  scripted_khepera k([](const std::string&, int) -> std::optional<std::string> {
    return std::string();
  });
  auto r = connect(k);
  CHECK_THROWS_WITH_AS(r.handshake(), doctest::Contains("no Khepera answers"), robot_error);
  // The give-up is bounded by counts, not by a stopwatch (load-proof): B with its 3 retries,
  // then the e-puck's V once (is it the other robot?), then E once, each attempt a timeout.
  auto cmds = k.commands();
  REQUIRE(!cmds.empty());
  CHECK(cmds.front() == "B");
  CHECK(cmds.back() == "E");
  CHECK(count_of(cmds, "B") == 4);
  CHECK(count_of(cmds, "V") == 1);
  CHECK(count_of(cmds, "E") == 1);
  CHECK(r.stats().timeouts == 6);
}

TEST_CASE("the other robot on the line: the handshake says which it looks like, and D,0,0 still stops it") {
  const robot_model epuck = sbs::test::shipped_model("e-puck");
  SUBCASE("a Khepera driver on an e-puck: B is refused as only an e-puck refuses") {
    scripted_khepera k({}, -1, {}, epuck);
    auto r = connect(k);
    std::optional<serial_dialect> found;
    std::string msg;
    try {
      r.handshake();
    } catch (const wrong_dialect_error& e) {
      found = e.found();
      msg = e.what();
    }
    CAPTURE(msg);
    CHECK(found == serial_dialect::epuck);
    CHECK(msg == k.path() + ": B was answered \"z,Command not found\", which only an e-puck sends: "
                            "this looks like an e-puck, not a Khepera");
    CHECK(k.commands() == std::vector<std::string>{"B"});  // at once, no retries, no E
    CHECK_FALSE(r.stop_checked());  // D,0,0 is the same in both dialects
    CHECK(k.last_d() == "D,0,0");
  }
  SUBCASE("an e-puck driver on a Khepera: V is refused as only a Khepera refuses") {
    scripted_khepera k;
    serial_robot_options o;
    o.model = epuck;
    serial_robot r(serial_port::open(k.path(), 115200, 1), o);
    CHECK_THROWS_WITH_AS(r.handshake(),
                         doctest::Contains("V was answered \"z,Protocol error\", which only a Khepera sends: "
                                           "this looks like a Khepera, not an e-puck"),
                         wrong_dialect_error);
    CHECK(k.commands() == std::vector<std::string>{"V"});
    CHECK_FALSE(r.stop_checked());
    CHECK(k.last_d() == "D,0,0");
  }
  SUBCASE("an e-puck that answers B with a bare b (its body light's acknowledgement): its V tells") {
    scripted_khepera k([](const std::string& line, int) -> std::optional<std::string> {
      if (line == "B") return "b\r\n";
      return std::nullopt;
    }, -1, {}, epuck);
    auto r = connect(k);
    CHECK_THROWS_WITH_AS(r.handshake(), doctest::Contains("V was answered \"v,Version sbs-emulator e-puck\""),
                         wrong_dialect_error);
    auto cmds = k.commands();
    CHECK(count_of(cmds, "B") == 4);
    CHECK(cmds.back() == "V");
    CHECK(count_of(cmds, "E") == 0);  // which e-puck answers too, with speeds a Khepera's codec takes
  }
}

TEST_CASE("the destructor stops a moving robot") {
  scripted_khepera k;
  {
    auto r = connect(k);
    r.set_wheel_speeds(80, -80);
  }
  CHECK(k.last_d() == "D,0,0");
}

TEST_CASE("serial retries: a robot that fails the first k attempts of a command") {
  // retries = 3: up to 3 failed attempts are absorbed, the 4th is an error. Garbled replies
  // are refused at once; silent ones after the timeout.
  for (bool silent : {false, true}) {
    for (int k = 0; k <= 4; ++k) {
      CAPTURE(silent);
      CAPTURE(k);
      scripted_khepera bot(test::failing_first('N', k, silent ? std::string() : std::string("n,1,2\r\n")));
      serial_robot_options o;
      o.retries = 3;
      // Silence costs the timeout; a reply that comes is read at once, so a long timeout for
      // the garbled case keeps a descheduled fake (a loaded machine) from counting as silent.
      o.timeout_s = silent ? 1.0 : 10;
      auto r = connect(bot, o);
      r.set_wheel_speeds(80, 80);
      if (k <= 3) {
        auto f = r.read_sensors();
        CHECK(f.proximity == bot.robot().frame.proximity);
        CHECK(r.stats().retries == k);
        CHECK(r.stats().timeouts == (silent ? k : 0));
      } else {
        CHECK_THROWS_AS(r.read_sensors(), robot_error);
        CHECK(r.stats().retries == 3);
      }
      long n_sent = 0;
      for (auto& c : bot.commands()) n_sent += c == "N";
      CHECK(n_sent == std::min(k + 1, 4));
      CHECK_FALSE(r.stop_checked());
      CHECK(bot.last_d() == "D,0,0");
    }
  }
}

TEST_CASE("every way out of a control cycle stops the motors (N, O, H or D failing every retry)") {
  auto out = compile_file(std::string(SBS_SOURCE_DIR) + "/tests/rules/turn-quarter.sbs");
  REQUIRE(out.rules);
  auto rules = std::make_shared<const compiled_rules>(std::move(*out.rules));
  for (char letter : {'N', 'O', 'H', 'D'}) {
    CAPTURE(letter);
    // The first cycle runs (the turn sets the wheels going); in the second the command fails
    // all 4 attempts with the robot's own refusal.
    scripted_khepera bot(test::failing_first(letter, 4, "z,Protocol error\r\n", 1));
    serial_robot_options o;
    o.timeout_s = 10;  // every reply comes (a refusal): the timeout only guards a hang
    auto r = connect(bot, o);
    r.handshake();
    controller c(rules, r.model());
    auto first = run_cycle(r, c);
    CHECK(first.command.left_mm_s != 0);
    CHECK(bot.last_d() != "D,0,0");
    CHECK_FALSE(r.stopped());
    CHECK_THROWS_AS(run_cycle(r, c), robot_error);
    CHECK(bot.last_d() == "D,0,0");
    CHECK(r.stopped());  // acknowledged
  }
}
