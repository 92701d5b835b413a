// SPDX-License-Identifier: MIT
// Divergence guards of the coupled injection (analysis/divergence_guard.hpp, issue 23 item 3):
// each guard trips just past its limit and not at it, its message names the guard, the flow
// step, the time, the value and the limit; the limits are validated; P_ref is the Kirsch bound
// (the guards on a hydraulic-fracturing run: tests/scenarios/test_hf_scheme.cpp).
#include <doctest/doctest.h>

#include <hfdem/analysis/divergence_guard.hpp>

#include <limits>
#include <string>

namespace an = hfdem::analysis;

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
}
