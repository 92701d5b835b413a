// SPDX-License-Identifier: MIT
/// \file PFC "linear" contact law (MODEL.md §2): no-tension normal spring, incremental shear
/// spring with a Coulomb limit, optional normal/shear dashpots (MODEL.md §1.3). Satisfies
/// contact::ContactLaw. Stiffness from the particle modulus E_c (`ba_Ec`) and the kn/ks ratio
/// (`ba_krat`) by the PFC 4.0 ball-series rule (default, MODEL.md §2.2a) or the PFC 5
/// deformability rule (§2.2b), or given directly. Optional rolling resistance (PFC "rrlinear",
/// docs/rolling_resistance.md): a bending moment with rolling stiffness k_r = k_s R_bar^2 and
/// the limit |M_r| <= rr_fric R_bar F_n; rr_fric = 0 (the default) is the plain linear law.
#pragma once
#include <hfdem/contact/concepts.hpp>
#include <hfdem/core/error.hpp>

#include <algorithm>
#include <cmath>
#include <string_view>

namespace hfdem::contact {

/// How contact stiffness follows from the moduli (MODEL.md §2.2).
enum class stiffness_rule {
  ball_series,    ///< PFC 4.0: ball kn = 2 t E_c, two balls in series -> kn = t E_c (2D)
  deformability,  ///< PFC 5+: kn = A E*/L, A = 2 r_min t, L = R_A + R_B (2D)
  direct          ///< kn, ks given in N/m
};

namespace detail {
/// Normal stiffness [N/m] of the linear springs for the given radii (MODEL.md §2.2).
/// Inlined: called once per contact, and out of line the kinematics are passed through memory.
template <Dimension D, Scalar S>
[[gnu::always_inline]] inline S linear_kn(stiffness_rule rule, S emod, S kn_direct, const contact_kinematics<D, S>& k) {
  constexpr bool two_d = std::is_same_v<D, dim2>;
  switch (rule) {
    case stiffness_rule::direct: return kn_direct;
    case stiffness_rule::ball_series: {
      // 2D: ball stiffness 2 t E_c; 3D: 4 R E_c (PFC3D convention); wall assumed as stiff as the ball.
      auto ball = [&](S r) { return two_d ? S(2) * k.thickness * emod : S(4) * r * emod; };
      const S kb = ball(k.radius_b);
      const S ka = k.wall ? kb : ball(k.radius_a);
      return ka * kb / (ka + kb);
    }
    case stiffness_rule::deformability: {
      const S rmin = k.wall ? k.radius_b : std::min(k.radius_a, k.radius_b);
      const S len = k.wall ? k.radius_b : k.radius_a + k.radius_b;
      const S area = two_d ? S(2) * rmin * k.thickness : S(hfdem::pi) * rmin * rmin;
      return area * emod / len;
    }
  }
  return kn_direct;
}
}  // namespace detail

template <Dimension D = dim2, Scalar S = double>
struct linear {
  static constexpr std::string_view name() noexcept { return "linear"; }  ///< recorded in checkpoints (model_tag)
  struct params {
    S emod = 0;        ///< E_c, particle contact modulus `ba_Ec` [Pa] (rules ball_series, deformability)
    S kratio = 1;      ///< kn/ks `ba_krat` [-]
    S fric = 0;        ///< Coulomb friction coefficient `fric` [-]
    S kn = 0;          ///< normal stiffness, rule direct [N/m]
    S ks = 0;          ///< shear stiffness, rule direct [N/m]
    S dp_nratio = 0;   ///< normal critical-damping ratio beta_n [-] (MODEL.md §1.3)
    S dp_sratio = 0;   ///< shear critical-damping ratio beta_s [-]
    S rr_fric = 0;     ///< rolling-resistance coefficient mu_r `rr_fric` [-] (0: no rolling resistance)
    stiffness_rule rule = stiffness_rule::ball_series;

    void validate() const {
      if (rule == stiffness_rule::direct) {
        require_positive("kn", kn);
        require_positive("ks", ks);
      } else {
        require_positive("emod", emod);
        require_positive("kratio", kratio);
      }
      require_non_negative("fric", fric);
      require_closed("dp_nratio", dp_nratio, 0, 1);
      require_closed("dp_sratio", dp_sratio, 0, 1);
      require_closed("rr_fric", rr_fric, 0, 10);
    }
  };

  struct state {
    vec<D, S> fs = vec<D, S>::Zero();  ///< elastic shear force on B [N]
    rot<D, S> mr = rot_zero<D, S>();   ///< rolling-resistance moment on B [N m] (rr_fric > 0)
    bool slip = false;
  };

  /// True when compute() reads contact_kinematics::mass (the dashpots, MODEL.md §1.3).
  static bool uses_mass(const params& p) { return p.dp_nratio > 0 || p.dp_sratio > 0; }

  /// Effective radius R_bar = R_A R_B / (R_A + R_B) of the rolling law (wall: R_B).
  static S rolling_radius(const contact_kinematics<D, S>& k) {
    return k.wall ? k.radius_b : k.radius_a * k.radius_b / (k.radius_a + k.radius_b);
  }

  /// The springs' stiffness for these radii, loaded or not: {kn, ks} [N/m] (MODEL.md §2.2).
  static contact_stiffness<S> springs(const params& p, const contact_kinematics<D, S>& k) {
    const S kn = detail::linear_kn<D, S>(p.rule, p.emod, p.kn, k);
    return {kn, p.rule == stiffness_rule::direct ? p.ks : kn / p.kratio, S(0)};
  }

  /// Stiffness of a loaded (overlapping) contact; a candidate pair with a gap contributes nothing,
  /// so the timestep does not depend on the neighbour list's skin.
  static contact_stiffness<S> stiffness(const params& p, const state&, const contact_kinematics<D, S>& k) {
    if (k.overlap <= 0) return {};
    const S kn = detail::linear_kn<D, S>(p.rule, p.emod, p.kn, k);
    const S ks = p.rule == stiffness_rule::direct ? p.ks : kn / p.kratio;
    // Dashpots shorten the stable step: divide by (sqrt(1+b^2)-b)^2 (MODEL.md §1.3).
    auto corr = [](S b) { const S c = std::sqrt(S(1) + b * b) - b; return S(1) / (c * c); };
    const S rb = rolling_radius(k);
    return {kn * corr(p.dp_nratio), ks * corr(p.dp_sratio), p.rr_fric > 0 ? ks * rb * rb : S(0)};
  }

  /// MODEL.md §2.1: Fn = kn U (U > 0), Fs* = Fs - ks dus, |Fs| <= fric Fn. Report = false
  /// skips the reporting-only magnitude `fs` (left 0; the simulation's cycle never reads it);
  /// force, fn and the state are the same either way.
  /// True when the pair is apart (overlap <= 0): compute() would return a zero force and
  /// couple and leave the state as this leaves it, so the caller may skip the relative motion.
  /// False otherwise (state untouched).
  static bool idle(state& s, S overlap) {
    if (!(overlap <= 0)) return false;
    s.fs.setZero();
    s.mr = rot_zero<D, S>();
    s.slip = false;
    return true;
  }

  /// Inlined into the simulation's contact loop: the kinematics then stay in registers and the
  /// fields this law never reads (dcentre, dtheta, mass without dashpots) are not computed.
  template <bool Report = true>
  [[gnu::always_inline]] static inline contact_force<D, S> compute(const params& p, state& s,
                                                                   const contact_kinematics<D, S>& k) {
    contact_force<D, S> out;
    if (k.overlap <= 0) {  // separated: the linear part carries nothing and forgets its shear
      s.fs.setZero();
      s.mr = rot_zero<D, S>();
      s.slip = false;
      return out;
    }
    const S kn = detail::linear_kn<D, S>(p.rule, p.emod, p.kn, k);
    const S ks = p.rule == stiffness_rule::direct ? p.ks : kn / p.kratio;
    const S fn_el = kn * k.overlap;
    rotate_into_plane<D, S>(s.fs, k.normal);
    s.fs -= ks * k.dshear;
    const S limit = p.fric * fn_el;
    // |Fs| > limit decided on the squares (limit >= 0); the sqrt and the division only for a
    // sliding contact (mag2 > limit^2 >= 0, so mag > 0 there).
    const S mag2 = s.fs.squaredNorm();
    s.slip = mag2 > limit * limit;
    if (s.slip) s.fs *= limit / std::sqrt(mag2);
    S fn_d = 0;
    vec<D, S> fs_d = vec<D, S>::Zero();
    if (p.dp_nratio > 0 && k.dt > 0) {
      // MODEL.md §1.3: dashpot opposing the normal velocity; never pulls (full normal mode).
      fn_d = -S(2) * p.dp_nratio * std::sqrt(k.mass * kn) * k.dnormal / k.dt;
      fn_d = std::max(fn_d, -fn_el);
    }
    if (p.dp_sratio > 0 && k.dt > 0 && !s.slip)
      fs_d = -S(2) * p.dp_sratio * std::sqrt(k.mass * ks) * k.dshear / k.dt;
    out.fn_linear = fn_el;
    out.fn_damping = fn_d;
    out.fn = fn_el + fn_d;
    const vec<D, S> fs_tot = s.fs + fs_d;
    if constexpr (Report) out.fs = fs_tot.norm();
    out.force = out.fn * k.normal + fs_tot;
    out.slipping = s.slip;
    if (p.rr_fric > 0) out.couple = rolling_moment(p.rr_fric, ks, s, k, fn_el);
    return out;
  }

  /// PFC rrlinear: M_r -= k_r dtheta_b with k_r = k_s R_bar^2, then |M_r| <= rr_fric R_bar F_n
  /// (linear part of F_n). 3D: bending only (the twist about the normal is free) and M_r kept
  /// in the contact plane. Returns the couple on B.
  static rot<D, S> rolling_moment(S rr_fric, S ks, state& s, const contact_kinematics<D, S>& k, S fn_el) {
    const S rb = rolling_radius(k);
    rot<D, S> dth = k.dtheta;
    if constexpr (std::is_same_v<D, dim3>) {
      dth -= dth.dot(k.normal) * k.normal;
      rotate_into_plane<D, S>(s.mr, k.normal);
    }
    s.mr -= ks * rb * rb * dth;
    const S limit = rr_fric * rb * fn_el;
    S mag;
    if constexpr (std::is_same_v<D, dim3>) mag = s.mr.norm();
    else mag = std::abs(s.mr);
    if (mag > limit) s.mr *= (mag > 0 ? limit / mag : S(0));
    return s.mr;
  }
};

}  // namespace hfdem::contact
