// SPDX-License-Identifier: MIT
// Several notch lines through the wellbore (hf_params::extra_notch_angles_deg, SPEC R3b's notch
// pairs): a second line at 90 deg cuts about as many contacts again as the first, every cut
// contact is a smooth joint, and an extra line without a notch is refused.
#include <doctest/doctest.h>

#include <hfdem_scenarios/hydraulic_fracture.hpp>

#include "support/hf_rigs.hpp"

namespace ex = hfdem::experiment;

namespace {
ex::hf_params rig() {
  auto p = hfdem::test::small_hf_rig(4e6, 4e6, ex::notch_direction::along_sigma_H);
  p.settle_cycles = 200;
  p.aperture = hfdem::flow::residual_closure::params{.residual_aperture = 1e-6, .half_closure_force = 100.0};
  return p;
}
}  // namespace

TEST_CASE("hydraulic_fracture: extra notch lines are installed as smooth joints (0/90 pair)") {
  ex::hydraulic_fracture one(rig());
  one.build();
  auto p = rig();
  p.extra_notch_angles_deg = {90.0};
  ex::hydraulic_fracture two(p);
  two.build();
  const auto n1 = one.notch_report().contacts, n2 = two.notch_report().contacts;
  MESSAGE("notch contacts: one line " << n1 << ", 0/90 pair " << n2);
  REQUIRE(n1 > 0);
  // the same packing (same seed): the 90 deg line adds a similar number of cut contacts
  CHECK(n2 > n1 + n1 / 2);
  CHECK(n2 < 3 * n1);
  CHECK(two.sim().joints.size() == n2);
  CHECK(one.sim().joints.size() == n1);
}

TEST_CASE("hydraulic_fracture: extra notch lines need a notch; non-finite angles throw") {
  auto p = rig();
  p.sample.notch = ex::notch_direction::none;
  p.extra_notch_angles_deg = {90.0};
  CHECK_THROWS_WITH_AS(ex::hydraulic_fracture{p}, doctest::Contains("extra_notch_angles_deg"), hfdem::invalid_parameter);
  p.notch_angle_deg = 45.0;
  p.extra_notch_angles_deg = {std::nan("")};
  CHECK_THROWS_WITH_AS(ex::hydraulic_fracture{p}, doctest::Contains("extra_notch_angles_deg"), hfdem::invalid_parameter);
}
