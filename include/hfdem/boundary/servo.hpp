// SPDX-License-Identifier: MIT
/// \file Servo control of a wall's stress (MODEL.md §5, Potyondy & Cundall 2004): each step
/// v_w = G (sigma_req - sigma_w) along the inward direction, G = alpha L t / (kn_w N_c dt),
/// with the speed capped. Stresses compression positive.
#pragma once
#include <hfdem/boundary/wall.hpp>
#include <hfdem/core/error.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>

namespace hfdem::boundary {

template <Dimension D, Scalar S = double>
struct servo {
  struct params {
    S target_stress = 0;      ///< sigma_req, compression + [Pa]
    S alpha = 0.5;            ///< relaxation factor alpha_s [-], in (0, 1] (MODEL.md §5)
    S max_velocity = 1.0;     ///< speed cap [m/s] (density-scaled runs: m per step when dt = 1)
    void validate() const {
      require_finite("target_stress", target_stress);
      require_open("alpha", alpha, 0, 1.0 + 1e-12);
      require_positive("max_velocity", max_velocity);
    }
  };
  params p{};
  std::size_t wall_index = 0;   ///< the controlled wall
  vec<D, S> inward = vec<D, S>::UnitX();  ///< unit direction that loads the specimen
  /// Loaded length L_w: distance along this wall between the lines of two other walls (a box),
  /// or the wall's own length when either index is npos.
  std::size_t bound_a = npos, bound_b = npos;
  S kn_wall = 0;                ///< stiffness of one disc–wall contact [N/m] (set by the simulation)
  bool active = true;
  S stress = 0;                 ///< last measured wall stress [Pa]

  static constexpr std::size_t npos = std::numeric_limits<std::size_t>::max();

  template <class Walls>
  S loaded_length(const Walls& walls) const {
    const auto& w = walls[wall_index];
    if constexpr (std::is_same_v<D, dim2>) {
      if (bound_a == npos || bound_b == npos) return w.length();
      return std::abs((walls[bound_b].p0 - walls[bound_a].p0).dot(w.direction()));
    } else {
      return S(1);  // 3D: stress per unit area is the caller's business (area set via thickness)
    }
  }

  /// New wall velocity for this step (MODEL.md §5).
  template <class Walls>
  vec<D, S> velocity(const Walls& walls, S thickness, S dt) {
    const auto& w = walls[wall_index];
    const S area = loaded_length(walls) * thickness;
    stress = area > 0 ? w.normal_force / area : S(0);
    if (!active) return vec<D, S>::Zero();
    const S error = p.target_stress - stress;
    if (!(kn_wall > 0) || !(dt > 0)) {
      // Stiffness not known yet (the wall has not touched the specimen): approach (or retreat)
      // at the capped speed; any gain would exceed the cap with no contact anyway.
      const S v = error > 0 ? p.max_velocity : (error < 0 ? -p.max_velocity : S(0));
      return v * inward;
    }
    const S nc = std::max(1, w.contacts);
    const S gain = p.alpha * area / (kn_wall * nc * dt);
    const S v = std::clamp(gain * error, -p.max_velocity, p.max_velocity);
    return v * inward;
  }
};

}  // namespace hfdem::boundary
