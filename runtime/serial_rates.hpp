#pragma once
// The rates each serial dialect talks at: the one list that robot model files (serial.baud),
// `sbs run --robot --baud` and the emulator are checked against.
#include <span>
#include <string>
#include <vector>

#include "runtime/robot_model.hpp"

namespace sbs {

/// d's rates, baud: the Khepera's RS-232 at 9600, 19200 or 38400 (docs/khepera.md), the e-puck's
/// Bluetooth link at 115200 (robots/e-puck.toml says where the figure comes from).
std::span<const int> dialect_bauds(serial_dialect d);
/// `baud` is one of d's rates.
bool dialect_baud(serial_dialect d, int baud);
/// d's rates for a message: "9600, 19200 or 38400".
std::string dialect_bauds_text(serial_dialect d);
/// Every rate some dialect talks at, ascending, baud: the rates `--baud` takes.
std::vector<int> every_dialect_baud();

}  // namespace sbs
