// SPDX-License-Identifier: MIT
/// \file domain_network: the pore domains and pipes of a 2D disc packing, built from plain
/// arrays (disc centres, radii, contact edges) and independent of the particle engine.
///
/// Construction (MODEL.md §8.1), done once; the topology is then frozen ("pipes persist")
/// except for the optional incremental face split below:
///  * half-edge traversal of the planar contact graph: at a vertex v reached by u->v the walk
///    continues along v->w, w the neighbour of v immediately clockwise from u; every half-edge
///    lies in one face, the face is on the left of each of its half-edges;
///  * per connected component, the face with the most negative signed area is its outer face,
///    every other face is an interior face = one pore domain;
///  * a component whose outer face lies inside an interior face of another component is an
///    island: its outer face belongs to that domain and its footprint is subtracted; a disc with
///    no edge inside an interior face is a floater and its area is subtracted;
///  * dangling edges (both sides in the same face) and edges with the same domain on both sides
///    carry no pipe; an edge between two domains is an internal pipe; an edge between a domain
///    and a true outer face is a boundary pipe to the reservoir chosen by a classifier callback
///    (or no pipe when the classifier says closed_boundary);
///  * the wellbore domain is the smallest interior face containing a given point (optional).
///
/// Volumes (MODEL.md §8.2), recomputed by update_volumes() from current positions in
/// O(total cycle length) without allocation:
///   V_d = t [ sum over the domain's faces of (signed polygon area - sum_k alpha_k R_k^2 / 2)
///             - sum_floaters pi R^2 ],   clamped to V_d >= V_min,
/// alpha_k = angle of the face at its k-th vertex occurrence (2 pi at a dangling end). For an
/// island's outer face this sum is minus the island footprint, so one formula serves both.
/// alpha_k = theta(v->u) - theta(v->w) (mod 2 pi, in (0, 2 pi]) from the directions of the
/// two sides, which edge_directions gives per edge without a libm call for edges that turned
/// less than 5.7 degrees since construction (edge_directions.hpp); the same angle as
/// atan2(cross, dot) at the vertex within a few ulp of 2 pi (docs/flow.md "Domain volumes").
///
/// Face split (re-identification, docs/flow.md): a new edge (i, j) whose centre segment runs
/// inside one interior face as a chord (both discs on that face's cycle, the segment inside the
/// face's angle at both ends) cuts the face into two: find_face_split() locates the chord
/// (geometry: O(edges) to find the half-edges of i, O(face) for the rest) and returns a
/// face_split record; split_face() applies it (pure topology, so a checkpoint can replay it):
/// the part i .. j of the cycle plus j -> i keeps the face and domain index, the part
/// j .. i plus i -> j becomes a new face and domain (index num_domains() - 1); islands and
/// floaters of the domain go with the part containing them; the new edge is a pipe between the
/// two, a dangling edge that now separates them becomes one too, and the pipes of the new part
/// name the new domain. Pipe, edge and existing domain indices are unchanged; per-face and
/// per-domain lists are stored as (begin, length) slices, so the shrinking part is rewritten in
/// place and the new lists are appended (no re-packing of the other domains).
///
/// Length (over 600 lines): construction, volumes and the face split all work on one half-edge
/// structure and its (begin, length) slices; the split must keep every invariant the
/// construction sets up, so the three stay together.
#pragma once
#include <hfdem/core/error.hpp>
#include <hfdem/core/scalar.hpp>
#include <hfdem/flow/edge_directions.hpp>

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

template <Scalar S = double>
class domain_network {
 public:
  using scalar = S;
  using vec2 = vec<dim2, S>;
  using params = network_params<S>;

  /// \brief Builds faces, domains, pipes and initial volumes.
  /// \param positions disc centres [m]; \param radii disc radii [m] (> 0);
  /// \param edges contact edges (i != j, no duplicates, planar straight-line drawing);
  /// \param classify callable `int(const boundary_edge<S>&)`: reservoir id >= 0, or
  /// closed_boundary. Called once per outer-face edge, at construction only.
  template <class Classifier = single_reservoir>
  domain_network(std::span<const vec2> positions, std::span<const S> radii, std::span<const edge> edges,
                 const params& p = params{}, Classifier classify = Classifier{})
      : params_(p), num_discs_(positions.size()), edges_(edges.begin(), edges.end()) {
    p.validate();
    check_input(positions, radii);
    build_faces(positions);
    classify_faces(positions);
    place_floaters(positions);
    build_pipes(positions, classify);
    find_wellbore(positions);
    volume_.assign(num_domains_, S(0));
    min_volume_ = 0;
    dirs_.reset(edges_, positions);
    update_volumes(positions, radii);
    if (num_domains_ > 0) {
      const S mean = std::accumulate(raw_volume_.begin(), raw_volume_.end(), S(0)) / S(num_domains_);
      min_volume_ = std::max(S(0), params_.min_volume_fraction * mean);
      for (std::size_t d = 0; d < num_domains_; ++d) volume_[d] = std::max(raw_volume_[d], min_volume_);
    }
  }

  // ---- sizes --------------------------------------------------------------------------
  std::size_t num_discs() const { return num_discs_; }
  std::size_t num_edges() const { return edges_.size(); }
  std::size_t num_faces() const { return face_begin_.size(); }
  std::size_t num_domains() const { return num_domains_; }
  std::size_t num_pipes() const { return pipes_.size(); }
  std::size_t num_reservoirs() const { return num_reservoirs_; }
  S thickness() const { return params_.thickness; }
  const params& parameters() const { return params_; }

  // ---- topology -----------------------------------------------------------------------
  std::span<const edge> edges() const { return edges_; }
  /// Vertex cycle of face f (disc indices, the face on the left of each step k -> k+1).
  std::span<const std::size_t> face_cycle(std::size_t f) const {
    return {face_vertex_.data() + face_begin_[f], face_len_[f]};
  }
  /// Half-edges of face f's cycle: step k is half-edge 2e (edge e from i to j) or 2e + 1 (j to i),
  /// leaving face_cycle(f)[k].
  std::span<const std::size_t> face_halfedges(std::size_t f) const {
    return {face_he_.data() + face_begin_[f], face_len_[f]};
  }
  face_kind kind(std::size_t f) const { return face_kind_[f]; }
  /// Domain owning face f (interior or island outer face), no_index for an outer face.
  std::size_t face_domain(std::size_t f) const { return face_domain_[f]; }
  /// The faces on the two sides of edge e: (face left of i->j, face left of j->i).
  std::pair<std::size_t, std::size_t> edge_faces(std::size_t e) const {
    return {he_face_[2 * e], he_face_[2 * e + 1]};
  }
  /// The interior face that defines domain d.
  std::size_t domain_face(std::size_t d) const { return domain_faces_[domain_face_begin_[d]]; }
  /// Vertex cycle of domain d's own polygon.
  std::span<const std::size_t> domain_cycle(std::size_t d) const { return face_cycle(domain_face(d)); }
  /// All faces of domain d: its interior face first, then the outer faces of its islands.
  std::span<const std::size_t> domain_faces(std::size_t d) const {
    return {domain_faces_.data() + domain_face_begin_[d], domain_face_len_[d]};
  }
  /// Discs without edges lying inside domain d.
  std::span<const std::size_t> domain_floaters(std::size_t d) const {
    return {floater_.data() + floater_begin_[d], floater_len_[d]};
  }
  std::span<const network_pipe> pipes() const { return pipes_; }
  /// Pipes touching domain d.
  std::span<const std::size_t> domain_pipes(std::size_t d) const {
    return {domain_pipe_.data() + domain_pipe_begin_[d], domain_pipe_len_[d]};
  }
  /// +1 where domain d is the pipe's side a, -1 where it is side b (same order as domain_pipes).
  std::span<const std::int8_t> domain_pipe_signs(std::size_t d) const {
    return {domain_pipe_sign_.data() + domain_pipe_begin_[d], domain_pipe_len_[d]};
  }
  /// The wellbore domain, or no_index when no wellbore point was given (or it lies in no domain).
  std::size_t wellbore() const { return wellbore_; }
  /// The pipe carried by edge e, or no_index.
  std::size_t edge_pipe(std::size_t e) const { return edge_pipe_[e]; }
  /// Number of edges incident to disc v.
  std::size_t degree(std::size_t v) const { return degree_[v]; }
  /// The face splits applied since construction, in order (their edges are the last
  /// splits().size() entries of edges()).
  std::span<const face_split> splits() const { return splits_; }
  /// Edges given to the constructor (edges() minus the split edges).
  std::size_t num_built_edges() const { return edges_.size() - splits_.size(); }

  // ---- geometry -----------------------------------------------------------------------
  /// Clamped domain volumes V_d [m^3] (MODEL.md §8.2), as of the last update_volumes().
  std::span<const S> volumes() const { return volume_; }
  S volume(std::size_t d) const { return volume_[d]; }
  /// Unclamped volumes (may be below V_min or negative under large overlaps) [m^3].
  std::span<const S> raw_volumes() const { return raw_volume_; }
  S min_volume() const { return min_volume_; }

  /// Signed polygon area of face f [m^2] (positive for interior faces).
  S signed_area(std::size_t f, std::span<const vec2> x) const {
    const auto c = face_cycle(f);
    S a = 0;
    const vec2 o = x[c[0]];
    for (std::size_t k = 0; k + 1 < c.size(); ++k) a += detail::cross2<S>(x[c[k]] - o, x[c[k + 1]] - o);
    return a / S(2);
  }
  /// Pore area of face f [m^2]: signed polygon area minus the disc sectors inside the face.
  S face_pore_area(std::size_t f, std::span<const vec2> x, std::span<const S> r) const {
    return pore_area(f, x, r, [&](std::size_t e) { return edge_theta(e, x); });
  }
  /// Area centroid of domain d's polygon [m] (e.g. to select fixed-pressure domains, MODEL.md §8.5).
  vec2 centroid(std::size_t d, std::span<const vec2> x) const {
    const auto c = domain_cycle(d);
    const vec2 o = x[c[0]];
    S a = 0;
    vec2 m = vec2::Zero();
    for (std::size_t k = 0; k < c.size(); ++k) {
      const vec2 p = x[c[k]] - o, q = x[c[(k + 1) % c.size()]] - o;
      const S w = detail::cross2<S>(p, q);
      a += w;
      m += w * (p + q);
    }
    if (a == S(0)) return o;
    return o + m / (S(3) * a);
  }
  /// Is point p inside face f's polygon (crossing-number test)?
  bool face_contains(std::size_t f, std::span<const vec2> x, const vec2& p) const {
    return detail::cycle_contains<S>(face_cycle(f), x, p);
  }

  /// \brief Recomputes every domain volume from current centres and radii (MODEL.md §8.2):
  /// O(total cycle length), no allocation. Topology is unchanged whatever the discs do.
  void update_volumes(std::span<const vec2> x, std::span<const S> r) {
    check_sizes(x.size(), r.size());
    raw_volume_.resize(num_domains_);
    theta_.resize(edges_.size());   // every edge's direction once (file comment)
    for (std::size_t e = 0; e < edges_.size(); ++e) theta_[e] = edge_theta(e, x);
    const auto cached = [&](std::size_t e) { return theta_[e]; };
    for (std::size_t d = 0; d < num_domains_; ++d) volume_of(d, x, r, cached);
  }
  /// The same for domain d only (the same bits as update_volumes() gives it).
  void update_volume(std::size_t d, std::span<const vec2> x, std::span<const S> r) {
    check_sizes(x.size(), r.size());
    volume_of(d, x, r, [&](std::size_t e) { return edge_theta(e, x); });
  }
  /// The same for the listed domains only (the others keep their last volumes), the same bits
  /// as update_volumes() gives them. An edge borders two faces, so updating domain by domain
  /// evaluates most directions twice: when the list holds at least half of the domains, every
  /// edge's direction is taken once first, as update_volumes() does (e.g. the undrained split
  /// of flow/staggered_scheme.hpp after each mechanical sub-step, when most domains are wet).
  void update_volumes(std::span<const std::size_t> domains, std::span<const vec2> x, std::span<const S> r) {
    check_sizes(x.size(), r.size());
    if (2 * domains.size() < num_domains_) {
      for (std::size_t d : domains) volume_of(d, x, r, [&](std::size_t e) { return edge_theta(e, x); });
      return;
    }
    theta_.resize(edges_.size());
    for (std::size_t e = 0; e < edges_.size(); ++e) theta_[e] = edge_theta(e, x);
    const auto cached = [&](std::size_t e) { return theta_[e]; };
    for (std::size_t d : domains) volume_of(d, x, r, cached);
  }

  /// \brief Where a new edge (i, j) would cut an interior face as a chord (file comment), from
  /// the current centres x; nullopt when it does not: an existing edge, a disc without edges
  /// (a floater: no face changes), discs of another component or of the outer face, or a
  /// segment that does not lie inside one face at both ends. No state changes.
  std::optional<face_split> find_face_split(std::size_t i, std::size_t j, std::span<const vec2> x) const {
    if (x.size() != num_discs_ || i >= num_discs_ || j >= num_discs_ || i == j) return std::nullopt;
    if (degree_[i] == 0 || degree_[j] == 0) return std::nullopt;
    const vec2 dir = x[j] - x[i];
    std::size_t face = no_index, at_i = no_index;
    for (std::size_t e = 0; e < edges_.size(); ++e) {
      const edge& ed = edges_[e];
      if ((ed.i == i && ed.j == j) || (ed.i == j && ed.j == i)) return std::nullopt;  // already an edge
      if (ed.i != i && ed.j != i) continue;
      if (face != no_index) continue;  // keep scanning for a duplicate
      const std::size_t h = ed.i == i ? 2 * e : 2 * e + 1;  // half-edge leaving i
      const std::size_t f = he_face_[h];
      const auto c = face_cycle(f);
      const auto hs = face_halfedges(f);
      const std::size_t n = c.size();
      for (std::size_t k = 0; k < n; ++k) {
        if (hs[k] != h) continue;
        if (detail::in_wedge<S>(x[c[k == 0 ? n - 1 : k - 1]], x[i], x[c[k + 1 == n ? 0 : k + 1]], dir)) {
          face = f;
          at_i = k;
        }
        break;
      }
    }
    if (face == no_index || face_kind_[face] != face_kind::interior) return std::nullopt;
    const auto c = face_cycle(face);
    const std::size_t n = c.size();
    std::size_t at_j = no_index;
    for (std::size_t k = 0; k < n && at_j == no_index; ++k)
      if (c[k] == j && detail::in_wedge<S>(x[c[k == 0 ? n - 1 : k - 1]], x[j], x[c[k + 1 == n ? 0 : k + 1]], -dir))
        at_j = k;
    if (at_j == no_index) return std::nullopt;
    // both parts must be proper polygons (a crossing, non-planar segment fails here)
    const auto part_area = [&](std::size_t from, std::size_t to) {
      S a = 0;
      const vec2 o = x[c[from]];
      for (std::size_t k = from; k != to; k = (k + 1) % n) a += detail::cross2<S>(x[c[k]] - o, x[c[(k + 1) % n]] - o);
      return a / S(2);
    };
    if (!(part_area(at_i, at_j) > S(0)) || !(part_area(at_j, at_i) > S(0))) return std::nullopt;
    face_split rec;
    rec.i = i;
    rec.j = j;
    rec.face = face;
    rec.at_i = at_i;
    rec.at_j = at_j;
    const auto in_new_part = [&](const vec2& p) {   // crossing number over the cycle j .. i, closed
      bool in = false;
      for (std::size_t k = at_j;; k = (k + 1) % n) {
        const std::size_t k1 = k == at_i ? at_j : (k + 1) % n;
        const vec2& a = x[c[k]];
        const vec2& b = x[c[k1]];
        if ((a.y() > p.y()) != (b.y() > p.y())) {
          const S xc = a.x() + (p.y() - a.y()) * (b.x() - a.x()) / (b.y() - a.y());
          if (p.x() < xc) in = !in;
        }
        if (k == at_i) break;
      }
      return in;
    };
    const std::size_t d = face_domain_[face];
    const auto fs = domain_faces(d);
    for (std::size_t m = 1; m < fs.size(); ++m)
      if (in_new_part(x[face_cycle(fs[m])[0]])) rec.moved_faces.push_back(fs[m]);
    for (std::size_t q : domain_floaters(d))
      if (in_new_part(x[q])) rec.moved_floaters.push_back(q);
    rec.wellbore_moves = wellbore_ == d && params_.wellbore_point && in_new_part(*params_.wellbore_point);
    return rec;
  }

  /// \brief Applies a face_split (file comment); returns the new domain's index. Topology only
  /// (no positions), so a recorded split replays exactly. Volumes of the two domains are stale
  /// until the next update_volumes() / update_volume(). Throws invalid_parameter when the
  /// record does not fit the network.
  std::size_t split_face(const face_split& rec) {
    check_split(rec);
    const std::size_t f = rec.face, d = face_domain_[f], n = face_len_[f];
    const std::size_t e = edges_.size();
    edges_.push_back(edge{rec.i, rec.j});
    he_face_.push_back(no_index);
    he_face_.push_back(no_index);
    edge_pipe_.push_back(no_index);
    ++degree_[rec.i];
    ++degree_[rec.j];
    const std::vector<std::size_t> cv(face_cycle(f).begin(), face_cycle(f).end());
    const std::vector<std::size_t> ch(face_halfedges(f).begin(), face_halfedges(f).end());
    // kept part: i .. j, then j -> i (half-edge 2e + 1), in place (it is not longer than the face)
    const std::size_t len_a = (rec.at_j + n - rec.at_i) % n + 1, len_b = n + 2 - len_a;
    const std::size_t b0 = face_begin_[f];
    for (std::size_t m = 0; m + 1 < len_a; ++m) {
      face_vertex_[b0 + m] = cv[(rec.at_i + m) % n];
      face_he_[b0 + m] = ch[(rec.at_i + m) % n];
    }
    face_vertex_[b0 + len_a - 1] = rec.j;
    face_he_[b0 + len_a - 1] = 2 * e + 1;
    face_len_[f] = len_a;
    // new part: j .. i, then i -> j (half-edge 2e), appended
    const std::size_t g = num_faces(), d2 = num_domains_++;
    face_begin_.push_back(face_vertex_.size());
    face_len_.push_back(len_b);
    for (std::size_t m = 0; m + 1 < len_b; ++m) {
      face_vertex_.push_back(cv[(rec.at_j + m) % n]);
      face_he_.push_back(ch[(rec.at_j + m) % n]);
      he_face_[ch[(rec.at_j + m) % n]] = g;
    }
    face_vertex_.push_back(rec.i);
    face_he_.push_back(2 * e);
    he_face_[2 * e] = g;
    he_face_[2 * e + 1] = f;
    face_kind_.push_back(face_kind::interior);
    face_component_.push_back(face_component_[f]);
    face_domain_.push_back(d2);
    area_.push_back(0);   // construction-only arrays keep their size
    box_lo_.push_back(box_lo_[f]);
    box_hi_.push_back(box_hi_[f]);
    // islands and floaters
    for (std::size_t q : rec.moved_faces) face_domain_[q] = d2;
    const auto is_moved = [](const std::vector<std::size_t>& v, std::size_t q) {
      return std::find(v.begin(), v.end(), q) != v.end();
    };
    {
      const std::size_t b = domain_face_begin_[d], len = domain_face_len_[d];
      std::size_t keep = 1;
      domain_face_begin_.push_back(domain_faces_.size());
      domain_faces_.push_back(g);
      for (std::size_t m = 1; m < len; ++m) {
        const std::size_t q = domain_faces_[b + m];
        if (is_moved(rec.moved_faces, q)) domain_faces_.push_back(q);
        else domain_faces_[b + keep++] = q;
      }
      domain_face_len_[d] = keep;
      domain_face_len_.push_back(domain_faces_.size() - domain_face_begin_.back());
    }
    {
      const std::size_t b = floater_begin_[d], len = floater_len_[d];
      std::size_t keep = 0;
      floater_begin_.push_back(floater_.size());
      for (std::size_t m = 0; m < len; ++m) {
        const std::size_t q = floater_[b + m];
        if (is_moved(rec.moved_floaters, q)) floater_.push_back(q);
        else floater_[b + keep++] = q;
      }
      floater_len_[d] = keep;
      floater_len_.push_back(floater_.size() - floater_begin_.back());
    }
    if (rec.wellbore_moves && wellbore_ == d) wellbore_ = d2;
    // pipes: the new edge, then the edges of the new part and of the moved islands
    const std::size_t np0 = pipes_.size();
    add_pipe(e, d, d2);
    const auto relink = [&](std::size_t h) {
      const std::size_t ee = h >> 1;
      const std::size_t s1 = face_domain_[he_face_[2 * ee]], s2 = face_domain_[he_face_[2 * ee + 1]];
      const std::size_t k = edge_pipe_[ee];
      if (k == no_index) {
        if (s1 != s2 && s1 != no_index && s2 != no_index) add_pipe(ee, std::min(s1, s2), std::max(s1, s2));
        return;   // a dangling edge that now separates the two parts becomes a pipe
      }
      if (k >= np0) return;
      network_pipe& p = pipes_[k];
      const std::size_t other = p.to_reservoir ? no_index : (p.a == d ? p.b : p.a);
      const std::size_t now = s1 == other ? s2 : s1;
      if (p.a == d) p.a = now;
      else if (!p.to_reservoir && p.b == d) p.b = now;
    };
    for (std::size_t m = 0; m + 1 < len_b; ++m) relink(ch[(rec.at_j + m) % n]);
    for (std::size_t q : rec.moved_faces)
      for (std::size_t h : face_halfedges(q)) relink(h);
    // pipe lists of d and d2 (the other domains' lists are unchanged: same pipes, same sides)
    {
      std::vector<std::size_t> ks(domain_pipes(d).begin(), domain_pipes(d).end());
      for (std::size_t k = np0; k < pipes_.size(); ++k) ks.push_back(k);
      for (std::size_t dd : {d, d2}) {
        const std::size_t b = domain_pipe_.size();
        for (std::size_t k : ks) {
          const network_pipe& p = pipes_[k];
          if (p.a == dd) {
            domain_pipe_.push_back(k);
            domain_pipe_sign_.push_back(1);
          } else if (!p.to_reservoir && p.b == dd) {
            domain_pipe_.push_back(k);
            domain_pipe_sign_.push_back(-1);
          }
        }
        if (dd == d) {
          domain_pipe_begin_[d] = b;
          domain_pipe_len_[d] = domain_pipe_.size() - b;
        } else {
          domain_pipe_begin_.push_back(b);
          domain_pipe_len_.push_back(domain_pipe_.size() - b);
        }
      }
    }
    volume_.push_back(volume_[d]);
    raw_volume_.push_back(raw_volume_[d]);
    splits_.push_back(rec);
    return d2;
  }

 private:
  void check_sizes(std::size_t nx, std::size_t nr) const {
    if (nx != num_discs_ || nr != num_discs_)
      throw invalid_parameter("hfdem: parameter 'positions/radii' sizes (" + std::to_string(nx) + ", " +
                              std::to_string(nr) + ") do not match the network's " +
                              std::to_string(num_discs_) + " discs");
  }

  // Direction of edge e's centre vector i -> j [rad] (edge_directions.hpp).
  S edge_theta(std::size_t e, std::span<const vec2> x) const {
    return dirs_.theta(e, x[edges_[e].j] - x[edges_[e].i]);
  }

  // Polygon area minus the disc sectors of face f (MODEL.md §8.2), the sector angle at vertex
  // k from the directions of its sides (file comment): half-edge h = 2e (i -> j) points along
  // theta_e, h = 2e + 1 along theta_e + pi; the side v->u is the reverse of the arriving
  // half-edge. theta(e) gives theta_e.
  template <class Theta>
  S pore_area(std::size_t f, std::span<const vec2> x, std::span<const S> r, const Theta& theta) const {
    const auto c = face_cycle(f);
    const auto hs = face_halfedges(f);
    const std::size_t n = c.size();
    const vec2 o = x[c[0]];
    // one theta per side: half-edge h's direction and its reverse's come from the same theta_e
    // (the last side's is needed first, at vertex 0, and reused at k = n - 1)
    const S t_last = theta(hs[n - 1] >> 1);
    S poly = 0, sectors = 0;
    S back = (hs[n - 1] & 1) ? t_last : t_last + S(pi);   // v->u at vertex 0: the reverse of the last half-edge
    for (std::size_t k = 0; k < n; ++k) {
      const std::size_t v = c[k], w = c[k + 1 == n ? 0 : k + 1];
      poly += detail::cross2<S>(x[v] - o, x[w] - o);
      const S t = k + 1 == n ? t_last : theta(hs[k] >> 1);
      const bool odd = hs[k] & 1;
      const S fwd = odd ? t + S(pi) : t;
      S alpha = back - fwd;                              // ccw from v->w to v->u
      if (alpha <= S(0)) alpha += S(2 * pi);
      if (alpha <= S(0)) alpha += S(2 * pi);
      if (alpha > S(2 * pi)) alpha -= S(2 * pi);
      sectors += alpha * r[v] * r[v];                    // MODEL.md §8.2
      back = odd ? t : t + S(pi);
    }
    return (poly - sectors) / S(2);
  }

  template <class Theta>
  void volume_of(std::size_t d, std::span<const vec2> x, std::span<const S> r, const Theta& theta) {
    S area = 0;
    for (std::size_t f : domain_faces(d)) area += pore_area(f, x, r, theta);
    for (std::size_t q : domain_floaters(d)) area -= S(pi) * r[q] * r[q];
    raw_volume_[d] = params_.thickness * area;
    volume_[d] = std::max(raw_volume_[d], min_volume_);                       // clamp, MODEL.md §8.2
  }

  void add_pipe(std::size_t e, std::size_t a, std::size_t b) {
    edge_pipe_[e] = pipes_.size();
    pipes_.push_back(network_pipe{e, edges_[e].i, edges_[e].j, a, b, false});
  }

  void check_split(const face_split& rec) const {
    const auto bad = [](const std::string& why) {
      throw invalid_parameter("hfdem: parameter 'face_split' does not fit the network: " + why);
    };
    if (rec.face >= num_faces() || face_kind_[rec.face] != face_kind::interior) bad("no such interior face");
    const auto c = face_cycle(rec.face);
    if (rec.at_i >= c.size() || rec.at_j >= c.size() || rec.at_i == rec.at_j || c[rec.at_i] != rec.i ||
        c[rec.at_j] != rec.j)
      bad("cycle positions do not hold the edge's discs");
    const std::size_t n = c.size();
    if ((rec.at_i + 1) % n == rec.at_j || (rec.at_j + 1) % n == rec.at_i) bad("the discs are neighbours on the face");
    const std::size_t d = face_domain_[rec.face];
    for (std::size_t q : rec.moved_faces)
      if (q >= num_faces() || face_kind_[q] != face_kind::island_outer || face_domain_[q] != d) bad("bad island face");
    for (std::size_t q : rec.moved_floaters) {
      const auto fl = domain_floaters(d);
      if (std::find(fl.begin(), fl.end(), q) == fl.end()) bad("bad floater");
    }
  }

  void check_input(std::span<const vec2> x, std::span<const S> r) {
    check_sizes(x.size(), r.size());
    for (std::size_t k = 0; k < r.size(); ++k) require_positive("radii", double(r[k]));
    std::vector<std::pair<std::size_t, std::size_t>> keys;
    keys.reserve(edges_.size());
    for (const edge& e : edges_) {
      if (e.i >= num_discs_ || e.j >= num_discs_ || e.i == e.j)
        throw invalid_parameter("hfdem: parameter 'edges' holds (" + std::to_string(e.i) + ", " +
                                std::to_string(e.j) + "): indices must differ and be below " +
                                std::to_string(num_discs_));
      keys.emplace_back(std::min(e.i, e.j), std::max(e.i, e.j));
    }
    std::sort(keys.begin(), keys.end());
    if (std::adjacent_find(keys.begin(), keys.end()) != keys.end())
      throw invalid_parameter("hfdem: parameter 'edges' holds a duplicate pair");
  }

  std::size_t origin(std::size_t h) const { return (h & 1) ? edges_[h >> 1].j : edges_[h >> 1].i; }
  std::size_t target(std::size_t h) const { return (h & 1) ? edges_[h >> 1].i : edges_[h >> 1].j; }

  // Half-edge traversal (MODEL.md §8.1 step 2).
  void build_faces(std::span<const vec2> x) {
    const std::size_t nh = 2 * edges_.size();
    std::vector<std::size_t> off(num_discs_ + 1, 0), out(nh), pos(nh);
    for (const edge& e : edges_) { ++off[e.i + 1]; ++off[e.j + 1]; }
    std::partial_sum(off.begin(), off.end(), off.begin());
    {
      std::vector<std::size_t> fill(off.begin(), off.end() - 1);
      for (std::size_t h = 0; h < nh; ++h) out[fill[origin(h)]++] = h;
    }
    std::vector<S> ang(nh);
    for (std::size_t h = 0; h < nh; ++h) {
      const vec2 d = x[target(h)] - x[origin(h)];
      ang[h] = std::atan2(d.y(), d.x());
    }
    for (std::size_t v = 0; v < num_discs_; ++v) {
      std::sort(out.begin() + off[v], out.begin() + off[v + 1],
                [&](std::size_t a, std::size_t b) { return ang[a] < ang[b]; });
      for (std::size_t k = off[v]; k < off[v + 1]; ++k) pos[out[k]] = k - off[v];
    }
    auto next = [&](std::size_t h) {
      const std::size_t t = h ^ 1, v = origin(t), deg = off[v + 1] - off[v];
      return out[off[v] + (pos[t] + deg - 1) % deg];   // clockwise neighbour of u around v
    };
    degree_.resize(num_discs_);
    for (std::size_t v = 0; v < num_discs_; ++v) degree_[v] = off[v + 1] - off[v];

    he_face_.assign(nh, no_index);
    face_begin_.clear();
    face_len_.clear();
    face_vertex_.clear();
    face_vertex_.reserve(nh);
    face_he_.clear();
    face_he_.reserve(nh);
    for (std::size_t h0 = 0; h0 < nh; ++h0) {
      if (he_face_[h0] != no_index) continue;
      const std::size_t f = face_begin_.size();
      face_begin_.push_back(face_vertex_.size());
      std::size_t h = h0;
      do {
        he_face_[h] = f;
        face_vertex_.push_back(origin(h));
        face_he_.push_back(h);
        h = next(h);
      } while (h != h0);
      face_len_.push_back(face_vertex_.size() - face_begin_.back());
    }
  }

  // Outer face per component, islands, domain numbering (MODEL.md §8.1 step 3).
  void classify_faces(std::span<const vec2> x) {
    const std::size_t nf = num_faces();
    // components by union-find over the edges
    std::vector<std::size_t> parent(num_discs_);
    std::iota(parent.begin(), parent.end(), std::size_t(0));
    auto find = [&](std::size_t a) {
      while (parent[a] != a) a = parent[a] = parent[parent[a]];
      return a;
    };
    for (const edge& e : edges_) parent[find(e.i)] = find(e.j);
    area_.resize(nf);
    box_lo_.resize(nf);
    box_hi_.resize(nf);
    std::vector<std::size_t>& comp = face_component_;
    comp.resize(nf);
    std::vector<std::size_t> outer_of(num_discs_, no_index);
    for (std::size_t f = 0; f < nf; ++f) {
      area_[f] = signed_area(f, x);
      vec2 lo = x[face_cycle(f)[0]], hi = lo;
      for (std::size_t v : face_cycle(f)) { lo = lo.cwiseMin(x[v]); hi = hi.cwiseMax(x[v]); }
      box_lo_[f] = lo;
      box_hi_[f] = hi;
      comp[f] = find(face_cycle(f)[0]);
      std::size_t& o = outer_of[comp[f]];
      if (o == no_index || area_[f] < area_[o]) o = f;
    }
    face_kind_.assign(nf, face_kind::interior);
    for (std::size_t f = 0; f < nf; ++f)
      if (outer_of[comp[f]] == f) face_kind_[f] = face_kind::outer;
    face_domain_.assign(nf, no_index);
    num_domains_ = 0;
    for (std::size_t f = 0; f < nf; ++f)
      if (face_kind_[f] == face_kind::interior) face_domain_[f] = num_domains_++;
    // islands: an outer face inside an interior face of another component
    std::vector<std::size_t> island_container(nf, no_index);
    for (std::size_t f = 0; f < nf; ++f) {
      if (face_kind_[f] != face_kind::outer) continue;
      const std::size_t g = smallest_containing_face(x, x[face_cycle(f)[0]], comp[f]);
      if (g != no_index) {
        face_kind_[f] = face_kind::island_outer;
        island_container[f] = g;
        face_domain_[f] = face_domain_[g];
      }
    }
    std::vector<std::size_t> off(num_domains_ + 1, 0);
    for (std::size_t f = 0; f < nf; ++f)
      if (face_domain_[f] != no_index) ++off[face_domain_[f] + 1];
    std::partial_sum(off.begin(), off.end(), off.begin());
    domain_faces_.resize(off.back());
    make_slices(off, domain_face_begin_, domain_face_len_);
    std::vector<std::size_t> fill(off.begin(), off.end() - 1);
    for (std::size_t f = 0; f < nf; ++f)   // interior faces first: they come before their islands
      if (face_kind_[f] == face_kind::interior) domain_faces_[fill[face_domain_[f]]++] = f;
    for (std::size_t f = 0; f < nf; ++f)
      if (face_kind_[f] == face_kind::island_outer) domain_faces_[fill[face_domain_[f]]++] = f;
  }

  /// Smallest interior face (not of component `skip`) whose polygon contains p.
  std::size_t smallest_containing_face(std::span<const vec2> x, const vec2& p, std::size_t skip) const {
    const std::vector<std::size_t>& comp = face_component_;
    std::size_t best = no_index;
    for (std::size_t g = 0; g < num_faces(); ++g) {
      if (face_kind_[g] != face_kind::interior || comp[g] == skip) continue;
      if (p.x() < box_lo_[g].x() || p.y() < box_lo_[g].y() || p.x() > box_hi_[g].x() || p.y() > box_hi_[g].y())
        continue;
      if (best != no_index && area_[g] >= area_[best]) continue;
      if (face_contains(g, x, p)) best = g;
    }
    return best;
  }

  // Floaters (MODEL.md §8.1 step 4).
  void place_floaters(std::span<const vec2> x) {
    std::vector<std::size_t> dom_of;
    std::vector<std::size_t> who;
    for (std::size_t v = 0; v < num_discs_; ++v) {
      if (degree_[v] != 0) continue;
      const std::size_t g = smallest_containing_face(x, x[v], no_index);
      if (g == no_index) continue;
      who.push_back(v);
      dom_of.push_back(face_domain_[g]);
    }
    std::vector<std::size_t> off(num_domains_ + 1, 0);
    for (std::size_t d : dom_of) ++off[d + 1];
    std::partial_sum(off.begin(), off.end(), off.begin());
    floater_.resize(who.size());
    make_slices(off, floater_begin_, floater_len_);
    std::vector<std::size_t> fill(off.begin(), off.end() - 1);
    for (std::size_t k = 0; k < who.size(); ++k) floater_[fill[dom_of[k]]++] = who[k];
  }

  // Pipes (MODEL.md §8.1 step 5, §8.5).
  template <class Classifier>
  void build_pipes(std::span<const vec2> x, Classifier& classify) {
    vec2 lo = vec2::Constant(std::numeric_limits<S>::max()), hi = -lo;
    for (std::size_t v = 0; v < num_discs_; ++v)
      if (degree_[v] > 0) { lo = lo.cwiseMin(x[v]); hi = hi.cwiseMax(x[v]); }
    pipes_.clear();
    edge_pipe_.assign(edges_.size(), no_index);
    num_reservoirs_ = 0;
    for (std::size_t e = 0; e < edges_.size(); ++e) {
      std::size_t d1 = face_domain_[he_face_[2 * e]], d2 = face_domain_[he_face_[2 * e + 1]];
      if (d1 == d2) continue;   // dangling edge, bridge inside one domain, or outside everything
      const edge& ed = edges_[e];
      if (d1 == no_index) std::swap(d1, d2);
      if (d2 == no_index) {
        const boundary_edge<S> be{e, ed.i, ed.j, S(0.5) * (x[ed.i] + x[ed.j]), lo, hi};
        const int res = classify(be);
        if (res < 0) continue;  // closed boundary
        edge_pipe_[e] = pipes_.size();
        pipes_.push_back(network_pipe{e, ed.i, ed.j, d1, std::size_t(res), true});
        num_reservoirs_ = std::max(num_reservoirs_, std::size_t(res) + 1);
      } else {
        edge_pipe_[e] = pipes_.size();
        pipes_.push_back(network_pipe{e, ed.i, ed.j, std::min(d1, d2), std::max(d1, d2), false});
      }
    }
    std::vector<std::size_t> off(num_domains_ + 1, 0);
    for (const network_pipe& p : pipes_) {
      ++off[p.a + 1];
      if (!p.to_reservoir) ++off[p.b + 1];
    }
    std::partial_sum(off.begin(), off.end(), off.begin());
    domain_pipe_.resize(off.back());
    domain_pipe_sign_.resize(off.back());
    make_slices(off, domain_pipe_begin_, domain_pipe_len_);
    std::vector<std::size_t> fill(off.begin(), off.end() - 1);
    for (std::size_t k = 0; k < pipes_.size(); ++k) {
      const network_pipe& p = pipes_[k];
      domain_pipe_[fill[p.a]] = k;
      domain_pipe_sign_[fill[p.a]++] = 1;
      if (!p.to_reservoir) {
        domain_pipe_[fill[p.b]] = k;
        domain_pipe_sign_[fill[p.b]++] = -1;
      }
    }
  }

  /// (begin, length) slices from CSR offsets.
  static void make_slices(const std::vector<std::size_t>& off, std::vector<std::size_t>& begin,
                            std::vector<std::size_t>& len) {
    begin.assign(off.begin(), off.end() - 1);
    len.resize(begin.size());
    for (std::size_t d = 0; d < begin.size(); ++d) len[d] = off[d + 1] - off[d];
  }

  void find_wellbore(std::span<const vec2> x) {
    wellbore_ = no_index;
    if (!params_.wellbore_point) return;
    const std::size_t g = smallest_containing_face(x, *params_.wellbore_point, no_index);
    if (g != no_index) wellbore_ = face_domain_[g];
  }

  params params_;
  std::size_t num_discs_ = 0;
  std::vector<edge> edges_;
  std::vector<std::size_t> degree_;
  std::vector<std::size_t> he_face_;                     // face of half-edge 2e (i->j), 2e+1 (j->i)
  std::vector<std::size_t> face_begin_, face_len_;      // slice of face f in face_vertex_ / face_he_
  std::vector<std::size_t> face_vertex_, face_he_;      // vertex cycles of all faces, and their half-edges
  std::vector<face_kind> face_kind_;
  std::vector<std::size_t> face_component_;             // root disc of each face's component
  std::vector<std::size_t> face_domain_;
  std::vector<S> area_;                                  // initial signed areas (construction only)
  std::vector<vec2> box_lo_, box_hi_;                    // initial face bounding boxes (construction only)
  std::size_t num_domains_ = 0;
  std::vector<std::size_t> domain_face_begin_, domain_face_len_, domain_faces_;   // slices per domain
  std::vector<std::size_t> floater_begin_, floater_len_, floater_;
  std::vector<network_pipe> pipes_;
  std::vector<std::size_t> edge_pipe_;                   // pipe of each edge, or no_index
  std::size_t num_reservoirs_ = 0;
  std::vector<std::size_t> domain_pipe_begin_, domain_pipe_len_, domain_pipe_;
  std::vector<std::int8_t> domain_pipe_sign_;
  std::size_t wellbore_ = no_index;
  std::vector<S> volume_, raw_volume_;
  S min_volume_ = 0;
  edge_directions<S> dirs_;      // reference directions of the construction's edges
  std::vector<S> theta_;         // every edge's direction in update_volumes() [rad]
  std::vector<face_split> splits_;
};

}  // namespace hfdem::flow
