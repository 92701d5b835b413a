// SPDX-License-Identifier: MIT
/// \file The face split of a domain_network (re-identification, docs/flow.md; the rule in the
/// file comment of flow/domain_network.hpp): find_face_split() locates the chord a new edge
/// cuts, split_face() applies the record (topology only, so a checkpoint replays it).
/// Definitions of domain_network members declared in domain_network.hpp, which includes this header.
#pragma once
#include <hfdem/flow/domain_network.hpp>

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

template <Scalar S>
inline std::optional<face_split> domain_network<S>::find_face_split(std::size_t i, std::size_t j, std::span<const vec2> x) const {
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

template <Scalar S>
inline std::size_t domain_network<S>::split_face(const face_split& rec) {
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

template <Scalar S>
inline void domain_network<S>::check_split(const face_split& rec) const {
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

}  // namespace hfdem::flow
