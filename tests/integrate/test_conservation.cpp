// SPDX-License-Identifier: MIT
// Conservation: pair forces are equal and opposite (the contact forces on all particles sum to
// zero, and so do their moments about the origin), and in a free collision cascade with the
// linear law and no damping the total linear and angular momentum about the origin are conserved
// (the leapfrog conserves both exactly for pairwise forces, up to rounding).
#include <doctest/doctest.h>

#include "support/mech_rigs.hpp"

#include <set>
#include <utility>
#include <vector>

using namespace hfdem;
using test::mech::vec2;

TEST_CASE("free collision cascade: zero force/torque sums, momentum and angular momentum conserved") {
  simulation<test::elastic_2d> sim;
  sim.settings.contact.contact = {.emod = 1e9, .kratio = 1.5, .fric = 0.5};
  rng g(5);
  const vec2 origin(0.01, 0.02);  // away from the origin: lever arms matter
  test::mech::jittered_grid(sim, 8, 8, 2.05e-3, 0.85e-3, 1e-3, g, 2650, origin);
  const vec2 centre = origin + vec2(4 * 2.05e-3, 4 * 2.05e-3);
  for (std::size_t i = 0; i < sim.particles.size(); ++i) {
    const vec2 r = sim.particles.position[i] - centre;
    // Random velocities, inward motion and a rigid spin so that the cascade is rich.
    sim.particles.velocity[i] = vec2(uniform(g, -1, 1), uniform(g, -1, 1)) - 200.0 * r + 300.0 * vec2(-r.y(), r.x());
    sim.particles.spin[i] = uniform(g, -100, 100);
  }
  const double m0 = sim.particles.mass[0];
  sim.settings.timestep.dt = 0.1 * std::sqrt(0.5 * m0 / 1e9);
  auto momentum = [&] {
    vec2 p = vec2::Zero();
    for (std::size_t i = 0; i < sim.particles.size(); ++i) p += sim.particles.mass[i] * sim.particles.velocity[i];
    return p;
  };
  auto angular = [&](double* scale) {
    double l = 0, s = 0;
    for (std::size_t i = 0; i < sim.particles.size(); ++i) {
      const double orbital = sim.particles.mass[i] * moment_of(sim.particles.position[i], sim.particles.velocity[i]);
      const double own = sim.particles.inertia[i] * sim.particles.spin[i];
      l += orbital + own;
      s += std::abs(orbital) + std::abs(own);
    }
    if (scale) *scale = s;
    return l;
  };
  double lscale = 0;
  const double l0 = angular(&lscale);
  const vec2 p0 = momentum();
  double pscale = 0;
  for (std::size_t i = 0; i < sim.particles.size(); ++i) pscale += sim.particles.mass[i] * sim.particles.velocity[i].norm();
  int max_loaded = 0;
  std::set<std::pair<std::uint32_t, std::uint32_t>> touched;
  double max_shear = 0;
  double worst_f = 0, worst_m = 0, worst_l = 0, worst_p = 0;
  for (int k = 0; k < 2000; ++k) {
    const std::vector<vec2> x = sim.particles.position;  // the configuration the forces are computed at
    sim.step();
    vec2 fsum = vec2::Zero();
    double msum = 0, fabs_sum = 0, mabs = 0;
    for (std::size_t i = 0; i < sim.particles.size(); ++i) {
      fsum += sim.particles.force[i];
      msum += sim.particles.moment[i] + moment_of(x[i], sim.particles.force[i]);
      mabs += std::abs(moment_of(x[i], sim.particles.force[i]));
    }
    int loaded = 0;
    for (std::size_t c = 0; c < sim.contacts.size(); ++c) {
      fabs_sum += sim.contacts.force[c].norm();
      loaded += sim.contacts.fn[c] > 0;
      if (sim.contacts.fn[c] > 0) touched.insert({sim.contacts.pair[c].i, sim.contacts.pair[c].j});
      max_shear = std::max(max_shear, sim.contacts.state[c].contact.fs.norm());
    }
    max_loaded = std::max(max_loaded, loaded);
    if (fabs_sum > 0) {
      worst_f = std::max(worst_f, fsum.norm() / fabs_sum);
      worst_m = std::max(worst_m, std::abs(msum) / mabs);
    }
    worst_l = std::max(worst_l, std::abs(angular(nullptr) - l0) / lscale);
    worst_p = std::max(worst_p, (momentum() - p0).norm() / pscale);
  }
  CHECK(touched.size() >= 20);  // a real cascade
  CHECK(max_loaded >= 3);
  CHECK(worst_f <= 1e-12);
  CHECK(worst_m <= 1e-12);
  CHECK(worst_p <= 1e-12);
  CHECK(worst_l <= 1e-9);
  CHECK(max_shear > 0);  // tangential forces (and their torques) took part
}
