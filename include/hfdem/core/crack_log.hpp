// SPDX-License-Identifier: MIT
/// \file The crack log: one record per bond (or bonded smooth joint) breakage, with time,
/// place, mode, the bond's forces at failure and the two particles (MODEL.md §9), and the three
/// crack modes reported (MODEL.md §3.5, §9): tensile, shear under compression, shear on the
/// tensile side of the envelope.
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

/// The mode a crack is reported with (MODEL.md §9 "Mode", §3.5 note): the criterion that fired,
/// and for a shear break whether the bond was in tension (sigma < 0) when it broke. With the
/// PFC 5 envelope a bond pulled past c / tan(phi) (below its tensile strength) breaks "in shear"
/// at little or no shear stress: a tension-driven break that the criterion alone would call
/// shear. The numbers are the `mode` column of cracks.csv and the VTK crack layer.
enum class crack_mode : std::uint8_t {
  tensile = 0,             ///< the tensile criterion fired
  shear = 1,               ///< the shear criterion fired with the bond in compression (sigma >= 0)
  shear_tensile_side = 2   ///< the shear criterion fired with the bond in tension (sigma < 0)
};

/// The reported mode of one crack (crack_mode).
template <Dimension D, Scalar S>
crack_mode mode_of(const crack_event<D, S>& e) {
  if (e.mode == failure_mode::tension) return crack_mode::tensile;
  return e.tensile_side ? crack_mode::shear_tensile_side : crack_mode::shear;
}

/// Cracks per reported mode (crack_mode); tensile + shear + shear_tensile_side = all.
struct crack_mode_counts {
  std::size_t tensile = 0, shear = 0, shear_tensile_side = 0;
  std::size_t total() const { return tensile + shear + shear_tensile_side; }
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
  /// Cracks per reported mode (crack_mode), of the events [from, size()).
  crack_mode_counts count_modes(std::size_t from = 0) const {
    crack_mode_counts c;
    for (std::size_t k = from; k < events.size(); ++k) {
      switch (mode_of(events[k])) {
        case crack_mode::tensile: ++c.tensile; break;
        case crack_mode::shear: ++c.shear; break;
        case crack_mode::shear_tensile_side: ++c.shear_tensile_side; break;
      }
    }
    return c;
  }
  void clear() { events.clear(); }
};

}  // namespace hfdem
