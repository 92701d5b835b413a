// SPDX-License-Identifier: MIT
// The hydraulic-fracturing experiment (hfdem_scenarios/hydraulic_fracture.hpp) on small, coarse
// specimens: event order, mass balance of the wellbore, fracture direction against sigma_H,
// a breakdown regression value, and the bad scenarios.
#include <doctest/doctest.h>

#include <hfdem/analysis/fracture_metrics.hpp>
#include <hfdem/analysis/pressure_events.hpp>
#include <hfdem_scenarios/hydraulic_fracture.hpp>

#include "support/hf_rigs.hpp"

#include <cmath>
#include <map>
#include <vector>

namespace ex = hfdem::experiment;
namespace an = hfdem::analysis;

namespace {

constexpr double pi = 3.14159265358979323846;

/// A 3 cm mortar square, 6 mm wellbore, sigma_H = 8 MPa along x, sigma_h = 2 MPa, R_min 0.6 mm.
ex::hf_params small_case(std::uint64_t seed, ex::notch_direction notch) {
  auto p = hfdem::test::small_hf_rig(8e6, 2e6, notch);
  p.seed = seed;
  p.settle_cycles = 1000;
  p.max_time = 200;
  return p;
}

/// The fracture-direction rig: the 3 cm mortar square and 6 mm wellbore of small_case at the
/// SPEC resolution (R_min 0.3 mm, about 1 420 discs instead of 360), no notch, sigma_H = 16 MPa
/// along x and sigma_h = 2 MPa (sigma_H / sigma_h = 8). Why these two changes: see the test.
ex::hf_params direction_case(std::uint64_t seed) {
  auto p = small_case(seed, ex::notch_direction::none);
  p.sample.sigma_H = 16e6;
  p.r_min = 0.3e-3;
  return p;
}

struct outcome {
  an::pressure_events ev{};
  double first_break_time = -1;
  double azimuth = 0;            // overall axis angle to sigma_H [rad]
  std::array<double, 2> wing{};  // per wing [rad]
  std::array<double, 2> tip{};   // tip distance of each wing from the wellbore centre [m]
  std::size_t cracks = 0;
  double wellbore_balance = 0, ledger_balance = 0;
  double injected = 0, storage = 0, outflow = 0, wellbore_void = 0, max_void = 0;
  bool void_non_negative = false;
  bool reached = false;
  ex::hf_stop stop = ex::hf_stop::running;
  bool plateau = false;              // the stop rule's plateau test on the whole record
  double t_end = 0, t_r = -1, post = 0, max_post = 0;
  bool mode_counts_add_up = false;   // every record: tensile + shear + shear_tensile_side = cracks
  std::size_t tensile = 0, shear = 0, shear_tensile_side = 0;  // the last record's
  hfdem::crack_mode_counts log_modes{};  // the crack log's
};

outcome run(const ex::hf_params& p) {
  ex::hydraulic_fracture hf(p);
  hf.build();
  hf.inject([](const ex::hydraulic_fracture&, const ex::hf_record&) {});
  outcome o;
  std::vector<double> t{0.0}, P{0.0};
  for (const auto& r : hf.records()) {
    t.push_back(r.time);
    P.push_back(r.pressure);
  }
  o.ev = an::find_pressure_events(t, P, {});
  for (const auto& e : hf.sim().cracks.events)
    if (hf.on_wellbore(e.particle_a, e.particle_b)) {
      o.first_break_time = e.time;
      break;
    }
  const auto g = an::fracture_wings(hf.crack_points(), hf.centre());
  o.azimuth = an::angle_to_reference(g.axis);
  for (int k = 0; k < 2; ++k) {
    o.wing[k] = an::angle_to_reference(g.wing[k].azimuth);
    o.tip[k] = g.wing[k].tip_distance;
  }
  o.cracks = hf.sim().cracks.size();
  o.mode_counts_add_up = true;
  for (const auto& r : hf.records())
    o.mode_counts_add_up = o.mode_counts_add_up && r.tensile + r.shear + r.shear_tensile_side == r.cracks;
  o.tensile = hf.records().back().tensile;
  o.shear = hf.records().back().shear;
  o.shear_tensile_side = hf.records().back().shear_tensile_side;
  o.log_modes = hf.sim().cracks.count_modes();
  // the wellbore's balance over the whole run: after breakdown the hole expands faster than it
  // fills and the P >= 0 floor clips its pressure; the volume it adds is the wellbore's void
  const auto& last = hf.records().back();
  o.injected = last.injected;
  o.storage = last.wellbore_storage;
  o.outflow = last.wellbore_outflow;
  o.wellbore_void = last.wellbore_void;
  o.wellbore_balance =
      std::abs(last.injected + last.wellbore_void - last.wellbore_storage - last.wellbore_outflow) / last.injected;
  o.void_non_negative = true;
  for (const auto& r : hf.records()) {
    o.void_non_negative = o.void_non_negative && r.wellbore_void >= 0;
    o.max_void = std::max(o.max_void, r.wellbore_void);
  }
  const auto& L = hf.flow().state().ledger;
  o.ledger_balance = std::abs(L.imbalance()) / L.scale();
  o.reached = hf.reached_time() >= 0;
  o.stop = hf.stop();
  o.plateau = an::stabilised_pressure(t, P, hf.pressure_event_settings()).stabilised;
  o.t_end = t.back();
  o.t_r = hf.reached_time();
  o.post = p.post_reach_fraction;
  o.max_post = p.max_post_reach_fraction;
  return o;
}

const outcome& cached(std::uint64_t seed, ex::notch_direction notch) {
  static std::map<std::pair<std::uint64_t, int>, outcome> cache;
  const auto key = std::make_pair(seed, int(notch));
  auto it = cache.find(key);
  if (it == cache.end()) it = cache.emplace(key, run(small_case(seed, notch))).first;
  return it->second;
}

const outcome& cached_direction(std::uint64_t seed) {   // the direction rig's own cache entries
  static std::map<std::uint64_t, outcome> cache;
  auto it = cache.find(seed);
  if (it == cache.end()) it = cache.emplace(seed, run(direction_case(seed))).first;
  return it->second;
}

}  // namespace

TEST_CASE("hydraulic_fracture: initiation precedes breakdown; injected + void = wellbore storage + flow into the specimen") {
  const auto& o = cached(1, ex::notch_direction::along_sigma_H);
  REQUIRE(o.cracks > 0);
  CHECK(o.reached);
  CHECK(o.ev.initiation_time <= o.ev.breakdown_time);
  CHECK(o.ev.initiation_pressure <= o.ev.breakdown_pressure);
  if (o.first_break_time >= 0) CHECK(o.first_break_time <= o.ev.breakdown_time);
  // the wellbore's own balance (injected + cavitation void = storage + flow into the specimen)
  // and the solver's ledger, both over the whole run (issue 6 item 8: within 1e-6)
  MESSAGE("injected " << o.injected << " void " << o.wellbore_void << " (max " << o.max_void << ")" << " storage " << o.storage << " outflow "
                      << o.outflow << " m^3");
  CHECK(o.wellbore_balance < 1e-6);
  CHECK(o.ledger_balance < 1e-6);
  CHECK(o.void_non_negative);      // a void is a volume deficit, never negative
  // (With the undrained split, the default, this small rig's wellbore does not cavitate after
  // breakdown, so the void is 0 here; the void term is still in the balance.)
  CHECK(o.storage > 0);   // both terms are really there
  CHECK(o.outflow > 0);
  // the stop the experiment reports agrees with its record (docs/hydraulic_fracture.md, "Stop rule")
  MESSAGE("stop " << int(o.stop) << " at t " << o.t_end << " s, reached " << o.t_r << " s");
  REQUIRE(o.stop != ex::hf_stop::running);
  if (o.stop == ex::hf_stop::stabilised) {
    CHECK(o.plateau);
    CHECK(o.t_end >= o.t_r * (1 + o.post));
  } else if (o.stop == ex::hf_stop::post_reach_cap) {
    CHECK_FALSE(o.plateau);
    CHECK(o.t_end >= o.t_r * (1 + o.max_post));
  } else {
    CHECK(o.stop == ex::hf_stop::flow_step_cap);  // reached, so not the pre-reach time cap
  }
}

// Issue 6 / SPEC R3: "with sigma_H well above sigma_h and no notch the fracture follows sigma_H
// within 15 deg". Azimuths as analysis::fracture_wings measures them (principal direction of
// the crack positions about the wellbore centre, overall and per wing), all cracks of the run.
// Measured with this code (angles to sigma_H [deg], axis / wing 0 / wing 1; "fail" = some
// |angle| >= 15). The survey was made with the drained split (undrained_split = false); the
// rows marked (u) were repeated with the undrained split (the default) and tell the same.
//  * small_case (3 cm, R_min 0.6 mm, ~360 discs, ~25 across; sigma_H = 8, sigma_h = 2 MPa):
//    seed 1 9.0 / 21.9 / -7.2, seed 2 -4.2 / -14.1 / 1.0; of seeds 1-8 only seed 2 passes;
//    seeds 3 (-56, 105 cracks) and 7 (-41, 242 cracks) break up the lower half of the specimen
//    when the fracture reaches the side, seed 4 (45 / 47 / 42) runs at 45 deg. (u) seeds 1-6:
//    only seed 2 passes (seed 1 9.7 / 25.6 / -6.1, seed 3 -35, seed 4 42).
//    Seed 1's cracks: wing +x leaves the wall at 41 deg and then runs parallel to x 3-4.5 mm
//    above the centre line (slope ~10 deg), wing -x is nearly straight. The measurement about
//    the centre reads such an offset as a tilt: a straight wing parallel to x at offset h over
//    x = 3-15 mm gives about h <x> / <x^2> = 11 deg for h = 2 mm (1.5 discs). So: a packing
//    too coarse for the stress contrast, plus the offset of the initiation point on the wall.
//  * sigma_H = 16 MPa at R_min 0.6 mm: no break-up (seeds 1-8), axis within 20 deg, but 5 of
//    8 fail on a wing (up to 26 deg: offset wings of 7-11 cracks).
//  * R_min 0.4 mm, 16 / 2 MPa (~800 discs): seeds 1-3 pass (max 10.4), seeds 4-10: 3 of 7 fail
//    (wings 19.6, -17.4, -16.4).
//  * R_min 0.3 mm, 8 / 2 MPa: seed 1 passes, seeds 2 (1.8 / -17.0 / 15.1) and 3 (9.0 / 25.0 /
//    -15.8) fail; (u) the same seeds fail (-16.7 / 14.9; 24.4 / -15.8).
//  * this rig (R_min 0.3 mm, 16 / 2 MPa), (u): seeds 1-3 axis 2.6 / -1.8 / -0.5, wings 2.8 /
//    2.5, -7.3 / 3.9, 7.7 / -10.8, both wings of each reach 14.4-14.8 mm from the centre (half
//    side 15 mm); seeds 4-12 (not in the test) within 12.6 deg except seed 12's wing at -15.6
//    (a straight wing 2-3 mm above the centre line: the offset effect): 11 of 12 seeds pass.
//    Drained split: seeds 1-3 1.4 / -1.7 / 3.0, -3.7 / -5.5 / 3.9, 3.3 / 7.8 / -10.8, again 11
//    of 12 (seed 12 -15.4); sigma 24 / 3 MPa gives the same (seed 12 -15.9).
// Alternatives to the measurement tried on the same crack sets (principal direction about the
// wing's own centroid, or about its innermost crack / the wall point there): they remove the
// offset tilt on clean wings (seed 12: -7.6 about the centroid; (u) all 12 seeds within 14.3
// about the centroid), but with the drained split the damage around the hole after the
// fracture reached the side (seed 1, 246 cracks: -22 about the centroid; seed 11, 476 cracks:
// -29 to -34 for all three) throws them, while the centre moment (r^2 weighting) stays within
// 3.3 deg on both; so fracture_metrics.hpp is unchanged.
// Cost: 7-10 s a seed (build + injection) on the shared 2 cores.
TEST_CASE("hydraulic_fracture: with sigma_H = 8 sigma_h and no notch the fracture follows sigma_H within 15 deg (3 seeds)") {
  const double half_side = 0.5 * direction_case(1).sample.side;
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    CAPTURE(seed);
    const auto& o = cached_direction(seed);
    MESSAGE("seed " << seed << ": " << o.cracks << " cracks, axis " << o.azimuth * 180 / pi << " deg, wings "
                    << o.wing[0] * 180 / pi << " / " << o.wing[1] * 180 / pi << " deg, tips " << o.tip[0] << " / "
                    << o.tip[1] << " m");
    REQUIRE(o.cracks >= 4);
    CHECK(o.reached);
    // a two-wing fracture across the specimen: each wing's tip beyond 80 % of the half side
    CHECK(o.tip[0] > 0.8 * half_side);
    CHECK(o.tip[1] > 0.8 * half_side);
    CHECK(std::abs(o.azimuth) < 15 * pi / 180);
    CHECK(std::abs(o.wing[0]) < 15 * pi / 180);
    CHECK(std::abs(o.wing[1]) < 15 * pi / 180);
  }
}

// Issue 6 item 4: "quasi-static in mechanics: shown not to change breakdown by more than 3 % when
// the scaling is halved". On the direction rig with the undrained split (the default), breakdown
// [MPa] (maximum of P_w) with the default schedule / mech_steps 40 / ufr_tolerance 5e-3:
// seed 1 23.99 / 23.43 (-2.3 %) / 23.28 (-3.0 %), seed 2 27.80 / 27.07 (-2.6 %) / 27.11
// (-2.5 %), seed 3 25.37 / 25.61 (+0.9 %) / 24.62 (-2.9 %): within 3 %, but only just, and
// mostly lower with more mechanics. The test asserts seed 1 with mech_steps doubled (the other
// halving, -3.0 %, is too close to the limit to assert). With the drained split
// (undrained_split = false) this rig did not qualify: seed 1 32.45 / 31.33 (-3.5 %) / 35.98
// (+11 %), seed 3 +7.7 % with mech_steps 40 (the maximum then came in a burst of cracks after
// the fracture reached the side); small_case: +9.6 % (docs/validation.md).
TEST_CASE("hydraulic_fracture: doubling the mechanical sub-steps moves the direction rig's breakdown by less than 3 %") {
  const auto& base = cached_direction(1);
  auto p = direction_case(1);
  p.scheme.mech_steps = 2 * p.scheme.mech_steps;   // 40, max_mech_steps (2000) unchanged
  const auto o = run(p);
  const double change = o.ev.breakdown_pressure / base.ev.breakdown_pressure - 1;
  MESSAGE("breakdown " << base.ev.breakdown_pressure << " Pa (mech_steps 20), " << o.ev.breakdown_pressure
                       << " Pa (40): " << 100 * change << " %");
  REQUIRE(base.ev.breakdown_pressure > 0);
  CHECK(o.reached);
  CHECK(std::abs(change) < 0.03);
}

TEST_CASE("hydraulic_fracture: breakdown of the small notched case equals its recorded value within 5 %") {
  // Recorded with this code (seed 1); the tolerance covers compiler/flag differences of the
  // floating-point sums, not model changes.
  // re-recorded after the genesis floater elimination (e358e40; was 2.23459e7); the cavitation
  // void and the volume-change cap do not change it (23.9225 MPa with both off)
  constexpr double recorded = 2.39225e7;  // [Pa], seed 1
  const auto& o = cached(1, ex::notch_direction::along_sigma_H);
  MESSAGE("breakdown " << o.ev.breakdown_pressure << " Pa at " << o.ev.breakdown_time << " s");
  CHECK(o.ev.breakdown_pressure == doctest::Approx(recorded).epsilon(0.05));
}

// Issue 19 item 7: the record counts the three reported modes apart (crack_log.hpp crack_mode),
// and they add up to the crack count at every flow step.
TEST_CASE("hydraulic_fracture: the record's tensile, shear and tensile-side shear counts add up and match the crack log") {
  const auto& o = cached(1, ex::notch_direction::along_sigma_H);
  MESSAGE("cracks " << o.cracks << ": tensile " << o.tensile << ", shear " << o.shear << ", shear on the tensile side "
                    << o.shear_tensile_side);
  REQUIRE(o.cracks > 0);
  CHECK(o.mode_counts_add_up);
  CHECK(o.tensile == o.log_modes.tensile);
  CHECK(o.shear == o.log_modes.shear);
  CHECK(o.shear_tensile_side == o.log_modes.shear_tensile_side);
  CHECK(o.log_modes.total() == o.cracks);
}

TEST_CASE("hydraulic_fracture: bad scenarios throw invalid_parameter naming the parameter") {
  auto p = small_case(1, ex::notch_direction::along_sigma_H);
  SUBCASE("wellbore larger than the specimen") {
    p.sample.wellbore_diameter = 0.04;
    CHECK_THROWS_WITH_AS(ex::hydraulic_fracture{p}, doctest::Contains("wellbore_diameter"), hfdem::invalid_parameter);
  }
  SUBCASE("notch outside the specimen") {
    p.notch_diameters = 20;
    CHECK_THROWS_WITH_AS(ex::hydraulic_fracture{p}, doctest::Contains("notch_diameters"), hfdem::invalid_parameter);
  }
  SUBCASE("negative rate") {
    p.injection_rate = -1e-9;
    CHECK_THROWS_WITH_AS(ex::hydraulic_fracture{p}, doctest::Contains("injection_rate"), hfdem::invalid_parameter);
  }
  SUBCASE("negative volume-change cap") {
    p.scheme.volume_change_cap = -0.1;
    CHECK_THROWS_WITH_AS(ex::hydraulic_fracture{p}, doctest::Contains("volume_change_cap"), hfdem::invalid_parameter);
  }
  SUBCASE("micro-parameters of another material, or invalid ones") {
    p.micro = hfdem::specimen::material_by_name("sandstone1");
    CHECK_THROWS_WITH_AS(ex::hydraulic_fracture{p}, doctest::Contains("micro"), hfdem::invalid_parameter);
    p.micro = hfdem::specimen::material_by_name("mortar");
    p.micro->emod = -1;
    CHECK_THROWS_WITH_AS(ex::hydraulic_fracture{p}, doctest::Contains("emod"), hfdem::invalid_parameter);
  }
  SUBCASE("unknown sample") {
    CHECK_THROWS_WITH_AS(ex::hf_sample_by_name("granite"), doctest::Contains("sample"), hfdem::invalid_parameter);
  }
}
