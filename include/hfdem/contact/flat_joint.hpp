// SPDX-License-Identifier: MIT
/// \file Potyondy's flat joint (Potyondy 2012, ARMA 12-501; PFC `flatjoint`, Itasca PFC 6–9
/// "Flat-Joint Model" pages), 2D: the bonded contact is a straight interface of length 2 R_bar
/// (R_bar = fj_rmul min(R_A, R_B)) through the contact point, normal to the line of centres,
/// cut into fj_nr equal elements. Each element is bonded or unbonded. A bonded element carries
/// tension and compression (normal stress kn_bar times the local interface closure, linear along
/// the interface because of the relative rotation) and shear up to its strengths: it breaks in
/// tension when its centroid normal stress (PFC `fj_sigma`) is a tension of fj_ten or more, in
/// shear when its shear stress reaches fj_coh + sigma tan(fj_fa). A broken element carries
/// only the compressive part of its stress profile and frictional shear |F_s| <= fj_fric F_n, so
/// a partly broken interface still resists relative rotation and a fully broken one in contact
/// still does (its contact area moves to the closed side). Docs and derivations: docs/flat_joint.md.
///
/// A pair that was never bonded behaves as the linear law (PFC gives a new contact the default
/// linear model); `install` turns a contact into a flat joint carrying, at that moment, the
/// linear contact's normal and shear force (so bonding a loaded packing does not jump). The law
/// is 2D only (3D flat joints have radial and circumferential elements).
#pragma once
#include <hfdem/contact/concepts.hpp>
#include <hfdem/contact/linear.hpp>
#include <hfdem/core/error.hpp>
#include <hfdem/core/random.hpp>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <string_view>
#include <type_traits>

namespace hfdem::contact {

template <Dimension D = dim2, Scalar S = double>
struct flat_joint {
  static constexpr std::string_view name() noexcept { return "flat_joint"; }  ///< recorded in checkpoints (model_tag)
  static_assert(std::is_same_v<D, dim2>, "contact::flat_joint: 2D only (elements along the joint segment)");
  using linear_law = linear<D, S>;
  /// Most elements an interface can have (the state holds a fixed array: trivially copyable).
  static constexpr int max_elements = 8;

  struct params {
    typename linear_law::params contact{};  ///< contacts that were never bonded: linear law
    S fj_emod = 0;     ///< effective modulus E* of the interface (PFC `fj_emod`) [Pa]; kn = E*/(R_A + R_B)
    S fj_kratio = 1;   ///< normal-to-shear stiffness ratio kappa* (PFC `fj_kratio`) [-]
    S fj_ten = 0;      ///< element tensile strength sigma_c (PFC `fj_ten`) [Pa]
    S fj_ten_sd = 0;   ///< its standard deviation between contacts [Pa]
    S fj_coh = 0;      ///< element cohesion c (PFC `fj_coh`) [Pa]
    S fj_coh_sd = 0;   ///< its standard deviation between contacts [Pa]
    S fj_fa = 0;       ///< element friction angle phi (PFC `fj_fa`) [deg]
    S fj_fric = 0;     ///< friction coefficient of unbonded elements mu (PFC `fj_fric`) [-]
    S fj_rmul = 1;     ///< radius multiplier lambda (PFC `fj_rmul`) [-]
    int fj_nr = 2;     ///< number of elements along the interface (PFC `fj_nr`, 2D) [-], 1..max_elements

    void validate() const {
      contact.validate();
      // fj_emod = 0 is allowed while no joint exists; install() requires a positive one.
      require_non_negative("fj_emod", fj_emod);
      require_positive("fj_kratio", fj_kratio);
      require_non_negative("fj_ten", fj_ten);
      require_non_negative("fj_ten_sd", fj_ten_sd);
      require_non_negative("fj_coh", fj_coh);
      require_non_negative("fj_coh_sd", fj_coh_sd);
      require_closed("fj_fa", fj_fa, 0, 90 - 1e-9);
      require_non_negative("fj_fric", fj_fric);
      require_positive("fj_rmul", fj_rmul);
      require_closed("fj_nr", S(fj_nr), 1, max_elements);
      if (fj_nr != int(S(fj_nr))) throw_invalid("fj_nr", S(fj_nr), "[1, 8] (an integer)");
    }
  };

  struct state {
    typename linear_law::state contact{};  ///< the linear law's state (contacts never bonded)
    std::array<S, max_elements> fs{};      ///< element shear forces on B along t = (-n_y, n_x) [N]
    S gap = 0;    ///< interface gap at the contact point, opening + (element stress -kn_bar gap) [m]
    S theta = 0;  ///< relative rotation of B w.r.t. A since installation [rad]
    S kn = 0, ks = 0;              ///< kn_bar, ks_bar per unit area, fixed at installation [Pa/m]
    S ten = 0, coh = 0, tan_fa = 0;  ///< this joint's strengths [Pa], tan(fj_fa) [-]
    // The failure of the last step, for the crack log (report): the first element that broke.
    S rep_fn = 0, rep_fs = 0, rep_sigma = 0, rep_tau = 0, rep_moment = 0;
    std::uint8_t elements = 0;     ///< fj_nr at installation; 0: not a flat joint (linear law)
    std::uint8_t bonded_mask = 0;  ///< bit e set: element e bonded
    std::uint8_t broke_count = 0;  ///< elements that broke in the last step
    failure_mode broke = failure_mode::none;  ///< mode of the first element that broke in the last step
    bool slip = false;             ///< an unbonded element slid in the last step
  };

  /// Interface half-length R_bar [m], element length [m] and area per element [m^2].
  struct geometry { S radius, length, area; };
  static geometry joint_geometry(const params& p, const state& s, const contact_kinematics<D, S>& k) {
    const S r = p.fj_rmul * (k.wall ? k.radius_b : std::min(k.radius_a, k.radius_b));
    const S len = S(2) * r / S(s.elements > 0 ? s.elements : p.fj_nr);
    return {r, len, len * k.thickness};
  }

  static bool installed(const state& s) { return s.elements > 0; }
  static bool element_bonded(const state& s, int e) { return (s.bonded_mask >> e) & 1u; }
  static int bonded_elements(const state& s) { return std::popcount(unsigned(s.bonded_mask)); }

  static bool uses_mass(const params& p) { return linear_law::uses_mass(p.contact); }

  /// The elements' normal force [N] (compression +) and first moment about the contact point
  /// int x sigma t dx [N m] over [x0, x1] along t, with sigma(x) = kn_bar (theta x - gap):
  /// the closure of the interface at x (B's point at x moves by -theta x along n under a
  /// relative rotation theta, docs/flat_joint.md). `tension` false keeps the compressive part only.
  struct element_load { S fn, first_moment; };
  static element_load integrate(S kn, S thickness, S gap, S theta, S x0, S x1, bool tension) {
    if (!tension) {
      if (theta == S(0)) {
        if (gap >= S(0)) return {0, 0};
      } else {
        const S root = gap / theta;  // sigma = 0 there
        if (theta > S(0)) x0 = std::max(x0, root);
        else x1 = std::min(x1, root);
        if (!(x1 > x0)) return {0, 0};
      }
    }
    const S l1 = x1 - x0, l2 = (x1 * x1 - x0 * x0) / S(2), l3 = (x1 * x1 * x1 - x0 * x0 * x0) / S(3);
    return {kn * thickness * (theta * l2 - gap * l1), kn * thickness * (theta * l3 - gap * l2)};
  }

  /// Stiffness of the interface (whole area, bonded or not: PFC's timestep uses it so): kn_bar A,
  /// ks_bar A, kn_bar I with A = 2 R_bar t, I = 2/3 R_bar^3 t. A pair never bonded: linear law.
  static contact_stiffness<S> stiffness(const params& p, const state& s, const contact_kinematics<D, S>& k) {
    if (!installed(s)) return linear_law::stiffness(p.contact, s.contact, k);
    const auto geo = joint_geometry(p, s, k);
    const S a = S(2) * geo.radius * k.thickness;
    const S i = S(2) / S(3) * geo.radius * geo.radius * geo.radius * k.thickness;
    return {s.kn * a, s.ks * a, s.kn * i};
  }

  /// A flat joint on this contact, every element bonded, stress-free in relative displacement but
  /// carrying the linear contact's present force: gap = -F_n/(kn_bar A) (uniform closure) and
  /// each element F_s/fj_nr. Strengths drawn per joint from truncated Gaussians.
  static void install(const params& p, state& s, const contact_kinematics<D, S>& k, rng& g) {
    require_positive("fj_emod", p.fj_emod);
    const auto lin = linear_law::springs(p.contact, k);
    const vec<D, S> t(-k.normal.y(), k.normal.x());
    vec<D, S> fs_lin = s.contact.fs;
    rotate_into_plane<D, S>(fs_lin, k.normal);
    const S fn_lin = k.overlap > 0 ? lin.kn * k.overlap : S(0);
    const S fs_t = k.overlap > 0 ? fs_lin.dot(t) : S(0);
    s = state{};
    s.elements = std::uint8_t(p.fj_nr);
    s.bonded_mask = std::uint8_t((1u << p.fj_nr) - 1u);
    s.kn = p.fj_emod / (k.wall ? k.radius_b : k.radius_a + k.radius_b);
    s.ks = s.kn / p.fj_kratio;
    const auto geo = joint_geometry(p, s, k);
    s.gap = -fn_lin / (s.kn * S(2) * geo.radius * k.thickness);
    for (int e = 0; e < p.fj_nr; ++e) s.fs[std::size_t(e)] = fs_t / S(p.fj_nr);
    s.ten = p.fj_ten_sd > 0 ? std::max(S(0), p.fj_ten + p.fj_ten_sd * S(standard_normal(g))) : p.fj_ten;
    s.coh = p.fj_coh_sd > 0 ? std::max(S(0), p.fj_coh + p.fj_coh_sd * S(standard_normal(g))) : p.fj_coh;
    s.tan_fa = std::tan(p.fj_fa * S(hfdem::pi) / S(180));
  }
  static bool intact(const state& s) { return s.bonded_mask != 0; }
  static failure_mode failure(const state& s) { return s.broke; }
  /// Kept through the neighbour search while an element is bonded; a fully broken joint lives
  /// while the pair stays a candidate, and a contact formed again later is linear (as PFC).
  static bool keep_alive(const state& s) { return s.bonded_mask != 0; }

  /// Never bonded and apart: what compute() would do (linear law, separated) without the motion.
  static bool idle(state& s, S overlap) {
    if (installed(s) || !(overlap <= 0)) return false;
    s.contact.fs.setZero();
    s.contact.mr = rot_zero<D, S>();
    s.contact.slip = false;
    s.broke = failure_mode::none;
    s.broke_count = 0;
    return true;
  }

  /// One step (docs/flat_joint.md "Force update"): gap and rotation advanced by the increments;
  /// per element the shear increment -ks_bar A_e ds, the normal force and moment from the stress
  /// profile; bonded elements checked in tension (centroid stress, PFC `fj_sigma`), then in shear
  /// (tau >= c + sigma tan(phi)); an element that breaks is evaluated as unbonded in the same
  /// step (compressive part, Coulomb limit fj_fric F_n^e).
  template <bool Report = true>
  static contact_force<D, S> compute(const params& p, state& s, const contact_kinematics<D, S>& k) {
    s.broke = failure_mode::none;
    s.broke_count = 0;
    if (!installed(s)) return linear_law::template compute<Report>(p.contact, s.contact, k);
    contact_force<D, S> out;
    const auto geo = joint_geometry(p, s, k);
    const vec<D, S> t(-k.normal.y(), k.normal.x());
    s.gap += k.dnormal;
    s.theta += k.dtheta;
    const S ds = k.dshear.dot(t);
    S fn = 0, fs = 0, first = 0;
    s.slip = false;
    for (int e = 0; e < int(s.elements); ++e) {
      const S x0 = -geo.radius + S(e) * geo.length, x1 = x0 + geo.length;
      S& f_s = s.fs[std::size_t(e)];
      f_s -= s.ks * geo.area * ds;
      bool bonded = element_bonded(s, e);
      auto load = integrate(s.kn, k.thickness, s.gap, s.theta, x0, x1, bonded);
      if (bonded) {
        const S sigma = load.fn / geo.area;  // centroid stress (linear profile), compression +
        const S tau = std::abs(f_s) / geo.area;
        failure_mode m = failure_mode::none;
        if (-sigma >= s.ten) m = failure_mode::tension;
        else if (tau >= s.coh + sigma * s.tan_fa) m = failure_mode::shear;
        if (m != failure_mode::none) {
          if (s.broke_count == 0) {
            s.broke = m;
            s.rep_fn = load.fn;
            s.rep_fs = std::abs(f_s);
            s.rep_sigma = sigma;
            s.rep_tau = tau;
            s.rep_moment = std::abs(load.first_moment - load.fn * (x0 + x1) / S(2));
          }
          ++s.broke_count;
          s.bonded_mask = std::uint8_t(s.bonded_mask & ~(1u << e));
          bonded = false;
          load = integrate(s.kn, k.thickness, s.gap, s.theta, x0, x1, false);
        }
      }
      if (!bonded) {  // Coulomb limit of a broken element (its compressive force only)
        const S limit = p.fj_fric * load.fn;
        if (std::abs(f_s) > limit) {
          f_s = std::copysign(limit, f_s);
          s.slip = true;
        }
      }
      fn += load.fn;
      fs += f_s;
      first += load.first_moment;
    }
    out.fn = fn;
    out.fn_bond = fn;
    out.force = fn * k.normal + fs * t;
    // Couple on B about the contact point: (x t) x (sigma n) = -x sigma per unit length.
    out.couple = -first;
    if constexpr (Report) out.fs = std::abs(fs);
    out.failure = s.broke;
    out.slipping = s.slip;
    return out;
  }

  /// The first element that broke in the last step (forces and stresses at its failure); size =
  /// the length of all elements that broke in that step (one crack event per contact and step).
  static bond_report<S> report(const params& p, const state& s, const contact_kinematics<D, S>& k) {
    const auto geo = joint_geometry(p, s, k);
    return {s.rep_fn, s.rep_fs, s.rep_moment, s.rep_sigma, s.rep_tau, geo.length * S(s.broke_count)};
  }
};

}  // namespace hfdem::contact
