// `sbs emulate` on every shipped scenario file (sim/scenarios/ and every folder under it): it
// starts, prints one device per robot, answers the handshake of its robots' dialect on the
// first device and the last, and exits 0 on SIGTERM. Each file is bounded by the child's
// deadlines (a hang is a kill and a failed check, never a suite that waits for ever).
#include <doctest/doctest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <vector>

#include "robot/serial_dialect.hpp"
#include "robot/serial_robot.hpp"
#include "robot_process.hpp"
#include "runtime/robot_model_file.hpp"
#include "sim/scenario.hpp"

using sbs::test::child;
namespace fs = std::filesystem;

namespace {

const std::string sbs_exe = std::string(SBS_BINARY_DIR) + "/sbs";

std::vector<fs::path> shipped_scenarios() {
  std::vector<fs::path> out;
  for (auto& e : fs::recursive_directory_iterator(fs::path(SBS_SOURCE_DIR) / "sim" / "scenarios"))
    if (e.is_regular_file() && e.path().extension() == ".toml") out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

// Robot i's model as the scenario gives it: its [[robots]] table's, else the scenario's own.
sbs::robot_model model_of(const sbs::sim::scenario& s, std::size_t i) {
  const auto& name = s.robots[i].model;
  return name.empty() ? s.physics.robot : s.models.at(name);
}

// The driver's handshake on `device` in `m`'s dialect at its rate; "" when it answered.
std::string handshake(const std::string& device, const sbs::robot_model& m) {
  try {
    sbs::serial_robot_options o;
    o.model = m;
    sbs::serial_robot r(sbs::serial_port::open(device, m.default_baud, sbs::facts(m.dialect).stop_bits), o);
    r.handshake();
    if (r.version().bios.empty() || r.version().bios == "?") return "no version in the handshake";
    return r.stop_checked().value_or("");
  } catch (const std::exception& e) {
    return e.what();
  }
}

}  // namespace

TEST_CASE("sbs emulate serves every shipped scenario: devices, a handshake in its robots' dialect, SIGTERM") {
  const auto files = shipped_scenarios();
  std::set<fs::path> folders;
  int served = 0, without_robots = 0;
  for (const auto& file : files) {
    CAPTURE(file.string());
    sbs::sim::scenario s;
    try {
      s = sbs::sim::load_scenario(file.string());
    } catch (const sbs::sim::scenario_error& e) {
      // An include base (base.toml) has no robots: refused as `sbs run` refuses it.
      CHECK(std::string(e.what()).find("scenario has no robots") != std::string::npos);
      child emu({sbs_exe, "emulate", "--scenario", file.string()});
      int st = emu.wait(60);
      CAPTURE(emu.err());
      REQUIRE(WIFEXITED(st));
      CHECK(WEXITSTATUS(st) == 1);
      CHECK(emu.err().find("scenario has no robots") != std::string::npos);
      ++without_robots;
      continue;
    }
    folders.insert(file.parent_path());
    child emu({sbs_exe, "emulate", "--scenario", file.string(), "--seed", "1"});
    REQUIRE(emu.started());
    // Its first word on stderr comes after every device on stdout: the devices' list, or why not.
    REQUIRE_MESSAGE(emu.wait_err("sbs emulate: ", 120), emu.err());
    if (emu.err().find("pseudo-terminals;") != std::string::npos) {
      // More robots than the system has ptys (swarm-10k, swarm-100k against Linux's default
      // kernel.pty.max of 4096): refused before any is made, saying which limit.
      int st = emu.wait(60);
      CAPTURE(emu.err());
      REQUIRE(WIFEXITED(st));
      CHECK(WEXITSTATUS(st) == 1);
      CHECK(emu.err().find("kernel.pty.max") != std::string::npos);
      CHECK(s.robots.size() > 1000);
      continue;
    }
    std::vector<std::string> devices;
    for (std::size_t i = 0; i < s.robots.size(); ++i) {
      auto l = emu.out_line(10);
      if (!l) break;
      devices.push_back(*l);
    }
    CAPTURE(emu.err());
    REQUIRE(devices.size() == s.robots.size());
    for (std::size_t i : {std::size_t{0}, devices.size() - 1}) {
      CAPTURE(i);
      CHECK(devices[i].rfind("/dev/pts/", 0) == 0);
      CHECK(handshake(devices[i], model_of(s, i)) == "");
    }
    emu.signal(SIGTERM);
    int st = emu.wait(120);
    CHECK_FALSE(emu.killed());
    REQUIRE(WIFEXITED(st));
    CHECK(WEXITSTATUS(st) == 0);
    CHECK(emu.err().find("stopped (signal)") != std::string::npos);
    ++served;
  }
  CHECK(without_robots >= 1);  // base.toml
  CHECK(served >= 20);
  // sim/scenarios/ itself, e-puck/, eight-robots/: every folder has a scenario served.
  std::set<fs::path> all;
  for (const auto& f : files) all.insert(f.parent_path());
  CHECK(folders == all);
  CHECK(all.size() >= 3);
}

TEST_CASE("sbs emulate on an e-puck scenario, with --model or without, speaks the e-puck's dialect") {
  const std::string file = std::string(SBS_SOURCE_DIR) + "/sim/scenarios/e-puck/s1.toml";
  for (std::vector<std::string> extra : {std::vector<std::string>{}, {"--model", "e-puck"}, {"--model", "khepera"}}) {
    CAPTURE(extra.size());
    std::vector<std::string> a{sbs_exe, "emulate", "--scenario", file};
    a.insert(a.end(), extra.begin(), extra.end());
    child emu(a);
    auto dev = emu.out_line(60);
    REQUIRE_MESSAGE(dev, emu.err());
    const bool khepera = extra.size() == 2 && extra[1] == "khepera";
    sbs::robot_model m = sbs::load_robot_model(std::string(SBS_SOURCE_DIR) + "/robots/" +
                                               (khepera ? "khepera" : "e-puck") + ".toml");
    CHECK(handshake(*dev, m) == "");
    emu.signal(SIGTERM);
    int st = emu.wait(60);
    CAPTURE(emu.err());
    REQUIRE(WIFEXITED(st));
    CHECK(WEXITSTATUS(st) == 0);
  }
}

TEST_CASE("sbs emulate: each pty speaks its own robot's dialect in a scenario of two models") {
  const auto dir = sbs_test::make_scratch_dir("robot-emulate-mixed");
  const std::string file = (dir / "mixed.toml").string();
  std::ofstream(file) << "include = \"" << SBS_SOURCE_DIR << "/sim/scenarios/base.toml\"\n"
                      << "name = \"mixed\"\n"
                      << "[[robots]]\nx_mm = 300\ny_mm = 250\n"
                      << "[[robots]]\nx_mm = 300\ny_mm = 650\nmodel = \"" << SBS_SOURCE_DIR << "/robots/e-puck.toml\"\n";
  const auto s = sbs::sim::load_scenario(file);
  REQUIRE(s.robots.size() == 2);
  REQUIRE(model_of(s, 0).dialect == sbs::serial_dialect::khepera);
  REQUIRE(model_of(s, 1).dialect == sbs::serial_dialect::epuck);
  child emu({sbs_exe, "emulate", "--scenario", file});
  std::vector<std::string> devices;
  for (int i = 0; i < 2; ++i) {
    auto l = emu.out_line(60);
    REQUIRE_MESSAGE(l, emu.err());
    devices.push_back(*l);
  }
  CHECK(handshake(devices[0], model_of(s, 0)) == "");
  CHECK(handshake(devices[1], model_of(s, 1)) == "");
  emu.signal(SIGTERM);
  int st = emu.wait(60);
  CAPTURE(emu.err());
  REQUIRE(WIFEXITED(st));
  CHECK(WEXITSTATUS(st) == 0);
}
