#pragma once
// The project's own random distributions. std::uniform_real_distribution,
// std::normal_distribution, std::uniform_int_distribution and std::shuffle
// are not specified bit for bit: libstdc++, libc++ and MSVC give different
// sequences for the same engine state. These are written out, so the same
// seed gives the same layout with any standard library. The engine,
// std::mt19937_64, is fully specified by the standard.

#include <cmath>
#include <cstdint>
#include <iterator>
#include <random>
#include <utility>

namespace ipack::geometry {

using Rng = std::mt19937_64;

/// Uniform in [0, 1): the top 53 bits of one engine output, times 2^-53.
inline double uniform01(Rng& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

/// Uniform in [lo, hi): lo + (hi − lo) · uniform01 (one engine output).
inline double uniform(Rng& rng, double lo, double hi) { return lo + (hi - lo) * uniform01(rng); }

/// Uniform integer in [0, n), n > 0, without modulo bias: Lemire's
/// multiply-and-reject on 64-bit outputs (n = 0 returns 0 and draws nothing).
inline std::uint64_t uniform_index(Rng& rng, std::uint64_t n) {
  if (n == 0) return 0;
  // Rejects the low 2^64 mod n products of each high word, so every result
  // has the same number of accepted engine outputs.
  const std::uint64_t threshold = (0 - n) % n;
  for (;;) {
    const unsigned __int128 product = static_cast<unsigned __int128>(rng()) * n;
    if (static_cast<std::uint64_t>(product) >= threshold) return static_cast<std::uint64_t>(product >> 64);
  }
}

/// Standard normal by Marsaglia's polar method: pairs (u, v) uniform in
/// [−1, 1)² until 0 < s = u² + v² < 1, then u · sqrt(−2 ln s / s). The
/// method's second value, v · sqrt(…), is dropped, so the function keeps no
/// state between calls. Uses only std::log and std::sqrt (sqrt is exact in
/// IEEE arithmetic; log comes from the platform's libm).
inline double standard_normal(Rng& rng) {
  for (;;) {
    const double u = uniform(rng, -1.0, 1.0);
    const double v = uniform(rng, -1.0, 1.0);
    const double s = u * u + v * v;
    if (s > 0.0 && s < 1.0) return u * std::sqrt(-2.0 * std::log(s) / s);
  }
}

/// Fisher–Yates shuffle: for i = n−1 … 1, swap element i with element
/// uniform_index(i + 1).
template <class RandomIt>
void shuffle(RandomIt first, RandomIt last, Rng& rng) {
  const auto n = static_cast<std::uint64_t>(std::distance(first, last));
  for (std::uint64_t i = n; i > 1; --i) {
    const std::uint64_t j = uniform_index(rng, i);
    using std::swap;
    swap(first[static_cast<std::ptrdiff_t>(i - 1)], first[static_cast<std::ptrdiff_t>(j)]);
  }
}

}  // namespace ipack::geometry
