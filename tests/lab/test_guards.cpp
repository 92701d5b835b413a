// SPDX-License-Identifier: MIT
// Divergence guards of the laboratory-test twins (lab/guards.hpp): each guard just past and at
// its limit, the validation of the limits, the maxima a small calibration run (seed 1 half-size
// mortar, UCS, biaxial, direct tension, Brazilian) reaches against recorded values and the
// defaults, and a deliberately diverging test stopped with the guard named.
#include <doctest/doctest.h>
#include "support/mortar_specimens.hpp"

#include <hfdem/lab/brazilian_test.hpp>
#include <hfdem/lab/direct_tension.hpp>
#include <hfdem/lab/guards.hpp>
#include <hfdem/lab/uniaxial_test.hpp>

#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

using namespace hfdem;
using namespace hfdem::lab;
using test::single_thread;
using test::specimen_of;

namespace {

/// The message of the simulation_error check_guards throws for `s`, "" when none.
std::string tripped(const guard_limits& lim, const guard_state& s) {
  try {
    check_guards(lim, s);
  } catch (const simulation_error& e) {
    return e.what();
  }
  return "";
}

bool has(const std::string& m, const char* part) { return m.find(part) != std::string::npos; }

/// A normal state: every guard far from its limit.
guard_state normal() {
  return {.test = "biaxial", .cycle = 40, .axial_stress = 3e7, .axial_strain = 1e-3, .lateral_stress = 5.1e6,
          .force = 1e4, .force_ratio = 0.01, .intact_before = 1000, .broken = 3, .servo_target = 5e6};
}

}  // namespace

TEST_CASE("lab guards: each guard trips just past its limit, not at it, and names itself") {
  const guard_limits lim;
  CHECK(tripped(lim, normal()).empty());
  auto s = normal();
  s.force_ratio = 10;
  CHECK(tripped(lim, s).empty());
  s.force_ratio = 10.001;
  const auto fr = tripped(lim, s);
  CHECK(has(fr, "'force ratio'"));
  CHECK(has(fr, "biaxial test at loading cycle 40"));
  CHECK(has(fr, "divergence.force_ratio_limit 10"));
  s = normal();
  s.broken = 200;  // 0.2 x 1000
  CHECK(tripped(lim, s).empty());
  s.broken = 201;
  CHECK(has(tripped(lim, s), "'bond breakage'"));
  CHECK(has(tripped(lim, s), "201 of the 1000 bonds"));
  s = normal();
  s.lateral_stress = 4 * 5e6;  // off by exactly 3 sigma_3
  CHECK(tripped(lim, s).empty());
  s.lateral_stress = 4.001 * 5e6;
  CHECK(has(tripped(lim, s), "'wall stress'"));
  s.servo_target = 0;  // no servo walls (UCS): not checked
  CHECK(tripped(lim, s).empty());
  s = normal();
  s.axial_stress = std::nan("");
  CHECK(has(tripped(lim, s), "'record'"));
  s = normal();
  s.force_ratio = std::nan("");
  CHECK(has(tripped(lim, s), "'force ratio'"));
  guard_limits off;
  off.enabled = false;
  CHECK(tripped(off, s).empty());
}

TEST_CASE("lab guards: limits are validated by name, as part of stop_params") {
  stop_params p;
  CHECK_NOTHROW(p.validate());
  p.divergence.force_ratio_limit = 0;
  CHECK_THROWS_WITH_AS(p.validate(), doctest::Contains("divergence.force_ratio_limit"), invalid_parameter);
  p = {};
  p.divergence.bond_break_fraction = 1.5;
  CHECK_THROWS_WITH_AS(p.validate(), doctest::Contains("divergence.bond_break_fraction"), invalid_parameter);
  p = {};
  p.divergence.wall_stress_factor = std::numeric_limits<double>::infinity();
  CHECK_THROWS_WITH_AS(p.validate(), doctest::Contains("divergence.wall_stress_factor"), invalid_parameter);
}

// Margins of a small calibration run: seed 1 half-size mortar (about 1 470 discs), every test
// of the suite at 3e-7 strain per cycle (the biaxial at sigma_3 = 5 MPa). Each maximum must stay
// below its default limit and equal the value recorded (Release, x86-64) within a stated band
// (bond breakage is chaotic, docs/failure.md "Divergence guards of the laboratory tests").
TEST_CASE("lab guards: a small calibration run stays clear of every default limit, margins as recorded") {
  const auto& s = specimen_of(1);
  const single_thread one;
  const guard_limits lim;
  struct row {
    const char* test;
    guard_margins m;
    double force_ratio, bond_breakage, wall_stress;
  };
  std::vector<row> rows;
  {
    auto sim = s.sim;
    const auto r = run_uniaxial(sim, s.vessel, {.confinement = 0, .loading = {.strain_rate = 3e-7, .elastic_speedup = 2.0},
                                                .equilibrium = s.params});
    rows.push_back({"UCS", r.divergence, 0.0961, 0.0019, 0});
  }
  {
    auto sim = s.sim;
    const auto r = run_uniaxial(sim, s.vessel, {.confinement = 5e6, .loading = {.strain_rate = 3e-7, .elastic_speedup = 2.0},
                                                .stop = {.post_peak_fraction = 0.9, .post_peak_strain = 0.25},
                                                .equilibrium = s.params});
    rows.push_back({"biaxial", r.divergence, 0.0129, 0.0033, 0.136});
  }
  {
    auto sim = s.sim;
    const auto r = run_direct_tension(sim, s.vessel, {.loading = {.strain_rate = 3e-7}, .equilibrium = s.params});
    rows.push_back({"direct tension", r.divergence, 0.1019, 0.0011, 0});
  }
  {
    auto sim = s.sim;
    const auto r = run_brazilian(sim, s.vessel, {.loading = {.strain_rate = 3e-7}, .equilibrium = s.params});
    rows.push_back({"Brazilian", r.divergence, 0.0995, 0.0039, 0});
  }
  for (const auto& r : rows) {
    std::printf("%s: force ratio %.4g, bond breakage %.4g (%zu bonds), wall stress %.4g\n", r.test, r.m.force_ratio,
                r.m.bond_breakage, r.m.most_broken, r.m.wall_stress);
    CHECK(r.m.force_ratio < lim.force_ratio_limit);
    CHECK(r.m.bond_breakage < lim.bond_break_fraction);
    CHECK(r.m.wall_stress < lim.wall_stress_factor);
    // recorded maxima (bonds: 3-6 of the about 2 800 in one recording interval), bands: force ratio 30 %, bond breakage
    // +-0.004 (about 11 bonds), wall stress +-0.05 sigma_3
    CHECK(r.m.force_ratio == doctest::Approx(r.force_ratio).epsilon(0.3));
    CHECK(std::abs(r.m.bond_breakage - r.bond_breakage) <= 0.004);
    CHECK(std::abs(r.m.wall_stress - r.wall_stress) <= 0.05);
  }
}

TEST_CASE("lab guards: a biaxial test loaded faster than its lateral servos can follow stops at the wall-stress guard") {
  const auto& s = specimen_of(1, 0.25);
  const single_thread one;
  // lateral_travel: the default servo speed cap, 2e-3 R_min per cycle; the platens close by 1e-3 per
  // cycle (the largest rate loading_params allows): the specimen widens faster than the walls may
  // move and the lateral stress climbs far above sigma_3 (recorded: 28 MPa at cycle 190).
  {
    const double travel = 2e-3;
    auto sim = s.sim;
    std::string msg;
    try {
      (void)run_uniaxial(sim, s.vessel, {.confinement = 5e6, .loading = {.strain_rate = 1e-3}, .lateral_travel = travel,
                                         .equilibrium = s.params});
    } catch (const simulation_error& e) {
      msg = e.what();
    }
    MESSAGE(msg);
    CHECK(has(msg, "divergence guard 'wall stress'"));
    CHECK(has(msg, "biaxial test at loading cycle"));
  }
}
