// SPDX-License-Identifier: MIT
// The lap-shear twin (lab/lap_shear.hpp, docs/lap_shear.md): the fitted fillings reproduce
// their tau_0, tau is F_max / A of the record, the plates stay elastic, tau is linear in the
// strengths, the elastic stiffness follows the series of plates and joints, bad input is named.
#include <doctest/doctest.h>

#include "../../examples/common/filling_file.hpp"
#include "support/invalid_input.hpp"

#include <hfdem/lab/lap_shear.hpp>
#include <hfdem/lab/lap_shear_fit.hpp>

#include <algorithm>
#include <cmath>

using namespace hfdem;
using model = specimen::genesis_model;
using joint_params = contact::smooth_joint<dim2, double>::params;

namespace {

/// The example's default specimen (lap_shear with no options), built once per process with the
/// brown-glue file's joint; the joint set's parameters are replaced per run.
struct prepared_specimen {
  lab::lap_shear_params p{};
  simulation<model> sim;
  lab::lap_shear_specimen s;
  prepared_specimen() { s = lab::build_lap_shear(sim, p, examples::load_filling("brown_glue").joint); }
};
const prepared_specimen& prepared() {
  static const prepared_specimen ps;
  return ps;
}

lab::lap_shear_result run_with(const joint_params& j, const lab::lap_shear_params* params = nullptr) {
  const auto& ps = prepared();
  simulation<model> sim = ps.sim;
  const auto normal = sim.joint_sets[ps.s.joint_set].joint_normal;
  sim.joint_sets[ps.s.joint_set] = j;
  sim.joint_sets[ps.s.joint_set].joint_normal = normal;
  return lab::run_lap_shear(sim, ps.s, params ? *params : ps.p);
}

void check_filling(const std::string& name) {
  CAPTURE(name);
  const auto f = examples::load_filling(name);
  const auto r = run_with(f.joint);
  const double target = lab::filling_by_name(name).target;
  // The acceptance of SPEC.md §5 / issue 20: within 5 % of tau_0.
  CHECK(std::abs(r.shear_strength - target) <= 0.05 * target);
  // The file records this run (same specimen, same joint): bit-identical is expected, 1e-9 allowed.
  CHECK(r.shear_strength == doctest::Approx(f.shear_strength).epsilon(1e-9));
  // tau = F_max / A recomputed from the record.
  double fmax = 0;
  for (const auto& s : r.history) fmax = std::max(fmax, s.force);
  CHECK(r.shear_strength == doctest::Approx(fmax / prepared().s.overlap_area).epsilon(1e-14));
  CHECK(r.peak_force == fmax);
  // The plates stay elastic; every joint bond breaks, in shear (the interface is sheared).
  CHECK(r.plate_breaks == 0);
  CHECK(r.joint_breaks_shear + r.joint_breaks_tension == prepared().s.joint_contacts);
  CHECK(r.reason == lab::lap_shear_stop::post_peak_drop);
  // Quasi-static before the peak: at half the peak load the force at the grips is the force
  // across the interface within 3 %.
  const auto half = std::find_if(r.history.begin(), r.history.end(), [&](const auto& s) { return s.force > 0.5 * fmax; });
  REQUIRE(half != r.history.end());
  CHECK(half->interface_force == doctest::Approx(half->force).epsilon(0.03));
}

}  // namespace

TEST_CASE("lap shear: the fitted brown and black glue reproduce tau_0 within 5 %") {
  check_filling("brown_glue");
  check_filling("black_glue");
}

TEST_CASE("lap shear: the fitted cement and white glue reproduce tau_0 within 5 %") {
  check_filling("cement");
  check_filling("white_glue");
}

TEST_CASE("lap shear: tau is linear in the joint strengths (rate scaled by u_ref = sj_coh / sj_ks)") {
  auto j = examples::load_filling("black_glue").joint;
  const auto a = run_with(j);
  j.sj_coh *= 3;
  j.sj_ten *= 3;
  const auto b = run_with(j);
  // Every force scales with the strengths; only the normal forces carried over at the
  // installation do not (lab/lap_shear.hpp): 0.5 % allowed.
  CHECK(b.shear_strength / a.shear_strength == doctest::Approx(3.0).epsilon(0.005));
  // The elastic response does not depend on the strengths.
  CHECK(b.stiffness == doctest::Approx(a.stiffness).epsilon(0.01));
  CHECK(b.u_ref == doctest::Approx(3 * a.u_ref).epsilon(1e-12));
}

TEST_CASE("lap shear: the elastic stiffness is the joints' in series with the plates") {
  // Series: 1 / K = 1 / K_plates + 1 / K_j, K_j = sj_ks sum A^j (every joint sheared alike by
  // rigid plates). So K < K_j, and K -> K_j as the joints soften against the plates: with the
  // joints 20 x softer (loaded 4 x slower: the plates' mass on the softer joints is a slower
  // mode) the plates' share of the compliance drops from more than half to about a tenth.
  const auto& ps = prepared();
  auto j = examples::load_filling("cement").joint;
  const auto stiff = run_with(j);
  const double kj = j.sj_ks * ps.s.joint_area;
  REQUIRE(std::isfinite(stiff.stiffness));
  CHECK(stiff.stiffness < 0.6 * kj);
  j.sj_kn /= 20;
  j.sj_ks /= 20;
  auto slow = ps.p;
  slow.rate /= 4;
  const auto soft = run_with(j, &slow);
  REQUIRE(std::isfinite(soft.stiffness));
  CHECK(soft.stiffness < kj / 20);
  CHECK(soft.stiffness > 0.85 * kj / 20);
}

TEST_CASE("lap shear: bad lap-shear parameters are named") {
  using test::rejects;
  const lab::lap_shear_params ok{};
  CHECK_NOTHROW(ok.validate());
  rejects(ok, [](auto& p) { p.overlap_length = -1e-3; }, "overlap_length", "-0.001");
  rejects(ok, [](auto& p) { p.plate_length = 15e-3; }, "plate_length", "0.015");
  rejects(ok, [](auto& p) { p.plate_thickness = 1e-3; }, "plate_thickness", "0.001");
  rejects(ok, [](auto& p) { p.grip_length = 0; }, "grip_length", "0");
  rejects(ok, [](auto& p) { p.rate = 0; }, "rate", "0");
  rejects(ok, [](auto& p) { p.rate = 0.5; }, "rate", "0.5");
  rejects(ok, [](auto& p) { p.plate_emod = test::nan_v; }, "plate_emod", "nan");
  rejects(ok, [](auto& p) { p.post_peak_fraction = 1; }, "post_peak_fraction", "1");
  rejects(ok, [](auto& p) { p.record_interval = 0; }, "record_interval", "0");
  const lab::lap_shear_fit_params fit{.target = 1e6};
  CHECK_NOTHROW(fit.validate());
  rejects(fit, [](auto& f) { f.target = 0; }, "target", "0");
  rejects(fit, [](auto& f) { f.ten_ratio = -1; }, "ten_ratio", "-1");
  rejects(fit, [](auto& f) { f.tolerance = 0; }, "tolerance", "0");
  rejects(fit, [](auto& f) { f.bracket_factor = 1; }, "bracket_factor", "1");
  rejects(fit, [](auto& f) { f.max_evaluations = 1; }, "max_evaluations", "1");
  // A joint without cohesion has no u_ref: the test refuses it by name.
  joint_params j{};
  j.sj_kn = j.sj_ks = 1e13;
  j.sj_bonded = true;
  test::throws_named([&] {
    simulation<model> sim;
    (void)lab::lap_shear_test(sim, ok, j);
  }, "sj_coh", "0");
  // Unknown filling names list the valid ones.
  const std::string m = test::message_of([] { (void)lab::filling_by_name("epoxy"); });
  CHECK(m.find("epoxy") != std::string::npos);
  CHECK(m.find("white_glue") != std::string::npos);
}
