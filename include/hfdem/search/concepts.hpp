// SPDX-License-Identifier: MIT
/// \file The neighbour-search role, `NeighborSearch<T, D, S>`, composed from small named atoms
/// (STYLE.md §C3) so a compiler diagnostic names the missing piece. A search policy is step 1
/// of the DEM cycle (MODEL.md §1.1): it proposes candidate pairs with surface gap <= a cutoff;
/// the contact layer decides which become contacts. Policies: brute_force (the oracle),
/// cell_list (the default), verlet_list (a cell list with a skin).
#pragma once
#include "hfdem/core/scalar.hpp"
#include "hfdem/search/particle_view.hpp"

#include <concepts>
#include <span>
#include <type_traits>

namespace hfdem::search {

namespace detail {
/// A stand-in visitor for checking `for_each_pair`: callable as f(i, j).
struct pair_sink {
  void operator()(index_t, index_t) const {}
};
}  // namespace detail

/// Has an aggregate `params` type with a `validate()` member.
template <class T>
concept HasSearchParams = requires { typename T::params; }
    && std::is_aggregate_v<typename T::params>
    && requires(const typename T::params& p) { p.validate(); };

/// Constructible from its params only explicitly (`T(params)`, never an implicit conversion).
template <class T>
concept ConstructibleFromParams = HasSearchParams<T>
    && std::constructible_from<T, const typename T::params&>
    && !std::convertible_to<const typename T::params&, T>;

/// `t.rebuild(view, margin)` collects the pairs with surface gap <= margin (+ skin).
template <class T, class D, class S>
concept RebuildsPairs = requires(T& t, particle_view<D, S> v, S margin) { t.rebuild(v, margin); };

/// `t.needs_rebuild(view) -> bool` on a const policy.
template <class T, class D, class S>
concept ReportsStaleness = requires(const T& t, particle_view<D, S> v) {
  { t.needs_rebuild(v) } -> std::same_as<bool>;
};

/// `t.pairs()` gives the sorted pair list of the last rebuild as a span.
template <class T>
concept ExposesPairs = requires(const T& t) {
  { t.pairs() } -> std::convertible_to<std::span<const pair_ij>>;
};

/// `t.for_each_pair(f)` calls f(i, j) for every pair.
template <class T>
concept IteratesPairs = requires(const T& t, detail::pair_sink f) { t.for_each_pair(f); };

/// `t.skin() -> S`: the distance [m] added to the margin at rebuild (0 without a skin).
template <class T, class S>
concept HasSkin = requires(const T& t) {
  { t.skin() } -> std::same_as<S>;
};

/// The neighbour-search role (STYLE.md §C3 table; MODEL.md §1.1 step 1).
template <class T, class D = dim2, class S = double>
concept NeighborSearch = Dimension<D> && Scalar<S>
    && ConstructibleFromParams<T>
    && RebuildsPairs<T, D, S>
    && ReportsStaleness<T, D, S>
    && ExposesPairs<T>
    && IteratesPairs<T>
    && HasSkin<T, S>;

}  // namespace hfdem::search
