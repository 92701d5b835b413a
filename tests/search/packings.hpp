// SPDX-License-Identifier: MIT
/// \file Particle sets for the search tests and the search benchmark: random boxes (mono- and
/// polydisperse), gaussian clusters far apart, a 1000:1 strip, 3D boxes and a dense jittered
/// hexagonal packing. All deterministic from a seed (hfdem::rng).
#pragma once
#include "hfdem/core/random.hpp"
#include "hfdem/core/scalar.hpp"
#include "hfdem/search/particle_view.hpp"

#include <cmath>
#include <cstddef>
#include <vector>

namespace hfdem::search::test {

template <Dimension D, Scalar S = double>
struct packing {
  std::vector<vec<D, S>> position;
  std::vector<S> radius;
  [[nodiscard]] particle_view<D, S> view() const { return {position, radius}; }
  [[nodiscard]] std::size_t size() const { return position.size(); }
};

/// n particles uniform in the box [0, L_0] x ... with radii uniform in [r_lo, r_hi]; overlaps
/// allowed (a search only needs positions).
template <Dimension D, Scalar S = double>
packing<D, S> random_box(std::size_t n, const vec<D, double>& box, double r_lo, double r_hi,
                         std::uint64_t seed) {
  rng g(seed);
  packing<D, S> p;
  p.position.resize(n);
  p.radius.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    for (int d = 0; d < D::value; ++d) p.position[i][d] = S(uniform(g, 0.0, box[d]));
    p.radius[i] = r_lo == r_hi ? S(r_lo) : S(uniform(g, r_lo, r_hi));
  }
  return p;
}

/// Side of a square (cube) box holding n particles of mean radius r at solid fraction phi.
template <Dimension D>
double box_side(std::size_t n, double r, double phi) {
  if constexpr (D::value == 2) return std::sqrt(double(n) * hfdem::pi * r * r / phi);
  else return std::cbrt(double(n) * 4.0 / 3.0 * hfdem::pi * r * r * r / phi);
}

/// k gaussian clusters (standard deviation sigma) with centres uniform in a box of side L
/// (L >> sigma: mostly empty space); radii uniform in [r_lo, r_hi].
template <Dimension D, Scalar S = double>
packing<D, S> clusters(std::size_t n, std::size_t k, double side, double sigma, double r_lo,
                       double r_hi, std::uint64_t seed) {
  rng g(seed);
  std::vector<vec<D, double>> centre(k);
  for (auto& c : centre)
    for (int d = 0; d < D::value; ++d) c[d] = uniform(g, 0.0, side);
  packing<D, S> p;
  p.position.resize(n);
  p.radius.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const auto& c = centre[i % k];
    for (int d = 0; d < D::value; ++d) p.position[i][d] = S(c[d] + sigma * standard_normal(g));
    p.radius[i] = S(uniform(g, r_lo, r_hi));
  }
  return p;
}

/// Dense 2D packing: hexagonal lattice of spacing a, each site jittered by up to +-jitter in x
/// and y, radii uniform in [r_lo, r_hi], about n sites in a near-square patch.
inline packing<dim2, double> jittered_hex(std::size_t n, double a, double jitter, double r_lo,
                                          double r_hi, std::uint64_t seed) {
  rng g(seed);
  const std::size_t nx = std::size_t(std::ceil(std::sqrt(double(n) * 2.0 / std::sqrt(3.0))));
  packing<dim2, double> p;
  p.position.reserve(n);
  p.radius.reserve(n);
  for (std::size_t k = 0; p.position.size() < n; ++k) {
    const std::size_t row = k / nx, col = k % nx;
    const double x = (double(col) + 0.5 * double(row % 2)) * a + uniform(g, -jitter, jitter);
    const double y = double(row) * a * std::sqrt(3.0) / 2.0 + uniform(g, -jitter, jitter);
    p.position.push_back({x, y});
    p.radius.push_back(uniform(g, r_lo, r_hi));
  }
  return p;
}

/// Hex spacing giving solid fraction phi for radii uniform in [r_lo, r_hi]
/// (mean disc area pi E[r^2], E[r^2] = (r_hi^3 - r_lo^3) / (3 (r_hi - r_lo)); hex cell sqrt(3)/2 a^2).
inline double hex_spacing(double r_lo, double r_hi, double phi) {
  const double er2 = r_hi == r_lo ? r_lo * r_lo
                                  : (r_hi * r_hi * r_hi - r_lo * r_lo * r_lo) / (3.0 * (r_hi - r_lo));
  return std::sqrt(hfdem::pi * er2 / (phi * std::sqrt(3.0) / 2.0));
}

}  // namespace hfdem::search::test
