// SPDX-License-Identifier: MIT
/// \file The contracts of the contact-law role (STYLE C3): small named atoms composed into
/// ContactLaw, BondLaw and JointLaw, so a compiler diagnostic names the missing piece.
#pragma once
#include <hfdem/core/concepts.hpp>
#include <hfdem/core/contact_kinematics.hpp>
#include <hfdem/core/random.hpp>

#include <concepts>
#include <type_traits>

namespace hfdem::contact {

/// L::compute(params const&, state&, contact_kinematics const&) -> contact_force.
template <class L, class D, class S>
concept ComputesContactForce = HasParams<L> && HasContactState<L> &&
    requires(const typename L::params& p, typename L::state& s, const contact_kinematics<D, S>& k) {
      { L::compute(p, s, k) } -> std::same_as<contact_force<D, S>>;
    };

/// L::stiffness(params const&, state const&, contact_kinematics const&) -> contact_stiffness,
/// read by the critical-timestep estimate (MODEL.md §1.4).
template <class L, class D, class S>
concept ReportsStiffness =
    requires(const typename L::params& p, const typename L::state& s, const contact_kinematics<D, S>& k) {
      { L::stiffness(p, s, k) } -> std::same_as<contact_stiffness<S>>;
    };

/// A contact law: params aggregate + trivially copyable per-contact state + force + stiffness.
template <class L, class D = dim2, class S = double>
concept ContactLaw = HasParams<L> && HasContactState<L> && ComputesContactForce<L, D, S> &&
                     ReportsStiffness<L, D, S>;

/// Optional: L::uses_mass(params const&) -> bool; false lets the simulation skip the effective
/// mass of contact_kinematics (left 0, a division saved per contact and cycle). A law without
/// it always gets the mass.
template <class L>
concept SaysIfItUsesMass = requires(const typename L::params& p) {
  { L::uses_mass(p) } -> std::same_as<bool>;
};

/// A law that can carry a bond: install it on an existing contact, tell whether it is intact
/// and how it failed (parallel bond; later flat joint).
template <class L, class D = dim2, class S = double>
concept BondLaw = ContactLaw<L, D, S> &&
    requires(const typename L::params& p, typename L::state& s, const typename L::state& cs,
             const contact_kinematics<D, S>& k, rng& g) {
      { L::install(p, s, k, g) } -> std::same_as<void>;
      { L::intact(cs) } -> std::convertible_to<bool>;
      { L::failure(cs) } -> std::same_as<failure_mode>;
    };

/// A law whose plane is fixed by a joint, not by the particles (smooth joint, MODEL.md §4).
template <class L, class D = dim2, class S = double>
concept JointLaw = ContactLaw<L, D, S> &&
    requires(const typename L::params& p) {
      { p.joint_normal } -> std::convertible_to<vec<D, S>>;
    };

/// What a broken bond reports to the crack log (MODEL.md §9).
template <class S>
struct bond_report {
  S fn = 0;      ///< normal force at failure, compression + [N]
  S fs = 0;      ///< shear force magnitude [N]
  S moment = 0;  ///< bending moment magnitude [N m]
  S sigma = 0;   ///< normal stress, compression + [Pa]
  S tau = 0;     ///< shear stress [Pa]
  S size = 0;    ///< crack length (2D: bond width 2 R_bar) [m]
};

/// Optional: a bond law can describe its state at failure, L::report(params, state, kinematics).
template <class L, class D, class S>
concept ReportsFailure =
    requires(const typename L::params& p, const typename L::state& s, const contact_kinematics<D, S>& k) {
      { L::report(p, s, k) } -> std::same_as<bond_report<S>>;
    };

/// Optional: a law may say a contact must survive the neighbour search (an intact bond).
template <class L>
concept KeepsAlive = requires(const typename L::state& s) {
  { L::keep_alive(s) } -> std::convertible_to<bool>;
};

template <class L>
constexpr bool keep_alive(const typename L::state& s) {
  if constexpr (KeepsAlive<L>) return L::keep_alive(s);
  else return false;
}

}  // namespace hfdem::contact
