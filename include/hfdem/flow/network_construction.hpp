// SPDX-License-Identifier: MIT
/// \file The construction of a domain_network (MODEL.md §8.1; the steps in the file comment of
/// flow/domain_network.hpp): input checks, the half-edge traversal into faces, outer faces and
/// islands, floaters, pipes and reservoirs, the wellbore domain. Definitions of domain_network
/// members declared in domain_network.hpp, which includes this header.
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
inline void domain_network<S>::check_input(std::span<const vec2> x, std::span<const S> r) {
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

template <Scalar S>
inline void domain_network<S>::build_faces(std::span<const vec2> x) {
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

template <Scalar S>
inline void domain_network<S>::classify_faces(std::span<const vec2> x) {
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

template <Scalar S>
inline std::size_t domain_network<S>::smallest_containing_face(std::span<const vec2> x, const vec2& p, std::size_t skip) const {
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

template <Scalar S>
inline void domain_network<S>::place_floaters(std::span<const vec2> x) {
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

template <Scalar S>
template <class Classifier>
inline void domain_network<S>::build_pipes(std::span<const vec2> x, Classifier& classify) {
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

template <Scalar S>
inline void domain_network<S>::make_slices(const std::vector<std::size_t>& off, std::vector<std::size_t>& begin,
                            std::vector<std::size_t>& len) {
  begin.assign(off.begin(), off.end() - 1);
  len.resize(begin.size());
  for (std::size_t d = 0; d < begin.size(); ++d) len[d] = off[d + 1] - off[d];
}

template <Scalar S>
inline void domain_network<S>::find_wellbore(std::span<const vec2> x) {
  wellbore_ = no_index;
  if (!params_.wellbore_point) return;
  const std::size_t g = smallest_containing_face(x, *params_.wellbore_point, no_index);
  if (g != no_index) wellbore_ = face_domain_[g];
}

}  // namespace hfdem::flow
