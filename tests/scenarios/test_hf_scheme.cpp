// SPDX-License-Identifier: MIT
// The coupling scheme (flow/staggered_scheme.hpp) through the hydraulic-fracturing experiment
// (hfdem_scenarios/hydraulic_fracture.hpp, hf_params.hpp): hf_params::validate names every bad
// scheme and guard field; the field tables name every field once and every text key once; the
// injection-system compliance (hf_params::injection_compliance) gives the wellbore's early
// pressurisation rate Q / (V_w / K_f + C); a checkpoint restarts bit-identically (hf.vref
// restored); a flow step far too long for the breakdown (pressure_step = 1e8 Pa, issue 23's
// probe, which the examples refuse up front) stops with a named divergence guard instead of
// ending with a 100 MPa "breakdown".
#include <doctest/doctest.h>

#include <hfdem/analysis/divergence_guard.hpp>
#include <hfdem/flow/staggered_scheme.hpp>
#include <hfdem_scenarios/hydraulic_fracture.hpp>

#include <cmath>
#include <filesystem>
#include <functional>
#include <set>
#include <sstream>
#include <string>

using namespace hfdem;
using namespace hfdem::flow;
namespace an = hfdem::analysis;
namespace ex = hfdem::experiment;

namespace {
bool has(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

// A 3 cm mortar square, 6 mm wellbore, sigma_H = 8 MPa, sigma_h = 2 MPa, R_min 0.6 mm, notch
// along sigma_H, the first flow steps only.
ex::hf_params small_rig(double compliance) {
  ex::hf_params p{};
  p.sample = {"test", "mortar", 0.03, 6e-3, 0.02, 8e6, 2e6, ex::notch_direction::along_sigma_H, 0.02, 0.15};
  p.r_min = 0.6e-3;
  p.settle_cycles = 1000;
  p.max_flow_steps = 12;
  p.injection_compliance = compliance;
  p.scheme.pressure_step = 0.1e6;  // the recorded figures were made at 0.1 MPa (4x faster than the 0.025 MPa default)
  p.scheme.force_relaxation = 0.5;  // the recorded figures were made with omega = 0.5 (the library default is 0.25)
  return p;
}

}  // namespace

TEST_CASE("hf_params: a bad scheme or guard value throws invalid_parameter naming the field") {
  struct bad {
    const char* field;
    std::function<void(ex::hf_params&)> set;
  };
  const bad cases[] = {
      {"mech_steps", [](auto& p) { p.scheme.mech_steps = 0; }},
      {"force_relaxation", [](auto& p) { p.scheme.force_relaxation = 1.5; }},
      {"undrained_interval", [](auto& p) { p.scheme.undrained_interval = 0; }},
      {"pressure_step", [](auto& p) { p.scheme.pressure_step = -1; }},
      {"volume_change_cap", [](auto& p) { p.scheme.volume_change_cap = -0.1; }},
  };
  for (const auto& c : cases) {
    CAPTURE(c.field);
    ex::hf_params h{};
    c.set(h);
    const std::string named = "parameter '" + std::string(c.field) + "'";
    CHECK_THROWS_WITH_AS(h.validate(), doctest::Contains(named.c_str()), invalid_parameter);
  }
  ex::hf_params p{};
  p.divergence.bond_break_fraction = 0;
  CHECK_THROWS_AS(p.validate(), hfdem::invalid_parameter);
}

TEST_CASE("parameter tables: every field named once, every text key once, a changed field changes the text") {
  std::set<std::string_view> names;
  for (const auto& f : staggered_fields) CHECK(names.insert(f.name).second);
  for (const auto& f : experiment::hf_fields) CHECK(names.insert(f.name).second);
  const experiment::hf_params p{};
  const std::string text = p.text();
  std::istringstream in(text);
  std::set<std::string> keys;
  for (std::string kv; in >> kv;) {
    CAPTURE(kv);
    const auto eq = kv.find('=');
    REQUIRE(eq != std::string::npos);
    CHECK(keys.insert(kv.substr(0, eq)).second);
  }
  for (const char* k : {"force_relaxation", "undrained_split", "mech_steps", "pressure_step", "volume_change_cap",
                        "cavitation_void", "dry_pores", "zero_pressure_rule", "settle_cycles", "max_flow_steps"})
    CHECK(keys.count(k) == 1);
  auto q = p;
  q.scheme.force_relaxation = 0.3;
  CHECK(q.text() != text);
  q = p;
  q.scheme.pressure_force = pressure_force_form::thesis;
  CHECK(q.text().find("pressure_force=thesis") != std::string::npos);
  q = p;
  q.settle_cycles = 10;
  CHECK(q.text() != text);
}

TEST_CASE("undrained split: undrained_interval 0 throws invalid_parameter naming it") {
  ex::hf_params p{};
  p.scheme.undrained_interval = 0;
  CHECK_THROWS_WITH_AS(ex::hydraulic_fracture{p}, doctest::Contains("undrained_interval"), hfdem::invalid_parameter);
}

TEST_CASE("hydraulic_fracture, injection compliance: early rate Q / (V_w/K_f + C), wellbore balance to 1e-6") {
  // C = 2 V_w / K_f (a stiff lab system: the storage triples), against no compliance
  ex::hf_params p0 = small_rig(0);
  ex::hydraulic_fracture a(p0);
  a.build();
  a.inject([](const ex::hydraulic_fracture&, const ex::hf_record&) {});
  const double q = p0.injection_rate / p0.sample.open_length, kf = p0.fluid_bulk_modulus;
  const double vw = kf * q * a.ramp_dt() / p0.scheme.pressure_step;   // V_w at the start (dt_ramp = dP V_w / (K_f Q))
  const double c = 2 * vw / kf;
  ex::hydraulic_fracture b(small_rig(c));
  b.build();
  b.inject([](const ex::hydraulic_fracture&, const ex::hf_record&) {});
  REQUIRE(a.records().size() >= 3);
  REQUIRE(b.records().size() >= 3);
  const auto& ra = a.records()[2];
  const auto& rb = b.records()[2];
  MESSAGE("V_w " << vw << " m^2; rate without C " << ra.pressure / ra.time << " (analytic " << kf * q / vw << "), with C "
                 << rb.pressure / rb.time << " (analytic " << q / (vw / kf + c) << ") Pa/s");
  // the first three flow steps: the rigid-hole ramp (the wall's own compliance and the first
  // outflow make the measured rate 3-4 % lower without C)
  CHECK(ra.pressure / ra.time == doctest::Approx(kf * q / vw).epsilon(0.05));
  CHECK(rb.pressure / rb.time == doctest::Approx(q / (vw / kf + c)).epsilon(0.02));
  // storages in series: the wall's (measured without C, as Q / rate - V_w / K_f) plus C
  // predict the compliant rate
  const double s_wall = q / (ra.pressure / ra.time);
  CHECK(rb.pressure / rb.time == doctest::Approx(q / (s_wall + c)).epsilon(2e-3));
  CHECK(b.ramp_dt() == doctest::Approx(3 * a.ramp_dt()).epsilon(1e-9));   // dt_ramp = dP / ramp
  for (const auto* h : {&a, &b}) {
    const auto& r = h->records().back();
    CHECK(std::abs(r.injected + r.wellbore_void - r.wellbore_storage - r.wellbore_outflow) < 1e-6 * r.injected);
    const auto& L = h->flow().state().ledger;
    CHECK(std::abs(L.imbalance()) < 1e-6 * L.scale());
  }
  // the storage of the compliant run includes C dP (about 2/3 of it)
  const auto& r = b.records().back();
  CHECK(c * r.pressure > 0.5 * r.wellbore_storage);
}

TEST_CASE("hydraulic_fracture, injection compliance: a negative value throws invalid_parameter naming it") {
  auto p = small_rig(-1e-15);
  CHECK_THROWS_WITH_AS(ex::hydraulic_fracture{p}, doctest::Contains("injection_compliance"), hfdem::invalid_parameter);
}

TEST_CASE("undrained split: a hydraulic_fracture checkpoint restarts bit-identically (hf.vref restored)") {
  ex::hf_params p{};
  p.sample = {"test", "mortar", 0.03, 6e-3, 0.02, 8e6, 2e6, ex::notch_direction::along_sigma_H, 0.02, 0.15};
  p.r_min = 0.6e-3;
  p.settle_cycles = 1000;
  p.max_flow_steps = 16;
  p.scheme.pressure_step = 0.1e6;  // the recorded figures were made at 0.1 MPa (4x faster than the 0.025 MPa default)
  p.scheme.force_relaxation = 0.5;  // the recorded figures were made with omega = 0.5 (the library default is 0.25)
  const auto path = (std::filesystem::temp_directory_path() / "hfdem_test_undrained_split.ckp").string();
  ex::hydraulic_fracture whole(p);
  whole.build();
  whole.inject([](const ex::hydraulic_fracture&, const ex::hf_record&) {});
  ex::hydraulic_fracture first(p);
  first.build();
  const bool done = first.inject([](const ex::hydraulic_fracture&, const ex::hf_record&) {},
                                 [](const ex::hydraulic_fracture& h) { return h.flow_steps() == 8; });
  REQUIRE(!done);
  first.save_checkpoint(path);
  {  // the geometry and the cursor are named fields: an extra one is refused by name
    const std::string odd = path + ".odd";
    first.save_checkpoint(odd, [](hfdem::io::archive_writer& w) { w.put_scalar("hf.cursor.spare", 1.0); });
    ex::hydraulic_fracture other(p);
    CHECK_THROWS_WITH_AS(other.restore(odd), doctest::Contains("hydraulic_fracture: unknown field 'spare' in 'hf.cursor'"),
                         hfdem::io::checkpoint_error);
    std::filesystem::remove(odd);
  }
  ex::hydraulic_fracture second(p);
  second.restore(path);
  second.inject([](const ex::hydraulic_fracture&, const ex::hf_record&) {});
  REQUIRE(second.records().size() == whole.records().size());
  for (std::size_t k = 0; k < whole.records().size(); ++k) {
    CAPTURE(k);
    CHECK(second.records()[k].pressure == whole.records()[k].pressure);   // bit-identical
    CHECK(second.records()[k].mech_steps == whole.records()[k].mech_steps);
  }
  std::filesystem::remove(path);
  std::filesystem::remove(path + ".prev");
}

TEST_CASE("divergence guard: a flow step of 100 MPa stops the run at the pressure-rise guard when it is on (issue 23 probe)") {
  // the 3 cm mortar square of small_rig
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
