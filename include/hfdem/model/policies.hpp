// SPDX-License-Identifier: MIT
/// \file The model bundle (STYLE C3, C6): a model is one struct of named policy slots.
/// default_policies<D, S> fills every slot; derive from it and replace one `using` to swap one
/// policy. detail::check_model<M>() checks the slots once with one readable message each.
/// model_tag<M>() names the composition from its policies' names (NamedPolicy): checkpoints
/// store it (io/checkpoint.hpp), so swapping one policy changes the tag on any compiler.
#pragma once
#include <hfdem/contact/concepts.hpp>
#include <hfdem/contact/linear.hpp>
#include <hfdem/contact/linear_parallel_bond.hpp>
#include <hfdem/contact/smooth_joint.hpp>
#include <hfdem/integrate/concepts.hpp>
#include <hfdem/integrate/damping.hpp>
#include <hfdem/integrate/leapfrog.hpp>
#include <hfdem/integrate/timestep.hpp>
#include <hfdem/search/concepts.hpp>
#include <hfdem/search/verlet_list.hpp>

#include <string>
#include <string_view>
#include <type_traits>

namespace hfdem {

template <Dimension D = dim2, Scalar S = double>
struct default_policies {
  using dimension = D;
  using scalar = S;
  using contact_law = contact::linear_parallel_bond<D, S>;  ///< disc–disc contacts (PFC "linearpbond")
  using joint_law = contact::smooth_joint<D, S>;            ///< contacts cut by a joint or notch
  using wall_law = contact::linear<D, S>;                   ///< disc–wall contacts
  using search = search::verlet_list<D, S>;                 ///< neighbour search
  using integrator = integrate::leapfrog;                   ///< central difference (PFC)
  using damping = integrate::local_damping;                 ///< Cundall local damping, alpha 0.7
  using timestep = integrate::critical_timestep;            ///< 0.8 x critical step
};

/// The slots every model must have.
template <class M>
concept ModelPolicies = requires {
  typename M::dimension;
  typename M::scalar;
  typename M::contact_law;
  typename M::joint_law;
  typename M::wall_law;
  typename M::search;
  typename M::integrator;
  typename M::damping;
  typename M::timestep;
};

namespace detail {
/// One static_assert per slot, in order, each naming the slot and what it must provide.
template <class M>
constexpr bool check_model() {
  static_assert(ModelPolicies<M>,
                "hfdem model: a model needs the slots dimension, scalar, contact_law, joint_law, wall_law, "
                "search, integrator, damping, timestep (derive from hfdem::default_policies<D, S>)");
  if constexpr (ModelPolicies<M>) {
    using D = typename M::dimension;
    using S = typename M::scalar;
    static_assert(Dimension<D>, "hfdem model: model::dimension must be hfdem::dim2 or hfdem::dim3");
    static_assert(Scalar<S>, "hfdem model: model::scalar must be a floating-point type");
    static_assert(contact::ContactLaw<typename M::contact_law, D, S>,
                  "hfdem model: model::contact_law must provide an aggregate `params` with validate(), a "
                  "trivially copyable `state`, `static contact_force<D,S> compute(params const&, state&, "
                  "contact_kinematics<D,S> const&)` and `static contact_stiffness<S> stiffness(...)`");
    static_assert(contact::JointLaw<typename M::joint_law, D, S>,
                  "hfdem model: model::joint_law must be a ContactLaw whose params carry `joint_normal`");
    static_assert(contact::ContactLaw<typename M::wall_law, D, S>,
                  "hfdem model: model::wall_law must be a ContactLaw (see contact/concepts.hpp)");
    static_assert(search::NeighborSearch<typename M::search, D, S>,
                  "hfdem model: model::search must satisfy search::NeighborSearch: T(params), rebuild(view, "
                  "margin), needs_rebuild(view) -> bool, pairs(), for_each_pair(f), skin()");
    static_assert(integrate::Damping<typename M::damping, S>,
                  "hfdem model: model::damping must provide `params` and `static S damp(params const&, S f, S v, S m)`");
    static_assert(integrate::Integrator<typename M::integrator, typename M::damping, D, S>,
                  "hfdem model: model::integrator must provide `params` and `template <class Damping> static "
                  "std::size_t advance(params const&, Damping::params const&, particle_store<D,S>&, S dt)`");
    static_assert(integrate::TimestepPolicy<typename M::timestep, D, S>,
                  "hfdem model: model::timestep must provide `params` (with `interval`), `needs_stiffness` and "
                  "`static S update(params const&, particle_store<D,S>&, span<const S> ktr, span<const S> krot)`");
  }
  return true;
}

template <class S>
constexpr std::string_view scalar_name() {
  if constexpr (std::is_same_v<S, float>) return "float";
  else if constexpr (std::is_same_v<S, double>) return "double";
  else if constexpr (std::is_same_v<S, long double>) return "long double";
  else return "scalar";
}
}  // namespace detail

/// \brief The stable name of model M, composed from its slots, e.g.
/// "model<dim2, double; contact_law=linear_parallel_bond, joint_law=smooth_joint, wall_law=linear,
/// search=verlet_list, integrator=leapfrog, damping=local_damping, timestep=critical_timestep>".
/// Two models with the same policies share a tag (their state has the same layout). Every slot's
/// policy must be a NamedPolicy; each one that is not fails with a message naming the slot.
template <ModelPolicies M>
constexpr std::string model_tag() {
  constexpr bool named = NamedPolicy<typename M::contact_law> && NamedPolicy<typename M::joint_law> &&
                         NamedPolicy<typename M::wall_law> && NamedPolicy<typename M::search> &&
                         NamedPolicy<typename M::integrator> && NamedPolicy<typename M::damping> &&
                         NamedPolicy<typename M::timestep>;
  static_assert(NamedPolicy<typename M::contact_law>,
                "hfdem model_tag: model::contact_law needs `static constexpr std::string_view name()` (NamedPolicy)");
  static_assert(NamedPolicy<typename M::joint_law>,
                "hfdem model_tag: model::joint_law needs `static constexpr std::string_view name()` (NamedPolicy)");
  static_assert(NamedPolicy<typename M::wall_law>,
                "hfdem model_tag: model::wall_law needs `static constexpr std::string_view name()` (NamedPolicy)");
  static_assert(NamedPolicy<typename M::search>,
                "hfdem model_tag: model::search needs `static constexpr std::string_view name()` (NamedPolicy)");
  static_assert(NamedPolicy<typename M::integrator>,
                "hfdem model_tag: model::integrator needs `static constexpr std::string_view name()` (NamedPolicy)");
  static_assert(NamedPolicy<typename M::damping>,
                "hfdem model_tag: model::damping needs `static constexpr std::string_view name()` (NamedPolicy)");
  static_assert(NamedPolicy<typename M::timestep>,
                "hfdem model_tag: model::timestep needs `static constexpr std::string_view name()` (NamedPolicy)");
  if constexpr (named) {
    std::string t = "model<";
    t += M::dimension::value == 2 ? "dim2" : "dim3";
    t += ", ";
    t += detail::scalar_name<typename M::scalar>();
    auto slot = [&t](std::string_view key, std::string_view name) {
      t += key;
      t += '=';
      t += name;
    };
    slot("; contact_law", M::contact_law::name());
    slot(", joint_law", M::joint_law::name());
    slot(", wall_law", M::wall_law::name());
    slot(", search", M::search::name());
    slot(", integrator", M::integrator::name());
    slot(", damping", M::damping::name());
    slot(", timestep", M::timestep::name());
    t += '>';
    return t;
  } else {
    return "model<unnamed>";
  }
}

}  // namespace hfdem
