// SPDX-License-Identifier: MIT
/// \file `verlet_list`: a cell list built with an extra skin, so the pair list stays valid
/// for several steps (Verlet neighbour list). Satisfies `search::NeighborSearch`; step 1 of
/// the DEM cycle (MODEL.md §1.1).
///
/// rebuild(v, margin) keeps every pair with surface gap <= margin + skin and stores the
/// reference positions and radii. A pair's gap |xi - xj| - ri - rj can fall by at most
/// 2 max|x - x_ref| + 2 max(r - r_ref) after that, so the list still holds every pair with
/// gap <= margin while 2 max displacement + 2 max radius growth <= skin; needs_rebuild()
/// reports the first configuration where that no longer holds (or the particle count changed).
#pragma once
#include "hfdem/core/error.hpp"
#include "hfdem/core/scalar.hpp"
#include "hfdem/search/cell_list.hpp"
#include "hfdem/search/concepts.hpp"
#include "hfdem/search/particle_view.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <span>
#include <string_view>
#include <vector>

namespace hfdem::search {

/// Cell list + skin with a displacement-based rebuild criterion.
template <Dimension D, Scalar S = double>
class verlet_list {
 public:
  static constexpr std::string_view name() noexcept { return "verlet_list"; }  ///< recorded in checkpoints (model_tag)
  struct params {
    /// Skin added to the margin at rebuild [m], >= 0. Larger: fewer rebuilds, more pairs.
    double skin = 0.0;
    /// The underlying grid.
    typename cell_list<D, S>::params grid = {};

    void validate() const {
      require_non_negative("skin", skin);
      grid.validate();
    }
  };

  explicit verlet_list(const params& p = {}) : params_(p), grid_((p.validate(), p.grid)), skin_(S(p.skin)) {}

  /// \brief Collects every pair with surface gap <= margin + skin [m], i < j, sorted by
  /// (i, j), and stores the reference configuration. Throws invalid_parameter for a
  /// negative/NaN margin, a radius <= 0 or NaN, a non-finite position or mismatched spans.
  void rebuild(particle_view<D, S> v, S margin) {
    detail::validate_margin(double(margin));
    grid_.rebuild(v, margin + skin_);
    ref_position_.assign(v.position.begin(), v.position.end());
    ref_radius_.assign(v.radius.begin(), v.radius.end());
    built_ = true;
  }

  /// \brief True when the pairs may be stale: no rebuild yet, the particle count changed, or
  /// 2 max|x - x_ref| + 2 max(r - r_ref) > skin (also true for NaN input).
  [[nodiscard]] bool needs_rebuild(particle_view<D, S> v) const {
    const std::size_t n = ref_position_.size();
    if (!built_ || v.position.size() != n || v.radius.size() != n) return true;
    // Serial on purpose: a memory-bound O(N) pass (~1 ns per particle) gains little from
    // threads and a parallel region costs more than the pass on a loaded machine.
    S d2max = 0;
    S growth = 0;
    bool nan = false;
    for (std::size_t i = 0; i < n; ++i) {
      const S d2 = (v.position[i] - ref_position_[i]).squaredNorm();
      const S g = v.radius[i] - ref_radius_[i];
      nan |= std::isnan(d2) || std::isnan(g);
      d2max = std::max(d2max, d2);
      growth = std::max(growth, g);
    }
    if (nan) return true;
    return !(2 * std::sqrt(d2max) + 2 * growth <= skin_);
  }

  [[nodiscard]] std::span<const pair_ij> pairs() const { return grid_.pairs(); }

  /// Calls f(i, j) for every pair, in (i, j) order.
  template <class F>
  void for_each_pair(F&& f) const {
    grid_.for_each_pair(static_cast<F&&>(f));
  }

  /// The skin [m].
  [[nodiscard]] S skin() const { return skin_; }

  /// The underlying grid (shape and cell size of the last rebuild).
  [[nodiscard]] const cell_list<D, S>& grid() const { return grid_; }

 private:
  params params_;
  cell_list<D, S> grid_;
  S skin_;
  bool built_ = false;
  std::vector<vec<D, S>> ref_position_;
  std::vector<S> ref_radius_;
};

static_assert(NeighborSearch<verlet_list<dim2, double>, dim2, double>);

}  // namespace hfdem::search
