// SPDX-License-Identifier: MIT
// 3D smoke test: two spheres colliding with the linear law and no damping rebound with their
// impact speed, after a contact lasting half a period of the contact spring (ball-series 3D
// stiffness kn = 2 R E for equal spheres).
#include <doctest/doctest.h>

#include "support/mech_rigs.hpp"

using namespace hfdem;

TEST_CASE("3D: two spheres colliding head-on, no damping, rebound speed = impact speed (1e-6)") {
  using v3 = vec<dim3, double>;
  simulation<test::elastic_3d> sim;
  const double R = 1e-3, rho = 2650, E = 1e9, v0 = 0.05;
  sim.settings.contact.contact = {.emod = E, .kratio = 1.5, .fric = 0.0};
  sim.particles.add(v3(0, 0, 0), R, rho);
  const double lat2 = 0.3e-3 * 0.3e-3 + 0.2e-3 * 0.2e-3;  // oblique, frictionless, gap 1e-6 m
  sim.particles.add(v3(std::sqrt((2 * R + 1e-6) * (2 * R + 1e-6) - lat2), 0.3e-3, -0.2e-3), R, rho);
  sim.particles.velocity[0] = v0 * v3::UnitX();
  sim.particles.velocity[1] = -v0 * v3::UnitX();
  const double m = sim.particles.mass[0];
  const double kn = 2 * R * E;  // 4 R E per ball in series
  const double T = pi * std::sqrt(0.5 * m / kn);
  sim.settings.timestep.dt = T / 4000;
  const v3 p0 = m * (sim.particles.velocity[0] + sim.particles.velocity[1]);
  const double e0 = sim.kinetic_energy();
  bool touched = false, done = false;
  for (int k = 0; k < 100000 && !done; ++k) {
    sim.step();
    const bool touching = sim.contacts.size() && sim.contacts.fn[0] > 0;
    touched = touched || touching;
    done = touched && !touching;
  }
  REQUIRE(done);
  // Frictionless oblique impact: kinetic energy and momentum conserved, the spheres deflected.
  CHECK(sim.particles.velocity[1].tail<2>().norm() > 1e-3 * v0);
  CHECK(std::abs(sim.kinetic_energy() - e0) / e0 < 1e-6);
  CHECK((m * (sim.particles.velocity[0] + sim.particles.velocity[1]) - p0).norm() < 1e-12 * m * v0);

  // Exactly central impact: speeds to 1e-6.
  simulation<test::elastic_3d> c;
  c.settings.contact.contact = {.emod = E, .kratio = 1.5, .fric = 0.5};
  c.settings.timestep.dt = T / 4000;
  c.particles.add(v3(0, 0, 0), R, rho);
  c.particles.add(v3(0, 0, 2 * R + 1e-6), R, rho);
  c.particles.velocity[0] = v0 * v3::UnitZ();
  c.particles.velocity[1] = -v0 * v3::UnitZ();
  double t0 = -1, t1 = -1;
  for (int k = 0; k < 100000 && t1 < 0; ++k) {
    c.step();
    const bool touching = c.contacts.size() && c.contacts.fn[0] > 0;
    if (touching && t0 < 0) t0 = c.time - c.dt;
    if (!touching && t0 >= 0) t1 = c.time - c.dt;
  }
  REQUIRE(t1 > 0);
  CHECK(std::abs(c.particles.velocity[0].z() + v0) / v0 < 1e-6);
  CHECK(std::abs(c.particles.velocity[1].z() - v0) / v0 < 1e-6);
  CHECK(c.particles.velocity[0].head<2>().norm() == 0.0);
  CHECK(std::abs((t1 - t0) - T) / T < 0.01);
}
