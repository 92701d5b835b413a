// SPDX-License-Identifier: MIT
// Core: particle store (mass and inertia formulas of MODEL.md §0, bad input, compaction keeps
// persistent ids), error messages, the shear rotation helper, 3D cross products, crack log.
#include <doctest/doctest.h>

#include "support/invalid_input.hpp"

#include "support/mech_rigs.hpp"

#include <Eigen/Geometry>

#include <limits>
#include <string>

using namespace hfdem;
using test::mech::vec2;
using test::mech::vec3;

using test::nan_v;
using test::rejects;
using test::throws_named;

TEST_CASE("particle_store: disc m = rho pi R^2 t, I = m R^2 / 2, sphere m = 4/3 pi R^3 rho, I = 2/5 m R^2") {
  particle_store<dim2, double> ps;
  ps.thickness = 0.5;
  const auto i = ps.add({1, 2}, 0.01, 2650);
  CHECK(ps.mass[i] == doctest::Approx(2650 * pi * 1e-4 * 0.5).epsilon(1e-15));
  CHECK(ps.inertia[i] == doctest::Approx(0.5 * ps.mass[i] * 1e-4).epsilon(1e-15));
  CHECK(ps.inertial_mass[i] == ps.mass[i]);
  ps.set_radius(i, 0.02);
  CHECK(ps.mass[i] == doctest::Approx(2650 * pi * 4e-4 * 0.5).epsilon(1e-15));
  particle_store<dim3, double> p3;
  p3.add(vec3(0, 0, 0), 0.01, 2000);
  CHECK(p3.mass[0] == doctest::Approx(4.0 / 3.0 * pi * 1e-6 * 2000).epsilon(1e-15));
  CHECK(p3.inertia[0] == doctest::Approx(0.4 * p3.mass[0] * 1e-4).epsilon(1e-15));
}

TEST_CASE("particle_store::add rejects zero, negative and NaN radius, bad density and position") {
  particle_store<dim2, double> ps;
  throws_named([&] { ps.add({0, 0}, 0.0, 2650); }, "radius", "0");
  throws_named([&] { ps.add({0, 0}, -1e-3, 2650); }, "radius", "-0.001");
  throws_named([&] { ps.add({0, 0}, nan_v, 2650); }, "radius", "nan");
  throws_named([&] { ps.add({0, 0}, 1e-3, 0.0); }, "density", "0");
  throws_named([&] { ps.add({0, 0}, 1e-3, -5.0); }, "density", "-5");
  throws_named([&] { ps.add({nan_v, 0}, 1e-3, 2650); }, "position", "nan");
  CHECK(ps.size() == 0);  // nothing half-added
  ps.add({0, 0}, 1e-3, 2650);
  throws_named([&] { ps.set_radius(0, -2.0); }, "radius", "-2");
  CHECK(ps.radius[0] == 1e-3);
}

TEST_CASE("particle_store::compact keeps order and persistent ids") {
  particle_store<dim2, double> ps;
  for (int k = 0; k < 5; ++k) ps.add({double(k), 0}, 1e-3 * (k + 1), 2650);
  const auto map = ps.compact({true, false, true, false, true});
  REQUIRE(ps.size() == 3);
  CHECK(map[0] == 0);
  CHECK(map[1] == UINT32_MAX);
  CHECK(map[2] == 1);
  CHECK(map[4] == 2);
  CHECK(ps.id[1] == 2);
  CHECK(ps.id[2] == 4);
  CHECK(ps.radius[2] == 5e-3);
  CHECK(ps.position[1].x() == 2.0);
  CHECK(ps.add({9, 9}, 1e-3, 2650) == 3);
  CHECK(ps.id[3] == 5);  // ids are never reused
}

TEST_CASE("error messages name the parameter, the shortest value and the range") {
  try {
    require_positive("pb_ten", -1e-6);
    FAIL("no throw");
  } catch (const invalid_parameter& e) {
    CHECK(std::string(e.what()) == "hfdem: parameter 'pb_ten' = -1e-06 is outside the allowed range (0, inf)");
  }
  CHECK_THROWS_WITH_AS(require_closed("pb_mcf", 1.25, 0, 1), "hfdem: parameter 'pb_mcf' = 1.25 is outside the allowed range [0, 1]",
                       invalid_parameter);
  CHECK_THROWS_AS(require_non_negative("x", std::numeric_limits<double>::infinity()), invalid_parameter);
  CHECK_THROWS_AS(require_open("x", 1.0, 0, 1), invalid_parameter);
  CHECK_NOTHROW(require_at_least("x", 2.0, 2.0));
}

TEST_CASE("rotate_into_plane keeps the magnitude and removes the normal part, 3D cross products") {
  vec2 fs(3, 4);
  const vec2 n = vec2(1, 1).normalized();
  rotate_into_plane<dim2, double>(fs, n);
  CHECK(fs.norm() == doctest::Approx(5.0).epsilon(1e-15));
  CHECK(std::abs(fs.dot(n)) < 1e-14);
  vec2 zero = vec2::Zero();
  rotate_into_plane<dim2, double>(zero, n);
  CHECK(zero.norm() == 0.0);
  const vec3 w(0.3, -1.2, 2.0), r(1.5, 0.25, -0.75);
  CHECK((cross(w, r) - w.cross(r)).norm() < 1e-15);
  CHECK((moment_of(r, w) - r.cross(w)).norm() < 1e-15);
  CHECK((cross(2.0, vec2(1, 0)) - vec2(0, 2)).norm() == 0.0);  // omega x r in 2D
  CHECK(moment_of(vec2(1, 0), vec2(0, 3)) == 3.0);
}

TEST_CASE("crack_log counts events by mode") {
  crack_log<dim2, double> log;
  log.events.push_back({.mode = failure_mode::tension});
  log.events.push_back({.mode = failure_mode::shear});
  log.events.push_back({.mode = failure_mode::tension});
  CHECK(log.size() == 3);
  CHECK(log.count(failure_mode::tension) == 2);
  CHECK(log.count(failure_mode::shear) == 1);
  log.clear();
  CHECK(log.size() == 0);
}
