#pragma once
// Statistics of paired successes (`sbs compare`): file A and file B on the same trials. A
// trial falls in one of four cells: both succeed, only A, only B, neither.
#include <string>

namespace sbs::sim {

/// The paired 2x2 table of n trials.
struct paired_counts {
  int both = 0, a_only = 0, b_only = 0, neither = 0;
  int n() const { return both + a_only + b_only + neither; }
  int a_successes() const { return both + a_only; }
  int b_successes() const { return both + b_only; }
};

/// The difference of success rates B - A, (b_only - a_only) / n.
double paired_difference(const paired_counts& t);

/// Newcombe's 95% interval for the difference B - A of paired proportions (Newcombe 1998,
/// Stat. Med. 17:2635, method 10: Wilson score intervals of both rates, combined with the
/// correlation phi of the table, phi's numerator moved toward 0 by n/2 when positive).
/// {0, 0} for n = 0.
std::pair<double, double> newcombe_paired_interval(const paired_counts& t);

/// Exact two-sided McNemar p-value: the discordant trials k = a_only + b_only as a
/// Binomial(k, 1/2), p = min(1, 2 P(X <= min(a_only, b_only))); 1 without discordant trials.
double mcnemar_exact_p(int a_only, int b_only);

/// The verdict of `sbs compare` (docs/evidence.md): "B better" or "B worse" when the exact McNemar
/// test rejects equal rates at 5%, else "no difference found at N trials".
std::string paired_verdict(const paired_counts& t);

}  // namespace sbs::sim
