// SPDX-License-Identifier: MIT
// Damping and density scaling (MODEL.md §1.2, §1.5): the local-damping formula, its amplitude
// decay on a linear oscillator, decreasing kinetic energy, viscous damping, and density scaling
// giving every particle the same critical step.
#include <doctest/doctest.h>

#include "support/mech_rigs.hpp"

#include <vector>

using namespace hfdem;
using test::mech::vec2;

TEST_CASE("local damping formula: F (1 - alpha sign(F v)), viscous F - c m v, none F") {
  const integrate::local_damping::params p{.alpha = 0.7};
  CHECK(integrate::local_damping::damp(p, 10.0, 2.0, 1.0) == doctest::Approx(3.0));    // F v > 0
  CHECK(integrate::local_damping::damp(p, 10.0, -2.0, 1.0) == doctest::Approx(17.0));  // F v < 0
  CHECK(integrate::local_damping::damp(p, -10.0, 2.0, 1.0) == doctest::Approx(-17.0));
  CHECK(integrate::local_damping::damp(p, -10.0, -2.0, 1.0) == doctest::Approx(-3.0));
  CHECK(integrate::local_damping::damp(p, 10.0, 0.0, 1.0) == 10.0);  // at rest: undamped
  CHECK(integrate::local_damping::damp(p, 0.0, 5.0, 1.0) == 0.0);
  CHECK(integrate::local_damping::params{}.alpha == 0.7);  // PFC default (MODEL.md §1.2)
  const integrate::viscous_damping::params pv{.coefficient = 3.0};
  CHECK(integrate::viscous_damping::damp(pv, 10.0, 2.0, 0.5) == doctest::Approx(7.0));
  CHECK(integrate::no_damping::damp(integrate::no_damping::params{}, 10.0, 2.0, 0.5) == 10.0);
}

TEST_CASE("local damping on a disc between two fixed discs: amplitude ratio sqrt((1-a)/(1+a)) per half cycle") {
  for (double alpha : {0.1, 0.3}) {
    CAPTURE(alpha);
    simulation<test::mech::local_fixed_2d> sim;
    const double R = 1e-3, rho = 2650, E = 1e9, U0 = 1e-4, a = 1e-6;
    sim.settings.contact.contact = {.emod = E, .kratio = 1.0, .fric = 0.5};
    sim.settings.damping.alpha = alpha;
    sim.particles.add({-(2 * R - U0), 0.0}, R, rho);
    sim.particles.add({a, 0.0}, R, rho);
    sim.particles.add({2 * R - U0, 0.0}, R, rho);
    sim.particles.fixity[0] = fix_all;
    sim.particles.fixity[2] = fix_all;
    const double w = std::sqrt(2 * E / sim.particles.mass[1]);
    sim.settings.timestep.dt = 0.002 / w;  // ~3000 steps per period
    std::vector<double> peaks, ke_peaks;
    double prev_v = 0, ke_max = 0;
    for (int k = 0; k < 20000 && peaks.size() < 7; ++k) {
      sim.step();
      const double v = sim.particles.velocity[1].x();
      ke_max = std::max(ke_max, sim.kinetic_energy());
      if (k > 0 && (v > 0) != (prev_v > 0)) {  // turning point
        peaks.push_back(std::abs(sim.particles.position[1].x()));
        ke_peaks.push_back(ke_max);
        ke_max = 0;
      }
      prev_v = v;
    }
    REQUIRE(peaks.size() == 7);
    const double ratio = std::sqrt((1 - alpha) / (1 + alpha));
    for (std::size_t i = 1; i < peaks.size(); ++i) {
      CAPTURE(i);
      CHECK(peaks[i] / peaks[i - 1] == doctest::Approx(ratio).epsilon(0.01));
      // Kinetic energy between turning points decreases, by the same factor squared.
      if (i >= 2) CHECK(ke_peaks[i] / ke_peaks[i - 1] == doctest::Approx(ratio * ratio).epsilon(0.02));
    }
  }
}

TEST_CASE("density scaling: every particle gets sqrt(m*/K) * safety = dt (translation and rotation)") {
  simulation<test::mech::scaled_2d> sim;
  sim.settings.contact.contact = {.emod = 1e9, .kratio = 2.0, .fric = 0.5};
  sim.settings.timestep = {.dt = 1.0, .safety = 0.8};
  rng g(21);
  // A small overlapping hexagonal patch with random radii: different masses and stiffnesses.
  for (int j = 0; j < 6; ++j)
    for (int i = 0; i < 6; ++i)
      sim.particles.add({(2 * i + (j % 2)) * 1e-3, j * std::sqrt(3.0) * 1e-3}, 1e-3 * uniform(g, 1.0, 1.05),
                        uniform(g, 2000, 3000));
  sim.update_timestep();
  CHECK(sim.dt == 1.0);
  const auto ktr = sim.translational_stiffness();
  const auto krot = sim.rotational_stiffness();
  std::size_t checked = 0;
  for (std::size_t i = 0; i < sim.particles.size(); ++i) {
    REQUIRE(ktr[i] > 0);
    CHECK(std::sqrt(sim.particles.inertial_mass[i] / ktr[i]) * 0.8 == doctest::Approx(1.0).epsilon(1e-12));
    CHECK(std::sqrt(sim.particles.inertial_moment[i] / krot[i]) * 0.8 == doctest::Approx(1.0).epsilon(1e-12));
    CHECK(sim.particles.mass[i] == doctest::Approx(sim.particles.density[i] * pi * std::pow(sim.particles.radius[i], 2)));
    ++checked;
  }
  CHECK(checked == 36);
  // An independent K for particle 7 (interior): sum over its overlapping neighbours of
  // (kn - ks) n_a^2 + ks, the larger of the two axes (MODEL.md §1.4), kn = t E, ks = kn / 2.
  const std::size_t p = 7;
  vec2 kdir = vec2::Zero();
  for (std::size_t q = 0; q < sim.particles.size(); ++q) {
    if (q == p) continue;
    const vec2 d = sim.particles.position[q] - sim.particles.position[p];
    if (d.norm() > sim.particles.radius[p] + sim.particles.radius[q]) continue;
    const vec2 n = d.normalized();
    for (int a = 0; a < 2; ++a) kdir[a] += (1e9 - 0.5e9) * n[a] * n[a] + 0.5e9;
  }
  CHECK(ktr[p] == doctest::Approx(kdir.maxCoeff()).epsilon(1e-12));
  // The scaled run is stable at dt = 1: the overlapping patch relaxes without any particle
  // moving more than a few percent of its radius per step.
  double vmax = 0;
  for (int k = 0; k < 400; ++k) {
    sim.step();
    for (const auto& v : sim.particles.velocity) vmax = std::max(vmax, v.norm());
  }
  CHECK(vmax * sim.dt < 0.05e-3);
}
