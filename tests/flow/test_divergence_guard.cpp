// SPDX-License-Identifier: MIT
// Divergence guards of the coupled injection (analysis/divergence_guard.hpp, issue 23 item 3):
// each guard trips just past its limit and not at it, its message names the guard, the flow
// step, the time, the value and the limit; the limits are validated; P_ref is the Kirsch bound;
// a hydraulic-fracturing run with a flow step far too long for the breakdown
// (pressure_step = 1e8 Pa, the probe, which the examples refuse up front) stops with a
// named guard instead of ending with a 100 MPa "breakdown".
#include <doctest/doctest.h>

#include <hfdem/analysis/divergence_guard.hpp>
#include <hfdem_scenarios/hydraulic_fracture.hpp>

#include <string>

namespace an = hfdem::analysis;
namespace ex = hfdem::experiment;

namespace {
std::string message_of(const an::divergence_limits& lim, const an::divergence_reference& ref,
                       const an::flow_step_state& s) {
  try {
    an::check_divergence(lim, ref, s);
  } catch (const hfdem::simulation_error& e) {
    return e.what();
  }
  return {};
}
bool has(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

// mortar R3: sigma_H 13.79 MPa, sigma_h 6.89 MPa, T 3.5 MPa (SPEC §2)
const an::divergence_reference mortar{.sigma_x_target = 13.79e6, .sigma_y_target = 6.89e6,
                                      .reference_pressure = an::kirsch_reference_pressure(13.79e6, 6.89e6, 3.5e6)};
an::flow_step_state calm() {
  return {.step = 7, .time = 2.5, .wellbore_pressure = 12e6, .sigma_x = 13.8e6, .sigma_y = 6.9e6,
          .intact_before = 1000, .broken = 3, .force_ratio = 0.01, .injected = 1e-6, .ledger_error = 1e-18};
}
}  // namespace

TEST_CASE("divergence guard: P_ref is the Kirsch bound 3 sigma_max - sigma_min + T, at least T") {
  CHECK(an::kirsch_reference_pressure(13.79e6, 6.89e6, 9.5e6) == doctest::Approx(3 * 13.79e6 - 6.89e6 + 9.5e6));
  CHECK(an::kirsch_reference_pressure(2e6, 8e6, 1e6) == doctest::Approx(3 * 8e6 - 2e6 + 1e6));  // order free
  CHECK(an::kirsch_reference_pressure(0, 0, 4e6) == doctest::Approx(4e6));
}

TEST_CASE("divergence guard: each guard trips past its limit, names itself, the step, the value and the limit") {
  an::divergence_limits lim{};
  lim.pressure_rise_fraction = 0.5;  // off by default (divergence_guard.hpp)
  const double pref = mortar.reference_pressure;  // 37.98 MPa
  CHECK(message_of(lim, mortar, calm()).empty());

  auto s = calm();
  s.wellbore_pressure = 0.999 * lim.pressure_factor * pref;
  CHECK(message_of(lim, mortar, s).empty());
  s.wellbore_pressure = 1.001 * lim.pressure_factor * pref;
  std::string m = message_of(lim, mortar, s);
  CHECK(has(m, "divergence guard 'pressure'"));
  CHECK(has(m, "flow step 7"));
  CHECK(has(m, "t = 2.5 s"));
  CHECK(has(m, "pressure_factor 20"));
  CHECK(message_of(an::divergence_limits{}, mortar, [] {
          auto r = calm();
          r.pressure_rise = 1e9;  // no rise limit by default
          return r;
        }()).empty());

  s = calm();
  s.pressure_rise = 0.999 * lim.pressure_rise_fraction * pref;
  CHECK(message_of(lim, mortar, s).empty());
  s.pressure_rise = 1.001 * lim.pressure_rise_fraction * pref;
  CHECK(has(message_of(lim, mortar, s), "divergence guard 'pressure rise'"));
  s.pressure_rise = -1.5 * pref;  // a fall at breakdown is no divergence
  CHECK(message_of(lim, mortar, s).empty());

  s = calm();
  s.sigma_y = mortar.sigma_y_target + 0.999 * lim.wall_stress_factor * pref;
  CHECK(message_of(lim, mortar, s).empty());
  s.sigma_y = 310e6;  // the drained-split probe: a wall stress of 310 MPa
  m = message_of(lim, mortar, s);
  CHECK(has(m, "divergence guard 'wall stress'"));
  CHECK(has(m, "sigma_y = 3.1e+08 Pa"));
  CHECK(has(m, "servo target 6.89e+06 Pa"));
  s = calm();
  s.sigma_x = -1.001 * lim.wall_stress_factor * pref + mortar.sigma_x_target;  // walls pulled apart
  CHECK(has(message_of(lim, mortar, s), "sigma_x"));

  s = calm();
  s.broken = 200;  // 0.2 x 1000: at the limit
  CHECK(message_of(lim, mortar, s).empty());
  s.broken = 201;
  m = message_of(lim, mortar, s);
  CHECK(has(m, "divergence guard 'bond breakage'"));
  CHECK(has(m, "201 of the 1000 bonds"));

  s = calm();
  s.force_ratio = 10;
  CHECK(message_of(lim, mortar, s).empty());
  s.force_ratio = 10.5;
  CHECK(has(message_of(lim, mortar, s), "divergence guard 'force ratio'"));

  s = calm();
  s.ledger_error = 0.999e-3 * s.injected;
  CHECK(message_of(lim, mortar, s).empty());
  s.ledger_error = -1.001e-3 * s.injected;
  CHECK(has(message_of(lim, mortar, s), "divergence guard 'mass ledger'"));

  an::divergence_limits off{};
  off.enabled = false;
  s.wellbore_pressure = 1e30;
  CHECK(message_of(off, mortar, s).empty());
}

TEST_CASE("divergence guard: the limits are validated, naming the field") {
  auto refused = [](an::divergence_limits l, const char* name) {
    try {
      l.validate();
    } catch (const hfdem::invalid_parameter& e) {
      return has(e.what(), name);
    }
    return false;
  };
  CHECK_NOTHROW(an::divergence_limits{}.validate());
  an::divergence_limits l{};
  l.pressure_factor = 1;
  CHECK(refused(l, "divergence.pressure_factor"));
  l = {};
  l.pressure_rise_fraction = -0.5;
  CHECK(refused(l, "divergence.pressure_rise_fraction"));
  l = {};
  l.wall_stress_factor = 0;
  CHECK(refused(l, "divergence.wall_stress_factor"));
  l = {};
  l.bond_break_fraction = 1.5;
  CHECK(refused(l, "divergence.bond_break_fraction"));
  l = {};
  l.force_ratio_limit = std::numeric_limits<double>::infinity();
  CHECK(refused(l, "divergence.force_ratio_limit"));
  l = {};
  l.ledger_tolerance = -1;
  CHECK(refused(l, "divergence.ledger_tolerance"));
  ex::hf_params p{};
  p.divergence.bond_break_fraction = 0;
  CHECK_THROWS_AS(p.validate(), hfdem::invalid_parameter);
}

TEST_CASE("divergence guard: a flow step of 100 MPa stops the run at the pressure-rise guard when it is on (issue 23 probe)") {
  // a 3 cm mortar square as tests/flow/test_injection_compliance.cpp's small rig
  ex::hf_params p{};
  p.sample = {"test", "mortar", 0.03, 6e-3, 0.02, 8e6, 2e6, ex::notch_direction::along_sigma_H, 0.02, 0.15};
  p.r_min = 0.6e-3;
  p.settle_cycles = 1000;
  p.max_flow_steps = 40;
  p.scheme.pressure_step = 1e8;
  p.scheme.force_relaxation = 0.5;  // the recorded figures were made with omega = 0.5 (the library default is 0.25)
  p.divergence.pressure_rise_fraction = 0.5;
  ex::hydraulic_fracture hf(p);
  hf.build();
  std::string what;
  std::size_t records = 0;
  try {
    hf.inject([&](const ex::hydraulic_fracture&, const ex::hf_record&) { ++records; });
  } catch (const hfdem::simulation_error& e) {
    what = e.what();
  }
  CAPTURE(what);
  CHECK(has(what, "divergence guard 'pressure rise'"));
  CHECK(has(what, "flow step 1,"));
  CHECK(records == 1);  // the record of the step went to the observer first
  // without the guards the run ends normally (its time cap) on that nonsense
  const double pref = an::kirsch_reference_pressure(8e6, 2e6, 3.5e6);  // mortar target T 3.5 MPa
  p.divergence.enabled = false;
  ex::hydraulic_fracture free_run(p);
  free_run.build();
  CHECK_NOTHROW(free_run.inject([](const ex::hydraulic_fracture&, const ex::hf_record&) {}));
  REQUIRE(!free_run.records().empty());
  CHECK(free_run.records().front().pressure > 0.5 * pref);
  CHECK(free_run.stop() != ex::hf_stop::running);
}
