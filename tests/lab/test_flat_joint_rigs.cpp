// SPDX-License-Identifier: MIT
// The lab rigs on a flat-joint specimen (specimen::flat_joint_model, docs/flat_joint.md): the
// genesis gives the parallel-bond model's packing (contacts are linear until bonded), every
// bond is a flat joint, and a half-size mortar with a finite joint tensile strength splits in
// tension in the Brazilian test and keeps a UCS/T far above the parallel bond's (recorded
// regression values with stated tolerances; docs/calibration.md "Flat-joint contact model").
#include <doctest/doctest.h>
#include "support/mortar_specimens.hpp"

#include <hfdem/lab/brazilian_test.hpp>
#include <hfdem/lab/uniaxial_test.hpp>
#include <hfdem/specimen/genesis.hpp>

#include <cstdint>

using namespace hfdem;
using namespace hfdem::lab;
using test::single_thread;
using test::specimen_of;

namespace {

/// The SPEC mortar row with the flat-joint probe's changes (fj_fric 0.5, fj_ten 8 MPa).
specimen::material probe_row() {
  specimen::material m = specimen::material_by_name("mortar");
  m.fric = 0.5;
  m.pb_ten = 8e6;
  return m;
}

struct fj_mortar {
  simulation<specimen::flat_joint_model> sim;
  specimen::rectangle_vessel vessel;
  specimen::genesis_params params;
  specimen::genesis_report report;
  fj_mortar() {
    const single_thread one;
    const auto m = probe_row();
    params = {.width = 0.5 * m.width, .height = 0.5 * m.height, .r_min = m.r_min, .ratio = m.ratio, .seed = 1};
    vessel = specimen::generate(sim, m, params, report);
  }
};

const fj_mortar& fj_specimen() {
  static fj_mortar s;
  return s;
}

// Recorded (Release, x86-64, 3e-7 per cycle, seed 1, half size). Bond failure is chaotic, so
// the strengths are checked to 10 %.
constexpr double recorded_fj_ucs = 51.09e6;        // [Pa]
constexpr double recorded_fj_brazilian = 2.759e6;  // [Pa]

}  // namespace

TEST_CASE("flat-joint specimen: the parallel-bond packing, every bond a flat joint of fj_nr elements") {
  const auto& f = fj_specimen();
  const auto& p = specimen_of(1);  // the same seed and size with parallel bonds
  REQUIRE(f.sim.particles.size() == p.sim.particles.size());
  double max_dx = 0;
  for (std::size_t i = 0; i < f.sim.particles.size(); ++i)
    max_dx = std::max(max_dx, (f.sim.particles.position[i] - p.sim.particles.position[i]).norm());
  CHECK(max_dx == 0.0);
  CHECK(f.report.bonds == p.report.bonds);
  CHECK(f.sim.bond_count() == p.sim.bond_count());
  std::size_t joints = 0;
  for (std::size_t c = 0; c < f.sim.contacts.size(); ++c) {
    const auto& s = f.sim.contacts.state[c];
    if (!specimen::flat_joint_model::contact_law::installed(s)) continue;
    ++joints;
    CHECK(int(s.elements) == 2);
    CHECK(specimen::flat_joint_model::contact_law::bonded_elements(s) == 2);
  }
  CHECK(joints == f.report.bonds);
}

TEST_CASE("flat-joint mortar: Brazilian splits in tension, UCS/T above the parallel bond's 6-9") {
  const single_thread one;
  const auto& f = fj_specimen();
  auto a = f.sim;
  const auto ucs = run_uniaxial(a, f.vessel, {.confinement = 0, .loading = {.strain_rate = 3e-7, .elastic_speedup = 2.0},
                                              .equilibrium = f.params});
  auto b = f.sim;
  const auto br = run_brazilian(b, f.vessel, {.loading = {.strain_rate = 3e-7}, .equilibrium = f.params});
  MESSAGE("flat-joint UCS " << ucs.peak_stress / 1e6 << " MPa, Brazilian " << br.tensile_strength / 1e6
                            << " MPa, UCS/T " << ucs.peak_stress / br.tensile_strength);
  REQUIRE(ucs.reason == stop_reason::post_peak_drop);
  REQUIRE(br.reason == stop_reason::post_peak_drop);
  const auto& last = br.history.samples.back();
  MESSAGE("Brazilian cracks: tension " << last.cracks_tension << ", shear " << last.cracks_shear);
  CHECK(last.cracks_tension > last.cracks_shear);  // the disc splits in tension
  CHECK(ucs.peak_stress == doctest::Approx(recorded_fj_ucs).epsilon(0.10));
  CHECK(br.tensile_strength == doctest::Approx(recorded_fj_brazilian).epsilon(0.10));
  CHECK(ucs.peak_stress / br.tensile_strength > 12);
}
