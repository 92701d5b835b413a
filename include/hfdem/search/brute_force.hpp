// SPDX-License-Identifier: MIT
/// \file `brute_force`: the O(N^2) neighbour search that tests every pair, the oracle the other
/// policies are tested against. Satisfies `search::NeighborSearch`. Use it for a few hundred
/// particles at most.
#pragma once
#include "hfdem/core/scalar.hpp"
#include "hfdem/search/concepts.hpp"
#include "hfdem/search/particle_view.hpp"

#include <cstddef>
#include <span>
#include <string_view>
#include <utility>
#include <vector>

namespace hfdem::search {

/// Tests all N(N-1)/2 pairs: pair (i, j) is kept when |xi - xj| - ri - rj <= margin.
/// The loop order (i outer, j > i inner) gives the sorted list directly. No skin, so
/// needs_rebuild() is always true.
template <Dimension D, Scalar S = double>
class brute_force {
 public:
  static constexpr std::string_view name() noexcept { return "brute_force"; }  ///< recorded in checkpoints (model_tag)
  /// No tunable parameters.
  struct params {
    void validate() const {}
  };

  explicit brute_force(const params& p = {}) : params_(p) { params_.validate(); }

  /// \brief Collects every pair with surface gap <= margin [m] (margin >= 0), i < j, sorted.
  /// Throws invalid_parameter for a negative/NaN margin, a radius <= 0 or NaN, a non-finite
  /// position or mismatched span sizes.
  void rebuild(particle_view<D, S> v, S margin) {
    detail::validate_margin(double(margin));
    detail::validate_view(v);
    pairs_.clear();
    const std::size_t n = v.size();
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = i + 1; j < n; ++j)
        if (detail::within_cutoff<D, S>(v.position[i], v.radius[i], v.position[j], v.radius[j], margin))
          pairs_.push_back({index_t(i), index_t(j)});
  }

  /// Always true: the list holds only pairs within the margin at the last rebuild.
  [[nodiscard]] bool needs_rebuild(particle_view<D, S>) const { return true; }

  [[nodiscard]] std::span<const pair_ij> pairs() const { return pairs_; }

  /// Calls f(i, j) for every pair, in (i, j) order.
  template <class F>
  void for_each_pair(F&& f) const {
    for (const pair_ij p : pairs_) f(p.i, p.j);
  }

  /// 0 [m]: no skin.
  [[nodiscard]] S skin() const { return S(0); }

 private:
  params params_;
  std::vector<pair_ij> pairs_;
};

static_assert(NeighborSearch<brute_force<dim2, double>, dim2, double>);

}  // namespace hfdem::search
