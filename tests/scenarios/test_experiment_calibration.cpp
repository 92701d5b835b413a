// SPDX-License-Identifier: MIT
// The calibration suite on the laboratory-test rigs (hfdem_scenarios/calibration.hpp; the rigs
// themselves are tested in tests/lab/test_rigs.cpp): the quasi-static check (halving the
// suite's platen rate changes the mean UCS by < 3 %), the suite's rate planning, and bad inputs
// (params, target files, material files).
#include <doctest/doctest.h>
#include "support/invalid_input.hpp"
#include "support/mortar_specimens.hpp"

#include <hfdem_scenarios/calibration.hpp>
#include <hfdem_scenarios/parameter_file.hpp>
#include <hfdem/lab/brazilian_test.hpp>
#include <hfdem/lab/direct_tension.hpp>
#include <hfdem/lab/uniaxial_test.hpp>
#include <hfdem/specimen/genesis.hpp>

#include "parameter_toml.hpp"  // examples/common: the examples' TOML parameter files

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

using namespace hfdem;
using namespace hfdem::experiment;
using namespace hfdem::lab;
using namespace example_params;

namespace {

using test::message_of;
using test::single_thread;
using test::specimen_of;

}  // namespace

// Issue 5 item 1: the suite's UCS loading (calibration_params: continuous, 1e-7 per cycle, 2x
// before the first crack, stop at 0.9 x peak) against the same with both rates halved, on
// quarter-size specimens (about 370 discs, so that the six runs stay short). Measured (Release,
// x86-64): mean 77.99 -> 77.22 MPa (-1.0 %; seeds 67.70 / 74.99 / 91.28 -> 65.45 / 74.89 /
// 91.31); on half-size specimens 81.53 -> 80.96 MPa (-0.7 %), docs/calibration.md
// "Quasi-static loading". About 290 k cycles of 370 discs in all.
TEST_CASE("experiment: halving the platen rate changes the mean UCS by less than 3 %") {
  // Mean over three seeds: one seed's peak moves by a few % under any perturbation (chaotic
  // bond failure), the mean over seeds is what the calibration reports.
  const calibration_params suite{};
  loading_params half = suite.loading;
  half.strain_rate *= 0.5;  // the elastic speed-up multiplies it: both rates halve
  auto ucs = [&](std::uint64_t seed, const loading_params& lp) {
    const auto& s = specimen_of(seed, 0.25);
    const single_thread one;
    auto sim = s.sim;
    const auto r = run_uniaxial(sim, s.vessel, {.confinement = 0, .loading = lp, .stop = suite.ucs_stop,
                                                .equilibrium = s.params});
    REQUIRE(r.reason == stop_reason::post_peak_drop);
    return r.peak_stress;
  };
  double fast = 0, slow = 0;
  for (std::uint64_t seed : {1, 2, 3}) {
    fast += ucs(seed, suite.loading) / 3;
    slow += ucs(seed, half) / 3;
  }
  MESSAGE("mean UCS at " << suite.loading.strain_rate << ": " << fast / 1e6 << " MPa, at " << half.strain_rate
                         << ": " << slow / 1e6 << " MPa");
  CHECK(std::abs(fast - slow) < 0.03 * slow);
  // the rate pair really differs by 2 (a test of the loading it claims to check)
  CHECK(half.rate(10000, true) == doctest::Approx(0.5 * suite.loading.rate(10000, true)));
  CHECK(half.rate(10000, false) == doctest::Approx(0.5 * suite.loading.rate(10000, false)));
}

TEST_CASE("experiment: bad parameters name the parameter") {
  CHECK(message_of([] { uniaxial_params{.confinement = -1}.validate(); }).find("confinement") != std::string::npos);
  CHECK(message_of([] { loading_params{.strain_rate = 0}.validate(); }).find("strain_rate") != std::string::npos);
  CHECK(message_of([] { loading_params{.elastic_speedup = 0.5}.validate(); }).find("elastic_speedup") !=
        std::string::npos);
  CHECK(message_of([] { loading_params{.increment = -1e-5}.validate(); }).find("increment") != std::string::npos);
  CHECK(message_of([] { loading_params{.hold_ufr = 0}.validate(); }).find("hold_ufr") != std::string::npos);
  CHECK(message_of([] { stop_params{.post_peak_fraction = 1.2}.validate(); }).find("post_peak_fraction") !=
        std::string::npos);
  CHECK(message_of([] { stop_params{.record_interval = 0}.validate(); }).find("record_interval") != std::string::npos);
  CHECK(message_of([] { direct_tension_params{.grip_fraction = 0.6}.validate(); }).find("grip_fraction") !=
        std::string::npos);
  CHECK(message_of([] { brazilian_params{.loading_angle = 70}.validate(); }).find("loading_angle") != std::string::npos);
  CHECK(message_of([] { brazilian_params{.platen_friction = -0.1}.validate(); }).find("platen_friction") !=
        std::string::npos);
  CHECK(message_of([] { brazilian_params{.rim_min_bonds = -1}.validate(); }).find("rim_min_bonds") != std::string::npos);
  CHECK(message_of([] { brazilian_params{.diameter_fraction = 0}.validate(); }).find("diameter_fraction") !=
        std::string::npos);
  CHECK(message_of([] { calibration_params{.biaxial_rate = -1e-7}.validate(); }).find("biaxial_rate") !=
        std::string::npos);
}

TEST_CASE("experiment: the biaxial tests load at biaxial_rate, the others at the suite rate") {
  calibration_params p;
  p.loading.strain_rate = 1e-7;
  p.biaxial_rate = 0;  // follows the suite rate
  CHECK(p.biaxial_loading().strain_rate == 1e-7);
  p.biaxial_rate = 2e-7;
  const loading_params b = p.biaxial_loading();
  CHECK(b.strain_rate == 2e-7);
  // only the rate differs: the ramp and the elastic speed-up are the suite's
  CHECK(b.ramp_steps == p.loading.ramp_steps);
  CHECK(b.elastic_speedup == p.loading.elastic_speedup);
  CHECK(b.rate(10000, true) == doctest::Approx(2 * p.loading.rate(10000, true)));
  CHECK(b.rate(10000, false) == doctest::Approx(2 * p.loading.rate(10000, false)));
}

TEST_CASE("experiment: the peak-strain rate factor follows Hooke's law and its clamps") {
  const loading_params lp{.strain_rate = 1e-7, .cycles_to_peak = 40000, .max_rate_factor = 3};
  // expected 200 MPa at a secant modulus of 20 GPa (40 MPa at 2e-3): peak strain 1e-2 against
  // 40 000 x 1e-7 = 4e-3 -> 2.5
  CHECK(lp.peak_rate_factor(200e6, 40e6, 2e-3) == doctest::Approx(2.5));
  CHECK(lp.peak_rate_factor(50e6, 40e6, 2e-3) == 1.0);     // peaks within 40 000 cycles: plain rate
  CHECK(lp.peak_rate_factor(1000e6, 40e6, 2e-3) == 3.0);   // capped
  CHECK(lp.peak_rate_factor(0, 40e6, 2e-3) == 1.0);        // unknown peak
  CHECK(lp.peak_rate_factor(200e6, std::nan(""), 2e-3) == 1.0);
  CHECK(lp.peak_rate_factor(200e6, -1e6, 2e-3) == 1.0);
  loading_params off = lp;
  off.cycles_to_peak = 0;
  CHECK(off.peak_rate_factor(200e6, 40e6, 2e-3) == 1.0);
  // halving the rate and doubling cycles_to_peak halves the loaded rate (a rate check)
  loading_params half = lp;
  half.strain_rate *= 0.5;
  half.cycles_to_peak *= 2;
  CHECK(half.strain_rate * half.peak_rate_factor(200e6, 40e6, 2e-3) ==
        doctest::Approx(0.5 * lp.strain_rate * lp.peak_rate_factor(200e6, 40e6, 2e-3)));
  CHECK(message_of([] { loading_params{.cycles_to_peak = -1}.validate(); }).find("cycles_to_peak") != std::string::npos);
  CHECK(message_of([] { loading_params{.max_rate_factor = 0.5}.validate(); }).find("max_rate_factor") !=
        std::string::npos);
}

TEST_CASE("experiment: the biaxial tests take their own cycles_to_peak, the UCS keeps the suite's") {
  const auto& m = specimen::material_by_name("sandstone1");
  calibration_params p;
  // defaults: the UCS at its plain rate, the biaxial tests scaled
  CHECK(p.ucs_test(m).loading.cycles_to_peak == 0);
  CHECK(p.biaxial_test(m, 0).loading.cycles_to_peak == p.biaxial_cycles_to_peak);
  CHECK(p.biaxial_cycles_to_peak > 0);
  p.biaxial_cycles_to_peak = 0;
  p.loading.cycles_to_peak = 40000;
  CHECK(p.biaxial_loading().cycles_to_peak == 40000);  // 0: the suite's value
  p.biaxial_cycles_to_peak = 20000;
  CHECK(p.biaxial_test(m, 0).loading.cycles_to_peak == 20000);
  CHECK(p.ucs_test(m).loading.cycles_to_peak == 40000);
  CHECK(p.biaxial_test(m, 0).loading.strain_rate == p.biaxial_rate);
  // with the UCS's scaling off the biaxial tests still scale: factor of a 2 % Hooke peak strain
  p.loading.cycles_to_peak = 0;
  p.loading.max_rate_factor = 4;
  const loading_params b = p.biaxial_test(m, 0).loading;
  CHECK(b.peak_rate_factor(200e6, 40e6, 4e-3) == 4.0);       // 5, capped at max_rate_factor
  CHECK(b.peak_rate_factor(120e6, 40e6, 4e-3) == doctest::Approx(1.2e-2 / (20000 * 2e-7)));  // 3
  CHECK(p.ucs_test(m).loading.peak_rate_factor(200e6, 40e6, 4e-3) == 1.0);
  p.biaxial_cycles_to_peak = -1;
  CHECK(message_of([&] { p.validate(); }).find("biaxial_cycles_to_peak") != std::string::npos);
}

TEST_CASE("experiment: expected peaks of the rate planning are the Mohr–Coulomb envelope of the targets") {
  const auto& m = specimen::material_by_name("mortar");
  calibration_params p;
  const double pi = 3.14159265358979323846, phi = m.targets.friction_angle.value * pi / 180;
  const double n = (1 + std::sin(phi)) / (1 - std::sin(phi));  // = tan^2(45 deg + phi / 2)
  const double c = m.targets.cohesion.value;
  CHECK(p.expected_peak_deviator(m, 0) == m.targets.ucs.value);  // UCS: the target itself
  CHECK(p.expected_peak_deviator(m, 10e6) == doctest::Approx(2 * c * std::sqrt(n) + 10e6 * (n - 1)));
  CHECK(p.ucs_test(m).expected_peak_deviator == m.targets.ucs.value);
  CHECK(p.biaxial_test(m, 3).confinement == 25e6);
  CHECK(p.biaxial_test(m, 3).expected_peak_deviator == doctest::Approx(2 * c * std::sqrt(n) + 25e6 * (n - 1)));
  CHECK(p.biaxial_test(m, 3).loading.strain_rate == p.biaxial_loading().strain_rate);
  // set values replace the targets; a missing envelope means no planning for the confined tests
  p.expected.cohesion = 10e6;
  p.expected.friction_angle = 30;
  CHECK(p.expected_peak_deviator(m, 10e6) == doctest::Approx(2 * 10e6 * std::sqrt(3.0) + 10e6 * 2));
  specimen::material bare = m;
  bare.targets = {};
  CHECK(calibration_params{}.expected_peak_deviator(bare, 10e6) == 0);
  CHECK(calibration_params{}.expected_peak_deviator(bare, 0) == 0);
  calibration_params bad;
  bad.expected.friction_angle = 95;
  CHECK(message_of([&] { bad.validate(); }).find("expected.friction_angle") != std::string::npos);
  bad = {};
  bad.expected.ucs = -1;
  CHECK(message_of([&] { bad.validate(); }).find("expected.ucs") != std::string::npos);
}

// The loading after the first crack: once a recorded sample shows a crack, the platens close
// at strain_rate x the factor fixed from that sample (quarter-size mortar, 3e-7 per cycle, an
// expected peak that makes the factor about 2).
TEST_CASE("experiment: a UCS with the peak-strain scaling loads at the factor it reports after its first crack") {
  const auto& s = specimen_of(1, 0.25);
  const single_thread one;
  auto sim = s.sim;
  uniaxial_params u{.confinement = 0,
                    .loading = {.strain_rate = 3e-7, .elastic_speedup = 2.0, .cycles_to_peak = 40000},
                    .stop = calibration_params{}.ucs_stop,
                    .equilibrium = s.params,
                    .expected_peak_deviator = 600e6};
  const auto r = run_uniaxial(sim, s.vessel, u);
  REQUIRE(r.reason == stop_reason::post_peak_drop);
  const auto& h = r.history.samples;
  std::size_t first = 0;
  while (first < h.size() && h[first].cracks_tension + h[first].cracks_shear == 0) ++first;
  REQUIRE(first + 5 < h.size());
  const double expected_factor = 600e6 * h[first].axial_strain / h[first].axial_stress / (40000 * 3e-7);
  const double f = rate_factor_of(r.history, u);
  MESSAGE("first crack at sample " << first << ", factor " << f);
  CHECK(f == doctest::Approx(std::clamp(expected_factor, 1.0, 3.0)));
  CHECK(f > 1.2);  // the case tested is a raised rate
  const double per_sample = double(u.stop.record_interval) * u.loading.strain_rate;
  std::size_t before = 0, after = 0;
  for (std::size_t k = 1; k < h.size(); ++k) {
    const double d = h[k].axial_strain - h[k - 1].axial_strain;
    if (h[k - 1].step >= u.loading.ramp_steps && k + 1 < first) {  // crack-free, past the ramp: x elastic_speedup
      CHECK(d == doctest::Approx(2.0 * per_sample).epsilon(1e-5));
      ++before;
    }
    if (k > first) {  // after the sample that fixed the factor
      CHECK(d == doctest::Approx(f * per_sample).epsilon(1e-5));
      ++after;
    }
  }
  CHECK(before > 10);
  CHECK(after > 10);
}

TEST_CASE("experiment: target files — good one read, bad ones give clear errors") {
  const std::string good =
      "# mortar targets\nmaterial = \"mortar\"\n[targets]\nE_GPa = 27.7\nnu = 0.2\nUCS_MPa = 79.5\n"
      "cohesion_MPa = 17.4  # MPa\nfriction_deg = 44.3\nbrazilian_MPa = 3.5\n";
  const auto t = targets_from(parse_parameter_file(good, "good.toml"));
  CHECK(t.material == "mortar");
  CHECK(t.young == doctest::Approx(27.7e9));
  CHECK(t.poisson == doctest::Approx(0.2));
  CHECK(t.ucs == doctest::Approx(79.5e6));
  CHECK(t.cohesion == doctest::Approx(17.4e6));
  CHECK(t.friction_angle == doctest::Approx(44.3));
  CHECK(t.brazilian == doctest::Approx(3.5e6));
  CHECK(std::isnan(t.tensile));

  auto err = [](const std::string& text) {
    return message_of([&] { (void)targets_from(parse_parameter_file(text, "bad.toml")); });
  };
  // missing key
  const std::string missing = err("material = \"mortar\"\n[targets]\nE_GPa = 27.7\nnu = 0.2\nUCS_MPa = 79.5\n"
                                  "friction_deg = 44.3\n");
  CHECK(missing.find("targets.cohesion_MPa") != std::string::npos);
  CHECK(missing.find("missing") != std::string::npos);
  CHECK(missing.find("bad.toml") != std::string::npos);
  // negative modulus
  const std::string negative = err("material = \"mortar\"\n[targets]\nE_GPa = -27.7\nnu = 0.2\nUCS_MPa = 79.5\n"
                                   "cohesion_MPa = 17.4\nfriction_deg = 44.3\n");
  CHECK(negative.find("targets.E_GPa") != std::string::npos);
  CHECK(negative.find("-27.7") != std::string::npos);
  // unknown material
  const std::string unknown = err("material = \"granite\"\n[targets]\nE_GPa = 27.7\n");
  CHECK(unknown.find("granite") != std::string::npos);
  CHECK(unknown.find("mortar") != std::string::npos);  // lists the valid names
  // malformed line and non-number
  CHECK(err("material = \"mortar\"\n[targets]\nE_GPa 27.7\n").find("line 3") != std::string::npos);
  CHECK(err("material = \"mortar\"\n[targets]\nE_GPa = 27.7x\n").find("targets.E_GPa") != std::string::npos);
}

TEST_CASE("experiment: material files round-trip and reject unknown keys") {
  auto m = specimen::material_by_name("sandstone1");
  m.pb_coh = 33e6;
  m.emod = 12.5e9;
  const auto back = material_from(parse_parameter_file(material_toml(m), "fitted.toml"));
  CHECK(back.name == "sandstone1");
  CHECK(back.pb_coh == doctest::Approx(33e6));
  CHECK(back.emod == doctest::Approx(12.5e9));
  CHECK(back.pb_fa == doctest::Approx(80));
  CHECK(message_of([] { (void)material_from(parse_parameter_file("material = \"mortar\"\n[micro]\npb_emd = 1e9\n")); })
            .find("micro.pb_emd") != std::string::npos);
  CHECK(message_of([] { (void)material_from(parse_parameter_file("material = \"mortar\"\n[micro]\nemod = -1e9\n")); })
            .find("micro.emod") != std::string::npos);
}
