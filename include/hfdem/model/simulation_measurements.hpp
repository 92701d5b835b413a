// SPDX-License-Identifier: MIT
/// \file The measurements of simulation<M> (model/simulation.hpp, which includes this header):
/// the contact stress sum (MODEL.md §6 step 2), the unbalanced force ratio, kinetic energy and
/// coordination numbers. Declared in the class, defined here.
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
inline auto simulation<M>::contact_stress_sum() const -> tensor {
  tensor s = tensor::Zero();
  auto add = [&](const auto& arr) {
    for (std::size_t c = 0; c < arr.size(); ++c) {
      const auto [i, j] = arr.pair[c];
      s += arr.force[c] * (particles.position[j] - particles.position[i]).transpose();
    }
  };
  add(contacts);
  add(joints);
  return s;
}

template <class M>
inline auto simulation<M>::unbalanced_force_ratio() const -> S {
  S fu = 0, fc = 0;
  std::size_t nu = 0, nc = 0;
  for (std::size_t i = 0; i < particles.size(); ++i) {
    if (particles.fixity[i] & (fix_x | fix_y)) continue;
    fu += (particles.force[i] + particles.applied_force[i]).norm();
    ++nu;
  }
  auto add = [&](const auto& arr) {
    for (std::size_t c = 0; c < arr.size(); ++c)
      if (arr.force[c].squaredNorm() > 0) {
        fc += arr.force[c].norm();
        ++nc;
      }
  };
  add(contacts);
  add(joints);
  add(wall_contacts);
  if (nc == 0 || nu == 0) return S(0);
  return (fu / S(nu)) / (fc / S(nc));
}

template <class M>
inline auto simulation<M>::kinetic_energy() const -> S {
  S e = 0;
  for (std::size_t i = 0; i < particles.size(); ++i) {
    e += S(0.5) * particles.mass[i] * particles.velocity[i].squaredNorm();
    if constexpr (std::is_same_v<D, dim2>) e += S(0.5) * particles.inertia[i] * particles.spin[i] * particles.spin[i];
    else e += S(0.5) * particles.inertia[i] * particles.spin[i].squaredNorm();
  }
  return e;
}

template <class M>
inline std::vector<int> simulation<M>::coordination() const {
  std::vector<int> n(particles.size(), 0);
  auto add = [&](const auto& arr, bool wall_pairs) {
    for (std::size_t c = 0; c < arr.size(); ++c)
      if (arr.force[c].squaredNorm() > 0) {
        if (!wall_pairs) ++n[arr.pair[c].i];
        ++n[arr.pair[c].j];
      }
  };
  add(contacts, false);
  add(joints, false);
  add(wall_contacts, true);
  return n;
}

}  // namespace hfdem
