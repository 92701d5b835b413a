// SPDX-License-Identifier: MIT
// The linear contact law called alone (MODEL.md §2, §11 item 1): normal spring from the
// stiffness rules, Coulomb-capped incremental shear, reset on separation, optional dashpots.
#include <doctest/doctest.h>

#include "support/mech_rigs.hpp"

#include <hfdem/contact/linear.hpp>

using namespace hfdem;
using test::mech::kin2;
using test::mech::rel_close;
using test::mech::vec2;
using law2 = contact::linear<dim2, double>;

TEST_CASE("linear law: static overlap gives Fn = kn U with kn = t E_c (ball-series rule)") {
  const double E = 2.5e9, U = 3e-6;
  law2::params p{.emod = E, .kratio = 2.0, .fric = 0.5};
  p.validate();
  const vec2 n = vec2(0.6, 0.8);
  law2::state s{};
  auto k = kin2(n, U, vec2::Zero());
  const auto f = law2::compute(p, s, k);
  const double kn = 1.0 * E;  // MODEL.md §2.2a: two balls of 2 t E_c in series, t = 1 m
  CHECK(rel_close(f.fn, kn * U, 1e-14));
  CHECK(rel_close(f.fn_linear, kn * U, 1e-14));
  CHECK(f.fn_damping == 0.0);
  CHECK((f.force - kn * U * n).norm() <= 1e-12 * kn * U);
  CHECK(f.fs == 0.0);
  CHECK_FALSE(f.slipping);

  SUBCASE("independent of the radii, proportional to the thickness") {
    law2::state s2{};
    auto k2 = kin2(n, U, vec2::Zero(), 1e-3, 3e-3);
    k2.thickness = 0.25;
    CHECK(rel_close(law2::compute(p, s2, k2).fn, 0.25 * E * U, 1e-14));
  }
  SUBCASE("a wall contact uses the ball stiffness in series with an equal wall stiffness") {
    law2::state s2{};
    auto k2 = kin2(n, U, vec2::Zero(), 0.0, 2e-3);
    k2.wall = true;
    CHECK(rel_close(law2::compute(p, s2, k2).fn, E * U, 1e-14));
  }
  SUBCASE("reported stiffness for the time step: kn and kn/kratio") {
    const auto st = law2::stiffness(p, s, k);
    CHECK(rel_close(st.kn, E, 1e-14));
    CHECK(rel_close(st.ks, E / 2.0, 1e-14));
    CHECK(st.krot == 0.0);
  }
}

TEST_CASE("linear law: deformability rule kn = 2 r_min t E / (R_A + R_B) and direct stiffness") {
  const double E = 1e9, U = 1e-6;
  law2::params p{.emod = E, .kratio = 1.5, .rule = contact::stiffness_rule::deformability};
  law2::state s{};
  // Unequal radii: 2 * 1e-3 * E / 3e-3 = (2/3) E, smaller than the ball-series t E.
  CHECK(rel_close(law2::compute(p, s, kin2(vec2::UnitX(), U, vec2::Zero(), 1e-3, 2e-3)).fn, 2.0 / 3.0 * E * U,
                  1e-14));
  // Equal radii: both rules give t E.
  law2::state s2{};
  CHECK(rel_close(law2::compute(p, s2, kin2(vec2::UnitX(), U, vec2::Zero(), 2e-3, 2e-3)).fn, E * U, 1e-14));
  // Ball-wall: A = 2 R t, L = R -> 2 t E.
  law2::state s3{};
  auto kw = kin2(vec2::UnitY(), U, vec2::Zero(), 0.0, 2e-3);
  kw.wall = true;
  CHECK(rel_close(law2::compute(p, s3, kw).fn, 2.0 * E * U, 1e-14));
  // Direct stiffness.
  law2::params pd{.kn = 7e7, .ks = 3e7, .rule = contact::stiffness_rule::direct};
  pd.validate();
  law2::state s4{};
  CHECK(rel_close(law2::compute(pd, s4, kin2(vec2::UnitX(), U, vec2::Zero())).fn, 7e7 * U, 1e-14));
  CHECK(rel_close(law2::stiffness(pd, s4, kin2(vec2::UnitX(), U, vec2::Zero())).ks, 3e7, 1e-14));
}

TEST_CASE("linear law 3D: ball-series kn = 4 E R_A R_B / (R_A + R_B) (PFC3D ball kn = 4 R E)") {
  using law3 = contact::linear<dim3, double>;
  law3::params p{.emod = 1e9, .kratio = 1.0};
  law3::state s{};
  contact_kinematics<dim3, double> k{};
  k.normal = vec<dim3, double>::UnitZ();
  k.overlap = 1e-6;
  k.point.setZero();
  k.dshear.setZero();
  k.dcentre.setZero();
  k.dtheta.setZero();
  k.dnormal = 0;
  k.radius_a = 1e-3;
  k.radius_b = 3e-3;
  k.mass = 1;
  k.dt = 1e-7;
  const double kn = 4e9 * 1e-3 * 3e-3 / 4e-3;
  CHECK(rel_close(law3::compute(p, s, k).fn, kn * 1e-6, 1e-14));
}

TEST_CASE("linear law: shear past mu Fn slips and caps |Fs|, separation resets the shear") {
  const double E = 1e9, U = 1e-5, kratio = 2.0, mu = 0.5;
  law2::params p{.emod = E, .kratio = kratio, .fric = mu};
  const double kn = E, ks = kn / kratio, fn = kn * U, cap = mu * fn;  // 1e4 N, cap 5e3 N
  const vec2 n = vec2(1.0, 1.0).normalized();
  const vec2 t(-n.y(), n.x());
  const double step = 1.1e-6;  // shear displacement of B per call, along +t (550 N of shear)
  law2::state s{};
  int first_slip = -1;
  for (int c = 1; c <= 30; ++c) {
    const auto f = law2::compute(p, s, kin2(n, U, step * t));
    const double elastic = ks * step * c;
    if (elastic <= cap * (1 - 1e-12)) {
      // Elastic: |Fs| = ks * accumulated shear, opposing B's displacement.
      CHECK_FALSE(f.slipping);
      CHECK(rel_close(f.fs, elastic, 1e-12));
      CHECK((f.force - (fn * n - elastic * t)).norm() <= 1e-9 * fn);
    } else {
      if (first_slip < 0) first_slip = c;
      CHECK(f.slipping);
      CHECK(s.slip);
      CHECK(rel_close(f.fs, cap, 1e-12));
      CHECK((f.force - (fn * n - cap * t)).norm() <= 1e-9 * fn);
    }
    CHECK(rel_close(f.fn, fn, 1e-14));  // no dilation in the linear law
  }
  CHECK(first_slip == 10);  // 9 calls: 4950 N < 5e3 N; 10 calls: 5500 N > 5e3 N

  // Moving back by one step unloads elastically from the cap (no slip).
  const auto back = law2::compute(p, s, kin2(n, U, -step * t));
  CHECK_FALSE(back.slipping);
  CHECK(rel_close(back.fs, cap - ks * step, 1e-12));

  // Separation: no force at all, stored shear and slip flag cleared.
  const auto apart = law2::compute(p, s, kin2(n, -1e-7, step * t));
  CHECK(apart.fn == 0.0);
  CHECK(apart.force.norm() == 0.0);
  CHECK(s.fs.norm() == 0.0);
  CHECK_FALSE(s.slip);
  // Re-contact: the shear starts from zero again.
  const auto again = law2::compute(p, s, kin2(n, U, step * t));
  CHECK(rel_close(again.fs, ks * step, 1e-12));
}

TEST_CASE("linear law: the stored shear force turns with the normal, keeping its magnitude") {
  law2::params p{.emod = 1e9, .kratio = 1.0, .fric = 10.0};
  law2::state s{};
  const double U = 1e-5;
  law2::compute(p, s, kin2(vec2::UnitX(), U, vec2(0, 2e-6)));  // Fs = -2e3 N along y
  const double a = 0.1;
  const vec2 n2(std::cos(a), std::sin(a));
  const auto f = law2::compute(p, s, kin2(n2, U, vec2::Zero()));
  CHECK(rel_close(f.fs, 2e3, 1e-12));
  CHECK(std::abs(s.fs.dot(n2)) <= 1e-12 * 2e3);
}

TEST_CASE("linear law: dashpots are off by default, with beta_n the normal dashpot is 2 beta sqrt(m kn) v") {
  const double E = 1e9, U = 1e-5, dt = 1e-7, m = 4e-3;
  law2::params p{.emod = E, .kratio = 1.0, .fric = 0.5};
  CHECK(p.dp_nratio == 0.0);
  CHECK(p.dp_sratio == 0.0);
  law2::state s{};
  const vec2 dc(-1e-9, 3e-10);  // closing and shearing
  const auto f = law2::compute(p, s, kin2(vec2::UnitX(), U, dc, 1e-3, 1e-3, dt, m));
  CHECK(f.fn_damping == 0.0);
  CHECK(rel_close(f.fn, E * U, 1e-14));

  law2::params pd = p;
  pd.dp_nratio = 0.2;
  law2::state sd{};
  const auto fd = law2::compute(pd, sd, kin2(vec2::UnitX(), U, dc, 1e-3, 1e-3, dt, m));
  const double expected = 2 * 0.2 * std::sqrt(m * E) * (1e-9 / dt);  // closing velocity 1e-2 m/s
  CHECK(rel_close(fd.fn_damping, expected, 1e-12));
  CHECK(rel_close(fd.fn, E * U + expected, 1e-12));
  // The time-step stiffness is raised by 1/(sqrt(1+b^2)-b)^2 (MODEL.md §1.3).
  const double c = std::sqrt(1 + 0.04) - 0.2;
  CHECK(rel_close(law2::stiffness(pd, sd, kin2(vec2::UnitX(), U, dc)).kn, E / (c * c), 1e-12));
}

TEST_CASE("linear law in a simulation: the dashpot gets the effective mass, the plain law does not need it") {
  using sim2 = simulation<test::elastic_2d>;
  using lpb = contact::linear_parallel_bond<dim2, double>;
  const double R = 1e-3, rho = 2650, E = 1e9, U = 1e-6, v = 0.01, dt = 1e-8;
  const double m = rho * pi * R * R;  // disc mass, t = 1 m
  auto first_fn = [&](double beta) {
    sim2 sim;
    sim.settings.contact.contact = {.emod = E, .kratio = 1.0, .fric = 0.5, .dp_nratio = beta};
    sim.settings.timestep.dt = dt;
    sim.particles.add({0.0, 0.0}, R, rho);
    sim.particles.add({2 * R - U, 0.0}, R, rho);
    test::mech::prescribe(sim, 0, vec2(v / 2, 0));  // closing at v
    test::mech::prescribe(sim, 1, vec2(-v / 2, 0));
    sim.step();
    REQUIRE(sim.contacts.size() == 1);
    return sim.contacts.fn[0];
  };
  CHECK_FALSE(lpb::uses_mass({}));
  CHECK(lpb::uses_mass({.contact = {.emod = E, .dp_nratio = 0.1}}));
  CHECK(lpb::uses_mass({.contact = {.emod = E, .dp_sratio = 0.1}}));
  const double kn = E;  // ball-series rule, t = 1 m
  CHECK(rel_close(first_fn(0), kn * U, 1e-9));
  // MODEL.md §1.3: 2 beta sqrt(m_eff kn) v with m_eff = m m / (m + m) = m / 2
  CHECK(rel_close(first_fn(0.2), kn * U + 2 * 0.2 * std::sqrt(0.5 * m * kn) * v, 1e-9));
}
