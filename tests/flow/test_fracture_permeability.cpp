// SPDX-License-Identifier: MIT
// Natural-fracture permeability (issue 20 item 3; flow/fracture_permeability.hpp): a fracture of
// set permeability k_f turned into pipe apertures by the documented rule is measured back by the
// permeameter on a bonded specimen holding one fracture along the flow.
#include <doctest/doctest.h>

#include <hfdem/lab/permeameter.hpp>
#include <hfdem/flow/aperture/constant_aperture.hpp>
#include <hfdem/flow/aperture/per_joint_set.hpp>
#include <hfdem/flow/fracture_permeability.hpp>
#include <hfdem/specimen/genesis.hpp>
#include <hfdem/specimen/joints.hpp>

#include <cmath>
#include <memory>

namespace lab = hfdem::lab;
namespace fl = hfdem::flow;
using hfdem::vec;
using hfdem::dim2;

namespace {
// The 4 cm mortar specimen both permeameter cases use (the coarse R3 resolution of a 10 cm
// sample, r_min 0.75 mm, seed 3) at 1 MPa; the fracture line lies slightly off the mid-line.
struct fracture_rig {
  std::unique_ptr<hfdem::simulation<hfdem::specimen::genesis_model>> sim =
      std::make_unique<hfdem::simulation<hfdem::specimen::genesis_model>>();
  const hfdem::specimen::material* mat = &hfdem::specimen::material_by_name("mortar");
  hfdem::specimen::vessel_box box{};
  double y_fracture = 0;

  fracture_rig() {
    const hfdem::specimen::genesis_params g{.width = 0.04, .height = 0.04, .r_min = 0.75e-3, .seed = 3};
    hfdem::specimen::genesis_report rep;
    const auto v = hfdem::specimen::generate(*sim, *mat, g, rep);
    hfdem::specimen::install_confinement(*sim, v, 1e6, 1e6, g);
    box = hfdem::specimen::box_of(*sim, v);
    y_fracture = 0.5 * (box.y0 + box.y1) + 0.137e-3;
  }
  // the horizontal fracture across the whole specimen, a joint on every contact it crosses
  auto install_fracture() {
    return hfdem::specimen::install_joint_segment(*sim, vec<dim2, double>(box.x0 - 1e-3, y_fracture),
                                                  vec<dim2, double>(box.x1 + 1e-3, y_fracture),
                                                  hfdem::specimen::notch_joint_params(*mat), 1e-9);
  }
};
}  // namespace

TEST_CASE("fracture permeability: w_h = sqrt(12 k) and the pipe aperture scales by the chain's cube root") {
  CHECK(fl::hydraulic_aperture(200 * lab::millidarcy) == doctest::Approx(std::sqrt(12 * 200 * 9.869233e-16)).epsilon(1e-15));
  CHECK(fl::hydraulic_aperture(200 * lab::millidarcy) == doctest::Approx(1.5390e-6).epsilon(1e-4));
  // w_h^3 / 12 = k w_h (transmissivity per unit depth, cubic law)
  const double k = 2 * lab::millidarcy, w = fl::hydraulic_aperture(k);
  CHECK(w * w * w / 12 == doctest::Approx(k * w).epsilon(1e-12));
  CHECK(fl::fracture_pipe_aperture(k, 0.08, 0.01) == doctest::Approx(2 * w).epsilon(1e-12));
  CHECK_THROWS_WITH_AS(fl::hydraulic_aperture(-1.0), doctest::Contains("fracture_permeability"), hfdem::invalid_parameter);
  CHECK_THROWS_WITH_AS(fl::fracture_pipe_aperture(k, 0.0, 1.0), doctest::Contains("chain_length"), hfdem::invalid_parameter);
  fl::per_joint_set<fl::constant_aperture>::params bad{.fracture_aperture = {1e-6, -1e-6}};
  CHECK_THROWS_WITH_AS(bad.validate(), doctest::Contains("fracture_aperture[1]"), hfdem::invalid_parameter);
}

TEST_CASE("fracture permeability: per_joint_set gives a fracture's pipes w_f (+ opening) and every other pipe the base law") {
  using law = fl::per_joint_set<fl::constant_aperture>;
  const law::params p{.base = {.aperture = 1e-7}, .fracture_aperture = {0.0, 2e-6}, .tension_multiplier = 0.5};
  fl::aperture_input<double> in{};
  CHECK(law::aperture(p, in) == 1e-7);  // matrix pipe
  in.joint = true;
  in.joint_set = 0;
  CHECK(law::aperture(p, in) == 1e-7);  // a set without w_f (a notch) keeps the base law
  in.joint_set = 1;
  in.gap = -1e-6;
  CHECK(law::aperture(p, in) == 2e-6);  // closed fracture pipe
  in.gap = 4e-6;
  CHECK(law::aperture(p, in) == doctest::Approx(2e-6 + 0.5 * 4e-6));  // opened: w_f + m_w g
  in.joint_set = 7;
  CHECK(law::aperture(p, in) == 1e-7);  // beyond the table
}

TEST_CASE("fracture permeability: the permeameter on a specimen with one fracture along the flow measures the set k_f within 10 %") {
  // The rig's specimen with its fracture along the flow, SPEC R5's three permeabilities.
  fracture_rig rig;
  auto& sim = rig.sim;
  const auto& box = rig.box;
  const auto jr = rig.install_fracture();
  REQUIRE(jr.contacts > 10);
  const double chain = fl::joint_chain_length(*sim, jr.set);
  const double mean_r = lab::mean_radius(*sim);
  const double length = (box.x1 - box.x0) - 2 * mean_r;  // between the reservoir lines (permeameter)
  CHECK(chain / length > 1.0);  // a zig-zag chain of contacts is longer than the straight line
  CHECK(chain / length < 2.5);
  for (double k_md : {0.02, 2.0, 200.0}) {
    CAPTURE(k_md);
    const double kf = k_md * lab::millidarcy, wh = fl::hydraulic_aperture(kf);
    fl::per_joint_set<fl::constant_aperture>::params lp{.base = {.aperture = 0.02 * wh}};
    lp.fracture_aperture.assign(sim->joint_sets.size(), 0.0);
    lp.fracture_aperture[jr.set] = fl::fracture_pipe_aperture(kf, chain, length);
    const auto r = lab::measure_fracture_permeability<fl::constant_aperture>(*sim, box.x0, box.x1, box.y0, box.y1, lp,
                                                                           jr.set, wh);
    CAPTURE(r.permeability_md);
    CHECK(r.without_fracture.permeability > 0);
    CHECK(r.with_fracture.permeability > 10 * r.without_fracture.permeability);  // the fracture carries the flow
    CHECK(std::abs(r.permeability / kf - 1) < 0.10);
  }
}

TEST_CASE("fracture permeability: a fracture on the matrix rule (permeability_md unset or matrix) conducts as the matrix") {
  // The R4 fillings' rule (docs/natural_fractures.md "Filling permeability"): no fracture aperture
  // for the set (w_f = 0 in per_joint_set), so its pipes keep the base law. The permeameter
  // measures the same specimen before the fracture is installed and with it along the flow.
  using law = fl::per_joint_set<fl::constant_aperture>;
  fracture_rig rig;
  auto& sim = rig.sim;
  const auto& box = rig.box;
  const double w0 = 0.57e-6;  // a matrix residual aperture (0.02 md, MODEL.md §8.9 estimate)
  law::params lp{.base = {.aperture = w0}};
  const auto before = lab::measure_permeability<law>(*sim, box.x0, box.x1, box.y0, box.y1, lp);
  const auto jr = rig.install_fracture();
  REQUIRE(jr.contacts > 10);
  lp.fracture_aperture.assign(sim->joint_sets.size(), 0.0);  // the matrix rule: no w_f for any set
  const auto with = lab::measure_permeability<law>(*sim, box.x0, box.x1, box.y0, box.y1, lp);
  CAPTURE(before.permeability_md);
  CAPTURE(with.permeability_md);
  CHECK(before.permeability > 0);
  CHECK(with.pipes == before.pipes);
  CHECK(with.permeability == doctest::Approx(before.permeability).epsilon(1e-9));
  // the same fracture given a pipe aperture of its own (4 w0) is measured above the matrix
  lp.fracture_aperture[jr.set] = 4 * w0;
  const auto o = lab::measure_fracture_permeability<fl::constant_aperture>(*sim, box.x0, box.x1, box.y0, box.y1, lp, jr.set,
                                                                         w0);
  CHECK(o.without_fracture.permeability == doctest::Approx(with.permeability).epsilon(1e-12));
  CHECK(o.with_fracture.permeability > 1.2 * o.without_fracture.permeability);
}
