// SPDX-License-Identifier: MIT
/// \file Timestep policies (satisfy integrate::TimestepPolicy): the critical-step estimate
/// with a safety factor (MODEL.md §1.4), a fixed step, and density scaling for quasi-static
/// runs (MODEL.md §1.5).
#pragma once
#include <hfdem/core/error.hpp>
#include <hfdem/core/particle_store.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <span>
#include <string_view>
#include <type_traits>

namespace hfdem::integrate {

namespace detail {
/// min over free degrees of freedom of sqrt(m/K_tr), sqrt(I/K_rot) (MODEL.md §1.4, PFC form).
/// A particle whose translations (rotation) are all fixed does not limit the translational
/// (rotational) step; in 2D "all translations" is x and y (fix_z does not exist there).
template <Dimension D, Scalar S>
S min_critical_dt(const particle_store<D, S>& ps, std::span<const S> ktr, std::span<const S> krot) {
  constexpr std::uint8_t translations =
      std::is_same_v<D, dim2> ? std::uint8_t(fix_x | fix_y) : std::uint8_t(fix_x | fix_y | fix_z);
  S best = std::numeric_limits<S>::infinity();
  for (std::size_t i = 0; i < ps.size(); ++i) {
    const bool moves = (ps.fixity[i] & translations) != translations;
    const bool turns = (ps.fixity[i] & fix_rotation) == 0;
    if (moves && ktr[i] > 0) best = std::min(best, std::sqrt(ps.inertial_mass[i] / ktr[i]));
    if (turns && krot[i] > 0) best = std::min(best, std::sqrt(ps.inertial_moment[i] / krot[i]));
  }
  return best;
}
}  // namespace detail

/// dt = safety * min_i dt_crit,i, re-estimated every `interval` steps.
struct critical_timestep {
  static constexpr std::string_view name() noexcept { return "critical_timestep"; }  ///< recorded in checkpoints (model_tag)
  struct params {
    double safety = 0.8;          ///< safety factor f_s [-], in (0, 1] (MODEL.md §1.4)
    std::uint64_t interval = 50;  ///< steps between estimates
    double fallback = 1e-6;       ///< step used while no particle has a contact [s]
    void validate() const {
      require_open("safety", safety, 0, 1.0 + 1e-12);
      if (interval == 0) throw_invalid("interval", 0, "[1, inf)");
      require_positive("fallback", fallback);
    }
  };
  static constexpr bool needs_stiffness = true;
  template <Dimension D, Scalar S>
  static S update(const params& p, particle_store<D, S>& ps, std::span<const S> ktr, std::span<const S> krot) {
    const S c = detail::min_critical_dt(ps, ktr, krot);
    return std::isfinite(c) ? S(p.safety) * c : S(p.fallback);
  }
};

/// A step chosen by the user.
struct fixed_timestep {
  static constexpr std::string_view name() noexcept { return "fixed_timestep"; }  ///< recorded in checkpoints (model_tag)
  struct params {
    double dt = 1e-7;             ///< [s]
    std::uint64_t interval = 1000000;
    void validate() const { require_positive("dt", dt); }
  };
  static constexpr bool needs_stiffness = false;
  template <Dimension D, Scalar S>
  static S update(const params& p, particle_store<D, S>&, std::span<const S>, std::span<const S>) {
    return S(p.dt);
  }
};

/// Density scaling (MODEL.md §1.5): every particle's inertial mass and moment are set so that its
/// critical step equals dt/safety; time then has no physical meaning (quasi-static runs only).
struct density_scaling {
  static constexpr std::string_view name() noexcept { return "density_scaling"; }  ///< recorded in checkpoints (model_tag)
  struct params {
    double dt = 1.0;              ///< the step every particle is scaled to [s]
    double safety = 0.8;          ///< [-]
    std::uint64_t interval = 50;
    void validate() const {
      require_positive("dt", dt);
      require_open("safety", safety, 0, 1.0 + 1e-12);
      if (interval == 0) throw_invalid("interval", 0, "[1, inf)");
    }
  };
  static constexpr bool needs_stiffness = true;
  /// Inertial masses depend on the contacts: the simulation re-estimates as soon as a particle
  /// that kept its true mass (no loaded contact anywhere at the last estimate) is loaded.
  static constexpr bool scales_mass = true;
  template <Dimension D, Scalar S>
  static S update(const params& p, particle_store<D, S>& ps, std::span<const S> ktr, std::span<const S> krot) {
    const S scale = S(p.dt / p.safety) * S(p.dt / p.safety);
    // A contact-free particle gets the largest stiffness of the others, so it is stable when it
    // meets one (and never lighter than its true mass).
    S kt_max = 0, kr_max = 0;
    for (std::size_t i = 0; i < ps.size(); ++i) {
      kt_max = std::max(kt_max, ktr[i]);
      kr_max = std::max(kr_max, krot[i]);
    }
    for (std::size_t i = 0; i < ps.size(); ++i) {
      // m* = K (dt/f_s)^2, so sqrt(m*/K) * f_s = dt (MODEL.md §1.5).
      const S kt = ktr[i] > 0 ? ktr[i] : kt_max;
      const S kr = krot[i] > 0 ? krot[i] : kr_max;
      if (kt > 0) ps.inertial_mass[i] = std::max(kt * scale, ps.mass[i]);
      if (kr > 0) ps.inertial_moment[i] = std::max(kr * scale, ps.inertia[i]);
    }
    return S(p.dt);
  }
};

}  // namespace hfdem::integrate
