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
/// The vocabulary types are in flow/network_types.hpp; the definitions of the construction
/// (flow/network_construction.hpp) and of the face split (flow/network_face_split.hpp) are
/// members of this class declared here and defined there, included at the end of this header.
#pragma once
#include <hfdem/core/error.hpp>
#include <hfdem/core/scalar.hpp>
#include <hfdem/flow/edge_directions.hpp>
#include <hfdem/flow/network_types.hpp>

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
  std::optional<face_split> find_face_split(std::size_t i, std::size_t j, std::span<const vec2> x) const;

  /// \brief Applies a face_split (file comment); returns the new domain's index. Topology only
  /// (no positions), so a recorded split replays exactly. Volumes of the two domains are stale
  /// until the next update_volumes() / update_volume(). Throws invalid_parameter when the
  /// record does not fit the network.
  std::size_t split_face(const face_split& rec);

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

  void check_split(const face_split& rec) const;

  void check_input(std::span<const vec2> x, std::span<const S> r);

  std::size_t origin(std::size_t h) const { return (h & 1) ? edges_[h >> 1].j : edges_[h >> 1].i; }
  std::size_t target(std::size_t h) const { return (h & 1) ? edges_[h >> 1].i : edges_[h >> 1].j; }

  // Half-edge traversal (MODEL.md §8.1 step 2).
  void build_faces(std::span<const vec2> x);

  // Outer face per component, islands, domain numbering (MODEL.md §8.1 step 3).
  void classify_faces(std::span<const vec2> x);

  /// Smallest interior face (not of component `skip`) whose polygon contains p.
  std::size_t smallest_containing_face(std::span<const vec2> x, const vec2& p, std::size_t skip) const;

  // Floaters (MODEL.md §8.1 step 4).
  void place_floaters(std::span<const vec2> x);

  // Pipes (MODEL.md §8.1 step 5, §8.5).
  template <class Classifier>
  void build_pipes(std::span<const vec2> x, Classifier& classify);

  /// (begin, length) slices from CSR offsets.
  static void make_slices(const std::vector<std::size_t>& off, std::vector<std::size_t>& begin,
                            std::vector<std::size_t>& len);

  void find_wellbore(std::span<const vec2> x);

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

// The member definitions of the construction and of the face split (file comment).
#include <hfdem/flow/network_construction.hpp>
#include <hfdem/flow/network_face_split.hpp>
