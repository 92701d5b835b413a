// SPDX-License-Identifier: MIT
// Bad input to walls and servos throws hfdem::invalid_parameter naming the parameter and value.
#include <doctest/doctest.h>

#include "support/invalid_input.hpp"

#include "support/mech_rigs.hpp"

#include <limits>
#include <string>

using namespace hfdem;
using test::mech::vec2;
using test::mech::vec3;

using test::nan_v;
using test::rejects;
using test::throws_named;

TEST_CASE("servo::params rejects NaN target, alpha outside (0, 1), non-positive speed cap") {
  using P = boundary::servo<dim2, double>::params;
  const P ok{.target_stress = 1e6, .alpha = 0.5, .max_velocity = 0.1};
  CHECK_NOTHROW(ok.validate());
  throws_named([&] { P p = ok; p.target_stress = nan_v; p.validate(); }, "target_stress", "nan");
  throws_named([&] { P p = ok; p.alpha = 0; p.validate(); }, "alpha", "0");
  throws_named([&] { P p = ok; p.alpha = 1.5; p.validate(); }, "alpha", "1.5");
  throws_named([&] { P p = ok; p.alpha = nan_v; p.validate(); }, "alpha", "nan");
  throws_named([&] { P p = ok; p.max_velocity = 0; p.validate(); }, "max_velocity", "0");
  throws_named([&] { P p = ok; p.max_velocity = -2; p.validate(); }, "max_velocity", "-2");
  // The simulation validates its servos at the first step.
  simulation<test::elastic_2d> sim;
  sim.settings.contact.contact = {.emod = 1e9};
  sim.add_wall(boundary::segment<double>({0, 0}, {1, 0}));
  boundary::servo<dim2, double> s;
  s.p.alpha = -1;
  sim.servos.push_back(s);
  throws_named([&] { sim.step(); }, "alpha", "-1");
}

TEST_CASE("walls reject NaN end points, zero length, zero or NaN normals and points") {
  throws_named([] { boundary::segment<double>({nan_v, 0}, {1, 0}); }, "wall end point", "nan");
  throws_named([] { boundary::segment<double>({0, 0}, {0, nan_v}); }, "wall end point", "nan");
  throws_named([] { boundary::segment<double>({1, 2}, {1, 2}); }, "wall length", "0");
  throws_named([] { boundary::plane<double>(vec3::Zero(), vec3::Zero()); }, "wall normal (norm)", "0");
  throws_named([] { boundary::plane<double>(vec3::Zero(), vec3(0, nan_v, 1)); }, "wall normal", "nan");
  throws_named([] { boundary::plane<double>(vec3(nan_v, 0, 0), vec3::UnitZ()); }, "wall point", "nan");
  const auto w = boundary::plane<double>(vec3(0, 0, 1), vec3(0, 0, 3));
  CHECK((w.normal - vec3::UnitZ()).norm() < 1e-15);  // normalised
  CHECK((w.closest_point(vec3(2, 3, 7)) - vec3(2, 3, 1)).norm() < 1e-15);
  const auto s = boundary::segment<double>({0, 0}, {2, 0});
  CHECK((s.closest_point(vec2(3, 1)) - vec2(2, 0)).norm() < 1e-15);  // clamped to the end
  CHECK((s.closest_point(vec2(0.5, -1)) - vec2(0.5, 0)).norm() < 1e-15);
}
