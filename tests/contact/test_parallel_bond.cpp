// SPDX-License-Identifier: MIT
// Parallel bond on a two-disc rig driven by prescribed velocities (MODEL.md §3, §11 items 3-4):
// tensile failure at pb_ten A, the Coulomb envelope's tensile-side shear failure at
// pb_coh / tan(pb_fa), shear failure at pb_coh + sigma tan(pb_fa) under a held compression,
// bending failure at pb_ten I / R, M = -kn_bar I theta, the crack record, and what is left after
// breakage (the linear frictional contact, no re-bonding).
#include <doctest/doctest.h>

#include "support/mech_rigs.hpp"

using namespace hfdem;
using test::mech::prescribe;
using test::mech::vec2;
using sim2 = simulation<test::elastic_2d>;

namespace {

constexpr double R = 1e-3, rho = 2650, E = 1e9, Eb = 1e9, dt = 1e-7;
constexpr double kn_bar = Eb / (2 * R);  // MODEL.md §3.1 [Pa/m]
constexpr double A = 2 * R;              // bond area 2 R_bar t, t = 1 m
constexpr double I = 2.0 / 3.0 * R * R * R;

double tan_deg(double a) { return std::tan(a * pi / 180); }

/// Two discs of radius R on the x axis, centre distance 2R - overlap, bonded.
void two_bonded(sim2& sim, double ten, double coh, double fa, double overlap = 0, double fric = 0.5) {
  sim.settings.contact.contact = {.emod = E, .kratio = 1.0, .fric = fric};
  sim.settings.contact.bond = {.pb_emod = Eb, .pb_kratio = 1.0, .pb_ten = ten, .pb_coh = coh, .pb_fa = fa};
  sim.settings.timestep.dt = dt;
  sim.particles.add({0.0, 0.0}, R, rho);
  sim.particles.add({2 * R - overlap, 0.0}, R, rho);
  rng g(7);
  REQUIRE(sim.install_bonds(g, 1e-9) == 1);
  REQUIRE(sim.bond_count() == 1);
  prescribe(sim, 0, vec2::Zero());
  prescribe(sim, 1, vec2::Zero());
}

/// Run until the crack log is non-empty (at most max_steps).
void run_to_failure(sim2& sim, std::uint64_t max_steps) {
  sim.run_until([&] { return sim.cracks.size() > 0; }, max_steps);
  REQUIRE(sim.cracks.size() == 1);
}

}  // namespace

TEST_CASE("parallel bond in pure tension breaks at pb_ten x 2 R_bar t when pb_coh/tan(pb_fa) > pb_ten") {
  const double ten = 5e6, coh = 20e6, fa = 30;  // coh / tan(fa) = 34.6 MPa > 5 MPa: tension governs
  sim2 sim;
  two_bonded(sim, ten, coh, fa);
  const double v = 0.05;  // relative opening 5e-9 m per step; failure after ~2000 steps
  prescribe(sim, 0, vec2(-v / 2, 0));
  prescribe(sim, 1, vec2(v / 2, 0));
  // Before failure the bond pulls with kn_bar A delta (the linear part is separated).
  sim.run(1000);
  REQUIRE(sim.contacts.size() == 1);
  // Incremental law: after k steps the bond has seen k increments v dt, the opening the
  // positions now show.
  const double opening = (sim.particles.position[1].x() - sim.particles.position[0].x()) - 2 * R;
  CHECK(opening == doctest::Approx(1000 * v * dt).epsilon(1e-9));
  CHECK(sim.contacts.fn[0] == doctest::Approx(-kn_bar * A * opening).epsilon(1e-6));
  CHECK(sim.contacts.state[0].contact.fs.norm() == 0.0);

  run_to_failure(sim, 5000);
  const auto& e = sim.cracks.events[0];
  CHECK(e.mode == failure_mode::tension);
  CHECK_FALSE(e.tensile_side);
  CHECK_FALSE(e.on_joint);
  CHECK(std::abs(-e.fn - ten * A) <= 0.01 * ten * A);
  CHECK(std::abs(-e.sigma - ten) <= 0.01 * ten);
  CHECK(e.fs == 0.0);
  CHECK(e.size == doctest::Approx(2 * R));
  CHECK(e.particle_a == sim.particles.id[0]);
  CHECK(e.particle_b == sim.particles.id[1]);
  // The event sits at the contact point (middle of the gap for equal discs) on the line of centres.
  const vec2 mid = 0.5 * (sim.particles.position[0] + sim.particles.position[1]);
  CHECK((e.position - mid).norm() <= 2 * v * dt);  // the discs moved one step after the event
  CHECK((e.normal - vec2::UnitX()).norm() <= 1e-12);
  CHECK(sim.bond_count() == 0);
  // Broken: no tension is carried any more.
  sim.run(5);
  CHECK(sim.cracks.size() == 1);
  CHECK(sim.particles.force[1].norm() == 0.0);
  CHECK(sim.particles.force[0].norm() == 0.0);
}

TEST_CASE("parallel bond stiffness is fixed at installation: a later pb_emod acts on new bonds only") {
  sim2 sim;
  two_bonded(sim, 1e12, 1e12, 30);
  const double v = 0.05;
  prescribe(sim, 0, vec2(-v / 2, 0));
  prescribe(sim, 1, vec2(v / 2, 0));
  sim.run(100);
  const double fn100 = sim.contacts.fn[0];
  // 4 x the modulus after installation: the installed bond keeps kn_bar = Eb / (2R) (PFC pb_kn)
  sim.settings.contact.bond.pb_emod = 4 * Eb;
  sim.settings.contact.bond.pb_kratio = 3;
  sim.run(100);
  CHECK(sim.contacts.fn[0] == doctest::Approx(2 * fn100).epsilon(1e-9));  // same increments, twice the opening
  CHECK(sim.contacts.fn[0] == doctest::Approx(-kn_bar * A * 200 * v * dt).epsilon(1e-6));
  const auto& st = sim.contacts.state[0].bond;
  CHECK(st.kn == kn_bar);
  CHECK(st.ks == kn_bar);  // pb_kratio 1 at installation
  // the timestep estimate reads the same installed stiffness
  using pb = contact::parallel_bond<dim2, double>;
  const auto k = sim.pair_kinematics(0, 1, 0.0);
  const auto stiff = pb::stiffness(sim.settings.contact.bond, st, k);
  CHECK(stiff.kn == doctest::Approx(kn_bar * A).epsilon(1e-14));
  CHECK(stiff.krot == doctest::Approx(kn_bar * I).epsilon(1e-14));
  // a bond installed now takes the new modulus and ratio
  pb::state fresh;
  rng g(1);
  pb::install(sim.settings.contact.bond, fresh, k, g);
  CHECK(fresh.kn == doctest::Approx(4 * kn_bar).epsilon(1e-14));
  CHECK(fresh.ks == doctest::Approx(4 * kn_bar / 3).epsilon(1e-14));
}

TEST_CASE("parallel bond with pb_ten > pb_coh/tan(pb_fa) fails 'in shear' at -Fn/A = pb_coh/tan(pb_fa)") {
  const double ten = 50e6, coh = 20e6, fa = 30;
  const double sigma_eff = coh / tan_deg(fa);  // 34.64 MPa (MODEL.md §3.5 consequence)
  REQUIRE(sigma_eff < ten);
  sim2 sim;
  two_bonded(sim, ten, coh, fa);
  const double v = 0.5;  // 5e-8 m per step, failure after ~1400 steps
  prescribe(sim, 0, vec2(-v / 2, 0));
  prescribe(sim, 1, vec2(v / 2, 0));
  run_to_failure(sim, 5000);
  const auto& e = sim.cracks.events[0];
  CHECK(e.mode == failure_mode::shear);
  CHECK(e.tensile_side);
  CHECK(e.tau == 0.0);
  CHECK(std::abs(-e.fn / A - sigma_eff) <= 0.01 * sigma_eff);
  CHECK(std::abs(-e.sigma - sigma_eff) <= 0.01 * sigma_eff);
}

TEST_CASE("parallel bond sheared under a held compressive stress breaks at tau = pb_coh + sigma tan(pb_fa)") {
  const double ten = 5e6, coh = 20e6, fa = 30, sigma = 10e6;
  sim2 sim;
  two_bonded(sim, ten, coh, fa, 0.0, 0.0);
  // 1. Compress: 400 steps of 5e-8 m closing -> bond sigma = kn_bar * 2e-5 m = 10 MPa.
  prescribe(sim, 1, vec2(-0.5, 0));
  sim.run(400);
  prescribe(sim, 1, vec2::Zero());
  sim.run(1);
  const double sig_now = sim.contacts.state[0].bond.fn / A;
  CHECK(sig_now == doctest::Approx(sigma).epsilon(1e-9));
  CHECK(sim.cracks.size() == 0);  // no compressive failure
  // 2. Shear: B moves along the current tangent every step (the centre distance, hence the bond's
  //    normal force, stays as it is), 5e-8 m per step.
  const double vs = 0.5;
  std::uint64_t k = 0;
  for (; k < 5000 && sim.cracks.size() == 0; ++k) {
    const vec2 n = (sim.particles.position[1] - sim.particles.position[0]).normalized();
    prescribe(sim, 1, vec2(-n.y() * vs, n.x() * vs));
    sim.step();
  }
  REQUIRE(sim.cracks.size() == 1);
  const auto& e = sim.cracks.events[0];
  const double tau_c = coh + sigma * tan_deg(fa);  // 25.8 MPa
  CHECK(e.mode == failure_mode::shear);
  CHECK_FALSE(e.tensile_side);
  CHECK(e.sigma == doctest::Approx(sigma).epsilon(1e-6));
  CHECK(std::abs(e.tau - tau_c) <= 0.01 * tau_c);
  CHECK(std::abs(e.fs - tau_c * A) <= 0.01 * tau_c * A);
  // The shear path was ks_bar A s with s the tangential travel (ks_bar = kn_bar, kratio 1).
  CHECK(std::abs(double(k) * vs * dt * kn_bar - tau_c) <= 0.01 * tau_c);
}

TEST_CASE("parallel bond in bending: M = -kn_bar I theta, failure at M = pb_ten I / R (mcf = 1, Fn = 0)") {
  const double ten = 5e6, coh = 200e6, fa = 30, U0 = 1e-6;  // start overlapping by U0
  sim2 sim;
  two_bonded(sim, ten, coh, fa, U0);
  const double w = 50.0;  // counter-rotation: relative rotation 2 w dt = 1e-5 rad per step, no shear
  prescribe(sim, 0, vec2::Zero(), -w);
  prescribe(sim, 1, vec2::Zero(), w);
  sim.run(300);
  {
    // Incremental law: k steps of 2 w dt, the relative rotation the particles now show.
    const double theta_used = sim.particles.rotation[1] - sim.particles.rotation[0];
    CHECK(theta_used == doctest::Approx(300 * 2 * w * dt).epsilon(1e-9));
    CHECK(sim.contacts.state[0].bond.moment == doctest::Approx(-kn_bar * I * theta_used).epsilon(1e-9));
    CHECK(sim.contacts.state[0].bond.fn == 0.0);
    CHECK(sim.contacts.state[0].bond.fs.norm() <= 1e-12);
    // The couple reaches the particles: M_B = M_bar, M_A = -M_bar (no lever-arm part, F along n).
    CHECK(sim.particles.moment[1] == doctest::Approx(-kn_bar * I * theta_used).epsilon(1e-9));
    CHECK(sim.particles.moment[0] == doctest::Approx(kn_bar * I * theta_used).epsilon(1e-9));
    // Total normal force = linear part kn U0 (bond fn 0).
    CHECK(sim.contacts.fn[0] == doctest::Approx(E * U0).epsilon(1e-12));
  }
  run_to_failure(sim, 5000);
  const auto& e = sim.cracks.events[0];
  const double m_fail = ten * I / R;  // 3.33 N m
  CHECK(e.mode == failure_mode::tension);
  CHECK(std::abs(e.moment - m_fail) <= 0.01 * m_fail);
  CHECK(e.fn == 0.0);
  CHECK(e.particle_a == 0);
  CHECK(e.particle_b == 1);
  // Contact point of overlapping equal discs: x_A + (R - U/2) n, the middle.
  CHECK((e.position - vec2(R - U0 / 2, 0)).norm() <= 1e-15);

  // After breakage the linear frictional contact remains: Fn = kn U0, no couple.
  prescribe(sim, 0, vec2::Zero());
  prescribe(sim, 1, vec2::Zero());
  sim.run(3);
  REQUIRE(sim.contacts.size() == 1);
  CHECK(sim.contacts.fn[0] == doctest::Approx(E * U0).epsilon(1e-12));
  CHECK(std::abs(sim.particles.moment[1]) <= 1e-12);
  CHECK(sim.bond_count() == 0);

  // Never re-bonds: pull apart (no tension), press together again (only kn U), log unchanged.
  prescribe(sim, 1, vec2(0.1, 0));
  sim.run(100);  // 1e-6 m of opening: gap 0
  prescribe(sim, 1, vec2(0.1, 0));
  sim.run(100);  // gap 1e-6 m
  CHECK(sim.particles.force[1].norm() == 0.0);  // a bond would pull with kn_bar A 1e-6 = 1e3 N
  prescribe(sim, 1, vec2(-0.1, 0));
  sim.run(300);
  prescribe(sim, 1, vec2::Zero());
  sim.run(1);
  const double U = 2 * R - (sim.particles.position[1] - sim.particles.position[0]).norm();
  REQUIRE(U > 0);
  REQUIRE(sim.contacts.size() == 1);
  CHECK(sim.contacts.fn[0] == doctest::Approx(E * U).epsilon(1e-9));
  CHECK(sim.bond_count() == 0);
  CHECK(sim.cracks.size() == 1);
}

TEST_CASE("parallel bond 3D: a sphere pair in tension breaks at pb_ten x pi R_bar^2") {
  using sim3 = simulation<test::elastic_3d>;
  using v3 = vec<dim3, double>;
  sim3 sim;
  const double ten = 5e6;
  sim.settings.contact.contact = {.emod = E, .kratio = 1.0, .fric = 0.5};
  sim.settings.contact.bond = {.pb_emod = Eb, .pb_kratio = 1.0, .pb_ten = ten, .pb_coh = 200e6, .pb_fa = 30};
  sim.settings.timestep.dt = dt;
  sim.particles.add(v3::Zero(), R, rho);
  sim.particles.add(v3(2 * R, 0, 0), R, rho);
  rng g(3);
  REQUIRE(sim.install_bonds(g, 1e-9) == 1);
  prescribe(sim, 0, v3(-0.025, 0, 0));
  prescribe(sim, 1, v3(0.025, 0, 0));
  sim.run_until([&] { return sim.cracks.size() > 0; }, 10000);
  REQUIRE(sim.cracks.size() == 1);
  const auto& e = sim.cracks.events[0];
  const double area = pi * R * R;
  CHECK(e.mode == failure_mode::tension);
  CHECK(std::abs(-e.fn - ten * area) <= 0.01 * ten * area);
  CHECK(sim.bond_count() == 0);
}

TEST_CASE("crack modes (MODEL.md §3.5, §9): tension, shear under compression and shear with a small tension are counted apart") {
  // Three two-disc rigs broken by constructed loads, their crack events gathered in one log.
  const double ten = 5e6, coh = 20e6, fa = 30;  // coh / tan(fa) = 34.6 MPa > ten: tension fires first when pulled
  crack_log<dim2, double> log;
  // (1) pure tension: the tensile criterion fires at -sigma = pb_ten
  {
    sim2 sim;
    two_bonded(sim, ten, coh, fa);
    prescribe(sim, 0, vec2(-0.025, 0));
    prescribe(sim, 1, vec2(0.025, 0));
    run_to_failure(sim, 5000);
    const auto& e = sim.cracks.events[0];
    CHECK(mode_of(e) == crack_mode::tensile);
    CHECK(std::abs(-e.sigma - ten) <= 0.01 * ten);
    log.events.push_back(e);
  }
  // Shear at a held normal stress: B moves along the current tangent every step (centre
  // distance unchanged), 5e-8 m per step, until the bond breaks.
  auto shear_at = [&](double closing_steps, double v_normal) {
    sim2 sim;
    two_bonded(sim, ten, coh, fa, 0.0, 0.0);
    prescribe(sim, 1, vec2(v_normal, 0));
    sim.run(std::uint64_t(closing_steps));
    prescribe(sim, 1, vec2::Zero());
    sim.run(1);
    const double sig = sim.contacts.state[0].bond.fn / A;
    REQUIRE(sim.cracks.size() == 0);
    for (std::uint64_t k = 0; k < 5000 && sim.cracks.size() == 0; ++k) {
      const vec2 n = (sim.particles.position[1] - sim.particles.position[0]).normalized();
      prescribe(sim, 1, vec2(-n.y() * 0.5, n.x() * 0.5));
      sim.step();
    }
    REQUIRE(sim.cracks.size() == 1);
    return std::make_pair(sim.cracks.events[0], sig);
  };
  // (2) shear under compression: 400 steps of 5e-8 m closing = +10 MPa
  {
    const auto [e, sig] = shear_at(400, -0.5);
    CHECK(sig == doctest::Approx(10e6).epsilon(1e-9));
    CHECK(mode_of(e) == crack_mode::shear);
    CHECK(std::abs(e.tau - (coh + sig * tan_deg(fa))) <= 0.01 * (coh + sig * tan_deg(fa)));
    log.events.push_back(e);
  }
  // (3) shear with a small tension: 80 steps of 5e-8 m opening = -2 MPa (below pb_ten = 5 MPa,
  //     so the tensile criterion does not fire); tau_c = coh - 2 MPa tan(fa) = 18.8 MPa
  {
    const auto [e, sig] = shear_at(80, 0.5);
    CHECK(sig == doctest::Approx(-2e6).epsilon(1e-9));
    CHECK(mode_of(e) == crack_mode::shear_tensile_side);
    CHECK(e.tensile_side);
    const double tau_c = coh + sig * tan_deg(fa);
    CHECK(std::abs(e.tau - tau_c) <= 0.01 * tau_c);
    log.events.push_back(e);
  }
  const auto c = log.count_modes();
  CHECK(c.tensile == 1);
  CHECK(c.shear == 1);
  CHECK(c.shear_tensile_side == 1);
  CHECK(c.total() == log.size());
  // the criterion alone (failure_mode) counts both shear breaks as shear
  CHECK(log.count(failure_mode::shear) == 2);
  CHECK(log.count_modes(1).tensile == 0);  // from the second event on
  CHECK(log.count_modes(1).total() == 2);
}
