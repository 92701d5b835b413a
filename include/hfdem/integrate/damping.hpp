// SPDX-License-Identifier: MIT
/// \file Damping policies (satisfy integrate::Damping): Cundall local non-viscous damping
/// (MODEL.md §1.2, default alpha = 0.7), global viscous (mass-proportional) damping, none.
#pragma once
#include <hfdem/core/error.hpp>

#include <string_view>

namespace hfdem::integrate {

/// MODEL.md §1.2: F <- F (1 - alpha sign(F v)), v the mid-step velocity (first-order form).
struct local_damping {
  static constexpr std::string_view name() noexcept { return "local_damping"; }  ///< recorded in checkpoints (model_tag)
  struct params {
    double alpha = 0.7;  ///< damping coefficient [-], in [0, 1)
    void validate() const { require_closed("alpha", alpha, 0, 1); }
  };
  template <class S>
  static S damp(const params& p, S f, S v, S) {
    const S fv = f * v;
    const S sgn = S(fv > 0) - S(fv < 0);  // 1, -1 or 0 without a data-dependent branch
    return f * (S(1) - S(p.alpha) * sgn);
  }
};

/// Global viscous damping F_d = -c m v (mass-proportional, rate dependent).
struct viscous_damping {
  static constexpr std::string_view name() noexcept { return "viscous_damping"; }  ///< recorded in checkpoints (model_tag)
  struct params {
    double coefficient = 0;  ///< c [1/s]
    void validate() const { require_non_negative("coefficient", coefficient); }
  };
  template <class S>
  static S damp(const params& p, S f, S v, S m) { return f - S(p.coefficient) * m * v; }
};

/// No damping (energy-conserving runs, impact tests).
struct no_damping {
  static constexpr std::string_view name() noexcept { return "no_damping"; }  ///< recorded in checkpoints (model_tag)
  struct params { void validate() const {} };
  template <class S>
  static S damp(const params&, S f, S, S) { return f; }
};

}  // namespace hfdem::integrate
