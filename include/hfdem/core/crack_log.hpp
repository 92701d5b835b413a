// SPDX-License-Identifier: MIT
/// \file The crack log: one record per bond (or bonded smooth joint) breakage, with time,
/// place, mode, the bond's forces at failure and the two particles (MODEL.md §9).
#pragma once
#include <hfdem/core/contact_kinematics.hpp>

#include <cstddef>
#include <cstdint>
#include <vector>

namespace hfdem {

template <Dimension D, Scalar S = double>
struct crack_event {
  S time = 0;                 ///< simulated time (mechanical clock, or fluid clock when coupled) [s]
  std::uint64_t step = 0;     ///< mechanical cycle
  vec<D, S> position = vec<D, S>::Zero();  ///< bond centre (contact point) [m]
  vec<D, S> normal = vec<D, S>::Zero();    ///< line of centres (joint: joint normal)
  std::uint32_t particle_a = 0, particle_b = 0;  ///< persistent particle ids
  failure_mode mode = failure_mode::none;  ///< criterion that fired
  S fn = 0;          ///< bond normal force at failure, compression + [N]
  S fs = 0;          ///< bond shear force magnitude at failure [N]
  S moment = 0;      ///< bond bending moment magnitude at failure [N m]
  S sigma = 0;       ///< bond normal stress Fn/A at failure, compression + [Pa]
  S tau = 0;         ///< bond shear stress |Fs|/A at failure [Pa]
  S size = 0;        ///< crack length 2 R_bar (2D) [m]
  bool on_joint = false;       ///< a bonded smooth joint broke
  bool tensile_side = false;   ///< shear break with sigma < 0 ("shear on the tensile side", MODEL.md §3.5)
};

template <Dimension D, Scalar S = double>
struct crack_log {
  std::vector<crack_event<D, S>> events;
  std::size_t size() const { return events.size(); }
  std::size_t count(failure_mode m) const {
    std::size_t n = 0;
    for (const auto& e : events) n += (e.mode == m);
    return n;
  }
  void clear() { events.clear(); }
};

}  // namespace hfdem
