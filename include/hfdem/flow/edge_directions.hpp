// SPDX-License-Identifier: MIT
/// \file edge_directions: the directions theta_e = atan2(d_y, d_x) [rad] of the centre vectors
/// d = x_j - x_i of a pore network's edges, from which domain_network takes the sector angles of
/// the volume formula (MODEL.md §8.2: alpha at a vertex = the difference of the directions of
/// its two sides, docs/flow.md "Domain volumes"), without a transcendental function per edge
/// in the common case.
///
/// Each edge keeps a reference vector d0 and its direction theta0 = atan2(d0) from the
/// positions the network was built from. The direction of the current d is theta0 plus the
/// rotation from d0 to d, atan2(d0 x d, d0 . d) = atan(t), t = (d0 x d) / (d0 . d) when
/// d0 . d > 0; for |t| <= 0.1 (a rotation below 5.7 degrees since construction) atan(t) is
/// its Taylor series t - t^3/3 + ... - t^15/15 (Abramowitz & Stegun 4.4.42; the remainder is
/// below |t|^17/17 < 6e-19 rad, far below the rounding of theta0 + atan(t) near pi, 2.2e-16),
/// otherwise std::atan2(d) itself. The result depends on the current positions and the
/// construction positions only, never on the order or history of the updates: a network
/// rebuilt from its construction inputs (a checkpoint restart) gives the same bits, and one
/// domain's update equals the full update's. Edges added later (face splits) have no
/// reference and always use std::atan2.
#pragma once
#include <hfdem/core/scalar.hpp>

#include <cmath>
#include <cstddef>
#include <span>
#include <vector>

namespace hfdem::flow {

namespace detail {
/// atan(t) for |t| <= 0.1 by the Taylor series to t^15 (file comment), Horner in t^2.
template <Scalar S>
inline S atan_small(S t) {
  const S u = t * t;
  S p = S(-1) / S(15);
  p = p * u + S(1) / S(13);
  p = p * u - S(1) / S(11);
  p = p * u + S(1) / S(9);
  p = p * u - S(1) / S(7);
  p = p * u + S(1) / S(5);
  p = p * u - S(1) / S(3);
  return t + t * u * p;
}
}  // namespace detail

/// Reference directions of a network's edges and the direction of an edge now (file comment).
template <Scalar S = double>
class edge_directions {
 public:
  using vec2 = vec<dim2, S>;
  /// Largest |t| = |tan(rotation)| served by the series [-] (file comment).
  static constexpr S series_limit = S(0.1);

  /// References from the centres x of edges (i_k, j_k), k = 0 .. n - 1 (end_i / end_j give them).
  template <class EdgeRange>
  void reset(const EdgeRange& edges, std::span<const vec2> x) {
    ref_.clear();
    theta0_.clear();
    ref_.reserve(edges.size());
    theta0_.reserve(edges.size());
    for (const auto& e : edges) {
      const vec2 d = x[e.j] - x[e.i];
      ref_.push_back(d);
      theta0_.push_back(std::atan2(d.y(), d.x()));
    }
  }

  /// Direction [rad] of edge k's centre vector d = x_j - x_i now (file comment); within a few
  /// ulp of pi of std::atan2(d_y, d_x), in [-pi - 0.1, pi + 0.1].
  S theta(std::size_t k, const vec2& d) const {
    if (k < ref_.size()) {
      const vec2& d0 = ref_[k];
      const S c = d0.x() * d.y() - d0.y() * d.x();
      const S p = d0.x() * d.x() + d0.y() * d.y();
      if (p > S(0) && std::abs(c) <= series_limit * p) return theta0_[k] + detail::atan_small<S>(c / p);
    }
    return std::atan2(d.y(), d.x());
  }

  std::size_t size() const { return ref_.size(); }

 private:
  std::vector<vec2> ref_;   // d0 per edge [m]
  std::vector<S> theta0_;   // atan2(d0) per edge [rad]
};

}  // namespace hfdem::flow
