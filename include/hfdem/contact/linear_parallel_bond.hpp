// SPDX-License-Identifier: MIT
/// \file PFC "linearpbond": the linear contact law (MODEL.md §2) in parallel with a
/// parallel bond (MODEL.md §3). The contact force is the sum of both parts; a broken bond
/// leaves the linear frictional contact. Satisfies contact::BondLaw.
#pragma once
#include <hfdem/contact/linear.hpp>
#include <hfdem/contact/parallel_bond.hpp>

#include <string_view>

namespace hfdem::contact {

template <Dimension D = dim2, Scalar S = double>
struct linear_parallel_bond {
  static constexpr std::string_view name() noexcept { return "linear_parallel_bond"; }  ///< recorded in checkpoints (model_tag)
  using linear_law = linear<D, S>;
  using bond_law = parallel_bond<D, S>;

  struct params {
    typename linear_law::params contact{};  ///< linear part: emod, kratio, fric, ...
    typename bond_law::params bond{};       ///< bond part: pb_emod, pb_ten, pb_coh, ...
    void validate() const {
      contact.validate();
      bond.validate();
    }
  };

  struct state {
    typename linear_law::state contact{};
    typename bond_law::state bond{};
  };

  /// The bond never reads contact_kinematics::mass; the linear part only with dashpots.
  static bool uses_mass(const params& p) { return linear_law::uses_mass(p.contact); }

  static contact_stiffness<S> stiffness(const params& p, const state& s, const contact_kinematics<D, S>& k) {
    const auto a = linear_law::stiffness(p.contact, s.contact, k);
    const auto b = bond_law::stiffness(p.bond, s.bond, k);
    return {a.kn + b.kn, a.ks + b.ks, a.krot + b.krot};
  }

  /// Report = false skips the reporting-only shear magnitude `fs` (left 0): the simulation's
  /// cycle reads force, couple, fn and failure only (same values either way).
  template <bool Report = true>
  static contact_force<D, S> compute(const params& p, state& s, const contact_kinematics<D, S>& k) {
    // the parts' own fs are overwritten below: never computed
    auto out = linear_law::template compute<false>(p.contact, s.contact, k);
    const auto b = bond_law::template compute<false>(p.bond, s.bond, k);
    out.force += b.force;
    out.couple += b.couple;  // bond moment plus the linear part's rolling resistance, if any
    out.fn += b.fn;
    out.fn_bond = b.fn_bond;
    if constexpr (Report) out.fs = (out.force - out.force.dot(k.normal) * k.normal).norm();
    out.failure = b.failure;
    return out;
  }

  /// True when the pair is apart (overlap <= 0) and unbonded: then compute() would return a
  /// zero force and couple, no failure, and leave the state as this leaves it (the linear
  /// part's shear forgotten, no failure flag), so the caller may skip it. False otherwise
  /// (state untouched).
  static bool idle(state& s, S overlap) {
    if (!(overlap <= 0) || s.bond.bonded) return false;
    s.contact.fs.setZero();  // linear::compute, separated branch
    s.contact.mr = rot_zero<D, S>();
    s.contact.slip = false;
    s.bond.broke = failure_mode::none;  // parallel_bond::compute, unbonded branch
    return true;
  }

  static void install(const params& p, state& s, const contact_kinematics<D, S>& k, rng& g) {
    bond_law::install(p.bond, s.bond, k, g);
  }
  static bond_report<S> report(const params& p, const state& s, const contact_kinematics<D, S>& k) {
    return bond_law::report(p.bond, s.bond, k);
  }
  static void clear_broken(state& s) { bond_law::clear_broken(s.bond); }
  static bool intact(const state& s) { return s.bond.bonded; }
  static failure_mode failure(const state& s) { return s.bond.broke; }
  static bool keep_alive(const state& s) { return s.bond.bonded; }
};

}  // namespace hfdem::contact
