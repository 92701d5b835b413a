// SPDX-License-Identifier: MIT
/// \file Potyondy–Cundall parallel bond, the bond part only (MODEL.md §3; P&C 2004, PFC
/// `linearpbond`): elastic springs over a rectangular cross-section (2D) centred on the
/// contact, incremental force and moment, peripheral stresses, tensile strength and a
/// Coulomb shear strength c + sigma tan(phi) with the PFC 5 tensile cap; no compressive
/// failure. Satisfies contact::BondLaw (with a broken bond the law carries nothing).
#pragma once
#include <hfdem/contact/concepts.hpp>
#include <hfdem/core/error.hpp>
#include <hfdem/core/random.hpp>

#include <algorithm>
#include <cmath>
#include <string_view>

namespace hfdem::contact {

template <Dimension D = dim2, Scalar S = double>
struct parallel_bond {
  static constexpr std::string_view name() noexcept { return "parallel_bond"; }  ///< recorded in checkpoints (model_tag)
  struct params {
    S pb_emod = 0;     ///< bond modulus `pb_Ec` [Pa]
    S pb_kratio = 1;   ///< bond kn/ks `pb_krat` [-]
    S pb_ten = 0;      ///< tensile strength mean `pb_sn_mean` / `pb_ten` [Pa]
    S pb_ten_sd = 0;   ///< tensile strength standard deviation [Pa]
    S pb_coh = 0;      ///< cohesion mean `pb_coh` [Pa]
    S pb_coh_sd = 0;   ///< cohesion standard deviation [Pa]
    S pb_fa = 0;       ///< friction angle `pb_fa` / `pb_phi` [deg]
    S pb_mcf = 1;      ///< moment contribution factor beta `pb_mcf` [-], in [0, 1]
    S pb_rmul = 1;     ///< radius multiplier lambda `pb_rmul` [-]

    void validate() const {
      // pb_emod = 0 is allowed while no bond exists; install() requires a positive one.
      require_non_negative("pb_emod", pb_emod);
      require_positive("pb_kratio", pb_kratio);
      require_non_negative("pb_ten", pb_ten);
      require_non_negative("pb_ten_sd", pb_ten_sd);
      require_non_negative("pb_coh", pb_coh);
      require_non_negative("pb_coh_sd", pb_coh_sd);
      require_closed("pb_fa", pb_fa, 0, 90 - 1e-9);
      require_closed("pb_mcf", pb_mcf, 0, 1);
      require_positive("pb_rmul", pb_rmul);
    }
  };

  struct state {
    vec<D, S> fs = vec<D, S>::Zero();  ///< bond shear force on B [N]
    rot<D, S> moment = rot_zero<D, S>();  ///< bond moment on B [N m]
    S fn = 0;           ///< bond normal force, compression + [N]
    S ten = 0;          ///< this bond's tensile strength [Pa]
    S coh = 0;          ///< this bond's cohesion [Pa]
    S tan_fa = 0;       ///< tan of the friction angle, cached at installation [-]
    /// Normal and shear stiffness per unit area kn_bar, ks_bar [Pa/m], fixed at installation
    /// (as PFC's per-contact pb_kn, pb_ks): a later pb_emod / pb_kratio acts on new bonds only.
    S kn = 0, ks = 0;
    bool bonded = false;
    failure_mode broke = failure_mode::none;
  };

  /// Bond geometry (MODEL.md §3.1): radius, area, second moment, polar moment (3D).
  struct geometry { S radius, area, inertia, polar; };
  static geometry bond_geometry(const params& p, const contact_kinematics<D, S>& k) {
    const S r = p.pb_rmul * (k.wall ? k.radius_b : std::min(k.radius_a, k.radius_b));
    if constexpr (std::is_same_v<D, dim2>) {
      return {r, S(2) * r * k.thickness, S(2) / S(3) * r * r * r * k.thickness, S(0)};
    } else {
      const S r2 = r * r;
      return {r, S(hfdem::pi) * r2, S(hfdem::pi) * r2 * r2 / S(4), S(hfdem::pi) * r2 * r2 / S(2)};
    }
  }
  /// Bond stiffness per unit area kn_bar = E_bar/(R_A + R_B) (MODEL.md §3.1) [Pa/m].
  static S bond_kn(const params& p, const contact_kinematics<D, S>& k) {
    return p.pb_emod / (k.wall ? k.radius_b : k.radius_a + k.radius_b);
  }

  /// Create a stress-free bond (MODEL.md §3.2), strengths drawn from truncated Gaussians.
  static void install(const params& p, state& s, const contact_kinematics<D, S>& k, rng& g) {
    require_positive("pb_emod", p.pb_emod);
    s = state{};
    s.bonded = true;
    s.kn = bond_kn(p, k);
    s.ks = s.kn / p.pb_kratio;
    s.ten = p.pb_ten_sd > 0 ? std::max(S(0), p.pb_ten + p.pb_ten_sd * S(standard_normal(g))) : p.pb_ten;
    s.coh = p.pb_coh_sd > 0 ? std::max(S(0), p.pb_coh + p.pb_coh_sd * S(standard_normal(g))) : p.pb_coh;
    s.tan_fa = std::tan(p.pb_fa * S(hfdem::pi) / S(180));
  }
  static bool intact(const state& s) { return s.bonded; }
  static failure_mode failure(const state& s) { return s.broke; }
  static bool keep_alive(const state& s) { return s.bonded; }

  static contact_stiffness<S> stiffness(const params& p, const state& s, const contact_kinematics<D, S>& k) {
    if (!s.bonded) return {};
    const auto geo = bond_geometry(p, k);
    return {s.kn * geo.area, s.ks * geo.area, s.kn * geo.inertia};
  }

  /// MODEL.md §3.3–3.5: increments, then tensile check, then shear check. Report = false
  /// skips the reporting-only magnitude `fs` (linear_parallel_bond recomputes its own).
  template <bool Report = true>
  static contact_force<D, S> compute(const params& p, state& s, const contact_kinematics<D, S>& k) {
    contact_force<D, S> out;
    s.broke = failure_mode::none;
    if (!s.bonded) return out;
    const auto geo = bond_geometry(p, k);
    const S kn = s.kn, ks = s.ks;  // fixed at installation: two divisions fewer per cycle
    rotate_into_plane<D, S>(s.fs, k.normal);
    s.fn -= kn * geo.area * k.dnormal;  // opening lowers the compressive force (§3.3)
    s.fs -= ks * geo.area * k.dshear;
    S bend_mag, twist_mag = 0;
    (void)twist_mag;
    if constexpr (std::is_same_v<D, dim2>) {
      s.moment -= kn * geo.inertia * k.dtheta;
      bend_mag = std::abs(s.moment);
    } else {
      // 3D: bending about axes in the contact plane, twisting about the normal.
      const vec<D, S> dtw = k.dtheta.dot(k.normal) * k.normal;
      const vec<D, S> dbe = k.dtheta - dtw;
      s.moment -= kn * geo.inertia * dbe + ks * geo.polar * dtw;
      const S mt = s.moment.dot(k.normal);
      twist_mag = std::abs(mt);
      bend_mag = (s.moment - mt * k.normal).norm();
    }
    const S tan_fa = s.tan_fa;
    if constexpr (std::is_same_v<D, dim2>) {
      // The checks below in force units, without a division or square root (the cycle's cost
      // is in the divider): sigma_t >= ten times I, and tau >= tau_c times A, with A = 2 r t,
      // I = 2/3 r^3 t, I/A = r^2/3. Same outcome but at a tie within rounding.
      const S r = geo.radius;
      const S sigma_t_i = -s.fn * (r * r * S(1.0 / 3.0)) + p.pb_mcf * bend_mag * r;  // sigma_t I
      // Coulomb shear strength with the tension used in it capped at the tensile strength (§3.5).
      const S tau_c_a = -s.fn > s.ten * geo.area ? (s.coh - s.ten * tan_fa) * geo.area
                                                 : s.coh * geo.area + s.fn * tan_fa;  // tau_c A
      if (sigma_t_i >= s.ten * geo.inertia) s.broke = failure_mode::tension;
      else if (tau_c_a <= 0 || s.fs.squaredNorm() >= tau_c_a * tau_c_a) s.broke = failure_mode::shear;
    } else {
      const S sigma = s.fn / geo.area;
      const S sigma_t = -sigma + p.pb_mcf * bend_mag * geo.radius / geo.inertia;
      const S tau = s.fs.norm() / geo.area + p.pb_mcf * twist_mag * geo.radius / geo.polar;
      // Coulomb shear strength with the tension used in it capped at the tensile strength (§3.5).
      const S tau_c = -sigma > s.ten ? s.coh - s.ten * tan_fa : s.coh + sigma * tan_fa;
      if (sigma_t >= s.ten) s.broke = failure_mode::tension;
      else if (tau >= tau_c) s.broke = failure_mode::shear;
    }
    out.fn_bond = s.fn;
    if (s.broke != failure_mode::none) {
      // The bond is removed: it carries nothing from this step on (§3.5). Its forces stay in
      // the state (not applied) so the crack log can record them.
      out.failure = s.broke;
      s.bonded = false;
      return out;
    }
    out.fn = s.fn;
    if constexpr (Report) out.fs = s.fs.norm();
    out.force = s.fn * k.normal + s.fs;
    out.couple = s.moment;
    return out;
  }

  /// The bond's forces and stresses (at failure, before clear_broken) for the crack log.
  static bond_report<S> report(const params& p, const state& s, const contact_kinematics<D, S>& k) {
    const auto geo = bond_geometry(p, k);
    S m;
    if constexpr (std::is_same_v<D, dim2>) m = std::abs(s.moment);
    else m = s.moment.norm();
    return {s.fn, s.fs.norm(), m, s.fn / geo.area, s.fs.norm() / geo.area, S(2) * geo.radius};
  }

  /// Drop the forces a broken bond kept for the crack log.
  static void clear_broken(state& s) {
    s.fn = 0;
    s.fs.setZero();
    s.moment = rot_zero<D, S>();
  }
};

}  // namespace hfdem::contact
