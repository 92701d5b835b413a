// SPDX-License-Identifier: MIT
/// \file The project's random numbers: std::mt19937_64 (fixed by the standard) with our own
/// distribution code, because the standard-library distributions differ between vendors and
/// a seed must give the same specimen everywhere.
#pragma once
#include <cmath>
#include <cstdint>
#include <random>

namespace hfdem {

using rng = std::mt19937_64;

/// Uniform in [0, 1) with 53 random bits.
inline double uniform01(rng& g) { return double(g() >> 11) * 0x1.0p-53; }

/// Uniform in [a, b).
inline double uniform(rng& g, double a, double b) { return a + (b - a) * uniform01(g); }

/// Standard normal by Box–Muller (both values drawn every call, so the stream is fixed).
inline double standard_normal(rng& g) {
  double u1 = uniform01(g);
  const double u2 = uniform01(g);
  if (u1 < 1e-300) u1 = 1e-300;
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * 3.14159265358979323846 * u2);
}

/// Integer uniform in [0, n) without modulo bias.
inline std::uint64_t uniform_index(rng& g, std::uint64_t n) {
  const std::uint64_t limit = ~std::uint64_t(0) - (~std::uint64_t(0) % n);
  std::uint64_t x;
  do { x = g(); } while (x >= limit);
  return x % n;
}

}  // namespace hfdem
