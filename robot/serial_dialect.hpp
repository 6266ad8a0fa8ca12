#pragma once
// What each serial dialect needs of the line: its rates, its character frame, what to call the
// robot in messages. One table (serial_dialect.cpp) for the driver, the emulator and `sbs`.
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "runtime/robot_model.hpp"
#include "runtime/serial_rates.hpp"  // dialect_baud, dialect_bauds_text

namespace sbs {

/// The line facts of one dialect.
struct dialect_facts {
  const char* robot;       ///< "Khepera", "e-puck" (messages)
  const char* a_robot;     ///< "a Khepera", "an e-puck" (messages)
  std::vector<int> bauds;  ///< the rates it talks at, baud
  int stop_bits;           ///< 2 (Khepera, 8N2) or 1 (e-puck, 8N1)
  int bits_per_char;       ///< start + 8 data + stop bits: 11 or 10
};

/// The facts of `d`.
const dialect_facts& facts(serial_dialect d);
/// Seconds `chars` characters take on a line of dialect d at `baud`.
double line_time_s(serial_dialect d, std::size_t chars, int baud);

/// The dialect a reply line (without its terminator) can only have come from: a refusal
/// ("z,Protocol error" is a Khepera's, "z,Command not found" an e-puck's) or an answer to the
/// handshake's version command ("b,BIOS,PROTOCOL" a Khepera's B, "v,TEXT" an e-puck's V).
/// nullopt for anything else, which both could send (a reading, "d", junk).
std::optional<serial_dialect> dialect_of_reply(std::string_view line);

}  // namespace sbs
