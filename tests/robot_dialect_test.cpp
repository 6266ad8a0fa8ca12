// The serial dialects' table and the handshake's test of which robot is on the line, alone.
#include <doctest/doctest.h>

#include "robot/epuck_protocol.hpp"
#include "robot/khepera_protocol.hpp"
#include "robot/serial_dialect.hpp"

using sbs::dialect_of_reply;
using sbs::serial_dialect;

TEST_CASE("a refusal names its robot: z,Protocol error is a Khepera's, z,Command not found an e-puck's") {
  CHECK(dialect_of_reply("z,Protocol error") == serial_dialect::khepera);
  CHECK(dialect_of_reply("z,Command not found") == serial_dialect::epuck);
  // The codecs' own constants, without their CRLF (the line reader strips it).
  auto line = [](std::string_view reply) { return reply.substr(0, reply.size() - 2); };
  CHECK(dialect_of_reply(line(sbs::khepera::protocol_error_reply)) == serial_dialect::khepera);
  CHECK(dialect_of_reply(line(sbs::epuck::unknown_command_reply)) == serial_dialect::epuck);
}

TEST_CASE("a version reply names its robot: b,BIOS,PROTOCOL a Khepera, v,TEXT an e-puck") {
  CHECK(dialect_of_reply("b,sbs-emulator,1") == serial_dialect::khepera);
  CHECK(dialect_of_reply("b,5.03,6.01") == serial_dialect::khepera);
  CHECK(dialect_of_reply("v,Version sbs-emulator e-puck") == serial_dialect::epuck);
  CHECK(dialect_of_reply("v,Version 1.2.2 August 2008 GCtronic") == serial_dialect::epuck);
}

TEST_CASE("what both robots could send names neither") {
  for (const char* line : {"", "d", "b", "v", "z", "z,", "z,Protocol errors", "z,protocol error",
                           "zProtocol error", "z,Command not found!", "b,1", "b,1,2,3", "v,", "n,1,2,3,4,5,6,7,8",
                           "o,500,480,20,50,450,400,499,498", "e,0,0", "h,-12,345678", "q,1,2", "\x01\x02 junk"}) {
    CAPTURE(line);
    CHECK_FALSE(dialect_of_reply(line).has_value());
  }
}

TEST_CASE("each dialect names its robot with its article, for messages") {
  CHECK(std::string(sbs::facts(serial_dialect::khepera).a_robot) == "a Khepera");
  CHECK(std::string(sbs::facts(serial_dialect::epuck).a_robot) == "an e-puck");
  // The hint names the shipped model by the dialect's name.
  CHECK(std::string(sbs::to_string(serial_dialect::khepera)) == "khepera");
  CHECK(std::string(sbs::to_string(serial_dialect::epuck)) == "e-puck");
}
