#pragma once
// The running hash of a world's state (world::state_hash): FNV-like with a strong finalizer
// (sim/rng.hpp). Internal to sim/.
#include <cstdint>
#include <cstring>

#include "sim/rng.hpp"

namespace sbs::sim {

/// Mixes 64 bits into a running hash `h`.
inline void mix(std::uint64_t& h, std::uint64_t v) {
  std::uint64_t x = v + golden_gamma + (h << 6) + (h >> 2);
  h ^= splitmix64(x);
}
/// Mixes a double's 64 bits into `h`.
inline void mix(std::uint64_t& h, double d) {
  std::uint64_t v;
  std::memcpy(&v, &d, sizeof v);
  mix(h, v);
}

}  // namespace sbs::sim
