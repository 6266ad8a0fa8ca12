#pragma once
// A real robot on a serial port, as an sbs::robot, in its model's dialect: a Khepera reads N
// (proximity), O (light) and H (encoders) each cycle, an e-puck N, O and Q (steps); both set
// the speeds with D. A timeout per command, retries, and a resynchronisation (drain the input,
// resend) when a reply does not answer what was asked; the same for both.
#include <cstdint>
#include <functional>
#include <optional>
#include <string>

#include "epuck_protocol.hpp"
#include "khepera_protocol.hpp"
#include "runtime/robot.hpp"
#include "serial_port.hpp"

namespace sbs {

/// The robot on the line speaks the other dialect (a Khepera driver on an e-puck, or the
/// reverse), as one of its replies in the handshake shows: nothing but D,0,0 (the same in both)
/// should be sent. what() names the device, the command, the reply and the robot it looks like.
class wrong_dialect_error : public robot_error {
 public:
  wrong_dialect_error(const std::string& what, serial_dialect found) : robot_error(what), found_(found) {}
  /// The dialect the robot spoke.
  serial_dialect found() const { return found_; }

 private:
  serial_dialect found_;
};

/// How the driver talks to the robot.
struct serial_robot_options {
  /// Wait for one reply, s; 0 = automatic: 0.1 s plus the line time of the longest exchange
  /// (about 0.11 s at 38400 baud, 0.15 s at 9600).
  double timeout_s = 0;
  /// Extra attempts after a timeout or a bad reply (the drivers docs/khepera.md names use up to 3). With the
  /// automatic timeout a silent robot is reported after about 0.5-0.6 s.
  int retries = 3;
  /// A drain ends after this much silence on the line, s.
  double drain_quiet_s = 0.02;
  /// Read ambient light every N-th read_sensors (reusing the last reading between): 1 = every
  /// cycle; see recommended_light_every (9600 baud needs 3 to keep a 100 ms cycle).
  int light_every = 1;
  /// Sensor frames are stamped with wall-clock time since the start times this factor: 1 on a
  /// real robot; 10 against an emulator run with `--clock 10` so both sides agree on time.
  double time_scale = 1;
  /// The robot: its dialect picks the protocol, its speed step converts mm/s to the D
  /// command's units (saturated at its limit), its sensor channels order the readings, and the
  /// controller drives with it (wheel base, encoder scale, sensor facings). Default: a Khepera I
  /// (runtime/robot_model.hpp); others come from robots/*.toml (runtime/robot_model_file.hpp).
  robot_model model;
};

/// What the driver has done so far.
struct serial_robot_stats {
  long exchanges = 0;   ///< commands answered correctly
  long retries = 0;     ///< attempts beyond the first
  long resyncs = 0;     ///< drains after a reply of the wrong letter or a malformed one
  long timeouts = 0;    ///< attempts that got no complete reply in time
  long bytes_out = 0;   ///< characters sent
  long bytes_in = 0;    ///< characters received
};

/// The light-reading period to keep `cycle_s` at `baud`: the smallest n (1..4) for which the
/// average line time of a cycle (Khepera: N+O+H+D, about 110 characters, the O exchange about
/// 37) fits in the cycle: 1 at 38400 and 19200 baud, 3 at 9600 for a 100 ms cycle (the cycles
/// that do read light then take about 120 ms; the others about 76 ms). An e-puck at 115200: 1.
int recommended_light_every(int baud, double cycle_s, serial_dialect d = serial_dialect::khepera);

/// A dialect's side of the driver: the commands of one cycle and their reply parsers.
struct serial_codec {
  std::string version_command;  ///< the handshake's "are you there" (B, V)
  std::function<khepera::parsed<khepera::version_info>(std::string_view)> parse_version;
  std::string speeds_command;   ///< the handshake's second try (E, both)
  std::function<bool(std::string_view)> speeds_ok;
  std::string proximity_command, light_command, encoders_command;
  std::function<khepera::parsed<std::array<int, 8>>(std::string_view)> parse_proximity, parse_light;
  /// The encoder reply as read: Khepera 32-bit pulses; e-puck 16-bit steps (wide_encoders false:
  /// the driver widens them with epuck::step_counter).
  std::function<khepera::parsed<std::array<std::int32_t, 2>>(std::string_view)> parse_encoders;
  bool wide_encoders = true;
  std::function<std::string(int, int)> set_speeds;  ///< D,l,r in the dialect's units, clamped
  std::function<khepera::parsed<bool>(std::string_view)> parse_speeds_ack;  ///< "d"
  bool drain_after_version = false;  ///< the e-puck's V may add a second line ("HW version")
  std::size_t longest_exchange_chars = 45;  ///< command + reply, characters (the timeout's line time)
  std::size_t cycle_chars = 110;  ///< N+O+encoders+D of one cycle with typical values
  std::size_t light_chars = 37;   ///< of which the O exchange
};
/// The codec of `d`.
const serial_codec& codec_for(serial_dialect d);

class serial_robot : public robot {
 public:
  /// Takes the port; does not talk yet (see handshake).
  serial_robot(serial_port port, serial_robot_options options = {});
  /// Tries D,0,0 unless the robot is known stopped or the line is gone.
  ~serial_robot() override;

  /// Flushes junk (sends "\r\n", drains the input) and checks the robot answers B (e-puck: V),
  /// or else E. Throws robot_error if it does not; wrong_dialect_error if a reply is one only
  /// the other dialect sends (its refusal, its version), or when B (V) went unanswered and the
  /// other dialect's V (B) is answered as that dialect answers it.
  void handshake();

  /// N, O (see light_every) and H (e-puck: Q); the readings in the model's sensor order.
  /// Throws robot_error when the robot stops answering.
  sensor_frame read_sensors() override;
  /// D with the speeds in the model's speed steps (Khepera: 8 mm/s, saturated at 127; e-puck:
  /// 1 step/s = 0.1288 mm/s, saturated at 1000).
  /// Throws robot_error.
  void set_wheel_speeds(double left_mm_s, double right_mm_s) override;
  /// D,0,0, never throws; see stop_checked for the outcome.
  void stop() override;
  /// D,0,0; nullopt when the robot acknowledged, else what went wrong. With its retries on a
  /// responsive robot; one attempt when the last command used up its retries; and when a stop
  /// has already failed with nothing answered since, D,0,0 is sent once more without waiting
  /// (so the several stops of an error path cost one timeout, not several).
  std::optional<std::string> stop_checked();

  /// The robot model this driver talks to (serial_robot_options::model): hand it to the controller.
  const robot_model& model() const { return options_.model; }
  /// The handshake's answer (empty before it; an e-puck's version text is `bios`).
  const khepera::version_info& version() const { return version_; }
  const serial_robot_stats& stats() const { return stats_; }
  /// The reply timeout in use, s.
  double timeout_s() const { return timeout_s_; }
  /// The last D acknowledged was D,0,0 (true before any D: a robot starts stopped).
  bool stopped() const { return stopped_; }
  /// Why the last stop()/stop_checked() failed; nullopt if it succeeded or none was tried.
  const std::optional<std::string>& last_stop_error() const { return last_stop_error_; }
  /// The line has hung up (the device went away): nothing more can be sent.
  bool hung_up() const { return hung_up_; }
  const serial_port& port() const { return port_; }

 private:
  // Sends `cmd` and returns the first reply line `parse` accepts, retrying; throws robot_error
  // naming the command, the bytes that came back and how long it waited.
  template <class T, class Parse>
  T exchange(const std::string& cmd, Parse parse);
  void resync();
  // Throws wrong_dialect_error when `line`, the reply to `cmd`, is one only the other dialect sends.
  void check_dialect(const std::string& cmd, std::string_view line);

  serial_port port_;
  serial_robot_options options_;
  double timeout_s_;
  khepera::line_reader lines_;
  khepera::version_info version_;
  serial_robot_stats stats_;
  const serial_codec& codec_;
  std::array<epuck::step_counter, 2> steps_;  // the e-puck's 16-bit counters, widened
  std::array<int, 8> last_light_{};
  long reads_ = 0;
  double start_s_;
  bool stopped_ = true;   // the last acknowledged D was 0,0 (a robot starts stopped)
  bool hung_up_ = false;
  bool unresponsive_ = false;  // the last exchange used up its retries
  std::optional<std::string> last_stop_error_;
};

}  // namespace sbs
