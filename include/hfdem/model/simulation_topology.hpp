// SPDX-License-Identifier: MIT
/// \file The topology members of simulation<M> (model/simulation.hpp, which includes this
/// header): the contact-list update at a rebuild, bond installation (MODEL.md §3.2), smooth
/// joints and registered joint planes (MODEL.md §4.3), particle removal, the wall candidates,
/// and the per-particle contact adjacency that fixes the force summation order. Declared in
/// the class, defined here.
#pragma once
#include <hfdem/model/simulation.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <span>
#include <sstream>
#include <vector>

namespace hfdem {

template <class M>
inline void simulation<M>::update_contacts(bool force) {
  const auto view = particle_view();
  bool rebuild = force || topology_dirty_ || search_.needs_rebuild(view);
  if (!rebuild) {  // walls move on their own; with skin 0 any wall motion needs a rebuild
    for (std::size_t w = 0; w < walls.size() && !rebuild; ++w)
      rebuild = w >= wall_ref_.size() || (walls[w].p0 - wall_ref_[w]).norm() > S(0.5) * search_.skin();
  }
  if (!rebuild) return;
  search_.rebuild(view, std::max(settings.contact_margin, extra_margin_));
  auto keep = [&](std::size_t k) {
    return contact::keep_alive<contact_law>(contacts.state[k]) || contacts.flags[k] != 0;
  };
  if (joint_segments.empty()) {
    merge_contacts(contacts, search_.pairs(), scratch_contacts_, keep);
    std::swap(contacts, scratch_contacts_);
  } else {  // registered joint planes: new pairs across them become joints (register_joint_segment)
    new_contacts_.clear();
    merge_contacts(contacts, search_.pairs(), scratch_contacts_, keep,
                   [&](std::size_t m) { new_contacts_.push_back(m); });
    std::swap(contacts, scratch_contacts_);
    form_joints(new_contacts_);
  }
  rebuild_wall_candidates();
  build_adjacency();
  wall_ref_.resize(walls.size());
  for (std::size_t w = 0; w < walls.size(); ++w) wall_ref_[w] = walls[w].p0;
  topology_dirty_ = false;
  ++rebuild_count;
}

template <class M>
inline std::size_t simulation<M>::install_bonds(rng& g, S max_gap) {
  static_assert(contact::BondLaw<contact_law, D, S>,
                "install_bonds: model::contact_law is not a BondLaw (it needs static install(params const&, "
                "state&, contact_kinematics const&, rng&), intact(state), failure(state))");
  require_finite("max_gap", max_gap);
  extra_margin_ = std::max(S(0), max_gap);
  update_contacts(true);
  std::size_t n = 0;
  for (std::size_t c = 0; c < contacts.size(); ++c) {
    if (contacts.flags[c] & contact_replaced) continue;
    const auto k = pair_kinematics(contacts.pair[c].i, contacts.pair[c].j, S(0));
    if (k.gap() <= max_gap) {
      contact_law::install(settings.contact, contacts.state[c], k, g);
      ++n;
    }
  }
  extra_margin_ = 0;
  dt_dirty_ = true;
  return n;
}

template <class M>
inline std::size_t simulation<M>::install_joint(std::size_t set, const vec_t& a, const vec_t& b, S gap_tol) {
  static_assert(std::is_same_v<D, dim2>, "install_joint: joint segments are 2D");
  if (set >= joint_sets.size()) throw_invalid("joint set", double(set), "[0, number of joint sets)");
  extra_margin_ = std::max(S(0), gap_tol);
  update_contacts(true);
  extra_margin_ = 0;
  std::vector<std::size_t> made;
  for (std::size_t c = 0; c < contacts.size(); ++c) {
    if (contacts.flags[c] & contact_replaced) continue;
    const auto [i, j] = contacts.pair[c];
    const auto k = pair_kinematics(i, j, S(0));
    if (k.gap() > gap_tol) continue;
    if (!segments_cross(a, b, particles.position[i], particles.position[j])) continue;
    made.push_back(c);
  }
  for (std::size_t c : made) {
    const auto [i, j] = contacts.pair[c];
    const auto k = pair_kinematics(i, j, S(0));
    typename joint_law::state js{};
    joint_law::install(joint_sets[set], js, k, contacts.force[c]);
    const std::size_t m = joints.size();
    joints.resize(m + 1);
    joints.make_new(contacts.pair[c], m);
    joints.state[m] = js;
    joint_set_of.push_back(static_cast<std::uint32_t>(set));
    contacts.state[c] = typename contact_law::state{};
    contacts.flags[c] |= contact_replaced;
    contacts.force[c].setZero();
  }
  sort_joints();
  topology_dirty_ = true;
  dt_dirty_ = true;
  return made.size();
}

template <class M>
inline std::size_t simulation<M>::register_joint_segment(std::size_t set, const vec_t& a, const vec_t& b) {
  static_assert(std::is_same_v<D, dim2>, "register_joint_segment: joint segments are 2D");
  static_assert(requires(const typename joint_law::params& p, typename joint_law::state& s, const kinematics& k) {
    joint_law::install_formed(p, s, k);
  }, "register_joint_segment: model::joint_law needs static install_formed(params const&, state&, "
     "contact_kinematics const&)");
  if (set >= joint_sets.size()) throw_invalid("joint set", double(set), "[0, number of joint sets)");
  for (int q = 0; q < 2; ++q) {
    require_finite("joint segment a", a[q]);
    require_finite("joint segment b", b[q]);
  }
  if (!((b - a).squaredNorm() > 0)) throw_invalid("joint segment length", (b - a).norm(), "(0, inf)");
  joint_segments.push_back({a, b, static_cast<std::uint32_t>(set)});
  const std::size_t before = joints.size();
  update_contacts(true);  // pairs new to the list are formed here ...
  std::vector<std::size_t> all(contacts.size());
  for (std::size_t c = 0; c < all.size(); ++c) all[c] = c;
  form_joints(all);       // ... the pairs already in it here
  build_adjacency();
  dt_dirty_ = true;
  return joints.size() - before;
}

template <class M>
inline void simulation<M>::remove_particles(const std::vector<bool>& keep) {
  if (keep.size() != particles.size()) throw_invalid("keep.size()", double(keep.size()), "[particles.size()]");
  const auto map = particles.compact(keep);
  auto remap = [&](auto& arr, bool wall_pairs, std::vector<std::uint32_t>* sets) {
    std::size_t m = 0;
    for (std::size_t k = 0; k < arr.size(); ++k) {
      auto p = arr.pair[k];
      const std::uint32_t nj = map[p.j];
      const std::uint32_t ni = wall_pairs ? p.i : map[p.i];
      if (ni == UINT32_MAX || nj == UINT32_MAX) continue;
      arr.copy_from(arr, k, m);
      arr.pair[m] = {ni, nj};
      if (sets) (*sets)[m] = (*sets)[k];
      ++m;
    }
    arr.resize(m);
    if (sets) sets->resize(m);
  };
  remap(contacts, false, nullptr);
  remap(joints, false, &joint_set_of);
  remap(wall_contacts, true, nullptr);
  topology_dirty_ = true;
  dt_dirty_ = true;
}

template <class M>
inline bool simulation<M>::segments_cross(const vec_t& p, const vec_t& q, const vec_t& xa, const vec_t& xb) {
  auto orient = [](const vec_t& u, const vec_t& v, const vec_t& w) {
    return (v - u).x() * (w - u).y() - (v - u).y() * (w - u).x();
  };
  const S o1 = orient(p, q, xa), o2 = orient(p, q, xb), o3 = orient(xa, xb, p), o4 = orient(xa, xb, q);
  return (o1 > 0) != (o2 > 0) && o1 != 0 && o2 != 0 && (o3 > 0) != (o4 > 0) && o3 != 0 && o4 != 0;
}

template <class M>
inline void simulation<M>::form_joints(const std::vector<std::size_t>& cand) {
  if constexpr (std::is_same_v<D, dim2>) {
    std::size_t made = 0;
    for (std::size_t c : cand) {
      if (contacts.flags[c] & contact_replaced) continue;
      const auto [i, j] = contacts.pair[c];
      const vec_t& xa = particles.position[i];
      const vec_t& xb = particles.position[j];
      for (const auto& sg : joint_segments) {
        if (!segments_cross(sg.a, sg.b, xa, xb)) continue;
        const auto k = pair_kinematics(i, j, S(0));
        const std::size_t m = joints.size();
        joints.resize(m + 1);
        joints.make_new(contacts.pair[c], m);
        joint_law::install_formed(joint_sets[sg.set], joints.state[m], k);
        joints.flags[m] = contact_formed;
        joint_set_of.push_back(sg.set);
        contacts.state[c] = typename contact_law::state{};
        contacts.flags[c] |= contact_replaced;
        contacts.force[c].setZero();
        ++made;
        break;
      }
    }
    // No timestep re-estimate: a dormant joint adds no stiffness (and a restarted run,
    // which forms them at its first rebuild, must keep the uninterrupted run's steps).
    if (made > 0) sort_joints();
  }
}

template <class M>
inline void simulation<M>::rebuild_wall_candidates() {
  wall_pairs_.clear();
  const S cut = std::max(settings.contact_margin, extra_margin_) + search_.skin();
  for (std::uint32_t w = 0; w < walls.size(); ++w)
    for (std::uint32_t p = 0; p < particles.size(); ++p) {
      const S dist = (particles.position[p] - walls[w].closest_point(particles.position[p])).norm();
      if (dist <= particles.radius[p] + cut) wall_pairs_.push_back({w, p});
    }
  merge_contacts(wall_contacts, std::span<const search::pair_ij>(wall_pairs_), scratch_walls_,
                 [](std::size_t) { return false; });
  std::swap(wall_contacts, scratch_walls_);
}

template <class M>
inline void simulation<M>::build_adjacency() {
  const std::size_t n = particles.size();
  adj_offset_.assign(n + 1, 0);
  for (const auto& p : contacts.pair) { ++adj_offset_[p.i + 1]; ++adj_offset_[p.j + 1]; }
  for (const auto& p : joints.pair) { ++adj_offset_[p.i + 1]; ++adj_offset_[p.j + 1]; }
  for (std::size_t i = 0; i < n; ++i) adj_offset_[i + 1] += adj_offset_[i];
  adj_.resize(adj_offset_[n]);
  fill_.assign(adj_offset_.begin(), adj_offset_.end() - 1);
  const std::uint32_t nc = static_cast<std::uint32_t>(contacts.size());
  for (std::uint32_t c = 0; c < contacts.size(); ++c) {
    adj_[fill_[contacts.pair[c].i]++] = c << 1;
    adj_[fill_[contacts.pair[c].j]++] = (c << 1) | 1u;
  }
  for (std::uint32_t c = 0; c < joints.size(); ++c) {
    adj_[fill_[joints.pair[c].i]++] = (nc + c) << 1;
    adj_[fill_[joints.pair[c].j]++] = ((nc + c) << 1) | 1u;
  }
}

template <class M>
inline void simulation<M>::sort_joints() {
  std::vector<std::size_t> order(joints.size());
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    const auto x = joints.pair[a], y = joints.pair[b];
    return x.i < y.i || (x.i == y.i && x.j < y.j);
  });
  contact_array<joint_law, D, S> sorted;
  sorted.resize(joints.size());
  std::vector<std::uint32_t> sets(joints.size());
  for (std::size_t m = 0; m < order.size(); ++m) {
    sorted.copy_from(joints, order[m], m);
    sets[m] = joint_set_of[order[m]];
  }
  joints = std::move(sorted);
  joint_set_of = std::move(sets);
}

}  // namespace hfdem
