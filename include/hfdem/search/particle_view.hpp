// SPDX-License-Identifier: MIT
/// \file The data a neighbour search reads and the value it produces: `particle_view`
/// (non-owning spans of positions and radii), `pair_ij` (a candidate pair, always i < j) and
/// the pair predicate shared by every search policy, so that all policies accept exactly the
/// same pairs (the brute-force oracle and the grids differ only in which pairs they test).
#pragma once
#include "hfdem/core/error.hpp"
#include "hfdem/core/scalar.hpp"

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <string>

namespace hfdem::search {

/// Particle index used in pair lists (4 bytes: pair lists are the largest search output).
using index_t = std::uint32_t;

/// A candidate contact between particles i and j; always i < j.
struct pair_ij {
  index_t i;
  index_t j;
  friend bool operator==(pair_ij, pair_ij) = default;
  /// Lexicographic order by (i, j): the order of every pair list.
  friend constexpr bool operator<(pair_ij a, pair_ij b) {
    return a.i < b.i || (a.i == b.i && a.j < b.j);
  }
};

/// Non-owning view of the particles a search reads. Both spans have one entry per particle.
template <Dimension D, Scalar S = double>
struct particle_view {
  std::span<const vec<D, S>> position;  ///< centre positions [m]
  std::span<const S> radius;            ///< radii [m], each > 0

  [[nodiscard]] std::size_t size() const { return position.size(); }
};

namespace detail {

/// The pair predicate of every policy: surface gap |xi - xj| - ri - rj <= cutoff.
/// Evaluated as |xi - xj|^2 <= (ri + rj + cutoff)^2 (both sides non-negative for cutoff >= 0),
/// without a square root; every policy calls this one function so results agree bit for bit.
template <Dimension D, Scalar S>
inline bool within_cutoff(const vec<D, S>& xi, S ri, const vec<D, S>& xj, S rj, S cutoff) {
  const S reach = (ri + rj) + cutoff;
  return (xi - xj).squaredNorm() <= reach * reach;
}

/// Throws invalid_parameter unless `margin` is finite and >= 0.
inline void validate_margin(double margin) { require_non_negative("margin", margin); }

/// Checks a view before a rebuild: matching span sizes, a particle count that fits index_t,
/// every radius finite and > 0, every position component finite. The message names the
/// offending particle, e.g. "radius[17]" or "position[3]", and its value.
template <Dimension D, Scalar S>
inline void validate_view(const particle_view<D, S>& v) {
  if (v.radius.size() != v.position.size())
    throw_invalid("radius.size() (must equal position.size() = " +
                      std::to_string(v.position.size()) + ")",
                  double(v.radius.size()), "[position.size(), position.size()]");
  if (v.position.size() >= std::size_t(std::numeric_limits<index_t>::max()))
    throw_invalid("position.size()", double(v.position.size()), "[0, 2^32 - 1)");
  for (std::size_t i = 0; i < v.size(); ++i) {
    const S r = v.radius[i];
    if (!(r > 0) || !std::isfinite(r))
      throw_invalid("radius[" + std::to_string(i) + "]", double(r), "(0, inf)");
    for (int d = 0; d < D::value; ++d)
      if (!std::isfinite(v.position[i][d]))
        throw_invalid("position[" + std::to_string(i) + "][" + std::to_string(d) + "]",
                      double(v.position[i][d]), "(finite values only)");
  }
}

}  // namespace detail
}  // namespace hfdem::search
