#include "dualhex/physics/random.h"

#include <cmath>

namespace dualhex::physics {
namespace {
constexpr double kPi = 3.14159265358979323846;

std::uint64_t get_word(const RngState& s, int i) {
  return (static_cast<std::uint64_t>(s.w[2 * i]) << 32) | static_cast<std::uint64_t>(s.w[2 * i + 1]);
}
void set_word(RngState& s, int i, std::uint64_t v) {
  s.w[2 * i] = static_cast<double>(v >> 32);
  s.w[2 * i + 1] = static_cast<double>(v & 0xffffffffULL);
}
std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
}  // namespace

void rng_seed(RngState& s, std::uint64_t seed) {
  std::uint64_t z = seed;
  for (int i = 0; i < 4; ++i) {  // splitmix64
    z += 0x9e3779b97f4a7c15ULL;
    std::uint64_t x = z;
    x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
    x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
    set_word(s, i, x ^ (x >> 31));
  }
}

std::uint64_t rng_next(RngState& s) {
  std::uint64_t w[4];
  for (int i = 0; i < 4; ++i) w[i] = get_word(s, i);
  const std::uint64_t result = rotl(w[1] * 5, 7) * 9;
  const std::uint64_t t = w[1] << 17;
  w[2] ^= w[0];
  w[3] ^= w[1];
  w[1] ^= w[2];
  w[0] ^= w[3];
  w[2] ^= t;
  w[3] = rotl(w[3], 45);
  for (int i = 0; i < 4; ++i) set_word(s, i, w[i]);
  return result;
}

double rng_uniform(RngState& s) {
  // 53 random bits, shifted by half an LSB: never 0, never 1.
  return (static_cast<double>(rng_next(s) >> 11) + 0.5) * (1.0 / 9007199254740992.0);
}

double rng_normal(RngState& s) {
  const double u1 = rng_uniform(s), u2 = rng_uniform(s);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * kPi * u2);
}

}  // namespace dualhex::physics
