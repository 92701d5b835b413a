// SPDX-License-Identifier: MIT
/// \file Smooth-joint law (MODEL.md §4; Mas Ivars et al. 2011; PFC `smoothjoint`): a planar
/// interface whose normal is fixed by the joint, not by the line of centres. Absolute normal
/// law from the accumulated opening, incremental shear along the joint plane, optional bond
/// (tensile strength and Coulomb cohesion), friction with dilation, slip record. Forces act
/// through the particle centres (no torque, MODEL.md §4.2 default). Satisfies JointLaw.
#pragma once
#include <hfdem/contact/concepts.hpp>
#include <hfdem/core/error.hpp>

#include <algorithm>
#include <cmath>
#include <string_view>

namespace hfdem::contact {

template <Dimension D = dim2, Scalar S = double>
struct smooth_joint {
  static constexpr std::string_view name() noexcept { return "smooth_joint"; }  ///< recorded in checkpoints (model_tag)
  struct params {
    vec<D, S> joint_normal = vec<D, S>::UnitY();  ///< unit normal n_j, fixed in the global frame
    S sj_kn = 0;        ///< normal stiffness per unit area [Pa/m]
    S sj_ks = 0;        ///< shear stiffness per unit area [Pa/m]
    S sj_ten = 0;       ///< tensile strength of a bonded joint [Pa]
    S sj_coh = 0;       ///< cohesion of a bonded joint [Pa]
    S sj_fa = 0;        ///< friction angle of the bonded-joint strength envelope [deg]
    S sj_fric = 0;      ///< friction coefficient of the unbonded joint [-]
    S sj_da = 0;        ///< dilation angle psi [deg]
    S sj_rmul = 1;      ///< radius multiplier (joint radius = sj_rmul min(R_A, R_B)) [-]
    bool sj_bonded = false;    ///< install as bonded
    bool include_spin = false; ///< relative displacement at the contact point incl. spin (MODEL.md §4.2 [U])

    void validate() const {
      for (int i = 0; i < D::value; ++i) require_finite("joint_normal", joint_normal[i]);
      if (std::abs(joint_normal.norm() - S(1)) > S(1e-9))
        throw_invalid("joint_normal (norm)", joint_normal.norm(), "[1, 1] (a unit vector)");
      require_positive("sj_kn", sj_kn);
      require_positive("sj_ks", sj_ks);
      require_non_negative("sj_ten", sj_ten);
      require_non_negative("sj_coh", sj_coh);
      require_closed("sj_fa", sj_fa, 0, 90 - 1e-9);
      require_non_negative("sj_fric", sj_fric);
      require_closed("sj_da", sj_da, 0, 90 - 1e-9);
      require_positive("sj_rmul", sj_rmul);
    }
  };

  struct state {
    vec<D, S> fs = vec<D, S>::Zero();  ///< shear force on the surface-2 particle, in the joint plane [N]
    S fn0 = 0;          ///< normal force carried over at installation, compression + [N]
    S un = 0;           ///< accumulated opening along n_j since installation [m]
    S ud = 0;           ///< accumulated dilation offset [m]
    S fn = 0;           ///< current normal force, compression + [N]
    S slip_total = 0;   ///< accumulated irreversible slip [m]
    signed char side = 1;      ///< +1 when B is the surface-2 particle (n_j points from A's side to B's)
    S fn_failure = 0;   ///< normal force when the bond broke, compression + [N] (crack log)
    S fs_failure = 0;   ///< trial shear force magnitude when the bond broke [N] (crack log)
    bool bonded = false;
    bool slip = false;         ///< Coulomb limit reached in the last step
    failure_mode broke = failure_mode::none;
  };

  static S area(const params& p, const contact_kinematics<D, S>& k) {
    const S r = p.sj_rmul * std::min(k.radius_a, k.radius_b);
    if constexpr (std::is_same_v<D, dim2>) return S(2) * r * k.thickness;
    else return S(hfdem::pi) * r * r;
  }

  /// Install on a contact: side from the centre line, normal force carried over from the force
  /// the contact had on B (MODEL.md §4.3 step 3), shear starting from zero.
  static void install(const params& p, state& s, const contact_kinematics<D, S>& k,
                      const vec<D, S>& force_on_b) {
    s = state{};
    s.side = k.normal.dot(p.joint_normal) >= 0 ? 1 : -1;
    s.fn0 = std::max(S(0), S(s.side) * force_on_b.dot(p.joint_normal));
    s.fn = s.fn0;
    s.bonded = p.sj_bonded;
  }
  /// Install on a pair that comes within reach across the joint plane after the joint was
  /// installed (simulation::register_joint_segment): dormant (side 0), unbonded (the filling's
  /// bond exists only where discs touched at installation, as parallel bonds do), carrying
  /// nothing and adding no stiffness until its discs first touch. compute() then activates it at
  /// that configuration, from the geometry of that step alone: side from the line of centres,
  /// u_n = 0, and the stress-free opening u_d = overlap / |n . n_j| (the overlap measured along
  /// n_j, first order), so F_n = k_n A u_d of MODEL.md §4.2 step 1. A state that depends on the
  /// step it was installed in would make a restarted run (which rebuilds the pair list at once)
  /// differ from an uninterrupted one.
  /// While dormant, u_n - u_d is the current surface gap along n_j, g / |n . n_j| (what a
  /// reader of the joint opening, e.g. a flow pipe, sees), set from each step's geometry.
  static void install_formed(const params& p, state& s, const contact_kinematics<D, S>& k) {
    s = state{};
    s.side = 0;
    s.ud = -k.gap() / std::max(std::abs(k.normal.dot(p.joint_normal)), S(1e-6));
  }
  /// True while a joint installed by install_formed waits for its discs to touch.
  static bool dormant(const state& s) { return s.side == 0; }
  /// The bonded joint's forces when it broke (crack log, MODEL.md §9); the current forces when
  /// it has not broken.
  static bond_report<S> report(const params& p, const state& s, const contact_kinematics<D, S>& k) {
    const S a = area(p, k);
    const bool broken = s.broke != failure_mode::none || (!s.bonded && p.sj_bonded);
    const S fn = broken ? s.fn_failure : s.fn;
    const S fs = broken ? s.fs_failure : s.fs.norm();
    return {fn, fs, S(0), fn / a, fs / a, a / k.thickness};
  }
  static bool intact(const state& s) { return s.bonded; }
  static failure_mode failure(const state& s) { return s.broke; }
  static bool keep_alive(const state&) { return true; }  // small-strain mode: never deleted (§4.1)

  static contact_stiffness<S> stiffness(const params& p, const state& s, const contact_kinematics<D, S>& k) {
    if (dormant(s)) return {};  // a candidate pair, like an unloaded linear contact
    const S a = area(p, k);
    return {p.sj_kn * a, p.sj_ks * a, S(0)};
  }

  /// MODEL.md §4.2 steps 1–4.
  static contact_force<D, S> compute(const params& p, state& s, const contact_kinematics<D, S>& k) {
    contact_force<D, S> out;
    out.torque_free = true;
    s.broke = failure_mode::none;
    const vec<D, S>& nj = p.joint_normal;
    bool activated = false;
    if (dormant(s)) {  // install_formed: apart -> nothing; first touch -> installed here
      const S cosine = k.normal.dot(nj);
      s.ud = k.overlap / std::max(std::abs(cosine), S(1e-6));
      if (k.overlap < 0) {
        s.fn = 0;
        s.slip = false;
        return out;
      }
      s.side = cosine >= 0 ? 1 : -1;
      activated = true;
    }
    const S a = area(p, k);
    const S kn = p.sj_kn * a, ks = p.sj_ks * a;
    // Displacement of surface 2 relative to surface 1 (none in the step that activates a
    // formed joint: its u_n counts from this configuration).
    const vec<D, S> rel = k.dnormal * k.normal + k.dshear;
    const vec<D, S> du = activated ? vec<D, S>(vec<D, S>::Zero())
                                   : vec<D, S>(S(s.side) * (p.include_spin ? rel : k.dcentre));
    const S dun = du.dot(nj);
    const vec<D, S> dus = du - dun * nj;
    s.un += dun;
    S fn = s.fn0 - kn * (s.un - s.ud);                  // step 1, absolute normal law
    vec<D, S> trial = s.fs - ks * dus;
    if (s.bonded) {                                     // step 2
      const S tan_fa = std::tan(p.sj_fa * S(hfdem::pi) / S(180));
      if (fn <= -p.sj_ten * a) {
        s.bonded = false;
        s.broke = failure_mode::tension;
      } else if (trial.norm() >= (p.sj_coh + fn / a * tan_fa) * a) {
        s.bonded = false;
        s.broke = failure_mode::shear;
      }
      if (s.broke != failure_mode::none) {  // keep the forces at failure for the crack log
        s.fn_failure = fn;
        s.fs_failure = trial.norm();
      }
      out.failure = s.broke;
    }
    s.slip = false;
    if (!s.bonded) {                                    // step 3
      if (fn <= 0) {
        fn = 0;
        trial.setZero();
      } else {
        const S limit = p.sj_fric * fn;
        const S mag = trial.norm();
        if (mag > limit) {
          s.slip = true;
          const S excess = mag - limit;
          s.slip_total += excess / ks;
          // Dilation: the stress-free opening grows by slip tan(psi) (MODEL.md §4.2 step 3).
          const S tan_da = std::tan(p.sj_da * S(hfdem::pi) / S(180));
          s.ud += excess / ks * tan_da;
          fn += kn / ks * excess * tan_da;
          trial *= limit / mag;
        }
      }
    }
    s.fn = fn;
    s.fs = trial;
    out.fn = fn;
    out.fn_linear = fn;
    out.fs = trial.norm();
    out.slipping = s.slip;
    out.force = S(s.side) * (fn * nj + trial);  // step 4: force on B
    return out;
  }
};

}  // namespace hfdem::contact
