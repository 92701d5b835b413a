// SPDX-License-Identifier: MIT
// The worked example of docs/architecture.md compiles, satisfies the concepts, runs in a
// model, and breaks where the contact-bond law says.
#include <doctest/doctest.h>
#include "custom_law_example.hpp"
#include "support/models.hpp"

using namespace hfdem;

static_assert(contact::ContactLaw<example::contact_bond<>, dim2, double>);
static_assert(contact::BondLaw<example::contact_bond<>, dim2, double>);

struct contact_bond_model : default_policies<dim2, double> {
  using contact_law = example::contact_bond<dim2, double>;  // the one changed slot
  using damping = integrate::no_damping;
  using timestep = integrate::fixed_timestep;
  using search = hfdem::search::brute_force<dim2, double>;
};

TEST_CASE("custom law (contact bond): a pulled pair breaks at cb_tenf") {
  simulation<contact_bond_model> sim;
  const double R = 1e-3, E = 1e9, tenf = 50.0;
  sim.settings.contact = {.contact = {.emod = E, .kratio = 1.5}, .cb_tenf = tenf, .cb_shearf = 1e9};
  sim.settings.timestep.dt = 1e-8;
  sim.particles.add({0.0, 0.0}, R, 2650);
  sim.particles.add({2 * R, 0.0}, R, 2650);
  rng g(1);
  REQUIRE(sim.install_bonds(g, 1e-9) == 1);
  for (int i = 0; i < 2; ++i) sim.particles.fixity[i] = fix_all;
  sim.particles.velocity[1] = {1e-3, 0.0};  // pull B away at 1 mm/s
  double last_tension = 0;
  while (sim.cracks.size() == 0 && sim.step_count < 10000000) {
    sim.step();
    if (sim.cracks.size() == 0) last_tension = -sim.contacts.fn[0];
  }
  REQUIRE(sim.cracks.size() == 1);
  CHECK(sim.cracks.events[0].mode == failure_mode::tension);
  // kn = t E (ball-series rule); the break happens in the first step whose tension reaches cb_tenf.
  const double per_step = E * 1e-3 * 1e-8;
  CHECK(last_tension < tenf);
  CHECK(last_tension > tenf - 1.01 * per_step);
  CHECK(sim.bond_count() == 0);
}
