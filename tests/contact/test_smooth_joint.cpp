// SPDX-License-Identifier: MIT
// Smooth joint (MODEL.md §4, §11 item 5): response along the joint normal whatever the line of
// centres, Coulomb slip at sj_fric Fn, dilation increment, independence of particle spin, bonded
// joint strengths, and installation along a segment in a bonded block.
#include <doctest/doctest.h>

#include "support/mech_rigs.hpp"

using namespace hfdem;
using test::mech::kin2;
using test::mech::prescribe;
using test::mech::vec2;
using sj = contact::smooth_joint<dim2, double>;
using sim2 = simulation<test::elastic_2d>;

namespace {

constexpr double R = 1e-3, A = 2 * R;               // joint area 2 R t (sj_rmul 1, t = 1 m)
constexpr double skn = 5e11, sks = 2.5e11;          // [Pa/m]
constexpr double kn = skn * A, ks = sks * A;        // 1e9 N/m, 5e8 N/m
double deg(double a) { return a * pi / 180; }
vec2 rotate(const vec2& v, double a) {
  return {std::cos(a) * v.x() - std::sin(a) * v.y(), std::sin(a) * v.x() + std::cos(a) * v.y()};
}

sj::params joint(const vec2& nj, double fric = 0.6) {
  sj::params p{.joint_normal = nj, .sj_kn = skn, .sj_ks = sks, .sj_fric = fric};
  p.validate();
  return p;
}

}  // namespace

TEST_CASE("smooth joint: a centre line inclined 30 deg to the joint still loads along n_j") {
  const vec2 nj(std::sin(deg(20)), std::cos(deg(20)));  // dip 20 deg
  const auto p = joint(nj);
  for (double incl : {30.0, 150.0, -30.0}) {  // 150: B on the other side of the joint (surface 1)
    CAPTURE(incl);
    const vec2 n = rotate(nj, deg(incl));
    const double side = n.dot(nj) > 0 ? 1.0 : -1.0;
    sj::state s{};
    sj::install(p, s, kin2(n, 0.0, vec2::Zero()), vec2::Zero());
    CHECK(s.side == side);
    // B approaches A along n_j by 5 x 1e-7 m (pure normal loading of the joint).
    contact_force<dim2, double> f;
    for (int c = 0; c < 5; ++c) f = sj::compute(p, s, kin2(n, 0.0, vec2(-side * 1e-7 * nj)));
    const double fn = kn * 5e-7;
    CHECK(f.fn == doctest::Approx(fn).epsilon(1e-12));
    CHECK((f.force - side * fn * nj).norm() <= 1e-12 * fn);  // parallel to n_j, not to n
    CHECK(std::abs(f.force.dot(n) - side * fn * nj.dot(n)) <= 1e-9 * fn);
    CHECK(f.fs <= 1e-12 * fn);
    CHECK(f.torque_free);
    // Displacing B along the line of centres instead gives shear along the joint plane too.
    sj::state s2{};
    sj::install(p, s2, kin2(n, 0.0, vec2::Zero()), vec2::Zero());
    const auto g = sj::compute(p, s2, kin2(n, 0.0, vec2(-1e-7 * n)));
    const double un = -1e-7 * n.dot(nj) * side, us = 1e-7 * std::abs(n.dot(vec2(nj.y(), -nj.x())));
    CHECK(g.fn == doctest::Approx(-kn * un).epsilon(1e-12));
    CHECK(g.fs == doctest::Approx(ks * us).epsilon(1e-12));
  }
}

TEST_CASE("smooth joint: sliding under constant Fn slips at sj_fric Fn, with sj_da Fn rises per step") {
  const vec2 nj(0.0, 1.0), tj(1.0, 0.0);
  const vec2 n = rotate(nj, deg(30));
  const double mu = 0.6, delta = 1e-6, du = 1.3e-7;  // Fn = 1e3 N, cap 600 N, 65 N of shear per step
  SUBCASE("no dilation") {
    auto p = joint(nj, mu);
    sj::state s{};
    sj::install(p, s, kin2(n, 0.0, vec2::Zero()), vec2::Zero());
    sj::compute(p, s, kin2(n, 0.0, -delta * nj));
    const double fn = kn * delta;
    double slip = 0;
    int first = -1;
    for (int c = 1; c <= 20; ++c) {
      const auto f = sj::compute(p, s, kin2(n, 0.0, du * tj));
      CHECK(f.fn == doctest::Approx(fn).epsilon(1e-12));
      if (ks * du * c < mu * fn) {
        CHECK_FALSE(f.slipping);
        CHECK(f.fs == doctest::Approx(ks * du * c).epsilon(1e-12));
      } else {
        if (first < 0) first = c;
        CHECK(f.slipping);
        CHECK(f.fs == doctest::Approx(mu * fn).epsilon(1e-12));
        CHECK(f.force.dot(tj) < 0);  // resists the sliding of B
        slip += (first == c ? ks * du * c - mu * fn : ks * du) / ks;
      }
    }
    CHECK(first == 10);
    CHECK(s.slip_total == doctest::Approx(slip).epsilon(1e-9));
  }
  SUBCASE("dilation angle 10 deg: dFn = (kn/ks)(|Fs*| - mu Fn) tan(psi) per step") {
    auto p = joint(nj, mu);
    p.sj_da = 10;
    sj::state s{};
    sj::install(p, s, kin2(n, 0.0, vec2::Zero()), vec2::Zero());
    auto f = sj::compute(p, s, kin2(n, 0.0, -delta * nj));
    int slipping = 0;
    for (int c = 1; c <= 30; ++c) {
      const double fn_prev = f.fn, fs_prev = f.fs;
      f = sj::compute(p, s, kin2(n, 0.0, du * tj));
      const double trial = fs_prev + ks * du;  // |Fs*| (shear keeps its direction)
      if (trial <= mu * fn_prev) {
        CHECK(f.fn == doctest::Approx(fn_prev).epsilon(1e-12));
        continue;
      }
      ++slipping;
      const double dfn = (skn / sks) * (trial - mu * fn_prev) * std::tan(deg(10));
      CHECK(f.fn - fn_prev == doctest::Approx(dfn).epsilon(1e-6));
      CHECK(f.fs == doctest::Approx(mu * fn_prev).epsilon(1e-12));
    }
    CHECK(slipping == 21);
    // The dilation persists: with no further sliding Fn stays raised.
    const double fn_now = f.fn;
    CHECK(fn_now > kn * delta * 1.05);
    const auto still = sj::compute(p, s, kin2(n, 0.0, vec2::Zero()));
    CHECK(still.fn == doctest::Approx(fn_now).epsilon(1e-12));
  }
}

TEST_CASE("smooth joint: particle spin does not change the joint force (include_spin = false)") {
  const vec2 nj(std::sin(deg(15)), std::cos(deg(15)));
  const double a = deg(15 + 30);
  sim2 sim;
  sim.settings.contact.contact = {.emod = 1e9, .kratio = 1.0, .fric = 0.5};
  sim.settings.timestep.dt = 1e-7;
  sim.particles.add({0.0, 0.0}, R, 2650);
  sim.particles.add({2 * R * std::sin(a), 2 * R * std::cos(a)}, R, 2650);
  const vec2 xc = 0.5 * (sim.particles.position[0] + sim.particles.position[1]);
  const vec2 tj(nj.y(), -nj.x());
  const auto set = sim.add_joint_set(joint(nj));
  REQUIRE(sim.install_joint(set, xc - 2 * R * tj, xc + 2 * R * tj, 1e-9) == 1);
  REQUIRE(sim.joints.size() == 1);
  prescribe(sim, 0, vec2::Zero());
  prescribe(sim, 1, -0.1 * nj);  // 1e-8 m per step towards A along n_j
  sim.run(10);
  const double fn = kn * 10 * 1e-8;
  vec2 f_on_b = sim.joints.force[0];
  CHECK((f_on_b - fn * nj).norm() <= 1e-9 * fn);
  CHECK((sim.particles.force[1] - fn * nj).norm() <= 1e-9 * fn);
  CHECK((sim.particles.force[0] + fn * nj).norm() <= 1e-9 * fn);
  CHECK(sim.particles.moment[0] == 0.0);  // forces act through the centres
  CHECK(sim.particles.moment[1] == 0.0);
  // Hold the centres, spin both particles (different rates): the force must not change.
  prescribe(sim, 0, vec2::Zero(), 30.0);
  prescribe(sim, 1, vec2::Zero(), -70.0);
  sim.run(50);
  CHECK(sim.particles.rotation[1] != 0.0);
  CHECK((sim.joints.force[0] - f_on_b).norm() <= 1e-12 * fn);
  CHECK(sim.joints.state[0].fs.norm() == 0.0);

  // Control: with include_spin the spin shears the joint (so the rig above could fail).
  auto p = joint(nj);
  p.include_spin = true;
  sj::state s{};
  sj::install(p, s, kin2(vec2::UnitY(), 0.0, vec2::Zero()), 1e3 * nj);  // carried-over compression
  CHECK(s.fn0 == doctest::Approx(1e3));
  auto k = kin2(vec2::UnitY(), 0.0, vec2::Zero());
  k.dshear = vec2(1e-7, 0);  // what a spin produces at the contact point
  CHECK(sj::compute(p, s, k).fs > 0);
  auto q = joint(nj);
  sj::state s2{};
  sj::install(q, s2, kin2(vec2::UnitY(), 0.0, vec2::Zero()), 1e3 * nj);
  CHECK(sj::compute(q, s2, k).fs == 0.0);
}

TEST_CASE("bonded smooth joint: tensile failure at sj_ten A, shear failure at sj_coh + sigma tan(sj_fa)") {
  const vec2 nj(0.0, 1.0), tj(1.0, 0.0);
  const vec2 n = rotate(nj, deg(-30));
  auto p = joint(nj, 0.5);
  p.sj_bonded = true;
  p.sj_ten = 2e6;
  p.sj_coh = 5e6;
  p.sj_fa = 30;
  SUBCASE("tension") {
    sj::state s{};
    const auto k0 = kin2(n, 0.0, vec2::Zero());
    sj::install(p, s, k0, vec2::Zero());
    CHECK(s.bonded);
    int c = 0;
    contact_force<dim2, double> f;
    do {
      ++c;
      f = sj::compute(p, s, kin2(n, 0.0, 2e-8 * nj));  // opening 2e-8 m per call
      if (f.failure == failure_mode::none) CHECK(f.fn == doctest::Approx(-kn * 2e-8 * c).epsilon(1e-9));
    } while (f.failure == failure_mode::none && c < 1000);
    REQUIRE(f.failure == failure_mode::tension);
    CHECK_FALSE(s.bonded);
    const auto r = sj::report(p, s, k0);
    CHECK(std::abs(-r.fn - p.sj_ten * A) <= 0.01 * p.sj_ten * A);
    CHECK(std::abs(-r.sigma - p.sj_ten) <= 0.01 * p.sj_ten);
    CHECK(std::abs(c * 2e-8 * kn - p.sj_ten * A) <= 0.01 * p.sj_ten * A);
    // Broken and open: no force, also not when pulled further.
    CHECK(f.fn == 0.0);
    CHECK(f.force.norm() == 0.0);
    const auto g = sj::compute(p, s, kin2(n, 0.0, 2e-8 * nj));
    CHECK(g.force.norm() == 0.0);
    CHECK(g.failure == failure_mode::none);
  }
  SUBCASE("shear under a compressive stress sigma = 5 MPa") {
    const double sigma = 5e6;
    sj::state s{};
    const auto k0 = kin2(n, 0.0, vec2::Zero());
    sj::install(p, s, k0, vec2::Zero());
    sj::compute(p, s, kin2(n, 0.0, -(sigma * A / kn) * nj));
    const double tau_c = p.sj_coh + sigma * std::tan(deg(p.sj_fa));  // 7.89 MPa
    int c = 0;
    contact_force<dim2, double> f;
    do {
      ++c;
      f = sj::compute(p, s, kin2(n, 0.0, 1e-7 * tj));  // 50 N of shear per call
    } while (f.failure == failure_mode::none && c < 1000);
    REQUIRE(f.failure == failure_mode::shear);
    const auto r = sj::report(p, s, k0);
    CHECK(r.sigma == doctest::Approx(sigma).epsilon(1e-9));
    CHECK(std::abs(r.tau - tau_c) <= 0.01 * tau_c);
    CHECK(std::abs(r.fs - tau_c * A) <= 0.01 * tau_c * A);
    // The same step continues unbonded: Coulomb cap sj_fric Fn.
    CHECK(f.slipping);
    CHECK(f.fs == doctest::Approx(0.5 * sigma * A).epsilon(1e-12));
    CHECK(f.fn == doctest::Approx(sigma * A).epsilon(1e-12));
  }
}

TEST_CASE("bonded smooth joint in a simulation: one crack event on the joint with its force at failure") {
  const vec2 nj(0.0, 1.0);
  sim2 sim;
  sim.settings.contact.contact = {.emod = 1e9, .kratio = 1.0, .fric = 0.5};
  sim.settings.timestep.dt = 1e-7;
  sim.particles.add({0.0, 0.0}, R, 2650);
  sim.particles.add({2 * R * std::sin(deg(25)), 2 * R * std::cos(deg(25))}, R, 2650);
  auto p = joint(nj);
  p.sj_bonded = true;
  p.sj_ten = 2e6;
  p.sj_coh = 50e6;
  const auto set = sim.add_joint_set(p);
  REQUIRE(sim.install_joint(set, {-3 * R, R}, {3 * R, R}, 1e-9) == 1);
  prescribe(sim, 0, vec2::Zero());
  prescribe(sim, 1, 0.2 * nj);  // opens the joint by 2e-8 m per step
  sim.run_until([&] { return sim.cracks.size() > 0; }, 1000);
  REQUIRE(sim.cracks.size() == 1);
  const auto& e = sim.cracks.events[0];
  CHECK(e.on_joint);
  CHECK(e.mode == failure_mode::tension);
  CHECK(e.particle_a == 0);
  CHECK(e.particle_b == 1);
  CHECK(std::abs(-e.fn - p.sj_ten * A) <= 0.01 * p.sj_ten * A);
  sim.run(10);
  CHECK(sim.cracks.size() == 1);
  CHECK(sim.joints.force[0].norm() == 0.0);
}

TEST_CASE("install_joint on a bonded 2 x N block turns exactly the contacts whose centre segment crosses it") {
  sim2 sim;
  sim.settings.contact.contact = {.emod = 1e9, .kratio = 1.0, .fric = 0.5};
  sim.settings.contact.bond = {.pb_emod = 1e9, .pb_ten = 1e7, .pb_coh = 1e7, .pb_fa = 30};
  sim.settings.timestep.dt = 1e-7;
  const int nx = 12;
  test::mech::hex_block(sim, nx, 2, R);
  rng g(11);
  const std::size_t bonds = sim.install_bonds(g, 1e-9);
  CHECK(bonds == std::size_t(2 * (nx - 1) + (2 * nx - 1)));  // row contacts + zig-zag between rows
  // An inclined segment that cuts row contacts and inter-row contacts.
  const vec2 a(3.3 * R, -0.9 * R), b(16.1 * R, 2.4 * R);
  std::size_t expected = 0;
  const auto& x = sim.particles.position;
  for (std::size_t i = 0; i < x.size(); ++i)
    for (std::size_t j = i + 1; j < x.size(); ++j)
      if ((x[i] - x[j]).norm() <= 2 * R + 1e-9 && test::mech::segments_cross(x[i], x[j], a, b)) ++expected;
  REQUIRE(expected > 4);
  const vec2 d = (b - a).normalized();
  const auto set = sim.add_joint_set(joint(vec2(-d.y(), d.x())));
  CHECK(sim.install_joint(set, a, b, 1e-9) == expected);
  CHECK(sim.joints.size() == expected);
  CHECK(sim.bond_count() == bonds - expected);
  std::size_t replaced = 0;
  for (std::size_t c = 0; c < sim.contacts.size(); ++c) replaced += (sim.contacts.flags[c] & contact_replaced) != 0;
  CHECK(replaced == expected);
  // Each joint pair straddles the segment.
  for (std::size_t c = 0; c < sim.joints.size(); ++c)
    CHECK(test::mech::segments_cross(x[sim.joints.pair[c].i], x[sim.joints.pair[c].j], a, b));
  // The block still holds together under a step: joints carry no force (installed stress-free).
  sim.run(2);
  for (std::size_t c = 0; c < sim.joints.size(); ++c) CHECK(sim.joints.force[c].norm() <= 1e-9);
}
