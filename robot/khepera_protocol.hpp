#pragma once
// The Khepera serial protocol as text, with no I/O: commands to bytes, reply lines to values
// (both directions, so the driver and the emulator share one definition). See
// docs/khepera.md.
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "runtime/robot_model.hpp"

namespace sbs::khepera {

// The Khepera's speed step (8 mm/s), speed limit and encoder scale are the robot model's
// (runtime/robot_model.hpp); the driver and the emulator convert with the model they hold.

/// Largest speed the D and E commands carry, Khepera units: the Khepera's speed limit in
/// speed steps (127 = 1016 mm/s / 8 mm/s).
inline constexpr int max_speed_units = robot_model{}.max_speed_steps();
/// Largest proximity reading (touching): the Khepera's 10-bit converters' top, the robot
/// model's ir_reading_max.
inline constexpr int max_proximity = robot_model{}.ir_reading_max;
/// Largest ambient light reading we accept (about 500 in the dark; the same 10-bit converters).
inline constexpr int max_light = robot_model{}.ir_reading_max;
/// Bits on the line per character: start, 8 data, 2 stop (8N2).
inline constexpr int bits_per_char = 11;
/// The emulator's and the driver's longest accepted line, characters (real ones are < 80).
inline constexpr std::size_t max_line_length = 128;

/// Seconds a serial line at `baud` needs for `chars` characters (11 bits each).
double line_time_s(std::size_t chars, int baud);

// ---- commands (host -> robot); each ends with "\n", as the drivers of docs/khepera.md send ----

/// "D,l,r\n": set wheel speeds, Khepera units (clamped to +-127).
std::string set_speeds_command(int left_units, int right_units);
/// "N\n": read the 8 proximity sensors.
std::string read_proximity_command();
/// "O\n": read the 8 ambient light sensors.
std::string read_light_command();
/// "H\n": read the two encoder counters.
std::string read_encoders_command();
/// "B\n": read the software versions (the handshake's "are you there").
std::string read_version_command();
/// "E\n": read the wheel speeds.
std::string read_speeds_command();
/// "G,l,r\n": set the encoder counters, pulses.
std::string set_encoders_command(std::int32_t left, std::int32_t right);

/// Why a reply line was refused: a sentence naming what was wrong, e.g.
/// "expected 8 values, got 7" or "reply letter 'h', expected 'n'".
struct reply_error {
  std::string reason;
  bool wrong_letter = false;  ///< the reply answers another command: resynchronise
  bool protocol_error = false;  ///< the robot said "z,Protocol error" (it did not understand)
};

/// A parsed reply or the reason it was refused.
template <class T>
struct parsed {
  std::optional<T> value;
  reply_error error;
  explicit operator bool() const { return value.has_value(); }
};

/// The version reply "b,BIOS,PROTOCOL" (two non-empty fields).
struct version_info {
  std::string bios;
  std::string protocol;
};

// Reply parsers take one line WITHOUT its terminator (see line_reader). Strict: exact letter,
// exact count of fields, decimal integers only, values in range, nothing after the last field.

/// "n,v0,...,v7", each 0..1023.
parsed<std::array<int, 8>> parse_proximity(std::string_view line);
/// "o,v0,...,v7", each 0..1023.
parsed<std::array<int, 8>> parse_light(std::string_view line);
/// "h,l,r", signed 32-bit pulses.
parsed<std::array<std::int32_t, 2>> parse_encoders(std::string_view line);
/// "e,l,r", Khepera speed units -127..127.
parsed<std::array<int, 2>> parse_speeds(std::string_view line);
/// "b,BIOS,PROTOCOL".
parsed<version_info> parse_version(std::string_view line);
/// A bare acknowledgement: exactly the lower-case `letter` ("d", "g", "a", "l").
parsed<bool> parse_ack(std::string_view line, char letter);

/// Any reply "x,v0,...": the lower-case `letter` and exactly `count` decimal integers within
/// lo..hi (count 0: the bare letter). `refusal` is the robot's line for a command it did not
/// take, without its CRLF ("z,Protocol error"): reported as protocol_error. The parsers above
/// use it, and so does the e-puck's codec (its ASCII mode has the same shape).
parsed<std::vector<long long>> parse_reply(std::string_view line, char letter, std::size_t count,
                                           long long lo, long long hi, std::string_view refusal);

// ---- the robot's side (emulator): command lines to letter + arguments ----

/// A command as a robot reads it: upper-case letter and its integer arguments.
struct command {
  char letter = 0;
  std::vector<long> args;
};

/// "L,a,b,..." -> {letter, args}; nullopt with `reason` for anything that is not an upper-case
/// letter followed by comma-separated decimal integers (no spaces, no empty fields).
std::optional<command> parse_command(std::string_view line, std::string* reason = nullptr);

/// The robot's answer to anything it does not understand, with its CRLF.
inline constexpr std::string_view protocol_error_reply = "z,Protocol error\r\n";

// ---- framing ----

/// Splits a byte stream into lines. A line ends at CR, at LF, or at CRLF (the LF of a CRLF is
/// swallowed even when it arrives in a later chunk). A line longer than max_line_length is
/// cut off and reported as overlong; the rest of it, up to its terminator, is dropped.
class line_reader {
 public:
  struct line {
    std::string text;      ///< without its terminator
    bool overlong = false;  ///< the line was too long and was cut off
  };
  /// Adds received bytes.
  void feed(std::string_view bytes);
  /// Next complete line, if any.
  std::optional<line> next();
  /// Forgets everything received (after a resynchronisation drain).
  void clear();
  /// Bytes received but not yet part of a complete line.
  const std::string& partial() const { return current_; }

 private:
  std::vector<line> ready_;
  std::size_t ready_pos_ = 0;
  std::string current_;
  bool skipping_ = false;       // dropping the tail of an overlong line
  bool after_cr_ = false;       // the last byte was a CR: a LF now is part of it
};

/// Bytes as a C-like literal for error messages: "n,1,2\r\n" -> `n,1,2\r\n`, control bytes as
/// \xNN; cut to `max` characters with "..." after.
std::string printable(std::string_view bytes, std::size_t max = 80);

}  // namespace sbs::khepera
