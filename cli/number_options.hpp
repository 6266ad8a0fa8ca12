#pragma once
// Numeric flags, parsed strictly: the whole text must be the number, and a value out of range
// is a usage error (exit 2) whose message names the flag and says the bound in words
// ("--time: must be greater than 0, got -5"), never CLI11's DBL_MAX digits or a bare "stoi".
#include <cstdint>
#include <string>

#include <CLI/CLI.hpp>

namespace sbs::cli {

/// Parses a whole number in [lo, hi]; throws CLI::ValidationError naming `flag`.
long long parse_integer(const std::string& flag, const std::string& text, long long lo, long long hi);
/// Parses an unsigned 64-bit number (a seed); "-5" and values above 2^64-1 are refused.
std::uint64_t parse_seed(const std::string& flag, const std::string& text);
/// Parses a finite number greater than 0 (and at most `hi`); nan, inf, 0 and negatives refused.
double parse_positive(const std::string& flag, const std::string& text, double hi = 1e12);

/// --seed N into `target`.
CLI::Option* add_seed_option(CLI::App* cmd, const std::string& flag, std::uint64_t& target,
                             const std::string& help);
/// A whole-number flag in [lo, hi] into `target`.
template <class Int>
CLI::Option* add_integer_option(CLI::App* cmd, const std::string& flag, Int& target, long long lo,
                                long long hi, const std::string& help) {
  return cmd
      ->add_option_function<std::string>(
          flag, [flag, &target, lo, hi](const std::string& s) { target = static_cast<Int>(parse_integer(flag, s, lo, hi)); },
          help)
      ->type_name("N");
}
/// --shard K/N (0 <= K < N, K counts from 0) into `index` and `count`; `given` set when present.
CLI::Option* add_shard_option(CLI::App* cmd, int& index, int& count, const std::string& help,
                              bool* given = nullptr);
/// A flag that must be a finite number > 0 (seconds, a clock factor, ms) into `target`.
CLI::Option* add_positive_option(CLI::App* cmd, const std::string& flag, double& target,
                                 const std::string& help, const std::string& type_name = "SECONDS");

}  // namespace sbs::cli
