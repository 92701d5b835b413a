// SPDX-License-Identifier: MIT
// Automatic calibration driver (hfdem_scenarios/calibration_fit.hpp) on a synthetic surrogate whose
// macro-properties are known smooth functions of the micro-parameters, with sensitivities that
// differ from the driver's prior: it must reach targets made by the surrogate from hidden
// micro-parameters within tolerance in a bounded number of evaluations; a bias of the
// confirmation settings must be corrected; the iteration CSV and fitted.toml must hold what was
// evaluated; bad settings name the parameter. One real fit on a tiny specimen (E only) checks
// that E follows emod as the first guess assumes.
#include <doctest/doctest.h>
#include "support/invalid_input.hpp"

#include <hfdem_scenarios/calibration_fit.hpp>
#include <hfdem/io/csv.hpp>

#include "parameter_toml.hpp"  // examples/common: the examples' TOML parameter files

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

using namespace hfdem;
using namespace hfdem::experiment;
using namespace hfdem::lab;
using namespace example_params;

namespace {

using test::message_of;

/// Surrogate macro-properties [Pa; -; deg] of a material (no simulation): E ~ emod^0.9 with
/// stiffness-ratio and bond-modulus terms, nu from the stiffness ratio, strengths from the
/// bond cohesion and friction angle, phi from pb_fa and fric, tension capped by pb_ten. The
/// particle friction acts as measured on sandstone 1 (docs/calibration.md): UCS rises much
/// more than c, E and phi rise, nu falls.
struct surrogate {
  double ucs_bias = 1, young_bias = 1;  ///< factors applied when the settings have 5 seeds
  mutable std::size_t calls = 0, confirm_calls = 0;
  calibration_result operator()(const specimen::material& m, const calibration_params& p) const {
    ++calls;
    const bool conf = p.seeds.size() == 5;
    if (conf) ++confirm_calls;
    const double t = std::tan(m.pb_fa * 3.14159265358979323846 / 180);
    calibration_result r;
    r.young.mean = 1.3 * 18e9 * std::pow(m.emod / 18e9, 0.9) * std::pow(m.kratio, -0.15) *
                   std::pow(m.pb_emod / m.emod, 0.2) * std::exp(0.12 * m.fric) * (conf ? young_bias : 1.0);
    r.poisson.mean = 0.05 + 0.12 * std::log(1 + 2 * m.kratio) - 0.03 * m.fric;
    r.ucs.mean = 1.5 * m.pb_coh * std::pow(t, -0.15) * std::exp(0.4 * m.fric) * (conf ? ucs_bias : 1.0);
    r.cohesion.mean = 0.4 * m.pb_coh * std::pow(t, -0.6) * std::exp(0.1 * m.fric);
    r.friction_angle.mean = 33 + 9 * std::log(t) + 4 * m.fric;
    const double cap = 0.5 * m.pb_coh / t;
    r.tensile.mean = 1.0 / (1.0 / m.pb_ten + 1.0 / cap);
    r.brazilian.mean = 0.7 * r.tensile.mean;
    return r;
  }
};

/// Targets that the surrogate meets exactly at hidden micro-parameters near mortar's.
calibration_targets hidden_targets(bool with_tensile) {
  auto m = specimen::material_by_name("mortar");
  m.emod = 26e9;
  m.pb_emod = 26e9;
  m.kratio = m.pb_kratio = 0.6;
  m.pb_coh = 70e6;
  m.pb_fa = 72;
  m.fric = 0.4;
  m.pb_ten = 20e6;
  const auto r = surrogate{}(m, default_fit_search_settings());
  calibration_targets t;
  t.material = "mortar";
  t.young = r.young.mean;
  t.poisson = r.poisson.mean;
  t.ucs = r.ucs.mean;
  t.cohesion = r.cohesion.mean;
  t.friction_angle = r.friction_angle.mean;
  if (with_tensile) t.tensile = r.tensile.mean;
  return t;
}

std::string temp_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("hfdem_fit_" + name)).string();
}

}  // namespace

TEST_CASE("calibration fit: a surrogate rock is fitted within tolerance in a bounded number of evaluations") {
  const auto& mortar = specimen::material_by_name("mortar");
  fit_params p;
  p.targets = hidden_targets(false);
  surrogate s;
  std::vector<fit_iteration> seen;
  const auto r = fit_material(mortar, p, s, [&](const fit_iteration& it) { seen.push_back(it); });
  MESSAGE("surrogate fit: " << r.search_evaluations << " search evaluations, " << r.confirmations
                            << " confirmations, stop: " << r.stop_reason);
  CHECK(r.accepted);
  CHECK(r.search_evaluations <= 15);
  CHECK(r.confirmations == 1);
  CHECK(s.calls == r.search_evaluations + r.confirmations);
  // every fitted property within its tolerance, by an independent check of the confirmed figures
  CHECK(std::abs(r.figures[0] / p.targets.young - 1) <= 0.05);
  CHECK(std::abs(r.figures[1] - p.targets.poisson) <= 0.03);
  CHECK(std::abs(r.figures[2] / p.targets.ucs - 1) <= 0.10);
  CHECK(std::abs(r.figures[5] / p.targets.cohesion - 1) <= 0.15);
  CHECK(std::abs(r.figures[6] / p.targets.friction_angle - 1) <= 0.15);
  CHECK(std::isnan(r.errors[3]));  // tensile: no target, not fitted
  CHECK_FALSE(r.fitted_property[3]);
  // the observer saw every evaluation, numbered in order, the confirmation last
  REQUIRE(seen.size() == r.iterations.size());
  REQUIRE(seen.size() == s.calls);
  for (std::size_t i = 0; i < seen.size(); ++i) CHECK(seen[i].index == i);
  CHECK(seen.front().phase == fit_iteration::start);
  CHECK(seen.back().phase == fit_iteration::confirm);
  CHECK(seen.back().micro.emod == r.fitted.emod);
  // the start is the material as given; ties keep pb_emod = emod and pb_kratio = kratio (mortar's ratios are 1)
  CHECK(seen.front().micro.pb_coh == mortar.pb_coh);
  CHECK(r.fitted.pb_emod == doctest::Approx(r.fitted.emod));
  CHECK(r.fitted.pb_kratio == doctest::Approx(r.fitted.kratio));
  // the first guess applies the E scaling: E/E_t after it is much closer to 1 than at the start
  CHECK(seen[1].phase == fit_iteration::guess);
  CHECK(std::abs(seen[1].errors[0]) < 0.5 * std::abs(seen[0].errors[0]));
}

TEST_CASE("calibration fit: a tensile target frees pb_ten and is met too") {
  fit_params p;
  p.targets = hidden_targets(true);
  surrogate s;
  // start with pb_ten 100 MPa, so that the hidden 20 MPa is inside the search range (start / 8 ..
  // start x 8); from mortar's 1000 MPa it is not, and the fit has to trade pb_coh and pb_fa for it
  auto start = specimen::material_by_name("mortar");
  start.pb_ten = 100e6;
  const auto r = fit_material(start, p, s);
  MESSAGE("tensile surrogate fit: " << r.search_evaluations << " search evaluations, pb_ten " << r.fitted.pb_ten / 1e6
                                    << " MPa (hidden 20 MPa)");
  CHECK(r.fitted_property[3]);
  CHECK(r.accepted);
  CHECK(std::abs(r.figures[3] / p.targets.tensile - 1) <= 0.15);
  CHECK(r.fitted.pb_ten < 0.5 * start.pb_ten);  // moved towards the hidden 20 MPa
  CHECK(r.search_evaluations < p.max_evaluations);  // converged before the cap
}

TEST_CASE("calibration fit: a bias of the confirmation settings is corrected by a second confirmation") {
  fit_params p;
  p.targets = hidden_targets(false);
  surrogate s{.ucs_bias = 0.8, .young_bias = 1.08};  // 5-seed runs: UCS 20 % lower, E 8 % higher
  const auto r = fit_material(specimen::material_by_name("mortar"), p, s);
  MESSAGE("biased fit: " << r.search_evaluations << " search evaluations, " << r.confirmations << " confirmations");
  CHECK(r.confirmations == 2);  // the first one cannot pass: the bias exceeds the tolerance
  CHECK(r.accepted);
  CHECK(std::abs(r.figures[2] / p.targets.ucs - 1) <= 0.10);
  CHECK(std::abs(r.figures[0] / p.targets.young - 1) <= 0.05);
  std::size_t corrections = 0;
  for (const auto& it : r.iterations) corrections += it.phase == fit_iteration::correction;
  CHECK(corrections >= 1);
  CHECK(corrections <= p.correction_evaluations);
  CHECK(s.confirm_calls == 2);
}

TEST_CASE("calibration fit: the evaluation cap ends the search and Nelder-Mead takes over when secants stall") {
  fit_params p;
  p.targets = hidden_targets(false);
  p.max_evaluations = 6;
  p.secant_evaluations = 3;  // start, guess, one secant step, then the simplex
  p.tolerance.young = 1e-4;  // unreachable in 6 evaluations
  p.max_confirmations = 1;   // no correction steps after the failed confirmation
  surrogate s;
  const auto r = fit_material(specimen::material_by_name("mortar"), p, s);
  CHECK(r.search_evaluations == 6);
  CHECK(r.stop_reason == "evaluation cap");
  std::size_t nm = 0;
  for (const auto& it : r.iterations) nm += it.phase == fit_iteration::nelder_mead;
  CHECK(nm == 3);
  // the confirmed point is the best search point: its objective is the smallest of the search
  double best = 1e300;
  for (const auto& it : r.iterations)
    if (it.phase != fit_iteration::confirm) best = std::min(best, it.objective);
  CHECK(r.iterations.back().objective == doctest::Approx(best));
}

TEST_CASE("calibration fit: fit_iterations.csv has one row per evaluation and fitted.toml reads back") {
  fit_params p;
  p.targets = hidden_targets(false);
  surrogate s;
  const std::string csv = temp_path("iterations.csv");
  fit_result r;
  {
    fit_log log(csv);
    r = fit_material(specimen::material_by_name("mortar"), p, s, [&](const fit_iteration& it) { log.write(it); });
    log.close();
  }
  const auto t = io::read_csv(csv);
  REQUIRE(t.rows() == r.iterations.size());
  const auto& last = r.iterations.back();
  CHECK(t.column("phase").back() == 5);
  CHECK(t.column("iteration").back() == double(last.index));
  CHECK(t.column("emod_Pa").back() == last.micro.emod);  // shortest round-trip numbers
  CHECK(t.column("pb_fa_deg").back() == last.micro.pb_fa);
  CHECK(t.column("E_GPa").back() == doctest::Approx(last.figures[0] / 1e9));
  CHECK(t.column("err_UCS").back() == doctest::Approx(last.errors[2]));
  CHECK(std::isnan(t.column("err_tensile").back()));
  CHECK(t.column("within").back() == 1);
  CHECK(t.column("objective").front() == doctest::Approx(r.iterations.front().objective));
  std::filesystem::remove(csv);

  const std::string toml = material_toml(r.fitted, "fit test\nsecond line");
  CHECK(toml.find("# fit test\n# second line\n") != std::string::npos);
  const auto back = material_from(parse_parameter_file(toml, "fitted.toml"));
  CHECK(back.name == "mortar");
  for (auto [a, b] : {std::pair{back.emod, r.fitted.emod}, {back.pb_emod, r.fitted.pb_emod},
                      {back.kratio, r.fitted.kratio}, {back.pb_kratio, r.fitted.pb_kratio},
                      {back.pb_coh, r.fitted.pb_coh}, {back.pb_fa, r.fitted.pb_fa}, {back.fric, r.fitted.fric},
                      {back.pb_ten, r.fitted.pb_ten}})
    CHECK(a == b);  // exact: shortest round-trip text
}

TEST_CASE("calibration fit: the confirmation keeps the tests it was given, a fitted strength adds its test, and the result reports the settings run") {
  // Regression: a confirmation that took the search's tension flag would run a confirmation
  // with tension but no tensile target without it while the example reported it.
  for (const bool tensile_target : {false, true}) {
    CAPTURE(tensile_target);
    fit_params p;
    p.targets = hidden_targets(tensile_target);
    p.confirm.tension = !tensile_target;  // asked for without a target; with a target the fit adds it
    p.max_evaluations = 3;
    p.max_confirmations = 1;
    surrogate s;
    std::size_t search_with_tension = 0, search_calls = 0, confirm_with_tension = 0, confirm_calls = 0;
    double confirm_expected_ucs = 0;
    auto recording = [&](const specimen::material& m, const calibration_params& q) {
      const bool conf = q.seeds.size() == 5;
      (conf ? confirm_calls : search_calls) += 1;
      (conf ? confirm_with_tension : search_with_tension) += q.tension;
      if (conf) confirm_expected_ucs = q.expected.ucs;
      return s(m, q);
    };
    auto start = specimen::material_by_name("mortar");
    start.pb_ten = 100e6;
    const auto r = fit_material(start, p, recording);
    REQUIRE(confirm_calls == 1);
    CHECK(confirm_with_tension == 1);                            // kept (no target) or added (target)
    CHECK(search_with_tension == (tensile_target ? search_calls : 0));  // the search only runs what it fits
    CHECK(r.confirm_settings.tension);
    CHECK(r.search_settings.tension == tensile_target);
    CHECK(r.confirm_settings.seeds.size() == 5);
    CHECK(r.search_settings.seeds.size() == p.search.seeds.size());
    // the targets are the expected strengths of the rate planning (calibration_params::expected)
    CHECK(confirm_expected_ucs == p.targets.ucs);
    CHECK(r.confirm_settings.expected.ucs == p.targets.ucs);
    CHECK(r.search_settings.expected.cohesion == p.targets.cohesion);
  }
}

TEST_CASE("calibration fit: pb_ten is searched without a tensile target only with pb_ten_always") {
  for (const bool always : {false, true}) {
    CAPTURE(always);
    fit_params p;
    p.targets = hidden_targets(false);
    p.free.pb_ten_always = always;
    p.max_evaluations = 4;
    p.max_confirmations = 1;
    auto start = specimen::material_by_name("mortar");
    start.pb_ten = 100e6;
    const auto r = fit_material(start, p, surrogate{});
    std::size_t moved = 0;
    for (const auto& it : r.iterations) moved += it.micro.pb_ten != start.pb_ten;
    if (always) CHECK(moved > 0);  // the prior of a finite pb_ten moves it in the first guess already
    else CHECK(moved == 0);
    // within the search range start / 8 ... start x 8
    for (const auto& it : r.iterations) CHECK(it.micro.pb_ten >= start.pb_ten / p.range_factor * (1 - 1e-12));
  }
}

TEST_CASE("calibration fit: rr_fric is searched only with fit_free::rr_fric, within 0 ... rr_fric_max") {
  for (const bool on : {false, true}) {
    CAPTURE(on);
    fit_params p;
    p.targets = hidden_targets(false);
    p.free.rr_fric = on;
    p.rr_fric_max = 0.4;
    p.max_evaluations = 4;
    p.max_confirmations = 1;
    const auto start = specimen::material_by_name("mortar");  // rr_fric 0
    const auto r = fit_material(start, p, surrogate{});
    std::size_t moved = 0;
    for (const auto& it : r.iterations) {
      moved += it.micro.rr_fric != 0.0;
      CHECK(it.micro.rr_fric >= 0.0);
      CHECK(it.micro.rr_fric <= 0.4);
    }
    if (on) CHECK(moved > 0);  // its prior (UCS, c, phi rise with it) moves it in the first guess
    else CHECK(moved == 0);
  }
  fit_params bad;
  bad.rr_fric_max = 0;
  CHECK_THROWS_WITH_AS(bad.validate(), doctest::Contains("rr_fric_max"), invalid_parameter);
}

TEST_CASE("calibration fit: with conflicting UCS and cohesion targets, objective_power 8 centres both in their tolerances") {
  // pb_fa and fric fixed: the surrogate's UCS / c is then fixed too (both ~ pb_coh), and the
  // targets ask for a UCS / c 20 % higher. In ln residuals u (UCS, tol 0.10) and v (c, tol 0.15)
  // with v - u = ln 1.2, minimising (u/0.1)^p + (v/0.15)^p gives (v/0.15) / (|u|/0.1) =
  // 1.5^(1/(p-1)): 1.5 for least squares, 1.06 for p = 8.
  auto start = specimen::material_by_name("mortar");
  const auto r0 = surrogate{}(start, default_fit_search_settings());
  calibration_targets t;
  t.material = "mortar";
  t.young = 1.1 * r0.young.mean;
  t.poisson = r0.poisson.mean + 0.01;
  t.ucs = 1.1 * r0.ucs.mean;
  t.cohesion = 1.1 * r0.cohesion.mean / 1.2;
  t.friction_angle = r0.friction_angle.mean;  // met by the fixed pb_fa and fric
  double fraction_ratio[2] = {0, 0}, largest[2] = {0, 0};
  for (const int power : {2, 8}) {
    CAPTURE(power);
    fit_params p;
    p.targets = t;
    p.free.pb_fa = p.free.fric = false;
    p.objective_power = power;
    p.max_confirmations = 1;
    const auto r = fit_material(start, p, surrogate{});
    const double u = std::log(r.figures[2] / t.ucs), v = std::log(r.figures[5] / t.cohesion);
    CHECK(v - u == doctest::Approx(std::log(1.2)).epsilon(1e-6));  // the conflict is structural
    const double fu = std::abs(u) / 0.10, fv = std::abs(v) / 0.15;
    MESSAGE("power " << power << ": UCS at " << fu << ", c at " << fv << " of their tolerances, "
                     << r.search_evaluations << " evaluations");
    CHECK(u < 0);
    CHECK(v > 0);
    fraction_ratio[power == 8] = fv / fu;
    largest[power == 8] = std::max(fu, fv);
    CHECK(r.accepted);  // both inside either way here (fractions 0.56 / 0.84 and 0.71 / 0.76)
    CHECK(std::abs(r.errors[0]) < 0.6 * 0.05);  // the unconflicted properties are still met
    CHECK(std::abs(r.errors[1]) < 0.6 * 0.03);
  }
  CHECK(fraction_ratio[0] == doctest::Approx(1.5).epsilon(0.05));
  CHECK(fraction_ratio[1] == doctest::Approx(std::pow(1.5, 1.0 / 7)).epsilon(0.05));
  CHECK(largest[1] < largest[0] - 0.05);  // the largest tolerance fraction is smaller
}

TEST_CASE("calibration fit: the default confirmation is the full-size 5-seed suite and its cost is planned from the search") {
  const calibration_params c = default_fit_confirm_settings(), s = default_fit_search_settings();
  const calibration_params suite{};
  CHECK(c.size_factor == 1.0);
  CHECK(c.seeds.size() == 5);
  CHECK(c.confinements.size() == 4);
  CHECK(c.ucs);
  CHECK(c.biaxial);
  CHECK(c.loading.strain_rate == suite.loading.strain_rate);
  CHECK(c.biaxial_loading().strain_rate == suite.biaxial_loading().strain_rate);
  // cost ~ seeds x area x cycles: doubling the seeds doubles it, size x2 quadruples it, halving
  // every rate doubles the test part (the genesis part stays)
  calibration_params two = s;
  two.seeds = {1, 2, 3, 4};
  CHECK(suite_cost(two) == doctest::Approx(2 * suite_cost(s)));
  calibration_params big = s;
  big.size_factor = 2 * s.size_factor;
  CHECK(suite_cost(big) == doctest::Approx(4 * suite_cost(s)));
  calibration_params slow = s;
  slow.loading.strain_rate = 0.5 * s.loading.strain_rate;
  CHECK(suite_cost(slow) > 1.8 * suite_cost(s));
  CHECK(suite_cost(slow) < 2.0 * suite_cost(s));
  CHECK(suite_cost(c) > 10 * suite_cost(s));  // the confirmation dominates a short fit
}

TEST_CASE("calibration fit: search settings keep the suite's measuring options and change only size, rate, seeds and tests") {
  calibration_params suite{};
  suite.r_min = 0.4e-3;
  suite.threads = 3;
  suite.fit.end_before_first_crack = true;
  suite.loading.increment = 2e-5;
  suite.ucs_stop.post_peak_fraction = 0.85;
  const calibration_params s = search_settings_from(suite, 0.7, 4e-7, 3);
  CHECK(s.r_min == suite.r_min);
  CHECK(s.threads == 3);
  CHECK(s.fit.end_before_first_crack);
  CHECK(s.loading.increment == suite.loading.increment);
  CHECK(s.ucs_stop.post_peak_fraction == 0.85);
  CHECK(s.size_factor == 0.7);
  CHECK(s.loading.strain_rate == 4e-7);
  CHECK(s.biaxial_loading().strain_rate == 4e-7);  // every test at the search rate
  CHECK(s.seeds == std::vector<std::uint64_t>{1, 2, 3});
  CHECK(s.confinements == std::vector<double>{10e6, 25e6});
  CHECK((s.ucs && s.biaxial && !s.tension && !s.brazilian));
  // the default search is this rule applied to the suite defaults
  const calibration_params d = default_fit_search_settings();
  CHECK(d.size_factor == 0.5);
  CHECK(d.loading.strain_rate == 3e-7);
  CHECK(d.seeds == std::vector<std::uint64_t>{1, 2});
  // rate 0: the suite's rates (UCS and biaxial as the confirmation loads them)
  const calibration_params q = search_settings_from(suite, 1.0, 0, 2);
  CHECK(q.loading.strain_rate == suite.loading.strain_rate);
  CHECK(q.biaxial_loading().strain_rate == suite.biaxial_loading().strain_rate);
  CHECK(q.loading.cycles_to_peak == suite.loading.cycles_to_peak);
  CHECK(message_of([&] { (void)search_settings_from(suite, 0.7, -1e-7, 2); }).find("search rate") != std::string::npos);
  CHECK(message_of([&] { (void)search_settings_from(suite, 0.7, 4e-7, 0); }).find("search seeds") != std::string::npos);
  CHECK(message_of([&] { (void)search_settings_from(suite, -1, 4e-7, 2); }).find("size_factor") != std::string::npos);
}

TEST_CASE("calibration fit: bad settings name the parameter") {
  auto fit = [](fit_params p) {
    return message_of([&] { (void)fit_material(specimen::material_by_name("mortar"), p, surrogate{}); });
  };
  fit_params ok;
  ok.targets = hidden_targets(false);
  {
    auto p = ok;
    p.search_fraction = 0;
    CHECK(fit(p).find("search_fraction") != std::string::npos);
  }
  for (const double bad : {1.5, 100.0, std::numeric_limits<double>::quiet_NaN()}) {
    auto p = ok;
    p.objective_power = bad;
    CHECK(fit(p).find("objective_power") != std::string::npos);
  }
  {
    auto p = ok;
    p.tolerance.ucs = -0.1;
    CHECK(fit(p).find("tolerance.UCS") != std::string::npos);
  }
  {
    auto p = ok;
    p.targets.young = -1e9;
    CHECK(fit(p).find("targets.E") != std::string::npos);
  }
  {
    auto p = ok;
    p.weights = {.young = 0, .poisson = 0, .ucs = 0, .tensile = 0, .brazilian = 0, .cohesion = 0, .friction_angle = 0};
    CHECK(fit(p).find("fitted properties") != std::string::npos);
  }
  {
    auto p = ok;
    p.free = {.emod = false, .kratio = false, .pb_coh = false, .pb_fa = false, .fric = false, .pb_ten = false};
    CHECK(fit(p).find("free") != std::string::npos);
  }
  {
    auto p = ok;
    p.max_confirmations = 0;
    CHECK(fit(p).find("max_confirmations") != std::string::npos);
  }
  {
    auto p = ok;
    p.search.seeds.clear();
    CHECK(fit(p).find("seeds") != std::string::npos);
  }
}

TEST_CASE("calibration fit: a real tiny fit of E by emod reaches the target in two search evaluations") {
  // ~230-disc mortar specimen (size 0.2), one seed, UCS only; the target is 1.3 x the start's E.
  calibration_params tiny = default_fit_search_settings();
  tiny.biaxial = false;
  tiny.seeds = {1};
  tiny.size_factor = 0.2;
  tiny.threads = 1;
  const auto& mortar = specimen::material_by_name("mortar");
  const auto start = run_calibration(mortar, tiny);
  REQUIRE(std::isfinite(start.young.mean));
  fit_params p;
  p.targets = targets_of(mortar);
  p.targets.young = 1.3 * start.young.mean;
  p.weights = {.young = 1, .poisson = 0, .ucs = 0, .tensile = 0, .brazilian = 0, .cohesion = 0, .friction_angle = 0};
  p.free = {.emod = true, .kratio = false, .pb_coh = false, .pb_fa = false, .fric = false, .pb_ten = false};
  p.search = p.confirm = tiny;
  p.max_evaluations = 4;
  const auto r = fit_by_simulation(mortar, p);
  CHECK(r.accepted);
  CHECK(r.search_evaluations == 2);  // start, then the scaling emod x E_t/E lands within 3 %
  CHECK(r.fitted.emod == doctest::Approx(1.3 * mortar.emod).epsilon(0.03));
  CHECK(r.fitted.pb_emod == doctest::Approx(r.fitted.emod));
  CHECK(r.fitted.pb_coh == mortar.pb_coh);
  CHECK(std::abs(r.errors[0]) <= 0.05);
}

TEST_CASE("calibration fit: extract_properties applies the crack-free window to every seed's UCS record") {
  // Two seeds with the same synthetic UCS record: elastic (E 10 GPa, nu 0.25) to 12 MPa, then
  // cracking with d eps_2/d eps_1 = -1 up to the peak 30 MPa at eps_1 = 8.4e-3.
  std::vector<seed_run> seeds(2);
  for (auto& s : seeds) {
    uniaxial_result u;
    for (int i = 0; i <= 940; ++i) {
      const double e = 1e-5 * i, ec = 1.2e-3, D = 7.2e-3, d = std::max(0.0, e - ec);
      test_sample x{.step = std::uint64_t(i), .axial_strain = e};
      x.axial_stress = e <= ec ? 10e9 * e : 12e6 + 5e9 * d * (1 - d / (2 * D));
      x.lateral_strain = e <= ec ? -0.25 * e : -0.25 * ec - d;
      // the first crack in the sample after 12 MPa, half of them tensile
      x.cracks_tension = e <= ec ? 0 : std::size_t(1 + 5e3 * d);
      x.cracks_shear = e <= ec ? 0 : std::size_t(5e3 * d);
      u.history.add(x);
    }
    u.peak_stress = u.history.peak_axial_stress();
    s.ucs = u;
  }
  auto poisson_of = [&](const std::vector<seed_run>& rs) {
    std::vector<double> v;
    for (const auto& s : rs) v.push_back(s.poisson);
    return stat_of(v);
  };
  calibration_params p = default_fit_search_settings();
  p.fit.end_before_first_crack = false;
  for (auto& s : seeds) extract_properties(s, p);  // default window 20-60 %: includes the cracking branch
  CHECK(seeds[0].ucs_stress == doctest::Approx(30e6).epsilon(1e-6));
  CHECK(poisson_of(seeds).mean > 0.35);
  CHECK(poisson_of(seeds).n == 2);
  p.fit.end_before_first_crack = true;
  for (auto& s : seeds) extract_properties(s, p);
  for (const auto& s : seeds) {
    CHECK(s.young == doctest::Approx(10e9).epsilon(1e-9));
    CHECK(s.poisson == doctest::Approx(0.25).epsilon(1e-9));
    CHECK(s.young_2d == doctest::Approx(10e9).epsilon(1e-9));
  }
  CHECK(poisson_of(seeds).mean == doctest::Approx(0.25).epsilon(1e-9));
  CHECK(poisson_of(seeds).sd == doctest::Approx(0.0).scale(1));
  // cracks from the first sample on: no crack-free window, E and nu are NaN (not the default window)
  seed_run cracked = seeds[0];
  for (auto& x : cracked.ucs->history.samples) x.cracks_tension += 1;
  cracked.young = cracked.poisson = std::numeric_limits<double>::quiet_NaN();
  extract_properties(cracked, p);
  CHECK(std::isnan(cracked.young));
  CHECK(std::isnan(cracked.poisson));
  CHECK(cracked.ucs_stress == doctest::Approx(30e6).epsilon(1e-6));
}

TEST_CASE("parameter file: micro_fields names every micro-parameter once, read and written under its PFC name") {
  // The reference list is written out here by hand (name, member read directly, a valid value
  // that differs from the mortar row, > 0 required?), independently of the table.
  using mat = specimen::material;
  struct ref {
    const char* name;
    double (*get)(const mat&);
    double value;
    bool positive;
  };
  const ref refs[] = {
      {"density", [](const mat& m) { return m.density; }, 2710, true},
      {"emod", [](const mat& m) { return m.emod; }, 11e9, true},
      {"fric", [](const mat& m) { return m.fric; }, 0.55, false},
      {"kratio", [](const mat& m) { return m.kratio; }, 1.7, true},
      {"pb_rmul", [](const mat& m) { return m.pb_rmul; }, 0.9, true},
      {"pb_emod", [](const mat& m) { return m.pb_emod; }, 13e9, true},
      {"pb_ten", [](const mat& m) { return m.pb_ten; }, 21e6, false},
      {"pb_ten_sd", [](const mat& m) { return m.pb_ten_sd; }, 1.5e6, false},
      {"pb_mcf", [](const mat& m) { return m.pb_mcf; }, 0.7, false},
      {"pb_coh", [](const mat& m) { return m.pb_coh; }, 44e6, false},
      {"pb_coh_sd", [](const mat& m) { return m.pb_coh_sd; }, 2.5e6, false},
      {"pb_fa", [](const mat& m) { return m.pb_fa; }, 37, false},
      {"pb_kratio", [](const mat& m) { return m.pb_kratio; }, 1.9, true},
      {"rr_fric", [](const mat& m) { return m.rr_fric; }, 0.25, false},
  };
  REQUIRE(micro_fields.size() == std::size(refs));
  const mat base = specimen::material_by_name("mortar");
  for (std::size_t k = 0; k < micro_fields.size(); ++k) {
    CAPTURE(refs[k].name);
    CHECK(micro_fields[k].name == refs[k].name);  // file order
    CHECK(micro_fields[k].positive == refs[k].positive);
    REQUIRE(refs[k].get(base) != refs[k].value);
    // setting this key alone changes this member alone
    const std::string one = "material = \"mortar\"\n[micro]\n" + std::string(refs[k].name) + " = " +
                            hfdem::detail::format_value(refs[k].value) + "\n";
    const mat m = material_from(parse_parameter_file(one));
    for (std::size_t j = 0; j < std::size(refs); ++j)
      CHECK(refs[j].get(m) == (j == k ? refs[k].value : refs[j].get(base)));
    CHECK(m.*(micro_fields[k].member) == refs[k].value);  // the table's member is that member
    // a negative value is refused naming the key; zero too where > 0 is required
    const std::string key = "micro." + std::string(refs[k].name);
    const std::string neg = "material = \"mortar\"\n[micro]\n" + std::string(refs[k].name) + " = -1\n";
    CHECK(message_of([&] { (void)material_from(parse_parameter_file(neg)); }).find(key) != std::string::npos);
    if (refs[k].positive) {
      const std::string zero = "material = \"mortar\"\n[micro]\n" + std::string(refs[k].name) + " = 0\n";
      CHECK(message_of([&] { (void)material_from(parse_parameter_file(zero)); }).find(key) != std::string::npos);
    }
  }
  // material_toml writes the 13 lines in that order, each once
  const std::string text = material_toml(base);
  std::size_t at = 0;
  for (const auto& r : refs) {
    const std::string line = "\n" + std::string(r.name) + " = " + hfdem::detail::format_value(r.get(base)) + "\n";
    const std::size_t p = text.find(line, at);
    CAPTURE(r.name);
    REQUIRE(p != std::string::npos);
    CHECK(text.find(line, p + 1) == std::string::npos);
    at = p + 1;
  }
}
