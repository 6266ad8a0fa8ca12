#pragma once
// Helpers shared by the language tests.
#include <fstream>
#include <sstream>
#include <string>

#include "lang/compile.hpp"
#include "lang/parser.hpp"

namespace sbs::test {

inline std::string paper_path() { return std::string(SBS_SOURCE_DIR) + "/rules/yamada-saito.sbs"; }

inline std::string read_text(const std::string& path) { return sbs_test::read_file(path); }

/// "line:col code" of every diagnostic, one a line: compact expectations for tests.
inline std::string summary(const diagnostics& ds) {
  std::string s;
  for (auto& d : ds) s += std::to_string(d.pos.line) + ":" + std::to_string(d.pos.column) + " " + d.code + "\n";
  return s;
}

/// A minimal valid file around `body` (which may add sets, states ...): the paper's frame.
inline std::string frame(const std::string& states, const std::string& sets,
                         const std::string& situations =
                             "situations { S1 = M -> A-1  S2 = not M -> A-1 }") {
  return "sensors { forward = 1 2 3 4  back = 6 7 }\nstates {\n" + states +
         "\n}\nactions { go = drive(60 mm/s, 60 mm/s)  halt = stop() }\n" + situations + "\n" +
         sets + "\ndefault go\n";
}

}  // namespace sbs::test
