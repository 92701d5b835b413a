// SPDX-License-Identifier: MIT
// Every params struct of contact/ rejects bad input with hfdem::invalid_parameter naming the
// parameter and its value (STYLE: validate() with the core/error.hpp checks).
#include <doctest/doctest.h>

#include "support/invalid_input.hpp"

#include "support/mech_rigs.hpp"

#include <limits>
#include <string>

using namespace hfdem;
using test::mech::vec2;

using test::nan_v;
using test::rejects;
using test::throws_named;

TEST_CASE("linear::params rejects zero/negative moduli and stiffness, negative friction, bad dashpots, NaN") {
  using P = contact::linear<dim2, double>::params;
  const P ok{.emod = 1e9, .kratio = 2, .fric = 0.5};
  CHECK_NOTHROW(ok.validate());
  auto with = [&](auto f) { P p = ok; f(p); return p; };
  rejects(with([](P& p) { p.emod = 0; }), "emod", "0");
  rejects(with([](P& p) { p.emod = -1e9; }), "emod", "-1e+09");
  rejects(with([](P& p) { p.emod = nan_v; }), "emod", "nan");
  rejects(with([](P& p) { p.kratio = 0; }), "kratio", "0");
  rejects(with([](P& p) { p.kratio = -2; }), "kratio", "-2");
  rejects(with([](P& p) { p.fric = -0.1; }), "fric", "-0.1");
  rejects(with([](P& p) { p.fric = nan_v; }), "fric", "nan");
  rejects(with([](P& p) { p.dp_nratio = -0.5; }), "dp_nratio", "-0.5");
  rejects(with([](P& p) { p.dp_nratio = 1.5; }), "dp_nratio", "1.5");
  rejects(with([](P& p) { p.dp_sratio = nan_v; }), "dp_sratio", "nan");
  const P direct{.kn = 1e8, .ks = 5e7, .rule = contact::stiffness_rule::direct};
  CHECK_NOTHROW(direct.validate());
  P d1 = direct;
  d1.kn = 0;
  rejects(d1, "kn", "0");
  P d2 = direct;
  d2.ks = -3;
  rejects(d2, "ks", "-3");
  P d3 = direct;
  d3.kn = nan_v;
  rejects(d3, "kn", "nan");
}

TEST_CASE("parallel_bond::params rejects negative modulus/strengths, angle and mcf out of range, NaN") {
  using P = contact::parallel_bond<dim2, double>::params;
  const P ok{.pb_emod = 1e9, .pb_kratio = 1, .pb_ten = 1e6, .pb_coh = 1e6, .pb_fa = 30};
  CHECK_NOTHROW(ok.validate());
  auto with = [&](auto f) { P p = ok; f(p); return p; };
  rejects(with([](P& p) { p.pb_emod = -1; }), "pb_emod", "-1");
  rejects(with([](P& p) { p.pb_emod = nan_v; }), "pb_emod", "nan");
  rejects(with([](P& p) { p.pb_kratio = 0; }), "pb_kratio", "0");
  rejects(with([](P& p) { p.pb_ten = -5e6; }), "pb_ten", "-5e+06");
  rejects(with([](P& p) { p.pb_ten = nan_v; }), "pb_ten", "nan");
  rejects(with([](P& p) { p.pb_ten_sd = -1; }), "pb_ten_sd", "-1");
  rejects(with([](P& p) { p.pb_coh = -2; }), "pb_coh", "-2");
  rejects(with([](P& p) { p.pb_coh_sd = -3; }), "pb_coh_sd", "-3");
  rejects(with([](P& p) { p.pb_fa = -1; }), "pb_fa", "-1");
  rejects(with([](P& p) { p.pb_fa = 90; }), "pb_fa", "90");
  rejects(with([](P& p) { p.pb_fa = nan_v; }), "pb_fa", "nan");
  rejects(with([](P& p) { p.pb_mcf = -0.25; }), "pb_mcf", "-0.25");
  rejects(with([](P& p) { p.pb_mcf = 1.5; }), "pb_mcf", "1.5");
  rejects(with([](P& p) { p.pb_rmul = 0; }), "pb_rmul", "0");
  // A zero bond modulus is accepted while no bond exists, but installing a bond rejects it.
  P zero = ok;
  zero.pb_emod = 0;
  CHECK_NOTHROW(zero.validate());
  using pb = contact::parallel_bond<dim2, double>;
  pb::state s{};
  rng g(1);
  const auto k = test::mech::kin2(vec2::UnitX(), 0, vec2::Zero());
  CHECK_THROWS_WITH_AS(pb::install(zero, s, k, g), doctest::Contains("pb_emod"), invalid_parameter);
  simulation<test::elastic_2d> sim;
  sim.settings.contact.contact = {.emod = 1e9};
  sim.particles.add({0, 0}, 1e-3, 2650);
  sim.particles.add({2e-3, 0}, 1e-3, 2650);
  CHECK_THROWS_WITH_AS(sim.install_bonds(g, 1e-9), doctest::Contains("pb_emod"), invalid_parameter);
}

TEST_CASE("linear_parallel_bond::params validates both parts") {
  using P = contact::linear_parallel_bond<dim2, double>::params;
  P p{.contact = {.emod = 1e9}, .bond = {.pb_emod = 1e9, .pb_ten = 1e6, .pb_coh = 1e6}};
  CHECK_NOTHROW(p.validate());
  p.contact.fric = -1;
  rejects(p, "fric", "-1");
  p.contact.fric = 0;
  p.bond.pb_mcf = 2;
  rejects(p, "pb_mcf", "2");
}

TEST_CASE("smooth_joint::params rejects a non-unit or NaN normal, zero stiffness, negative strengths, NaN") {
  using P = contact::smooth_joint<dim2, double>::params;
  const P ok{.joint_normal = vec2(0.6, 0.8), .sj_kn = 1e11, .sj_ks = 5e10, .sj_ten = 1e6, .sj_coh = 1e6,
             .sj_fa = 20, .sj_fric = 0.7, .sj_da = 5};
  CHECK_NOTHROW(ok.validate());
  auto with = [&](auto f) { P p = ok; f(p); return p; };
  rejects(with([](P& p) { p.joint_normal = vec2(1, 1); }), "joint_normal (norm)", "1.414");
  rejects(with([](P& p) { p.joint_normal = vec2(nan_v, 1); }), "joint_normal", "nan");
  rejects(with([](P& p) { p.sj_kn = 0; }), "sj_kn", "0");
  rejects(with([](P& p) { p.sj_kn = nan_v; }), "sj_kn", "nan");
  rejects(with([](P& p) { p.sj_ks = -1; }), "sj_ks", "-1");
  rejects(with([](P& p) { p.sj_ten = -1; }), "sj_ten", "-1");
  rejects(with([](P& p) { p.sj_coh = -1; }), "sj_coh", "-1");
  rejects(with([](P& p) { p.sj_fa = 95; }), "sj_fa", "95");
  rejects(with([](P& p) { p.sj_fric = -0.2; }), "sj_fric", "-0.2");
  rejects(with([](P& p) { p.sj_fric = nan_v; }), "sj_fric", "nan");
  rejects(with([](P& p) { p.sj_da = -3; }), "sj_da", "-3");
  rejects(with([](P& p) { p.sj_rmul = -1; }), "sj_rmul", "-1");
  // add_joint_set validates.
  simulation<test::elastic_2d> sim;
  CHECK_THROWS_WITH_AS(sim.add_joint_set(with([](P& p) { p.sj_ks = 0; })), doctest::Contains("sj_ks"),
                       invalid_parameter);
}

TEST_CASE("a simulation validates its contact and wall laws at the first step") {
  simulation<test::elastic_2d> sim;
  sim.settings.contact.contact = {.emod = 1e9, .fric = -0.3};
  sim.particles.add({0, 0}, 1e-3, 2650);
  CHECK_THROWS_WITH_AS(sim.step(), doctest::Contains("fric"), invalid_parameter);
  simulation<test::elastic_2d> sim2;
  sim2.settings.contact.contact = {.emod = 1e9};
  sim2.settings.wall = {.emod = 1e9, .kratio = -1};
  sim2.add_wall(boundary::segment<double>({0, 0}, {1, 0}));
  sim2.particles.add({0.5, 0.5}, 1e-3, 2650);
  CHECK_THROWS_WITH_AS(sim2.step(), doctest::Contains("kratio"), invalid_parameter);
}
