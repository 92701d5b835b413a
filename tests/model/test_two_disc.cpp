// SPDX-License-Identifier: MIT
// Two-disc impact with the linear law and no damping (MODEL.md §11 item 1).
#include <doctest/doctest.h>
#include "support/models.hpp"

using namespace hfdem;

TEST_CASE("two discs, linear law, no damping: elastic rebound and contact duration") {
  simulation<test::elastic_2d> sim;
  const double R = 1e-3, rho = 2650, E = 1e9, v0 = 0.01;
  sim.settings.contact.contact = {.emod = E, .kratio = 1.5, .fric = 0.5};
  sim.particles.add({0.0, 0.0}, R, rho);
  sim.particles.add({2 * R + 1e-6, 0.0}, R, rho);
  sim.particles.velocity[0] = {v0, 0.0};
  sim.particles.velocity[1] = {-v0, 0.0};
  const double m = sim.particles.mass[0];
  const double mstar = m * m / (2 * m);
  const double kn = 1.0 * E;  // PFC 4.0 ball-series rule: kn = t E_c (MODEL.md §2.2a)
  const double T = M_PI * std::sqrt(mstar / kn);
  sim.settings.timestep.dt = T / 4000;
  double t_start = -1, t_end = -1;
  for (int k = 0; k < 200000 && t_end < 0; ++k) {
    sim.step();
    const bool touching = sim.contacts.size() && sim.contacts.fn[0] > 0;
    if (touching && t_start < 0) t_start = sim.time - sim.dt;
    if (!touching && t_start >= 0) t_end = sim.time - sim.dt;
  }
  REQUIRE(t_end > 0);
  CHECK(std::abs(sim.particles.velocity[0].x() + v0) / v0 < 1e-6);
  CHECK(std::abs(sim.particles.velocity[1].x() - v0) / v0 < 1e-6);
  CHECK(std::abs((t_end - t_start) - T) / T < 0.01);
}
