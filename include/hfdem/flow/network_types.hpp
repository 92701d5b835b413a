// SPDX-License-Identifier: MIT
/// \file The vocabulary of a domain_network (flow/domain_network.hpp, MODEL.md §8.1): contact
/// edges, boundary edges and the reservoir classifiers (single_reservoir, sealed_boundary,
/// by_side), network_params, network_pipe, the face_split record of re-identification, and the
/// planar-geometry helpers (cross product, face angle, wedge and cycle tests) the network uses.
#pragma once
#include <hfdem/core/error.hpp>
#include <hfdem/core/scalar.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <numeric>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

namespace hfdem::flow {

/// "No such index" (no wellbore, a face outside every domain, ...).
inline constexpr std::size_t no_index = std::numeric_limits<std::size_t>::max();
/// Classifier result: the outer-face edge is sealed, it carries no pipe.
inline constexpr int closed_boundary = -1;

/// One contact edge of the graph: the two disc indices (any order, i != j).
struct edge {
  std::size_t i = 0;
  std::size_t j = 0;
};

/// What a boundary classifier sees for an edge on an outer face.
template <Scalar S = double>
struct boundary_edge {
  std::size_t edge = 0;      ///< index into the constructor's edge list
  std::size_t i = 0, j = 0;  ///< its discs
  vec<dim2, S> midpoint;     ///< midpoint of the centre segment [m]
  vec<dim2, S> box_lo;       ///< bounding box of all disc centres that have edges [m]
  vec<dim2, S> box_hi;
};

/// Default classifier: every outer-face pipe drains into reservoir 0 (thesis R3).
struct single_reservoir {
  template <class E> int operator()(const E&) const { return 0; }
};

/// Classifier sealing the whole outer boundary (impermeable specimen).
struct sealed_boundary {
  template <class E> int operator()(const E&) const { return closed_boundary; }
};

/// Classifier by side of the bounding box nearest to the edge midpoint (SPEC R2 linear flow:
/// left reservoir, right reservoir, top and bottom closed). Each field is a reservoir id or
/// closed_boundary.
struct by_side {
  int left = 0;
  int right = 1;
  int bottom = closed_boundary;
  int top = closed_boundary;
  template <class E> int operator()(const E& e) const {
    const auto dl = e.midpoint.x() - e.box_lo.x(), dr = e.box_hi.x() - e.midpoint.x();
    const auto db = e.midpoint.y() - e.box_lo.y(), dt = e.box_hi.y() - e.midpoint.y();
    const auto m = std::min(std::min(dl, dr), std::min(db, dt));
    if (m == dl) return left;
    if (m == dr) return right;
    if (m == db) return bottom;
    return top;
  }
};

/// Construction options of a domain_network.
template <Scalar S = double>
struct network_params {
  S thickness = 1;                 ///< out-of-plane depth t [m] (MODEL.md §0), > 0
  S min_volume_fraction = 0.01;    ///< V_min as a fraction of the initial mean domain volume [-], in [0, 1]
  std::optional<vec<dim2, S>> wellbore_point{};  ///< a point inside the hole [m]; none = no wellbore
  void validate() const {
    require_positive("thickness", double(thickness));
    require_closed("min_volume_fraction", double(min_volume_fraction), 0.0, 1.0);
    if (wellbore_point) {
      require_finite("wellbore_point.x", double(wellbore_point->x()));
      require_finite("wellbore_point.y", double(wellbore_point->y()));
    }
  }
};

/// What a face of the contact graph is.
enum class face_kind : std::uint8_t {
  interior,      ///< a pore domain
  island_outer,  ///< outer face of an island component, part of the domain containing it
  outer          ///< outer face of a specimen component (the boundary)
};

/// One pipe: an edge between domain a and domain b, or between domain a and reservoir b.
struct network_pipe {
  std::size_t edge = 0;       ///< index into the edge list (edges())
  std::size_t i = 0, j = 0;   ///< the two discs of the edge
  std::size_t a = 0;          ///< first domain (positive flow = out of a)
  std::size_t b = 0;          ///< second domain, or reservoir id when to_reservoir
  bool to_reservoir = false;  ///< b is a boundary reservoir
};

/// A chord split of an interior face by a new edge (i, j), as found by
/// domain_network::find_face_split() and applied by split_face() (file comment).
struct face_split {
  std::size_t i = 0, j = 0;        ///< discs of the new edge
  std::size_t face = 0;            ///< the interior face it cuts
  std::size_t at_i = 0, at_j = 0;  ///< positions of i and j in that face's cycle
  std::vector<std::size_t> moved_faces;     ///< island outer faces that go to the new domain
  std::vector<std::size_t> moved_floaters;  ///< floaters that go to the new domain
  bool wellbore_moves = false;     ///< the wellbore point lies in the new part (face was the wellbore's)
};

namespace detail {

template <Scalar S>
inline S cross2(const vec<dim2, S>& a, const vec<dim2, S>& b) { return a.x() * b.y() - a.y() * b.x(); }

/// Angle of the face at v between the forward side v->w and the backward side v->u, measured
/// counter-clockwise from (w - v) to (u - v), in (0, 2 pi]; 2 pi when u == w (dangling end).
template <Scalar S>
inline S face_angle(const vec<dim2, S>& u, const vec<dim2, S>& v, const vec<dim2, S>& w) {
  const vec<dim2, S> a = u - v, b = w - v;
  S alpha = std::atan2(cross2(b, a), b.dot(a));
  if (alpha <= S(0)) alpha += S(2 * pi);
  return alpha;
}

/// Does direction dir from v point into the face's angle at v (strictly between the forward
/// side v->w and the backward side v->u, counter-clockwise from v->w)?
template <Scalar S>
inline bool in_wedge(const vec<dim2, S>& u, const vec<dim2, S>& v, const vec<dim2, S>& w, const vec<dim2, S>& dir) {
  const S alpha = face_angle<S>(u, v, w);
  const vec<dim2, S> b = w - v;
  S beta = std::atan2(cross2(b, dir), b.dot(dir));
  if (beta < S(0)) beta += S(2 * pi);
  return beta > S(0) && beta < alpha;
}

/// Crossing-number point-in-polygon test of a closed vertex cycle; back-and-forth (dangling)
/// segments cross twice and cancel.
template <Scalar S>
inline bool cycle_contains(std::span<const std::size_t> cyc, std::span<const vec<dim2, S>> x,
                           const vec<dim2, S>& p) {
  bool in = false;
  const std::size_t n = cyc.size();
  for (std::size_t k = 0; k < n; ++k) {
    const auto& a = x[cyc[k]];
    const auto& b = x[cyc[(k + 1) % n]];
    if ((a.y() > p.y()) != (b.y() > p.y())) {
      const S xc = a.x() + (p.y() - a.y()) * (b.x() - a.x()) / (b.y() - a.y());
      if (p.x() < xc) in = !in;
    }
  }
  return in;
}

}  // namespace detail

}  // namespace hfdem::flow
