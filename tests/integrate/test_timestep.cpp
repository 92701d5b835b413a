// SPDX-License-Identifier: MIT
// Integrator and time step (MODEL.md §1.4, §11 item 2): a disc between two fixed discs
// oscillates stably at the critical-timestep step with the leapfrog frequency, blows up above
// 2 sqrt(m / (2 kn)) with damping off (simulation_error naming the particle and the step);
// density scaling gives every particle sqrt(m*/K) * safety = dt.
#include <doctest/doctest.h>

#include "support/mech_rigs.hpp"

#include <string>

using namespace hfdem;
using test::mech::vec2;

namespace {

constexpr double R = 1e-3, rho = 2650, E = 1e9, U0 = 1e-5;

/// Three discs on the x axis, the outer two fixed, each contact pre-compressed by U0, the middle
/// one displaced by a.
template <class Sim>
void three_disc_chain(Sim& sim, double a, double kratio = 1.0) {
  sim.settings.contact.contact = {.emod = E, .kratio = kratio, .fric = 0.5};
  sim.particles.add({-(2 * R - U0), 0.0}, R, rho);
  sim.particles.add({a, 0.0}, R, rho);
  sim.particles.add({2 * R - U0, 0.0}, R, rho);
  sim.particles.fixity[0] = fix_x | fix_y | fix_rotation;  // every 2D degree of freedom
  sim.particles.fixity[2] = fix_x | fix_y | fix_rotation;
}

}  // namespace

TEST_CASE("critical step: a disc between two fixed discs oscillates stably with the leapfrog frequency") {
  simulation<test::mech::critical_undamped_2d> sim;
  const double a = 1e-6;
  three_disc_chain(sim, a, 1.0);
  sim.update_timestep();
  const double m = sim.particles.mass[1], I = sim.particles.inertia[1];
  const double kn = E, ks = E;  // t E_c, kratio 1
  // MODEL.md §1.4: K_tr = 2 kn (along x), K_rot = 2 ks R^2; the fixed discs do not count.
  CHECK(sim.translational_stiffness()[1] == doctest::Approx(2 * kn).epsilon(1e-12));
  CHECK(sim.rotational_stiffness()[1] == doctest::Approx(2 * ks * R * R).epsilon(1e-12));
  const double dt_expected = 0.8 * std::min(std::sqrt(m / (2 * kn)), std::sqrt(I / (2 * ks * R * R)));
  CHECK(sim.dt == doctest::Approx(dt_expected).epsilon(1e-12));

  // Leapfrog: sin(w~ dt / 2) = w dt / 2 (discrete dispersion of the central difference).
  const double w = std::sqrt(2 * kn / m);
  const double w_discrete = 2 / sim.dt * std::asin(0.5 * w * sim.dt);
  double max_amp = 0, t_first = -1, t_last = -1;
  int crossings = 0;
  double prev = sim.particles.position[1].x();
  for (int k = 0; k < 4000; ++k) {
    sim.step();
    const double x = sim.particles.position[1].x();
    max_amp = std::max(max_amp, std::abs(x));
    if ((prev > 0) != (x > 0)) {
      const double tc = sim.time - sim.dt * x / (x - prev);  // linear interpolation
      if (t_first < 0) t_first = tc;
      t_last = tc;
      ++crossings;
    }
    prev = x;
  }
  REQUIRE(crossings > 10);
  // Bounded: the amplitude of the discrete oscillator, a / sqrt(1 - (w dt / 2)^2) at most.
  CHECK(max_amp <= a / std::sqrt(1 - 0.25 * w * w * sim.dt * sim.dt) * (1 + 1e-9));
  CHECK(max_amp >= a * (1 - 1e-9));
  const double period = 2 * (t_last - t_first) / (crossings - 1);
  CHECK(period == doctest::Approx(2 * pi / w_discrete).epsilon(2e-3));
  CHECK(sim.particles.position[0].x() == -(2 * R - U0));  // fixed discs stay put
}

TEST_CASE("critical step: particles with every 2D degree of freedom fixed do not limit the step") {
  // Tiny fixed end discs (mass 1/100 of the middle one) would give a 10x smaller step.
  simulation<test::mech::critical_undamped_2d> sim;
  sim.settings.contact.contact = {.emod = E, .kratio = 1.0, .fric = 0.5};
  const double r = 0.1 * R;
  sim.particles.add({-(R + r - U0), 0.0}, r, rho);
  sim.particles.add({0.0, 0.0}, R, rho);
  sim.particles.add({R + r - U0, 0.0}, r, rho);
  sim.particles.fixity[0] = fix_x | fix_y | fix_rotation;
  sim.particles.fixity[2] = fix_x | fix_y | fix_rotation;
  sim.update_timestep();
  const double m = sim.particles.mass[1], I = sim.particles.inertia[1];
  const double dt_middle = 0.8 * std::min(std::sqrt(m / (2 * E)), std::sqrt(I / (2 * E * R * R)));
  CHECK(sim.dt == doctest::Approx(dt_middle).epsilon(1e-12));
  // Free the rotation of an end disc: its rotational step now counts.
  sim.particles.fixity[0] = fix_x | fix_y;
  sim.update_timestep();
  const double dt_end = 0.8 * std::sqrt(sim.particles.inertia[0] / (E * r * r));
  CHECK(sim.dt == doctest::Approx(std::min(dt_middle, dt_end)).epsilon(1e-12));
  CHECK(dt_end < dt_middle);
}

TEST_CASE("above 2 sqrt(m/(2 kn)) without damping the oscillation is unstable") {
  // The no-tension linear law: the instability grows until the disc leaves one contact, then the
  // disc is thrown about (and eventually out): far beyond the stable amplitude bound.
  simulation<test::elastic_2d> probe;
  three_disc_chain(probe, 0.0);
  const double m = probe.particles.mass[1];
  const double limit = 2 * std::sqrt(m / (2 * E));
  const double a = 1e-8;
  auto max_amplitude = [&](double factor) {
    simulation<test::elastic_2d> sim;
    three_disc_chain(sim, a);
    sim.settings.timestep.dt = factor * limit;
    double amp = 0;
    for (int k = 0; k < 3000; ++k) {
      sim.step();
      amp = std::max(amp, std::abs(sim.particles.position[1].x()));
    }
    return amp;
  };
  // Stable below: bounded by a / sqrt(1 - (w dt / 2)^2), w dt / 2 = 0.98.
  CHECK(max_amplitude(0.98) <= a / std::sqrt(1 - 0.98 * 0.98) * 1.001);
  CHECK(max_amplitude(1.05) > 100 * a / std::sqrt(1 - 0.98 * 0.98));
}

TEST_CASE("a linear chain above the limit blows up: simulation_error naming the particle and the step") {
  // Bonds make the springs act in tension too, so the chain is exactly linear (touching discs:
  // K = 2 kn_bar A + kn along x) and the unstable mode grows geometrically to a non-finite state.
  auto make = [](simulation<test::elastic_2d>& sim, double a) {
    sim.settings.contact.contact = {.emod = 1e3, .kratio = 1.0, .fric = 0.0};
    sim.settings.contact.bond = {.pb_emod = E, .pb_kratio = 1.0, .pb_ten = 1e300, .pb_coh = 1e300, .pb_fa = 10};
    sim.particles.add({-2 * R, 0.0}, R, rho);
    sim.particles.add({0.0, 0.0}, R, rho);
    sim.particles.add({2 * R, 0.0}, R, rho);
    rng g(5);
    REQUIRE(sim.install_bonds(g, 1e-9) == 2);
    sim.particles.fixity[0] = fix_x | fix_y | fix_rotation;
    sim.particles.fixity[2] = fix_x | fix_y | fix_rotation;
    sim.particles.position[1].x() = a;
  };
  const double K = 2 * E + 1e3;  // kn_bar A = pb_emod / (2R) * 2R t per bond, plus one linear spring
  simulation<test::elastic_2d> probe;
  make(probe, 0.0);
  const double limit = 2 * std::sqrt(probe.particles.mass[1] / K);
  {
    simulation<test::elastic_2d> sim;
    make(sim, 1e-8);
    sim.settings.timestep.dt = 0.98 * limit;
    double amp = 0;
    for (int k = 0; k < 3000; ++k) {
      sim.step();
      amp = std::max(amp, std::abs(sim.particles.position[1].x()));
    }
    CHECK(amp <= 1e-8 / std::sqrt(1 - 0.98 * 0.98) * 1.001);
    CHECK(sim.bond_count() == 2);
  }
  simulation<test::elastic_2d> sim;
  make(sim, 1e-8);
  sim.settings.timestep.dt = 1.02 * limit;
  std::string what;
  try {
    sim.run(100000);
  } catch (const simulation_error& e) {
    what = e.what();
  }
  INFO(what);
  REQUIRE_FALSE(what.empty());
  CHECK(sim.step_count < 5000);  // geometric growth, |lambda| = 1.49 per step
  CHECK(what.find("particle 1") != std::string::npos);
  CHECK(what.find("step " + std::to_string(sim.step_count)) != std::string::npos);
}
