// SPDX-License-Identifier: MIT
// Every params struct of integrate/ rejects bad input with invalid_parameter naming the
// parameter and its value.
#include <doctest/doctest.h>

#include "support/invalid_input.hpp"

#include "support/mech_rigs.hpp"

#include <limits>
#include <string>

using namespace hfdem;

using test::nan_v;
using test::rejects;
using test::throws_named;

TEST_CASE("damping params: alpha outside (0, 1) or NaN, negative viscous coefficient") {
  using L = integrate::local_damping::params;
  CHECK_NOTHROW(L{.alpha = 0}.validate());
  CHECK_NOTHROW(L{.alpha = 1}.validate());
  rejects(L{}, [](L& p) { p.alpha = -0.1; }, "alpha", "-0.1");
  rejects(L{}, [](L& p) { p.alpha = 1.5; }, "alpha", "1.5");
  rejects(L{}, [](L& p) { p.alpha = nan_v; }, "alpha", "nan");
  using V = integrate::viscous_damping::params;
  rejects(V{}, [](V& p) { p.coefficient = -1; }, "coefficient", "-1");
  rejects(V{}, [](V& p) { p.coefficient = nan_v; }, "coefficient", "nan");
}

TEST_CASE("timestep params: safety outside (0, 1), zero interval, non-positive or NaN steps") {
  using C = integrate::critical_timestep::params;
  CHECK_NOTHROW(C{}.validate());
  rejects(C{}, [](C& p) { p.safety = 0; }, "safety", "0");
  rejects(C{}, [](C& p) { p.safety = 1.5; }, "safety", "1.5");
  rejects(C{}, [](C& p) { p.safety = nan_v; }, "safety", "nan");
  rejects(C{}, [](C& p) { p.interval = 0; }, "interval", "0");
  rejects(C{}, [](C& p) { p.fallback = -1e-6; }, "fallback", "-1e-06");
  using F = integrate::fixed_timestep::params;
  rejects(F{}, [](F& p) { p.dt = 0; }, "dt", "0");
  rejects(F{}, [](F& p) { p.dt = -1e-7; }, "dt", "-1e-07");
  rejects(F{}, [](F& p) { p.dt = nan_v; }, "dt", "nan");
  using DS = integrate::density_scaling::params;
  rejects(DS{}, [](DS& p) { p.dt = 0; }, "dt", "0");
  rejects(DS{}, [](DS& p) { p.safety = 2; }, "safety", "2");
  rejects(DS{}, [](DS& p) { p.interval = 0; }, "interval", "0");
}

TEST_CASE("a simulation validates damping and time step at the first step") {
  simulation<test::mech::local_fixed_2d> sim;
  sim.settings.contact.contact = {.emod = 1e9};
  sim.settings.damping.alpha = 2;
  sim.particles.add({0, 0}, 1e-3, 2650);
  CHECK_THROWS_WITH_AS(sim.step(), doctest::Contains("'alpha' = 2"), invalid_parameter);
  simulation<test::mech::local_fixed_2d> sim2;
  sim2.settings.contact.contact = {.emod = 1e9};
  sim2.settings.timestep.dt = -1;
  sim2.particles.add({0, 0}, 1e-3, 2650);
  CHECK_THROWS_WITH_AS(sim2.step(), doctest::Contains("'dt' = -1"), invalid_parameter);
  simulation<test::mech::local_fixed_2d> sim3;
  sim3.settings.contact.contact = {.emod = 1e9};
  sim3.settings.contact_margin = -1e-3;
  CHECK_THROWS_WITH_AS(sim3.step(), doctest::Contains("'contact_margin' = -0.001"), invalid_parameter);
}
