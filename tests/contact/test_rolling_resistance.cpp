// SPDX-License-Identifier: MIT
// Rolling resistance of the linear law (PFC "rrlinear", docs/rolling_resistance.md): the law
// alone (rolling stiffness k_r = k_s R_bar^2, limit rr_fric R_bar F_n, unload, reset, 3D twist
// free), added to the parallel bond's moment, and a disc rolling on a floor decelerating at
// the analytic rate a = rr_fric F / (m + I / R^2).
#include <doctest/doctest.h>

#include "support/mech_rigs.hpp"
#include "support/models.hpp"

#include <hfdem/contact/linear.hpp>
#include <hfdem/contact/linear_parallel_bond.hpp>

using namespace hfdem;
using test::mech::kin2;
using test::mech::rel_close;
using test::mech::vec2;
using law2 = contact::linear<dim2, double>;

TEST_CASE("rolling resistance: M = -k_r theta with k_r = k_s R_bar^2, capped at rr_fric R_bar Fn") {
  const double E = 1e9, U = 1e-5, kratio = 2.0, mur = 0.2;
  const double ra = 1e-3, rb = 3e-3, rbar = ra * rb / (ra + rb);  // 0.75 mm
  law2::params p{.emod = E, .kratio = kratio, .fric = 0.5, .rr_fric = mur};
  p.validate();
  const double kn = E, ks = kn / kratio, kr = ks * rbar * rbar, fn = kn * U;
  const double cap = mur * rbar * fn;  // 0.2 * 0.75 mm * 1e4 N = 1.5 N m
  const double dth = 2e-4;             // rotation of B relative to A per call [rad]
  law2::state s{};
  int first_cap = -1;
  for (int c = 1; c <= 30; ++c) {
    auto k = kin2(vec2::UnitX(), U, vec2::Zero(), ra, rb);
    k.dtheta = dth;
    const auto f = law2::compute(p, s, k);
    const double elastic = kr * dth * c;
    if (elastic <= cap * (1 - 1e-12)) {
      CHECK(rel_close(f.couple, -elastic, 1e-12));  // opposes B's rotation
    } else {
      if (first_cap < 0) first_cap = c;
      CHECK(rel_close(f.couple, -cap, 1e-12));
    }
    CHECK(rel_close(f.fn, fn, 1e-14));  // the normal and shear parts are untouched
    CHECK(f.force.norm() == doctest::Approx(fn).epsilon(1e-14));
  }
  // kr dth = 5e8 N/m * (0.75 mm)^2 * 2e-4 = 0.05625 N m per call: 26 calls stay below 1.5 N m.
  CHECK(first_cap == 27);

  SUBCASE("turning back unloads elastically from the cap") {
    auto k = kin2(vec2::UnitX(), U, vec2::Zero(), ra, rb);
    k.dtheta = -dth;
    CHECK(rel_close(law2::compute(p, s, k).couple, -cap + kr * dth, 1e-12));
  }
  SUBCASE("separation forgets the moment, re-contact starts from zero") {
    auto apart = kin2(vec2::UnitX(), -1e-7, vec2::Zero(), ra, rb);
    apart.dtheta = dth;
    CHECK(law2::compute(p, s, apart).couple == 0.0);
    CHECK(s.mr == 0.0);
    auto k = kin2(vec2::UnitX(), U, vec2::Zero(), ra, rb);
    k.dtheta = dth;
    CHECK(rel_close(law2::compute(p, s, k).couple, -kr * dth, 1e-12));
  }
  SUBCASE("the time step sees k_r; without rolling resistance neither moment nor k_r") {
    const auto k = kin2(vec2::UnitX(), U, vec2::Zero(), ra, rb);
    CHECK(rel_close(law2::stiffness(p, s, k).krot, kr, 1e-14));
    law2::params plain = p;
    plain.rr_fric = 0;
    law2::state s0{};
    auto kk = k;
    kk.dtheta = dth;
    CHECK(law2::compute(plain, s0, kk).couple == 0.0);
    CHECK(law2::stiffness(plain, s0, k).krot == 0.0);
  }
  SUBCASE("a wall contact uses R_bar = R_B") {
    auto k = kin2(vec2::UnitX(), U, vec2::Zero(), 0.0, rb);
    k.wall = true;
    k.dtheta = 1e-9;
    law2::state sw{};
    CHECK(rel_close(law2::compute(p, sw, k).couple, -ks * rb * rb * 1e-9, 1e-12));
  }
}

TEST_CASE("rolling resistance: rr_fric is validated, naming the parameter") {
  law2::params p{.emod = 1e9, .kratio = 1.5, .fric = 0.5, .rr_fric = -0.1};
  CHECK_THROWS_WITH_AS(p.validate(), doctest::Contains("rr_fric"), invalid_parameter);
  p.rr_fric = std::nan("");
  CHECK_THROWS_WITH_AS(p.validate(), doctest::Contains("rr_fric"), invalid_parameter);
}

TEST_CASE("rolling resistance 3D: bending is resisted, twist about the normal is free") {
  using law3 = contact::linear<dim3, double>;
  using v3 = vec<dim3, double>;
  law3::params p{.emod = 1e9, .kratio = 1.5, .fric = 0.5, .rr_fric = 0.1};
  const double R = 1e-3, U = 1e-6;
  contact_kinematics<dim3, double> k{};
  k.normal = v3::UnitX();
  k.overlap = U;
  k.point = (R - 0.5 * U) * k.normal;
  k.dshear = k.dcentre = v3::Zero();
  k.dnormal = 0;
  k.radius_a = k.radius_b = R;
  k.mass = 1e-2;
  k.dt = 1e-7;
  const double kn = 4 * R * p.emod / 2, ks = kn / p.kratio, rbar = R / 2, kr = ks * rbar * rbar;
  law3::state s{};
  k.dtheta = v3(3e-7, 0, 0);  // pure twist
  CHECK(law3::compute(p, s, k).couple.norm() == 0.0);
  k.dtheta = v3(3e-7, 2e-7, -1e-7);  // twist plus bending about y and z
  const auto f = law3::compute(p, s, k);
  CHECK((f.couple - v3(0, -kr * 2e-7, kr * 1e-7)).norm() <= 1e-12 * kr * 2e-7);
  CHECK(std::abs(f.couple.dot(k.normal)) <= 1e-20);
}

TEST_CASE("rolling resistance with a parallel bond: the couples add") {
  using lpb = contact::linear_parallel_bond<dim2, double>;
  lpb::params p{};
  p.contact = {.emod = 1e9, .kratio = 1.5, .fric = 0.5, .rr_fric = 0.3};
  p.bond.pb_emod = 1e9;
  p.bond.pb_kratio = 1.5;
  p.bond.pb_ten = 1e12;
  p.bond.pb_coh = 1e12;
  p.validate();
  const double R = 1e-3, U = 2e-6;
  auto k = kin2(vec2::UnitX(), U, vec2::Zero(), R, R);
  rng g(1);
  lpb::state s{};
  lpb::install(p, s, k, g);
  k.dtheta = 1e-6;
  const auto both = lpb::compute(p, s, k);
  // The same step with each part alone.
  lpb::state sb{};
  lpb::install(p, sb, k, g);
  const auto bond_only = contact::parallel_bond<dim2, double>::compute(p.bond, sb.bond, k);
  law2::state sl{};
  const auto lin_only = law2::compute(p.contact, sl, k);
  REQUIRE(lin_only.couple != 0.0);
  REQUIRE(bond_only.couple != 0.0);
  CHECK(rel_close(both.couple, bond_only.couple + lin_only.couple, 1e-12));
}

TEST_CASE("rolling resistance: a disc rolling on a floor decelerates at rr_fric F / (m + I/R^2)") {
  // Rolling without slip under a vertical load F with the moment at its limit rr_fric R F:
  // m a = f_s, I alpha = -f_s R - rr_fric R F, a = -alpha R  =>  a = rr_fric F / (m + I / R^2).
  auto roll = [](double mur, double t_end) {
    simulation<test::elastic_2d> sim;
    const double R = 1e-3, rho = 2650, E = 1e9, v0 = 0.02;
    sim.settings.contact.contact = {.emod = E, .kratio = 1.5, .fric = 0.5};
    sim.settings.wall = {.emod = E, .kratio = 1.5, .fric = 0.8, .rr_fric = mur};
    sim.add_wall(boundary::segment<double>({-1.0, 0.0}, {1.0, 0.0}, "floor"));
    const double kn = E;  // ball-series with a wall as stiff as the ball: 2E * 2E / 4E
    sim.particles.add({0.0, R}, R, rho);
    const double m = sim.particles.mass[0];
    const double F = 50 * m * 9.81;  // a load of 50 g: the deceleration is large enough to measure
    sim.particles.position[0].y() = R - F / kn;  // start at the static overlap
    sim.particles.applied_force[0] = {0.0, -F};
    sim.particles.velocity[0] = {v0, 0.0};
    sim.particles.spin[0] = -v0 / R;  // rolling to +x on a floor below
    sim.settings.timestep.dt = 0.02 * std::sqrt(m / kn);
    while (sim.time < t_end) sim.step();
    const double I = sim.particles.inertia[0];
    return std::array<double, 4>{sim.particles.velocity[0].x(), v0, mur * F / (m + I / (R * R)), sim.time};
  };
  const double t = 0.8e-3;  // a = 16.4 m/s^2: stops after 1.2 ms
  const auto [v, v0, a, time] = roll(0.05, t);
  REQUIRE(v > 0);  // still rolling at the end
  CHECK((v0 - v) / time == doctest::Approx(a).epsilon(0.02));
  const auto free = roll(0.0, t);
  CHECK(std::abs(free[0] - free[1]) < 1e-3 * (v0 - v));  // no rolling resistance: keeps rolling
}
