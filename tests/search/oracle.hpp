// SPDX-License-Identifier: MIT
/// \file Test helpers: the brute-force pair set of a packing and checks on pair lists.
#pragma once
#include "hfdem/search/brute_force.hpp"
#include "hfdem/search/particle_view.hpp"

#include <algorithm>
#include <span>
#include <vector>

namespace hfdem::search::test {

template <Dimension D, Scalar S>
std::vector<pair_ij> oracle(particle_view<D, S> v, S margin) {
  brute_force<D, S> b;
  b.rebuild(v, margin);
  return {b.pairs().begin(), b.pairs().end()};
}

/// i < j for every pair and strictly increasing (i, j): sorted, no duplicates.
inline bool strictly_sorted(std::span<const pair_ij> p) {
  for (std::size_t k = 0; k < p.size(); ++k) {
    if (!(p[k].i < p[k].j)) return false;
    if (k > 0 && !(p[k - 1] < p[k])) return false;
  }
  return true;
}

inline bool same_pairs(std::span<const pair_ij> a, std::span<const pair_ij> b) {
  return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin());
}

/// Every pair of `sub` occurs in `super` (both sorted).
inline bool includes(std::span<const pair_ij> super, std::span<const pair_ij> sub) {
  return std::includes(super.begin(), super.end(), sub.begin(), sub.end());
}

}  // namespace hfdem::search::test
