// Random numbers kept in mjData: xoshiro256** (Blackman and Vigna), seeded by splitmix64; the
// 4 words are kept as 8 doubles of 32 bits each (exact integers), so the state is plain
// numbers in plugin_state and a copied mjData continues the same stream. Normal deviates by
// Box-Muller from two uniforms: a fixed algorithm, unlike std::normal_distribution. Used by
// the sensor models, the ESC telemetry and the wind.
#pragma once

#include <cstdint>

namespace dualhex::physics {

struct RngState {
  double w[8] = {0, 0, 0, 0, 0, 0, 0, 0};
};
void rng_seed(RngState& s, std::uint64_t seed);
std::uint64_t rng_next(RngState& s);
double rng_uniform(RngState& s);   // in (0, 1)
double rng_normal(RngState& s);    // N(0, 1)

}  // namespace dualhex::physics
