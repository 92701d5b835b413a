// SPDX-License-Identifier: MIT
// coupled_flow (flow/coupling.hpp): SPEC R2 linear flow on a coarse rigid packing against the
// series solution (MODEL.md §10.3), pressure forces through the coupling (§8.6, §11.8), a
// broken bond's pipe persisting with w = w0 + m_w g (§8.3), the mass ledger of a coupled run
// with moving discs (§8.4), the pipe -> contact map across contact-list rebuilds, bad input.
#include <doctest/doctest.h>

#include <hfdem/analysis/linear_flow.hpp>
#include <hfdem/flow/aperture/constant_aperture.hpp>
#include <hfdem/flow/aperture/residual_closure.hpp>
#include <hfdem/flow/coupling.hpp>
#include <hfdem/flow/explicit_solver.hpp>
#include <hfdem/flow/implicit_solver.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

#include "support/coupling_rigs.hpp"

using namespace hfdem;
using namespace hfdem::flow;
using test::coupling::vec2;

namespace {

using rigid_sim = simulation<test::coupling::rigid_2d>;
using damped_sim = simulation<test::coupling::damped_2d>;

/// SPEC R2 linear flow on n x n rigid discs of radius R; returns the worst RMS of P_D.
template <class Solver>
double linear_flow_worst_rms(int n, double R, double* k_out = nullptr) {
  rigid_sim sim;
  test::coupling::rock_params(sim, 1e-6);
  sim.settings.contact_margin = 1e-6 * R;
  test::coupling::square_lattice(sim, n, n, R, true);
  const double L = 2 * R * (n - 1), mu = 1, Kf = 1e9, phi = 0.2, P1 = 5e6;
  const double k_in = 2.67e3 * 9.869233e-16;
  const double w = std::cbrt(24 * R * k_in);
  coupling_params<double> cp{.fluid = {.bulk_modulus = Kf, .viscosity = mu, .pressure_floor = false},
                             .initial_pressure = P1,
                             .gap_tolerance = 1e-6 * R,
                             .storage_porosity = phi,
                             .reservoir_pipe_length_scale = 0.5,
                             .sides = {.left = side_condition<double>::fixed(P1),
                                       .right = side_condition<double>::fixed(0.0),
                                       .bottom = side_condition<double>::closed(),
                                       .top = side_condition<double>::closed()}};
  coupled_flow<rigid_sim, constant_aperture, Solver> cf(sim, cp, {.aperture = w}, flow_only{});
  REQUIRE(cf.network().num_domains() == std::size_t((n - 1) * (n - 1)));
  // storage: K_eff / K_f = pore area / (phi x polygon area) = (4 - pi) / (4 phi) on a square lattice
  CHECK(cf.effective_bulk_modulus() == doctest::Approx(Kf * (4 - pi) / (4 * phi)).epsilon(1e-9));
  const std::vector<double> times = {67, 267, 667, 1467, 3067, 15067};
  std::vector<std::vector<double>> snap;
  const bool implicit = std::is_same_v<Solver, implicit_solver<double>>;
  for (double t : times) {
    if (implicit) {
      while (cf.flow_time() < t) {
        const double h = std::min(std::max(0.5, 0.02 * cf.flow_time()), t - cf.flow_time());
        cf.flow_step(h);
      }
    } else {
      cf.run_until(t);
    }
    CHECK(cf.flow_time() == t);   // the clock lands exactly on the requested time
    snap.push_back(cf.state().pressure);
  }
  // towards steady state (t_D ~ 6)
  if (implicit) for (int k = 0; k < 40; ++k) cf.flow_step(2000.0);
  else cf.run_until(cf.flow_time() + 80000.0);
  const double q = cf.state().reservoir_flow_rate[std::size_t(cf.reservoir_of(1))];
  CHECK(-cf.state().reservoir_flow_rate[std::size_t(cf.reservoir_of(0))] == doctest::Approx(q).epsilon(1e-6));
  const double k = analysis::darcy_linear_permeability(q, L, P1, mu, L);
  if (k_out) *k_out = k;
  // the square network's permeability is w^3 / (24 R) (independent derivation, not the input k)
  CHECK(k == doctest::Approx(w * w * w / (24 * R)).epsilon(1e-6));
  const auto& led = cf.state().ledger;
  CHECK(std::abs(led.imbalance()) < 1e-9 * led.scale());
  double worst = 0;
  const auto x = std::span<const vec2>(sim.particles.position);
  for (std::size_t j = 0; j < times.size(); ++j) {
    const double tD = analysis::linear_flow_td(k, times[j], phi, mu, 1 / Kf, L);
    double s2 = 0;
    for (std::size_t d = 0; d < cf.network().num_domains(); ++d) {
      const double xD = std::clamp((cf.network().centroid(d, x).x() - R) / L, 0.0, 1.0);
      const double e = (P1 - snap[j][d]) / P1 - analysis::linear_flow_pd(xD, tD);
      s2 += e * e;
    }
    worst = std::max(worst, std::sqrt(s2 / double(cf.network().num_domains())));
  }
  return worst;
}

}  // namespace

TEST_CASE("coupled_flow: coarse SPEC R2 linear flow meets the RMS bound 0.02 with both solvers") {
  // 15 x 15 discs of R = 0.5 m: a 15 m packing whose boundary centre lines are 14 m apart
  SUBCASE("implicit") { CHECK(linear_flow_worst_rms<implicit_solver<double>>(15, 0.5) < 0.02); }
  SUBCASE("explicit") { CHECK(linear_flow_worst_rms<explicit_solver<double>>(15, 0.5) < 0.02); }
}

TEST_CASE("coupled_flow: uniform pressure in a closed bonded patch pushes the walls with P x length") {
  const int n = 6;
  const double R = 0.01, P0 = 1e5;
  damped_sim sim;
  test::coupling::rock_params(sim, 2e-6);
  // soft bonds (pb_emod << wall stiffness): the bonds that hold the outer discs carry almost no
  // tension, so the walls take the whole fluid push (with stiff bonds they share it)
  sim.settings.contact.bond.pb_emod = 1e6;
  sim.settings.contact_margin = 1e-6 * R;
  test::coupling::square_lattice(sim, n, n, R);
  test::coupling::box_walls(sim, 2 * R * n, 2 * R * n);
  rng g(5);
  REQUIRE(sim.install_bonds(g, 1e-9 * R) == std::size_t(2 * n * (n - 1)));
  // K_f small: the fluid stiffness K_f (2R)^2 / V_d stays far below the contact stiffness, so the
  // staggered (sub-cycled) coupling is stable (docs/flow.md)
  coupling_params<double> cp{.fluid = {.bulk_modulus = 1e6, .viscosity = 1e-3, .pressure_floor = false},
                             .initial_pressure = P0,
                             .sides = {.left = side_condition<double>::closed(),
                                       .right = side_condition<double>::closed(),
                                       .bottom = side_condition<double>::closed(),
                                       .top = side_condition<double>::closed()}};
  coupled_flow<damped_sim, constant_aperture, implicit_solver<double>> cf(sim, cp, {.aperture = 1e-6},
                                                                          sub_cycled{.n_mech = 100});
  REQUIRE(cf.network().num_domains() == std::size_t((n - 1) * (n - 1)));
  REQUIRE(cf.network().num_pipes() == std::size_t(2 * (n - 1) * (n - 2)));   // internal only, sealed
  for (int c = 0; c < 60; ++c) cf.advance(1e-3);
  // uniform pressure (closed, equal volumes): every domain at the same P
  const auto& P = cf.state().pressure;
  double Pm = 0;
  for (double p : P) Pm += p / double(P.size());
  for (double p : P) CHECK(p == doctest::Approx(Pm).epsilon(1e-3));
  CHECK(Pm == doctest::Approx(P0).epsilon(0.05));   // the patch barely deforms
  // the pressurised region spans (n - 1) 2R between the outer centre lines (MODEL.md §8.6)
  const double F = Pm * 2 * R * (n - 1) * sim.particles.thickness;
  for (std::size_t w = 0; w < 4; ++w) CHECK(sim.walls[w].normal_force == doctest::Approx(F).epsilon(0.01));
  // the fluid force written into applied_force sums to zero (momentum), and is all there is
  vec2 sum = vec2::Zero();
  for (std::size_t i = 0; i < sim.particles.size(); ++i) {
    sum += sim.particles.applied_force[i];
    CHECK((sim.particles.applied_force[i] - cf.fluid_forces()[i]).norm() < 1e-9 * F);
  }
  CHECK(sum.norm() < 1e-9 * F);
  // other applied forces are kept: add a load, step the flow, the load is still there
  sim.particles.applied_force[0] += vec2(3.0, 0.0);
  cf.flow_step(1e-3);
  CHECK((sim.particles.applied_force[0] - cf.fluid_forces()[0] - vec2(3.0, 0.0)).norm() < 1e-9 * F);
}

TEST_CASE("coupled_flow: a broken bond's pipe persists and opens as w0 + m_w g (MODEL.md §8.3)") {
  // 3 x 4 discs; rows 0-1 held, rows 2-3 pulled up: the vertical bonds between rows 1 and 2 break.
  const int nx = 3, ny = 4;
  const double R = 0.01, v = 0.5, dt = 1e-6;
  damped_sim sim;
  test::coupling::rock_params(sim, dt, 1e5, 1e5);
  sim.settings.search.skin = 0.05 * R;
  test::coupling::square_lattice(sim, nx, ny, R);
  rng g(9);
  REQUIRE(sim.install_bonds(g, 1e-9 * R) > 0);
  for (std::size_t i = 0; i < sim.particles.size(); ++i) {
    sim.particles.fixity[i] = fix_all;
    sim.particles.velocity[i] = i >= std::size_t(2 * nx) ? vec2(0, v) : vec2::Zero();
  }
  const residual_closure::params lp{.residual_aperture = 1e-5, .half_closure_force = 1e3, .tension_multiplier = 0.5};
  coupling_params<double> cp{.fluid = {.bulk_modulus = 1e9, .viscosity = 1e-3, .pressure_floor = false},
                             .initial_pressure = 0};
  coupled_flow<damped_sim, residual_closure, implicit_solver<double>> cf(sim, cp, lp, sub_cycled{.n_mech = 20});
  // the pipe on the middle vertical edge (1,1)-(1,2) joins domains (0,1) and (1,1)
  const std::size_t a = std::size_t(nx + 1), b = std::size_t(2 * nx + 1);
  std::size_t pipe = no_index;
  for (std::size_t k = 0; k < cf.network().num_pipes(); ++k) {
    const auto& p = cf.network().pipes()[k];
    if (!p.to_reservoir && std::min(p.i, p.j) == a && std::max(p.i, p.j) == b) pipe = k;
  }
  REQUIRE(pipe != no_index);
  const std::size_t e = cf.network().pipes()[pipe].edge;
  const std::size_t pipes_before = cf.network().num_pipes();
  const auto rebuilds0 = sim.rebuild_count;
  for (int c = 0; c < 200; ++c) cf.advance(0.5);   // 4000 steps: opening 2 mm = 0.2 R
  REQUIRE(sim.cracks.size() >= std::size_t(nx));
  CHECK(sim.rebuild_count > rebuilds0 + 5);         // the Verlet list was rebuilt on the way
  // crack times come from the fluid clock: multiples of the 0.5 s flow step, not the mechanical time
  for (const auto& ev : sim.cracks.events) {
    CHECK(std::abs(ev.time / 0.5 - std::round(ev.time / 0.5)) < 1e-9);
    CHECK(ev.time <= cf.flow_time());
  }
  CHECK(cf.network().num_pipes() == pipes_before);
  const std::size_t c = cf.edge_contact(e);
  REQUIRE(c < sim.contacts.size());                  // pinned: the contact survived the gap
  CHECK(sim.contacts.pair[c].i == a);
  CHECK(sim.contacts.pair[c].j == b);
  CHECK((sim.contacts.flags[c] & contact_pinned) != 0);
  cf.prepare();
  const double gap = (sim.particles.position[b] - sim.particles.position[a]).norm() - 2 * R;
  CHECK(gap == doctest::Approx(4000 * v * dt).epsilon(1e-6));
  const auto& in = cf.aperture_inputs()[e];
  CHECK_FALSE(in.bond_intact);
  CHECK(in.normal_force == 0.0);
  CHECK(in.gap == doctest::Approx(gap).epsilon(1e-12));
  CHECK(cf.state().aperture[pipe] == doctest::Approx(1e-5 + 0.5 * gap).epsilon(1e-12));
  // an intact horizontal bond in the held bottom group keeps the residual aperture (F = 0)
  for (std::size_t k = 0; k < cf.network().num_pipes(); ++k) {
    const auto& p = cf.network().pipes()[k];
    if (std::max(p.i, p.j) < std::size_t(2 * nx) && cf.aperture_inputs()[p.edge].bond_intact)
      CHECK(cf.state().aperture[k] == doctest::Approx(1e-5).epsilon(1e-9));
  }
}

TEST_CASE("coupled_flow: mass balance of a coupled run with moving discs within 1e-9") {
  const int n = 8;
  const double R = 0.01;
  damped_sim sim;
  test::coupling::rock_params(sim, 2e-6);
  sim.settings.contact_margin = 1e-6 * R;
  sim.settings.search.skin = 0.02 * R;
  test::coupling::square_lattice(sim, n, n, R);
  test::coupling::box_walls(sim, 2 * R * n, 2 * R * n);
  rng g(3);
  sim.install_bonds(g, 1e-9 * R);
  sim.walls[3].velocity = vec2(0, -0.05);   // the top wall squeezes the patch
  coupling_params<double> cp{.fluid = {.bulk_modulus = 1e8, .viscosity = 1e-3, .pressure_floor = false},
                             .initial_pressure = 1e5,
                             .sides = {.left = side_condition<double>::fixed(0.0),
                                       .right = side_condition<double>::closed(),
                                       .bottom = side_condition<double>::closed(),
                                       .top = side_condition<double>::closed()}};
  SUBCASE("implicit, sub-cycled") {
    coupled_flow<damped_sim, residual_closure, implicit_solver<double>> cf(
        sim, cp, {.residual_aperture = 2e-6, .half_closure_force = 1e4}, sub_cycled{.n_mech = 10});
    for (int c = 0; c < 100; ++c) cf.advance(1e-4);
    const auto& L = cf.state().ledger;
    CHECK(std::abs(L.volume_change) > 1e-3 * std::abs(L.compressed));   // the discs really moved
    CHECK(std::abs(L.boundary_outflow) > 0);
    CHECK(std::abs(L.imbalance()) < 1e-9 * L.scale());
  }
  SUBCASE("explicit, lock-step") {
    coupled_flow<damped_sim, residual_closure, explicit_solver<double>> cf(
        sim, cp, {.residual_aperture = 2e-6, .half_closure_force = 1e4}, lock_step{});
    for (int c = 0; c < 1000; ++c) cf.advance();
    CHECK(cf.flow_time() == doctest::Approx(1000 * 2e-6).epsilon(1e-12));   // both clocks advance by dt
    CHECK(cf.flow_time() == doctest::Approx(sim.time).epsilon(1e-12));
    const auto& L = cf.state().ledger;
    CHECK(std::abs(L.volume_change) > 0);
    CHECK(std::abs(L.imbalance()) < 1e-9 * L.scale());
  }
}

TEST_CASE("coupled_flow: the pipe -> contact map is refreshed at every contact-list rebuild") {
  const int n = 6;
  const double R = 0.01;
  damped_sim sim;
  test::coupling::rock_params(sim, 1e-6);
  sim.settings.search.skin = 0.01 * R;
  test::coupling::square_lattice(sim, n, n, R);
  rng g(1);
  sim.install_bonds(g, 1e-9 * R);
  // a loose disc that travels through the patch's neighbourhood creates and drops candidate
  // pairs, so the contact indices shift at each rebuild
  const std::size_t loose = sim.particles.add(vec2(0.0, -R - 3e-3 * R), R, 2650);
  for (std::size_t i = 0; i < sim.particles.size(); ++i) {
    sim.particles.fixity[i] = fix_all;
    const vec2 x = sim.particles.position[i];
    sim.particles.velocity[i] = i == loose ? vec2(10.0, 0.0) : vec2(0.02 * (x.x() - n * R), 0.01 * (x.y() - n * R));
  }
  sim.invalidate();
  coupled_flow<damped_sim, constant_aperture, implicit_solver<double>> cf(
      sim, {.fluid = {.bulk_modulus = 1e9, .viscosity = 1e-3}, .initial_pressure = 0}, {.aperture = 1e-6},
      sub_cycled{.n_mech = 25});
  const auto r0 = sim.rebuild_count;
  const std::size_t n0 = sim.contacts.size();
  std::size_t checked = 0, shifted = 0;
  for (int c = 0; c < 80; ++c) {
    cf.advance(1.0);
    shifted += sim.contacts.size() != n0;
    cf.prepare();
    for (const auto& p : cf.network().pipes()) {
      const search::pair_ij key{std::uint32_t(std::min(p.i, p.j)), std::uint32_t(std::max(p.i, p.j))};
      const std::size_t want = sim.contacts.find(key);
      REQUIRE(want < sim.contacts.size());   // pinned contacts never disappear
      CHECK(cf.edge_contact(p.edge) == want);
      ++checked;
    }
  }
  CHECK(sim.rebuild_count >= r0 + 5);
  CHECK(shifted > 0);   // candidates of the loose disc came and went: indices really moved
  CHECK(checked > 0);
}

TEST_CASE("coupled_flow: bad parameters throw invalid_parameter naming the parameter") {
  rigid_sim sim;
  test::coupling::rock_params(sim, 1e-6);
  test::coupling::square_lattice(sim, 3, 3, 0.1, true);
  using cf_t = coupled_flow<rigid_sim, constant_aperture, implicit_solver<double>>;
  auto make = [&](coupling_params<double> p) { cf_t cf(sim, p, {.aperture = 1e-6}, flow_only{}); };
  CHECK_THROWS_WITH_AS(make({.gap_tolerance = -1.0}), doctest::Contains("gap_tolerance"), invalid_parameter);
  CHECK_THROWS_WITH_AS(make({.storage_porosity = 1.5}), doctest::Contains("storage_porosity"), invalid_parameter);
  CHECK_THROWS_WITH_AS(make({.reservoir_pipe_length_scale = 0.0}), doctest::Contains("reservoir_pipe_length_scale"),
                       invalid_parameter);
  CHECK_THROWS_WITH_AS(make({.fluid = {.viscosity = -1.0}}), doctest::Contains("viscosity"), invalid_parameter);
  CHECK_THROWS_WITH_AS(cf_t(sim, {}, {.aperture = 0.0}, flow_only{}), doctest::Contains("aperture"),
                       invalid_parameter);
  CHECK_THROWS_WITH_AS(cf_t(sim, {}, {.aperture = 1e-6}, sub_cycled{.n_mech = 0}), doctest::Contains("n_mech"),
                       invalid_parameter);
  cf_t ok(sim, {}, {.aperture = 1e-6}, flow_only{});
  CHECK_THROWS_WITH_AS(ok.set_wellbore_rate(1.0), doctest::Contains("wellbore_point"), invalid_parameter);
  CHECK(sim.event_clock != nullptr);
}
