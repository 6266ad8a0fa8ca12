#pragma once
// Numeric flags, parsed strictly: the whole text must be the number, and a value out of range
// is a usage error (exit 2) whose message names the flag and says the bound in words
// ("--time: must be greater than 0, got -5"), never CLI11's DBL_MAX digits or a bare "stoi".
#include <cstdint>
#include <optional>
#include <string>

#include <CLI/CLI.hpp>

namespace sbs::cli {

/// Parses a whole number in [lo, hi]; throws CLI::ValidationError naming `flag`.
long long parse_integer(const std::string& flag, const std::string& text, long long lo, long long hi);
/// Parses an unsigned 64-bit number (a seed); "-5" and values above 2^64-1 are refused.
std::uint64_t parse_seed(const std::string& flag, const std::string& text);
/// Parses a finite number greater than 0 (and at most `hi`); nan, inf, 0 and negatives refused.
double parse_positive(const std::string& flag, const std::string& text, double hi = 1e12);

/// Parses a finite number in [lo, hi]; nan, inf and values outside refused.
double parse_number(const std::string& flag, const std::string& text, double lo, double hi);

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
/// The flags several commands share, one parser and one range each, so that every command
/// takes and refuses the same values.
/// --time SECONDS: a run's or a trial's length, simulated s, > 0 and at most a scenario's
/// longest time_limit_s (sim::max_time_limit_s).
CLI::Option* add_time_option(CLI::App* cmd, double& target, const std::string& help);
/// --trials N: trials per situation, 1 to 100000.
CLI::Option* add_trials_option(CLI::App* cmd, int& target, const std::string& help);
/// --jobs N: threads or parallel runs, 0 (all cores) to 1024.
CLI::Option* add_jobs_option(CLI::App* cmd, unsigned& target, const std::string& help);
/// --seed N for a command whose default is the scenario's: nullopt when not given.
CLI::Option* add_seed_option(CLI::App* cmd, const std::string& flag, std::optional<std::uint64_t>& target,
                             const std::string& help);

/// --shard K/N (0 <= K < N, K counts from 0) into `index` and `count`; `given` set when present.
/// A wrong value is refused whole ("--shard: want K/N ..., got 'a/b'").
CLI::Option* add_shard_option(CLI::App* cmd, int& index, int& count, const std::string& help,
                              bool* given = nullptr);
/// A flag that must be a finite number in [lo, hi] into `target`.
CLI::Option* add_number_option(CLI::App* cmd, const std::string& flag, double& target, double lo, double hi,
                               const std::string& help, const std::string& type_name = "SECONDS");
/// A flag that must be a finite number > 0 (seconds, a clock factor, ms) into `target`.
CLI::Option* add_positive_option(CLI::App* cmd, const std::string& flag, double& target,
                                 const std::string& help, const std::string& type_name = "SECONDS");

}  // namespace sbs::cli
