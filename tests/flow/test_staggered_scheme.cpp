// SPDX-License-Identifier: MIT
// The staggered scheme's library pieces (flow/staggered_scheme.hpp): the coupling hooks it uses
// keep the mass ledger exact (a booked volume deficit is fluid the compressed storage gives up,
// MODEL.md §8.4), a dry domain is a zero-pressure sink until wet, every parameter is checked
// naming the field (the field tables with hf_params': tests/scenarios/test_hf_scheme.cpp).
#include <doctest/doctest.h>

#include <hfdem/flow/aperture/constant_aperture.hpp>
#include <hfdem/flow/coupling.hpp>
#include <hfdem/flow/implicit_solver.hpp>
#include <hfdem/flow/staggered_scheme.hpp>

#include <cmath>
#include <functional>
#include <set>
#include <sstream>
#include <string>

#include "support/coupling_rigs.hpp"

using namespace hfdem;
using namespace hfdem::flow;

namespace {

using rigid_sim = simulation<test::coupling::rigid_2d>;
using flow_t = coupled_flow<rigid_sim, constant_aperture, implicit_solver<double>>;

/// A sealed 6 x 6 lattice of rigid discs at 1 MPa (every side closed, no floor).
struct sealed_rig {
  rigid_sim sim;
  std::unique_ptr<flow_t> cf;
  sealed_rig() {
    const double R = 0.01;
    test::coupling::rock_params(sim, 1e-6);
    sim.settings.contact_margin = 1e-6 * R;
    test::coupling::square_lattice(sim, 6, 6, R, true);
    coupling_params<double> cp{.fluid = {.bulk_modulus = 1e9, .viscosity = 1e-3, .pressure_floor = false},
                               .initial_pressure = 1e6,
                               .gap_tolerance = 1e-6 * R,
                               .sides = {.left = side_condition<double>::closed(),
                                         .right = side_condition<double>::closed(),
                                         .bottom = side_condition<double>::closed(),
                                         .top = side_condition<double>::closed()}};
    cf = std::make_unique<flow_t>(sim, cp, constant_aperture::params{.aperture = 1e-6}, flow_only{});
  }
};

}  // namespace

TEST_CASE("staggered scheme hooks: a booked volume deficit is taken from the stored fluid, the ledger stays exact") {
  sealed_rig rig;
  auto& cf = *rig.cf;
  cf.flow_step(1e-3);  // volumes of this configuration
  const auto& L = cf.state().ledger;
  const double vc0 = L.volume_change, comp0 = L.compressed;
  const std::size_t d = cf.network().num_domains() / 2;
  const double dv = 0.01 * cf.network().volume(d);
  cf.book_volume_deficit(d, dv);
  cf.flow_step(1e-3);
  // the rigid discs did not move: the only volume change booked is the deficit
  CHECK(L.volume_change - vc0 == doctest::Approx(dv).epsilon(1e-9));
  // sealed: the fluid that fills it comes out of the compressed storage of the network
  CHECK(L.compressed - comp0 == doctest::Approx(-dv).epsilon(1e-6));
  CHECK(std::abs(L.imbalance()) < 1e-9 * L.scale());
  CHECK(cf.state().pressure[d] < 1e6);
  SUBCASE("a non-finite deficit is refused naming it") {
    CHECK_THROWS_WITH_AS(cf.book_volume_deficit(d, std::nan("")), doctest::Contains("'dv'"), invalid_parameter);
  }
}

TEST_CASE("staggered scheme hooks: ignore_volume_change books nothing, hold_dry and wet switch a domain") {
  sealed_rig rig;
  auto& cf = *rig.cf;
  cf.flow_step(1e-3);
  const std::size_t d = 3;
  cf.book_volume_deficit(d, 1e-12);
  cf.ignore_volume_change(d);  // the reference is the current volume again
  const double vc0 = cf.state().ledger.volume_change;
  cf.flow_step(1e-3);
  CHECK(cf.state().ledger.volume_change == vc0);
  cf.hold_dry(d);
  CHECK(cf.state().fixed[d] == 1);
  CHECK(cf.state().pressure[d] == 0.0);
  cf.flow_step(1e-3);
  CHECK(cf.state().pressure[d] == 0.0);  // a sink: held at zero
  cf.wet(d);
  CHECK(cf.state().fixed[d] == 0);
  CHECK(cf.state().last_volume[d] == cf.network().volume(d));
  cf.flow_step(1e-3);
  CHECK(std::abs(cf.state().ledger.imbalance()) < 1e-9 * cf.state().ledger.scale());
}

TEST_CASE("staggered_params: every bad value throws invalid_parameter naming the field") {
  CHECK_NOTHROW(staggered_params{}.validate());
  struct bad {
    const char* field;
    std::function<void(staggered_params&)> set;
  };
  const bad cases[] = {
      {"mech_steps", [](auto& p) { p.mech_steps = 0; }},
      {"max_mech_steps", [](auto& p) { p.max_mech_steps = p.mech_steps - 1; }},
      {"ufr_tolerance", [](auto& p) { p.ufr_tolerance = 0; }},
      {"force_relaxation", [](auto& p) { p.force_relaxation = 0; }},
      {"force_relaxation", [](auto& p) { p.force_relaxation = 1.5; }},
      {"undrained_interval", [](auto& p) { p.undrained_interval = 0; }},
      {"pressure_force", [](auto& p) { p.pressure_force = static_cast<pressure_force_form>(7); }},
      {"pressure_step", [](auto& p) { p.pressure_step = -1; }},
      {"max_volume_change", [](auto& p) { p.max_volume_change = 0; }},
      {"volume_change_cap", [](auto& p) { p.volume_change_cap = -0.1; }},
      {"max_dt_growth", [](auto& p) { p.max_dt_growth = 0.5; }},
      {"min_flow_fraction", [](auto& p) { p.min_flow_fraction = 0; }},
  };
  for (const auto& c : cases) {
    CAPTURE(c.field);
    staggered_params p{};
    c.set(p);
    const std::string named = "parameter '" + std::string(c.field) + "'";
    CHECK_THROWS_WITH_AS(p.validate(), doctest::Contains(named.c_str()), invalid_parameter);
  }
  CHECK(staggered_params{.force_relaxation = 1.0}.force_relaxation == 1.0);
  CHECK_NOTHROW(staggered_params{.force_relaxation = 1.0}.validate());  // omega = 1: no relaxation
}
