// SPDX-License-Identifier: MIT
/// \file The timestep estimate of simulation<M> (model/simulation.hpp, which includes this
/// header): per-particle translational and rotational stiffness sums over every contact family,
/// the wall stiffness the servos read, and the density-scaling check for particles loaded
/// with their true mass (MODEL.md §1.5). Declared in the class, defined here.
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
inline void simulation<M>::update_timestep() {
  update_contacts();
  const std::size_t n = particles.size();
  ktr_.assign(n, 0);
  krot_.assign(n, 0);
  if constexpr (timestep_type::needs_stiffness) {
    auto& kdir = kdir_;  // member buffers: no allocation once grown
    kdir.assign(n, vec_t::Zero());
    auto add = [&](std::size_t p, const contact_stiffness<S>& st, const vec_t& nrm, S lever) {
      for (int a = 0; a < D::value; ++a) kdir[p][a] += (st.kn - st.ks) * nrm[a] * nrm[a] + st.ks;
      krot_[p] += st.ks * lever * lever + st.krot;
    };
    for (std::size_t c = 0; c < contacts.size(); ++c) {
      if (contacts.flags[c] & contact_replaced) continue;
      const auto [i, j] = contacts.pair[c];
      const auto k = pair_kinematics(i, j, S(0));
      const auto st = contact_law::stiffness(settings.contact, contacts.state[c], k);
      add(i, st, k.normal, particles.radius[i]);
      add(j, st, k.normal, particles.radius[j]);
    }
    for (std::size_t c = 0; c < joints.size(); ++c) {
      const auto [i, j] = joints.pair[c];
      const auto k = pair_kinematics(i, j, S(0));
      const auto st = joint_law::stiffness(joint_sets[joint_set_of[c]], joints.state[c], k);
      add(i, st, k.normal, S(0));
      add(j, st, k.normal, S(0));
    }
    auto& kw = kwall_;
    kw.assign(walls.size(), S(0));
    for (std::size_t c = 0; c < wall_contacts.size(); ++c) {
      const auto [w, p] = wall_contacts.pair[c];
      const auto k = wall_kinematics(w, p, S(0));
      const auto st = wall_law::stiffness(settings.wall, wall_contacts.state[c], k);
      add(p, st, k.normal, particles.radius[p]);
      kw[w] = std::max(kw[w], st.kn);
    }
    for (std::size_t i = 0; i < n; ++i) ktr_[i] = kdir[i].maxCoeff();
    for (auto& s : servos)
      if (s.wall_index < kw.size() && kw[s.wall_index] > 0) s.kn_wall = kw[s.wall_index];
  }
  dt = timestep_type::update(settings.timestep, particles, std::span<const S>(ktr_), std::span<const S>(krot_));
  unscaled_left_ = false;
  for (std::size_t i = 0; i < n && !unscaled_left_; ++i)
    unscaled_left_ = ktr_[i] == 0 && particles.inertial_mass[i] == particles.mass[i];
  if (!(dt > 0) || !std::isfinite(dt)) {
    std::ostringstream os;
    os << "hfdem: step " << step_count << ": timestep estimate is " << dt << " (not a positive number)";
    throw simulation_error(os.str());
  }
  dt_dirty_ = false;
}

template <class M>
inline bool simulation<M>::unscaled_particle_loaded() const {
  const std::size_t n = particles.size();
  auto unscaled = [&](std::uint32_t p) {
    return (ktr_.size() != n || ktr_[p] == 0) && particles.inertial_mass[p] == particles.mass[p];
  };
  for (std::size_t c = 0; c < contacts.size(); ++c)
    if (!(contacts.flags[c] & contact_replaced) && contacts.force[c].squaredNorm() > 0 &&
        (unscaled(contacts.pair[c].i) || unscaled(contacts.pair[c].j)))
      return true;
  for (std::size_t c = 0; c < joints.size(); ++c)
    if (joints.force[c].squaredNorm() > 0 && (unscaled(joints.pair[c].i) || unscaled(joints.pair[c].j)))
      return true;
  for (std::size_t c = 0; c < wall_contacts.size(); ++c)
    if (wall_contacts.force[c].squaredNorm() > 0 && unscaled(wall_contacts.pair[c].j)) return true;
  return false;
}

template <class M>
inline auto simulation<M>::wall_stiffness(std::size_t w) const -> S {
  S kw = 0;
  for (std::size_t c = 0; c < wall_contacts.size(); ++c) {
    const auto [wi, p] = wall_contacts.pair[c];
    if (wi != w) continue;
    kw = std::max(kw, wall_law::stiffness(settings.wall, wall_contacts.state[c], wall_kinematics(wi, p, S(0))).kn);
  }
  return kw;
}

}  // namespace hfdem
