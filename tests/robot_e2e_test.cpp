// End to end over real pseudo-terminals: `sbs emulate` serving simulated Kheperas (and, with
// --model e-puck, e-pucks) and one `sbs run --robot` process per robot, with no other link
// between them; and `sbs run --robot` against a misbehaving fake Khepera or e-puck, every fault
// for both dialects. Time: the emulator runs at --clock 10 and the drivers at
// --time-scale 10, so a 100 ms control cycle takes 10 ms of wall time on both sides.
#include <doctest/doctest.h>
#include <fcntl.h>
#include <sys/ioctl.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <cstdio>
#include <fstream>
#include <string>
#include <thread>

#include "robot_fake.hpp"
#include "robot_process.hpp"

using sbs::test::child;
using sbs::test::scripted_khepera;
using sbs::test::shipped_model;

namespace {

const std::string sbs_exe = std::string(SBS_BINARY_DIR) + "/sbs";
const std::string rules = std::string(SBS_SOURCE_DIR) + "/rules/yamada-saito.sbs";

// A scenario file in the build dir: the paper's table, robots right behind light boxes.
std::string write_scenario(const std::string& name, const std::string& bodies) {
  std::string path = std::string(SBS_BINARY_DIR) + "/tests/" + name + ".toml";
  std::ofstream f(path);
  f << "include = \"" << SBS_SOURCE_DIR << "/sim/scenarios/base.toml\"\n"
    << "name = \"" << name << "\"\ntime_limit_s = 300\n" << bodies;
  return path;
}

// `model` "" = the default (a Khepera), else a --model value.
std::vector<std::string> run_args(const std::string& device, const std::string& model = "") {
  std::vector<std::string> a{sbs_exe, "run", rules, "--robot", device, "--time-scale", "10"};
  if (!model.empty()) a.insert(a.end(), {"--model", model});
  return a;
}

// Both robots: the default Khepera, and the e-puck by its shipped model's name.
const char* const models[] = {"", "e-puck"};
std::string robot_name(const std::string& model) { return model.empty() ? "Khepera" : "e-puck"; }

// Runs the emulator on `scenario` and one driver process per robot for 20 s of robot time
// (2 s of wall time), then stops the emulator with SIGTERM. Asserts the protocol and the
// motors, not the task: how far the robots get depends on how the machine schedules three
// processes (a loaded machine once left the box short of the goal, with 690 late world
// steps), while every driver must run cycles, exit 0 and leave its wheels stopped.
void drive_over_ptys(const std::string& scenario, int robots, const std::string& model = "") {
  std::vector<std::string> emu_args{sbs_exe, "emulate", "--scenario", scenario, "--clock", "10", "--seed", "1"};
  if (!model.empty()) emu_args.insert(emu_args.end(), {"--model", model});
  child emu(emu_args);
  REQUIRE(emu.started());
  std::vector<std::string> devices;
  for (int i = 0; i < robots; ++i) {
    auto l = emu.out_line(60);
    REQUIRE_MESSAGE(l, emu.err());
    CHECK(l->rfind("/dev/pts/", 0) == 0);
    devices.push_back(*l);
  }
  std::vector<std::unique_ptr<child>> drivers;
  for (auto& d : devices) {
    auto args = run_args(d, model);
    args.insert(args.end(), {"--time", "20"});
    drivers.push_back(std::make_unique<child>(args));
  }
  for (auto& d : drivers) {
    int st = d->wait(60);
    CAPTURE(d->err());
    CHECK_FALSE(d->killed());
    REQUIRE(WIFEXITED(st));
    CHECK(WEXITSTATUS(st) == 0);
    CHECK(d->err().find(robot_name(model) + " on /dev/pts/") != std::string::npos);  // the handshake (B, V)
    CHECK(d->err().find(model.empty() ? "BIOS sbs-emulator" : "firmware \"Version sbs-emulator e-puck\"") !=
          std::string::npos);
    CHECK(d->err().find("motors stopped (D,0,0 acknowledged)") != std::string::npos);
    CHECK(d->err().find(" 0 cycles in") == std::string::npos);
  }
  emu.signal(SIGTERM);
  int st = emu.wait(60);
  CAPTURE(emu.err());
  REQUIRE(WIFEXITED(st));
  CHECK(WEXITSTATUS(st) == 0);
  CHECK(emu.err().find("stopped (signal)") != std::string::npos);
  // Every robot's last D was 0,0, after the drivers' commands (at least B, N, O, H, D; V, N,
  // O, Q, D).
  for (int i = 1; i <= robots; ++i) {
    const std::string who = "sbs emulate: r" + std::to_string(i) + " at (";
    auto at = emu.err().find(who);
    REQUIRE(at != std::string::npos);
    const std::string line = emu.err().substr(at, emu.err().find('\n', at) - at);
    CAPTURE(line);
    CHECK(line.find(", wheels 0 0 after ") != std::string::npos);
    CHECK(line.find(" after 0 commands") == std::string::npos);
  }
}

// Runs `sbs run --robot [--model M]` on the fake; returns its wait status.
int run_on_fake(scripted_khepera& k, child*& out, std::unique_ptr<child>& holder, double wait_s,
                const std::string& model = "") {
  holder = std::make_unique<child>(run_args(k.path(), model));
  out = holder.get();
  return holder->wait(wait_s);
}

}  // namespace

TEST_CASE("S1: one emulated robot, one driver process: the protocol runs, the motors end stopped") {
  drive_over_ptys(write_scenario("robot-e2e-s1",
                              "[[robots]]\nx_mm = 830\ny_mm = 450\nheading_deg = 0\n"
                              "[[boxes]]\nkind = \"light\"\nx_mm = 900\ny_mm = 450\n"),
               1);
}

TEST_CASE("S1 with e-pucks: sbs emulate --model e-puck and sbs run --model e-puck speak the e-puck's protocol") {
  drive_over_ptys(write_scenario("robot-e2e-s1-epuck",
                                 "[[robots]]\nx_mm = 820\ny_mm = 450\nheading_deg = 0\n"
                                 "[[boxes]]\nkind = \"light\"\nx_mm = 900\ny_mm = 450\n"),
                  1, "e-puck");
}

TEST_CASE("S2: two emulated robots, two independent driver processes, the motors end stopped") {
  drive_over_ptys(write_scenario("robot-e2e-s2",
                              "[[robots]]\nx_mm = 830\ny_mm = 250\nheading_deg = 0\n"
                              "[[robots]]\nx_mm = 830\ny_mm = 650\nheading_deg = 0\n"
                              "[[boxes]]\nkind = \"light\"\nx_mm = 900\ny_mm = 250\n"
                              "[[boxes]]\nkind = \"light\"\nx_mm = 900\ny_mm = 650\n"),
               2);
}

sbs::robot_model model_of(const std::string& model) { return model.empty() ? sbs::robot_model{} : shipped_model(model); }

TEST_CASE("sbs run --robot: garbled replies mid-run stop the motors and exit 1 (Khepera and e-puck)") {
  for (std::string model : models) {
    CAPTURE(model);
    scripted_khepera k([](const std::string& line, int i) -> std::optional<std::string> {
      if (i > 40 && line == "N") return "n,1,2,3,garbage\r\n";
      return std::nullopt;
    }, -1, {}, model_of(model));
    child* c;
    std::unique_ptr<child> h;
    int st = run_on_fake(k, c, h, 60, model);
    CAPTURE(c->err());
    REQUIRE(WIFEXITED(st));
    CHECK(WEXITSTATUS(st) == 1);
    CHECK(c->err().find("command N got no valid reply in 4 attempts") != std::string::npos);
    CHECK(c->err().find("n,1,2,3,garbage") != std::string::npos);
    CHECK(c->err().find("motors stopped (D,0,0 acknowledged)") != std::string::npos);
    CHECK(k.last_d() == "D,0,0");
  }
}

TEST_CASE("sbs run --robot: a robot that goes silent is reported after a bounded number of attempts") {
  for (std::string model : models) {
    CAPTURE(model);
    scripted_khepera k([&](const std::string&, int i) -> std::optional<std::string> {
      if (i < 40) return std::nullopt;
      return std::string();
    }, -1, {}, model_of(model));
    child* c;
    std::unique_ptr<child> h;
    int st = run_on_fake(k, c, h, 60, model);  // a hang guard only: a killed child fails below
    CAPTURE(c->err());
    CHECK_FALSE(c->killed());
    REQUIRE(WIFEXITED(st));
    CHECK(WEXITSTATUS(st) == 1);
    CHECK(c->err().find("no reply") != std::string::npos);
    CHECK(c->err().find("in 4 attempts") != std::string::npos);
    CHECK(c->err().find("could not stop the motors") != std::string::npos);
    CHECK(k.last_d() == "D,0,0");  // sent, though never acknowledged
    // Counted, not timed (load-proof): after the silence began the driver sent one command's
    // 4 attempts and then nothing but stops (D,0,0 once waited for, then resent without waiting).
    auto cmds = k.commands();
    REQUIRE(cmds.size() > 40);
    std::vector<std::string> after(cmds.begin() + 40, cmds.end());
    std::string seen;
    for (auto& a : after) seen += a + " ";
    CAPTURE(seen);
    CHECK(after.size() > 4);
    CHECK(after.size() <= 8);
    for (std::size_t i = 4; i < after.size(); ++i) CHECK(after[i] == "D,0,0");
  }
}

TEST_CASE("sbs run --robot: a hang-up mid-run is a clear error, not a crash") {
  for (std::string model : models) {
    CAPTURE(model);
    scripted_khepera k({}, 60, {}, model_of(model));
    child* c;
    std::unique_ptr<child> h;
    int st = run_on_fake(k, c, h, 60, model);
    CAPTURE(c->err());
    REQUIRE(WIFEXITED(st));
    CHECK(WEXITSTATUS(st) == 1);
    CHECK(c->err().find("hung up") != std::string::npos);
    CHECK(c->err().find("could not stop the motors") != std::string::npos);
  }
}

TEST_CASE("sbs run --robot: Ctrl-C stops the motors and exits 0") {
  for (std::string model : models) {
    CAPTURE(model);
    scripted_khepera k({}, -1, {}, model_of(model));
    child c(run_args(k.path(), model));
    REQUIRE(c.wait_err("Ctrl-C stops", 60));
    // Wait for the run to be under way by what it sent, not by a sleep (load-proof).
    for (int i = 0; i < 6000 && k.commands().size() <= 20; ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    REQUIRE(k.commands().size() > 20);  // else 60 s passed without 20 commands: a hang
    c.signal(SIGINT);
    int st = c.wait(60);
    CAPTURE(c.err());
    REQUIRE(WIFEXITED(st));
    CHECK(WEXITSTATUS(st) == 0);
    CHECK(c.err().find("stopped by SIGINT") != std::string::npos);
    CHECK(k.last_d() == "D,0,0");
    CHECK(k.commands().size() > 20);
    // The e-puck's cycle is its own: V to start, Q for the steps, never the Khepera's B or H.
    auto cmds = k.commands();
    const bool epuck = !model.empty();
    CHECK((std::find(cmds.begin(), cmds.end(), "V") != cmds.end()) == epuck);
    CHECK((std::find(cmds.begin(), cmds.end(), "Q") != cmds.end()) == epuck);
    CHECK((std::find(cmds.begin(), cmds.end(), "B") != cmds.end()) == !epuck);
    CHECK((std::find(cmds.begin(), cmds.end(), "H") != cmds.end()) == !epuck);
  }
}

TEST_CASE("sbs run --robot: no device, or nothing answering, exits 1 with the reason") {
  child c(run_args("/dev/does-not-exist"));
  int st = c.wait(60);
  REQUIRE(WIFEXITED(st));
  CHECK(WEXITSTATUS(st) == 1);
  CHECK(c.err().find("cannot open") != std::string::npos);
  for (std::string model : models) {
    CAPTURE(model);
    scripted_khepera mute([](const std::string&, int) -> std::optional<std::string> {
      return std::string();
    }, -1, {}, model_of(model));
    child m(run_args(mute.path(), model));
    st = m.wait(60);
    CAPTURE(m.err());
    REQUIRE(WIFEXITED(st));
    CHECK(WEXITSTATUS(st) == 1);
    CHECK(m.err().find("no " + robot_name(model) + " answers") != std::string::npos);
    CHECK(m.err().find("no motor command was sent") != std::string::npos);
  }
}

TEST_CASE("sbs run --robot --model: a bad model or rate is refused before the port is opened") {
  const auto dir = sbs_test::make_scratch_dir("robot-e2e-model");
  {
    child c(run_args("/dev/does-not-exist", "no-such-robot"));
    int st = c.wait(60);
    CAPTURE(c.err());
    REQUIRE(WIFEXITED(st));
    CHECK(WEXITSTATUS(st) == 2);
    CHECK(c.err().find("sbs run: --model: no robot model 'no-such-robot'") != std::string::npos);
  }
  {
    const std::string bad = (dir / "bad.toml").string();
    std::ofstream(bad) << "name = \"x\"\n[body]\ndiameter_mm = 3\n";
    child c(run_args("/dev/does-not-exist", bad));
    int st = c.wait(60);
    CAPTURE(c.err());
    REQUIRE(WIFEXITED(st));
    CHECK(WEXITSTATUS(st) == 1);
    CHECK(c.err().find(bad + ":3:15: key 'body.diameter_mm': 3 is out of range [5, 1000]") != std::string::npos);
  }
  {
    auto args = run_args("/dev/does-not-exist", "e-puck");
    args.insert(args.end(), {"--baud", "38400"});
    child c(args);
    int st = c.wait(60);
    CAPTURE(c.err());
    REQUIRE(WIFEXITED(st));
    CHECK(WEXITSTATUS(st) == 2);
    CHECK(c.err().find("--baud 38400: an e-puck talks at 115200") != std::string::npos);
  }
}

TEST_CASE("a made-up robot from a model file alone drives the e-puck dialect over a pty") {
  // Twice as slow a step as the e-puck, its sensors in reverse order: no C++ knows it.
  const auto dir = sbs_test::make_scratch_dir("robot-e2e-third");
  std::string text = sbs_test::read_file(std::string(SBS_SOURCE_DIR) + "/robots/e-puck.toml");
  auto replace = [&](const std::string& from, const std::string& to) {
    auto at = text.find(from);
    REQUIRE(at != std::string::npos);
    text.replace(at, from.size(), to);
  };
  replace("name = \"e-puck\"", "name = \"slow-puck\"");
  replace("limit_steps = 1000", "limit_steps = 500");
  const std::string path = (dir / "slow-puck.toml").string();
  std::ofstream(path) << text;
  const auto m = sbs::load_robot_model(path);
  REQUIRE(m.max_speed_steps() == 500);
  scripted_khepera k({}, -1, {}, m);
  child c(run_args(k.path(), path));
  REQUIRE(c.wait_err("Ctrl-C stops", 60));
  for (int i = 0; i < 6000 && k.commands().size() <= 20; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  REQUIRE(k.commands().size() > 20);
  c.signal(SIGINT);
  int st = c.wait(60);
  CAPTURE(c.err());
  REQUIRE(WIFEXITED(st));
  CHECK(WEXITSTATUS(st) == 0);
  CHECK(c.err().find("e-puck on ") != std::string::npos);
  // Its speeds are clamped at its own limit: the paper's 300 mm/s wander is 500 steps/s here.
  bool at_limit = false;
  for (auto& cmd : k.commands()) {
    if (cmd.rfind("D,", 0) != 0) continue;
    int l = 0, r = 0;
    REQUIRE(std::sscanf(cmd.c_str(), "D,%d,%d", &l, &r) == 2);
    CHECK(std::abs(l) <= 500);
    CHECK(std::abs(r) <= 500);
    at_limit |= l == 500 && r == 500;
  }
  CHECK(at_limit);
  CHECK(k.last_d() == "D,0,0");
}

TEST_CASE("sbs emulate in the background (stdin = /dev/null) serves until SIGTERM") {
  const std::string scen = write_scenario("robot-e2e-bg", "[[robots]]\nx_mm = 300\ny_mm = 450\n");
  // As `sbs emulate ... &` in a script: a background job's stdin is /dev/null.
  child emu({"/bin/sh", "-c", "exec '" + sbs_exe + "' emulate --scenario '" + scen + "' < /dev/null"});
  REQUIRE(emu.started());
  auto dev = emu.out_line(60);
  REQUIRE_MESSAGE(dev, emu.err());
  // It used to stop at once at the EOF of /dev/null ("stopped (end of input)").
  CHECK_FALSE(emu.wait_err("stopped", 1.0));
  emu.signal(SIGTERM);
  int st = emu.wait(60);
  CAPTURE(emu.err());
  REQUIRE(WIFEXITED(st));
  CHECK(WEXITSTATUS(st) == 0);
  CHECK(emu.err().find("stopped (signal)") != std::string::npos);

  // --stop-on-eof: the old behaviour, asked for.
  child eof({"/bin/sh", "-c", "exec '" + sbs_exe + "' emulate --stop-on-eof --scenario '" + scen + "' < /dev/null"});
  st = eof.wait(60);
  CAPTURE(eof.err());
  CHECK_FALSE(eof.killed());
  REQUIRE(WIFEXITED(st));
  CHECK(WEXITSTATUS(st) == 0);
  CHECK(eof.err().find("stopped (end of input)") != std::string::npos);
}

namespace {
// Starts `sbs emulate` on `scenario` (extra flags after) and returns it with its first device.
std::unique_ptr<child> start_emulator(const std::string& scenario, std::string& device,
                                      std::vector<std::string> extra = {}) {
  std::vector<std::string> a{sbs_exe, "emulate", "--scenario", scenario, "--clock", "10", "--seed", "1"};
  a.insert(a.end(), extra.begin(), extra.end());
  auto emu = std::make_unique<child>(a);
  auto l = emu->out_line(60);
  REQUIRE_MESSAGE(l, emu->err());
  device = *l;
  return emu;
}
void stop_emulator(child& emu) {
  emu.signal(SIGTERM);
  int st = emu.wait(60);
  CAPTURE(emu.err());
  REQUIRE(WIFEXITED(st));
  CHECK(WEXITSTATUS(st) == 0);
}
std::vector<std::string> with_time(std::vector<std::string> a, const char* seconds) {
  a.insert(a.end(), {"--time", seconds});
  return a;
}
const char* const one_robot = "[[robots]]\nx_mm = 300\ny_mm = 450\nheading_deg = 0\n";
}  // namespace

TEST_CASE("one robot, one driver: a second sbs run on the same emulated robot exits 2 and the first runs to the end") {
  std::string dev;
  auto emu = start_emulator(write_scenario("robot-e2e-two-drivers", one_robot), dev);
  child first(with_time(run_args(dev), "20"));
  REQUIRE_MESSAGE(first.wait_err("Ctrl-C stops", 60), first.err());  // it has the port
  child second(with_time(run_args(dev), "20"));
  int st = second.wait(60);
  CAPTURE(second.err());
  REQUIRE(WIFEXITED(st));
  CHECK(WEXITSTATUS(st) == 2);
  CHECK(second.err() == "sbs run: " + dev + " is in use by another process; nothing was sent\n");
  st = first.wait(60);
  CAPTURE(first.err());
  REQUIRE(WIFEXITED(st));
  CHECK(WEXITSTATUS(st) == 0);
  CHECK(first.err().find(" 0 cycles in") == std::string::npos);
  CHECK(first.err().find("motors stopped (D,0,0 acknowledged)") != std::string::npos);
  // Gone, it leaves the robot to the next driver.
  child third(with_time(run_args(dev), "1"));
  st = third.wait(60);
  CAPTURE(third.err());
  REQUIRE(WIFEXITED(st));
  CHECK(WEXITSTATUS(st) == 0);
  stop_emulator(*emu);
}

TEST_CASE("one robot, one driver: the second driver sends not a byte, for either dialect") {
  for (std::string model : models) {
    CAPTURE(model);
    scripted_khepera k({}, -1, {}, model_of(model));
    child first(run_args(k.path(), model));
    REQUIRE(first.wait_err("Ctrl-C stops", 60));
    child second(run_args(k.path(), model));
    int st = second.wait(60);
    CAPTURE(second.err());
    REQUIRE(WIFEXITED(st));
    CHECK(WEXITSTATUS(st) == 2);
    CHECK(second.err().find(k.path() + " is in use by another process") != std::string::npos);
    first.signal(SIGINT);
    st = first.wait(60);
    CAPTURE(first.err());
    REQUIRE(WIFEXITED(st));
    CHECK(WEXITSTATUS(st) == 0);
    CHECK(k.last_d() == "D,0,0");
    // One handshake: the first driver's (the second would have begun with its own B or V).
    auto cmds = k.commands();
    CHECK(std::count(cmds.begin(), cmds.end(), model.empty() ? "B" : "V") == 1);
  }
}

TEST_CASE("a driver killed on an emulated robot leaves it free: the emulator clears its exclusive flag") {
  std::string dev;
  auto emu = start_emulator(write_scenario("robot-e2e-killed-driver", one_robot), dev);
  child first(run_args(dev));
  REQUIRE(first.wait_err("Ctrl-C stops", 60));
  auto flag = [&] {
    int fd = ::open(dev.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);  // root may, when it is set
    REQUIRE(fd >= 0);
    int x = -1;
    CHECK(ioctl(fd, TIOCGEXCL, &x) == 0);
    ::close(fd);
    return x != 0;
  };
  CHECK(flag());  // TIOCEXCL: a user who is not root cannot open it now
  first.signal(SIGKILL);
  first.wait(60);
  // SIGKILL leaves the flag set; the emulator clears it within its check period (0.25 s).
  bool cleared = false;
  for (int i = 0; i < 600 && !(cleared = !flag()); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(100));
  CHECK(cleared);
  stop_emulator(*emu);
}

TEST_CASE("the other robot's driver is told which robot it is: try --model, exit 2, motors stopped") {
  struct pairing {
    std::string emulated, driver, looks_like, hint;
  };
  for (const pairing& p : {pairing{"e-puck", "", "this looks like an e-puck, not a Khepera", "try --model e-puck"},
                           pairing{"", "e-puck", "this looks like a Khepera, not an e-puck", "try --model khepera"}}) {
    CAPTURE(p.driver);
    std::string dev;
    std::vector<std::string> extra;
    if (!p.emulated.empty()) extra = {"--model", p.emulated};
    auto emu = start_emulator(write_scenario("robot-e2e-wrong-dialect", one_robot), dev, extra);
    child c(with_time(run_args(dev, p.driver), "20"));
    int st = c.wait(60);
    CAPTURE(c.err());
    REQUIRE(WIFEXITED(st));
    CHECK(WEXITSTATUS(st) == 2);
    CHECK(c.err().find(p.looks_like + ": " + p.hint + "\n") != std::string::npos);
    CHECK(c.err().find("motors stopped (D,0,0 acknowledged)") != std::string::npos);
    CHECK(c.err().find("BIOS ?") == std::string::npos);
    CHECK(c.err().find("Ctrl-C stops") == std::string::npos);  // no run began
    stop_emulator(*emu);
    CHECK(emu->err().find(", wheels 0 0 after ") != std::string::npos);
  }
}
