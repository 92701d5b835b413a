// SPDX-License-Identifier: MIT
// Laboratory-test rigs (lab/): stopping rule and ramp on synthetic records, a small mortar UCS
// against recorded regression values, the strain-controlled UCS, a direct tension and a
// Brazilian run against the quantities they must satisfy by construction.
#include <doctest/doctest.h>
#include "support/mortar_specimens.hpp"

#include <hfdem/analysis/macro_properties.hpp>
#include <hfdem/lab/brazilian_test.hpp>
#include <hfdem/lab/direct_tension.hpp>
#include <hfdem/lab/history.hpp>
#include <hfdem/lab/uniaxial_test.hpp>
#include <hfdem/specimen/genesis.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

using namespace hfdem;
using namespace hfdem::lab;
using test::single_thread;
using test::specimen_of;

namespace {

/// UCS of a copy of the seed's specimen at the given strain rate (elastic speed-up 2, as the suite).
uniaxial_result ucs_of(std::uint64_t seed, double rate) {
  const auto& s = specimen_of(seed);
  const single_thread one;
  auto sim = s.sim;
  return run_uniaxial(sim, s.vessel, {.confinement = 0, .loading = {.strain_rate = rate, .elastic_speedup = 2.0},
                                      .equilibrium = s.params});
}

/// Regression record of seed 1 at half size, UCS at 3e-7 per cycle (Release build, x86-64).
/// Bond failure is chaotic: a change of floating-point rounding (compiler flags, FMA) moves
/// the peak by up to about 3 %, so UCS is checked to 6 %; E (pre-failure, smooth) to 2 %.
/// Recorded with floater elimination on (the genesis default: 2 843 bonds; without it 2 632
/// bonds give 66.0 MPa and 22.1 GPa).
constexpr double recorded_ucs = 85.1e6;      // [Pa]
constexpr double recorded_young = 24.8e9;    // [Pa], plane stress, 20-60 % window

}  // namespace

TEST_CASE("rigs: ramp factor and stopping rule on a synthetic record") {
  CHECK(ramp_factor(0, 100) == doctest::Approx(0.0));
  CHECK(ramp_factor(50, 100) == doctest::Approx(0.5));
  CHECK(ramp_factor(25, 100) == doctest::Approx(0.5 * (1 - std::cos(0.25 * 3.14159265358979323846))));
  CHECK(ramp_factor(100, 100) == 1.0);
  CHECK(ramp_factor(7, 0) == 1.0);
  const loading_params lp{.strain_rate = 1e-6, .ramp_steps = 0, .elastic_speedup = 3};
  CHECK(lp.rate(10, false) == doctest::Approx(3e-6));
  CHECK(lp.rate(10, true) == doctest::Approx(1e-6));

  // Triangle: sigma rises 1 MPa per sample to 50 MPa, then falls; reference (sigma_3) 10 MPa.
  test_history h;
  h.reference = 10e6;
  const stop_params sp{.post_peak_fraction = 0.8, .min_peak = 1e6};
  int stopped_at = -1;
  for (int k = 0; k <= 100 && stopped_at < 0; ++k) {
    const double s = 1e6 * (10 + (k <= 40 ? k : 80 - k));
    h.add({.step = std::uint64_t(k), .axial_strain = 1e-4 * k, .axial_stress = s});
    if (h.dropped(sp)) stopped_at = k;
  }
  CHECK(h.peak_axial_stress() == doctest::Approx(50e6));
  CHECK(h.peak == doctest::Approx(40e6));
  CHECK(h.peak_index == 40);
  // deviator 40 -> below 32 MPa first at k = 49 (deviator 31)
  CHECK(stopped_at == 49);

  // post_peak_strain: a plateau stops once the strain exceeds 1.25 x the peak strain.
  test_history g;
  const stop_params sq{.min_peak = 1e6, .post_peak_strain = 0.25};
  stopped_at = -1;
  for (int k = 1; k <= 200 && stopped_at < 0; ++k) {
    g.add({.step = std::uint64_t(k), .axial_strain = 1e-4 * k, .axial_stress = 1e6 * std::min(k, 40)});
    if (g.dropped(sq)) stopped_at = k;
  }
  CHECK(stopped_at == 51);  // peak first at k = 40 (strain 4e-3); 1.25 x -> 5e-3, exceeded at k = 51

  // min_breaks_in_drop: a 30 % drop with 2 breaks (a disc giving way) does not stop; the load
  // recovers to a higher peak, and the drop after it, with 12 breaks, stops at once.
  test_history b;
  const stop_params sb{.post_peak_fraction = 0.8, .min_peak = 1e6, .min_breaks_in_drop = 10};
  stopped_at = -1;
  for (int k = 0; k <= 200 && stopped_at < 0; ++k) {
    double sig = 1e6 * k;                       // 0..20 MPa
    std::size_t cr = 0;
    if (k > 20) sig = 14e6, cr = 2;             // local drop to 0.7 x 20 MPa, two breaks
    if (k > 25) sig = 14e6 + 1e6 * (k - 25);    // reloading to 30 MPa at k = 41
    if (k > 41) sig = 20e6, cr = 14;            // the split: 12 breaks since the peak
    b.add({.step = std::uint64_t(k), .axial_strain = 1e-4 * k, .axial_stress = sig, .cracks_shear = cr});
    if (b.dropped(sb)) stopped_at = k;
  }
  CHECK(stopped_at == 42);
  CHECK(b.peak_axial_stress() == doctest::Approx(30e6));
  // the same record with min_breaks_in_drop = 0 stops on the local drop
  test_history b0;
  const stop_params s0{.post_peak_fraction = 0.8, .min_peak = 1e6};
  stopped_at = -1;
  for (int k = 0; k <= 30 && stopped_at < 0; ++k) {
    b0.add({.step = std::uint64_t(k), .axial_strain = 1e-4 * k, .axial_stress = k > 20 ? 14e6 : 1e6 * k});
    if (b0.dropped(s0)) stopped_at = k;
  }
  CHECK(stopped_at == 21);
}

TEST_CASE("rigs: small mortar UCS equals its regression record") {
  const auto r = ucs_of(1, 3e-7);
  REQUIRE(r.reason == stop_reason::post_peak_drop);
  const auto& h = r.history;
  const auto f = analysis::elastic_moduli(h.axial_strain(), h.lateral_strain(), h.axial_stress());
  MESSAGE("UCS " << r.peak_stress / 1e6 << " MPa, E " << f.young / 1e9 << " GPa, nu " << f.poisson);
  CHECK(r.peak_stress == doctest::Approx(recorded_ucs).epsilon(0.06));
  CHECK(f.young == doctest::Approx(recorded_young).epsilon(0.02));
  // Independent checks: the record starts unloaded, the specimen widens (nu > 0), the last
  // sample is below 0.8 x peak.
  CHECK(h.samples.front().axial_stress < 0.01 * r.peak_stress);
  CHECK(h.samples.back().axial_stress < 0.8 * r.peak_stress);
  CHECK(f.poisson > 0.1);
  CHECK(f.poisson < 0.4);
}

TEST_CASE("rigs: strain-controlled UCS records one equilibrated sample per increment") {
  const auto& s = specimen_of(1);
  const single_thread one;
  auto sim = s.sim;
  const double inc = 5e-5;  // about 65 samples to the peak, 25 in the 20-60 % fit window
  const auto r = run_uniaxial(sim, s.vessel, {.confinement = 0,
                                              .loading = {.strain_rate = 3e-7, .elastic_speedup = 2.0,
                                                          .increment = inc, .hold_ufr = 1e-2},
                                              .equilibrium = s.params});
  REQUIRE(r.reason == stop_reason::post_peak_drop);
  const auto& h = r.history.samples;
  REQUIRE(h.size() > 10);
  // The platens close by exactly one increment between samples: epsilon_1 = n x increment.
  for (std::size_t n = 1; n < h.size(); ++n) CHECK(h[n].axial_strain == doctest::Approx(double(n) * inc).epsilon(1e-6));
  // The pre-peak branch is elastic and rate-insensitive: the equilibrated record gives the
  // modulus of the continuous regression record (same specimen) to 3 %.
  const auto f = analysis::elastic_moduli(r.history.axial_strain(), r.history.lateral_strain(), r.history.axial_stress());
  CHECK(f.young == doctest::Approx(recorded_young).epsilon(0.03));
  CHECK(r.history.samples.back().axial_stress < 0.8 * r.peak_stress);
}

TEST_CASE("rigs: direct tension and Brazilian records follow their definitions") {
  const auto& s = specimen_of(1);
  const single_thread one;
  {
    auto sim = s.sim;
    const auto r = run_direct_tension(sim, s.vessel, {.loading = {.strain_rate = 3e-7}, .equilibrium = s.params});
    CHECK(r.reason == stop_reason::post_peak_drop);
    CHECK(r.tensile_strength == doctest::Approx(analysis::direct_tensile_strength(r.peak_force, r.width)));
    CHECK(r.width == doctest::Approx(specimen::box_of(s.sim, s.vessel).width()));
    // gauge length = height minus two grip bands of 10 % each (discs' extent, within a radius)
    CHECK(r.gauge_length == doctest::Approx(0.8 * specimen::box_of(s.sim, s.vessel).height()).epsilon(0.02));
    CHECK(r.tensile_strength > 1e6);
    CHECK(r.history.samples.back().axial_stress < 0.8 * r.tensile_strength);
  }
  {
    auto sim = s.sim;
    const auto r = run_brazilian(sim, s.vessel, {.loading = {.strain_rate = 3e-7}, .equilibrium = s.params});
    const auto box = specimen::box_of(s.sim, s.vessel);
    CHECK(r.diameter == doctest::Approx(box.width()));
    CHECK(r.tensile_strength == doctest::Approx(analysis::brazilian_tensile_strength(r.peak_force, r.diameter)));
    // every disc left lies inside the carved circle
    const double cx = 0.5 * (box.x0 + box.x1), cy = 0.5 * (box.y0 + box.y1);
    double worst = -1;
    for (std::size_t i = 0; i < sim.particles.size(); ++i)
      worst = std::max(worst, std::hypot(sim.particles.position[i].x() - cx, sim.particles.position[i].y() - cy) +
                                  sim.particles.radius[i] - 0.5 * r.diameter);
    CHECK(worst < 0.5 * s.params.r_min);  // the discs moved a little while loading
    // disc count between the area fractions of the full circle and of the circle shrunk by
    // one largest diameter (discs touching the rim are removed)
    const double pi = 3.14159265358979323846, a = box.width() * box.height(), rr = 0.5 * r.diameter;
    const double rmax = s.params.ratio * s.params.r_min;
    const double frac = double(r.discs) / double(s.sim.particles.size());
    CHECK(frac < pi * rr * rr / a);
    CHECK(frac > pi * (rr - 2 * rmax) * (rr - 2 * rmax) / a);
    CHECK(r.tensile_strength > 1e6);
  }
}

TEST_CASE("rigs: Brazilian disc with platen friction splits at a reproducible load") {
  // Frictionless platens (the vessel's walls), a 5 % stop and carved rim discs hanging on one
  // bond: the load fell with no bond broken and the test ended there (mortar, SPEC size:
  // 1.2-10.8 MPa over 5 seeds; here seeds 1-3 give 5.3-10.8 MPa with friction alone). With the
  // defaults (platen friction 0.5, 20 % stop with 10 breaks, rim discs with < 2 bonds removed) every test
  // ends on the split: bonds broke, a steep drop, strengths within 25 % of each other
  // (recorded: 9.08, 10.82, 10.96 MPa).
  const single_thread one;
  std::vector<double> t;
  for (std::uint64_t seed : {1, 2, 3}) {
    const auto& s = specimen_of(seed);
    auto sim = s.sim;
    const auto r = run_brazilian(sim, s.vessel, {.loading = {.strain_rate = 3e-7}, .equilibrium = s.params});
    CHECK(r.reason == stop_reason::post_peak_drop);
    CHECK(r.loose_removed < r.discs / 20);
    const auto& last = r.history.samples.back();
    CHECK(last.axial_stress < 0.8 * r.tensile_strength);
    CHECK(last.cracks_tension + last.cracks_shear >= 10);  // the split broke bonds
    t.push_back(r.tensile_strength);
  }
  const auto [lo, hi] = std::minmax_element(t.begin(), t.end());
  CHECK(*hi < 1.25 * *lo);
  CHECK(*lo > 5e6);  // well above the 1.2-5.3 MPa of the early stops
}

TEST_CASE("rigs: flattened Brazilian disc keeps its discs between the flats") {
  const auto& s = specimen_of(1);
  const single_thread one;
  auto sim = s.sim;
  const double angle = 30;
  const auto r = run_brazilian(sim, s.vessel, {.loading_angle = angle, .loading = {.strain_rate = 3e-7},
                                               .equilibrium = s.params});
  const auto box = specimen::box_of(s.sim, s.vessel);
  const double cy = 0.5 * (box.y0 + box.y1), pi = 3.14159265358979323846;
  const double flat = 0.5 * r.diameter * std::cos(0.5 * angle * pi / 180);
  double worst = -1;
  for (std::size_t i = 0; i < sim.particles.size(); ++i)
    worst = std::max(worst, std::abs(sim.particles.position[i].y() - cy) + sim.particles.radius[i] - flat);
  CHECK(worst < 0.5 * s.params.r_min);  // loading moved the discs a little
  CHECK(worst > -2 * s.params.ratio * s.params.r_min);  // the flats are where the platens bear
  CHECK(r.tensile_strength ==
        doctest::Approx(analysis::brazilian_tensile_strength(r.peak_force, r.diameter, 1.0, angle)));
  CHECK(r.reason == stop_reason::post_peak_drop);
}
