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
#include <vector>

using namespace hfdem;
using model = specimen::genesis_model;
using joint_params = contact::smooth_joint<dim2, double>::params;

namespace {

/// The example's default specimens (lap_shear with no options: seeds 1, 2, ...), built once per
/// process (the first `n` asked for) with the brown-glue file's joint; the joint set's
/// parameters are replaced per run.
struct prepared_specimens {
  lab::lap_shear_params p{};
  std::vector<simulation<model>> sims;
  std::vector<lab::lap_shear_specimen> specs;
  void ensure(std::size_t n) {
    const auto joint = examples::load_filling("brown_glue").joint;
    while (sims.size() < n) {
      auto pk = p;
      pk.seed = p.seed + sims.size();
      sims.emplace_back();
      specs.push_back(lab::build_lap_shear(sims.back(), pk, joint));
    }
  }
};
prepared_specimens& prepared(std::size_t n = 1) {
  static prepared_specimens ps;
  ps.ensure(n);
  return ps;
}

lab::lap_shear_result run_with(const joint_params& j, const lab::lap_shear_params* params = nullptr, std::size_t k = 0) {
  auto& ps = prepared(k + 1);
  simulation<model> sim = ps.sims[k];
  const auto normal = sim.joint_sets[ps.specs[k].joint_set].joint_normal;
  sim.joint_sets[ps.specs[k].joint_set] = j;
  sim.joint_sets[ps.specs[k].joint_set].joint_normal = normal;
  return lab::run_lap_shear(sim, ps.specs[k], params ? *params : ps.p);
}

void check_filling(const std::string& name) {
  CAPTURE(name);
  const auto f = examples::load_filling(name);
  const std::size_t n = f.per_seed.size();
  REQUIRE(f.seed == 1);
  auto& ps = prepared(n);
  double mean = 0;
  for (std::size_t k = 0; k < n; ++k) {
    CAPTURE(k);
    const auto r = run_with(f.joint, nullptr, k);
    mean += r.shear_strength / double(n);
    // The file records this run (same specimen, same joint): bit-identical is expected, 1e-9 allowed.
    CHECK(r.shear_strength == doctest::Approx(f.per_seed[k]).epsilon(1e-9));
    // tau = F_max / A recomputed from the record.
    double fmax = 0;
    for (const auto& s : r.history) fmax = std::max(fmax, s.force);
    CHECK(r.shear_strength == doctest::Approx(fmax / ps.specs[k].overlap_area).epsilon(1e-14));
    CHECK(r.peak_force == fmax);
    // The plates stay elastic; every joint bond breaks, in shear (the interface is sheared).
    CHECK(r.plate_breaks == 0);
    CHECK(r.joint_breaks_shear == ps.specs[k].joint_contacts);
    CHECK(r.reason == lab::lap_shear_stop::post_peak_drop);
    // Shear lag: the first joint to break sits in an outer quarter of the overlap.
    CHECK((r.first_break_along < 0.25 || r.first_break_along > 0.75));
    // Quasi-static before the peak: at half the peak load the force at the grips is the force
    // across the interface within 3 %.
    const auto half =
        std::find_if(r.history.begin(), r.history.end(), [&](const auto& s) { return s.force > 0.5 * fmax; });
    REQUIRE(half != r.history.end());
    CHECK(half->interface_force == doctest::Approx(half->force).epsilon(0.03));
  }
  // The acceptance of SPEC.md §5 / issue 20: the mean over the seeds within 5 % of tau_0.
  const double target = lab::filling_by_name(name).target;
  CHECK(std::abs(mean - target) <= 0.05 * target);
  CHECK(mean == doctest::Approx(f.shear_strength).epsilon(1e-9));
}

}  // namespace

TEST_CASE("lap shear: the fitted brown and black glue reproduce tau_0 within 5 % (mean of the seeds)") {
  check_filling("brown_glue");
  check_filling("black_glue");
}

TEST_CASE("lap shear: the fitted cement and white glue reproduce tau_0 within 5 % (mean of the seeds)") {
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
  auto& ps = prepared();
  auto j = examples::load_filling("cement").joint;
  const auto stiff = run_with(j);
  const double kj = j.sj_ks * ps.specs[0].joint_area;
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
