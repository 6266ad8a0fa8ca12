#pragma once
// The world's own random numbers: xoshiro256** seeded by splitmix64, and a polar-method normal
// sampler. std::random_device, global state and std:: distributions are never used, because
// the latter differ between standard libraries and a run must repeat bit for bit.
#include <cmath>
#include <cstdint>

namespace sbs::sim {

/// splitmix64: expands a seed into well-mixed 64-bit words (also used to derive sub-seeds).
inline std::uint64_t splitmix64(std::uint64_t& x) {
  std::uint64_t z = (x += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

/// xoshiro256** (Blackman & Vigna): a small, fast generator with 256 bits of state.
class rng {
 public:
  explicit rng(std::uint64_t seed = 1) {
    for (auto& w : s_) w = splitmix64(seed);
  }
  std::uint64_t next() {
    const std::uint64_t result = rotl(s_[1] * 5, 7) * 9;
    const std::uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = rotl(s_[3], 45);
    return result;
  }
  /// Uniform in [0, 1), 53 bits.
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
  /// Uniform in [lo, hi).
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  /// Standard normal (mean 0, sd 1), Marsaglia's polar method (no trigonometry); the second
  /// value is kept for the next call.
  double normal() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    double u, v, q;
    do {
      u = 2 * uniform() - 1;
      v = 2 * uniform() - 1;
      q = u * u + v * v;
    } while (q >= 1 || q == 0);
    const double f = std::sqrt(-2.0 * std::log(q) / q);
    spare_ = v * f;
    has_spare_ = true;
    return u * f;
  }
  /// Mixes the state into h (for world::state_hash).
  std::uint64_t state_word() const { return s_[0] ^ rotl(s_[1], 16) ^ rotl(s_[2], 32) ^ rotl(s_[3], 48) ^ has_spare_; }

 private:
  static std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  std::uint64_t s_[4];
  double spare_ = 0;
  bool has_spare_ = false;
};

}  // namespace sbs::sim
