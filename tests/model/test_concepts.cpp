// SPDX-License-Identifier: MIT
// Positive and negative compile-time checks of every policy role (STYLE C3, C5).
#include <doctest/doctest.h>
#include <hfdem/contact/flat_joint.hpp>
#include <hfdem/contact/parallel_bond.hpp>
#include <hfdem/model/policies.hpp>
#include <hfdem/search/brute_force.hpp>
#include <hfdem/search/cell_list.hpp>
#include <hfdem/search/verlet_list.hpp>

using namespace hfdem;

// Positive: the shipped models of each role.
static_assert(contact::ContactLaw<contact::linear<dim2>, dim2, double>);
static_assert(contact::ContactLaw<contact::linear<dim3>, dim3, double>);
static_assert(contact::BondLaw<contact::parallel_bond<dim2>, dim2, double>);
static_assert(contact::BondLaw<contact::linear_parallel_bond<dim2>, dim2, double>);
static_assert(contact::BondLaw<contact::linear_parallel_bond<dim3>, dim3, double>);
static_assert(contact::JointLaw<contact::smooth_joint<dim2>, dim2, double>);
static_assert(!contact::BondLaw<contact::linear<dim2>, dim2, double>);
static_assert(!contact::JointLaw<contact::linear<dim2>, dim2, double>);
static_assert(search::NeighborSearch<search::brute_force<dim2>, dim2, double>);
static_assert(search::NeighborSearch<search::cell_list<dim2>, dim2, double>);
static_assert(search::NeighborSearch<search::verlet_list<dim2>, dim2, double>);
static_assert(search::NeighborSearch<search::cell_list<dim3>, dim3, double>);
static_assert(integrate::Damping<integrate::local_damping, double>);
static_assert(integrate::Damping<integrate::viscous_damping, double>);
static_assert(integrate::Damping<integrate::no_damping, double>);
static_assert(integrate::Integrator<integrate::leapfrog, integrate::local_damping, dim2, double>);
static_assert(integrate::TimestepPolicy<integrate::critical_timestep, dim2, double>);
static_assert(integrate::TimestepPolicy<integrate::fixed_timestep, dim2, double>);
static_assert(integrate::TimestepPolicy<integrate::density_scaling, dim2, double>);
static_assert(ModelPolicies<default_policies<dim2, double>>);
static_assert(ModelPolicies<default_policies<dim3, double>>);

// Negative: each type misses exactly one requirement.
namespace neg {
struct no_state {  // a law without per-contact state
  struct params { void validate() const {} };
  static contact_force<dim2, double> compute(const params&, int&, const contact_kinematics<dim2, double>&);
};
struct no_compute {
  struct params { void validate() const {} };
  struct state {};
  static contact_stiffness<double> stiffness(const params&, const state&, const contact_kinematics<dim2, double>&);
};
struct state_without_default {
  struct params { void validate() const {} };
  struct state { explicit state(double h) : history(h) {} double history; };
  static contact_force<dim2, double> compute(const params&, state&, const contact_kinematics<dim2, double>&);
  static contact_stiffness<double> stiffness(const params&, const state&, const contact_kinematics<dim2, double>&);
};
struct params_not_validated {
  struct params { double kn = 0; };
  struct state {};
  static contact_force<dim2, double> compute(const params&, state&, const contact_kinematics<dim2, double>&);
  static contact_stiffness<double> stiffness(const params&, const state&, const contact_kinematics<dim2, double>&);
};
struct damping_without_params {
  static double damp(double f, double, double);
};
struct model_missing_search {
  using dimension = dim2; using scalar = double;
  using contact_law = contact::linear_parallel_bond<dim2>; using joint_law = contact::smooth_joint<dim2>;
  using wall_law = contact::linear<dim2>; using integrator = integrate::leapfrog;
  using damping = integrate::local_damping; using timestep = integrate::critical_timestep;
};
}  // namespace neg

static_assert(!contact::ContactLaw<neg::no_state, dim2, double>);
static_assert(!contact::ContactLaw<neg::no_compute, dim2, double>);
static_assert(!contact::ContactLaw<neg::state_without_default, dim2, double>);
static_assert(!contact::ContactLaw<neg::params_not_validated, dim2, double>);
static_assert(!integrate::Damping<neg::damping_without_params, double>);
static_assert(!ModelPolicies<neg::model_missing_search>);
// Every library policy names itself (NamedPolicy): a checkpoint records the names (model_tag).
static_assert(NamedPolicy<contact::linear<dim2>> && NamedPolicy<contact::parallel_bond<dim2>> &&
              NamedPolicy<contact::linear_parallel_bond<dim2>> && NamedPolicy<contact::flat_joint<dim2>> &&
              NamedPolicy<contact::smooth_joint<dim2>>);
static_assert(NamedPolicy<hfdem::search::brute_force<dim2>> && NamedPolicy<hfdem::search::cell_list<dim2>> &&
              NamedPolicy<hfdem::search::verlet_list<dim2>>);
static_assert(NamedPolicy<integrate::leapfrog> && NamedPolicy<integrate::local_damping> &&
              NamedPolicy<integrate::viscous_damping> && NamedPolicy<integrate::no_damping> &&
              NamedPolicy<integrate::critical_timestep> && NamedPolicy<integrate::fixed_timestep> &&
              NamedPolicy<integrate::density_scaling>);
static_assert(!NamedPolicy<neg::damping_without_params>);
static_assert(contact::flat_joint<dim2>::name() == "flat_joint");
static_assert(!contact::ContactLaw<contact::linear<dim2>, dim3, double>);  // wrong dimension

TEST_CASE("concept checks are compile-time (this file compiling is the test)") {
  CHECK(ModelPolicies<default_policies<dim2, double>>);
  CHECK_FALSE(ModelPolicies<neg::model_missing_search>);
}
