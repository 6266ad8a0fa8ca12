#pragma once
// Times as sbs writes them in every file (traces, experiment and compare JSON and CSV): a
// simulated time is whole control cycles (1 ms at the finest), but a sum of cycles in floating
// point drifts (59.70000000000058 s for 597 cycles of 0.1 s). Rounded to the microsecond, it is
// the decimal meant, and the shortest text that reads back as that value prints it ("59.7").
#include <string>

namespace sbs {

/// `s`, seconds, rounded to the nearest microsecond (the double nearest that decimal); a value
/// too large to round so (above 9e9 s) or not finite is returned as it is.
double exact_seconds(double s);

/// exact_seconds(s) in the shortest text that reads back as it: "59.7", "0.3", "600".
std::string seconds_text(double s);

}  // namespace sbs
