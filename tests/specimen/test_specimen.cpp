// SPDX-License-Identifier: MIT
// Specimen generation (MODEL.md §6): materials table, radii, genesis, wellbore, notch, bad input.
#include <doctest/doctest.h>
#include "support/invalid_input.hpp"

#include <hfdem/specimen/genesis.hpp>
#include <hfdem/specimen/joints.hpp>
#include <hfdem/specimen/materials.hpp>
#include <hfdem/specimen/radii.hpp>
#include <hfdem/specimen/wellbore.hpp>

#include <cmath>
#include <memory>
#include <string>
#include <utility>

using namespace hfdem;
using namespace hfdem::specimen;

namespace {

using test::message_of;

/// One small specimen (10 mm x 20 mm, R_min 0.3 mm, about 330 discs), generated once.
struct small_specimen {
  simulation<genesis_model> sim;
  genesis_report report;
  rectangle_vessel vessel;
  genesis_params params;
  explicit small_specimen(std::uint64_t seed = 7) {
    params = {.width = 10e-3, .height = 20e-3, .seed = seed};
    vessel = generate(sim, material_by_name("mortar"), params, report);
  }
};

small_specimen& shared_specimen() {
  static small_specimen s;
  return s;
}

}  // namespace

TEST_CASE("materials: SPEC §2 table values and lookup") {
  const auto& m = material_by_name("mortar");
  CHECK(m.density == 2650);
  CHECK(m.emod == doctest::Approx(18e9));
  CHECK(m.kratio == doctest::Approx(0.9));
  CHECK(m.pb_ten == doctest::Approx(1000e6));
  CHECK(m.pb_coh == doctest::Approx(60e6));
  CHECK(m.pb_fa == 66);
  CHECK(m.height == doctest::Approx(95.25e-3));
  CHECK(m.width == doctest::Approx(38.1e-3));
  const auto& rs = material_by_name("rich_shale");
  CHECK(rs.kratio == 1.5);
  CHECK(rs.kratio_assumed);
  CHECK(rs.pb_kratio == 2);
  CHECK(rs.height == doctest::Approx(60e-3));
  CHECK(rs.width == doctest::Approx(30e-3));
  CHECK(std::isnan(material_by_name("sandstone1").targets.tensile_strength.value));
  CHECK(material_by_name("lean_shale").targets.ucs.value == doctest::Approx(125e6));
  const auto p = contact_params(material_by_name("sandstone2"));
  CHECK(p.contact.emod == doctest::Approx(5.5e9));
  CHECK(p.bond.pb_ten == doctest::Approx(800e6));
  CHECK(p.bond.pb_rmul == 1);
  const std::string msg = message_of([] { (void)material_by_name("granite"); });
  CHECK(msg.find("material") != std::string::npos);
  CHECK(msg.find("granite") != std::string::npos);
  CHECK(msg.find("sandstone2") != std::string::npos);
}

TEST_CASE("radii: uniform in (R_min, ratio R_min), mean within 2 %, exact area fill") {
  rng g(3);
  const radius_params p{.r_min = 0.3e-3, .ratio = 1.66};
  const auto r = draw_radii(g, p, 20000);
  double sum = 0;
  for (double x : r) {
    REQUIRE(x >= p.r_min);
    REQUIRE(x <= p.r_max());
    sum += x;
  }
  CHECK(std::abs(sum / r.size() - p.mean()) / p.mean() < 0.02);
  const double area = 1e-4;
  const auto ra = draw_radii_for_area(g, p, area);
  double a = 0;
  for (double x : ra) {
    CHECK(x >= p.r_min);
    CHECK(x <= p.r_max() * (1 + 1e-12));
    a += hfdem::pi * x * x;
  }
  CHECK(a == doctest::Approx(area).epsilon(1e-9));
}

TEST_CASE("porosity_interior: exact disc-rectangle areas") {
  using hfdem::specimen::detail::disc_rectangle_area;
  const double r = 1e-3, a = hfdem::pi * r * r;
  CHECK(disc_rectangle_area(0, 0, r, -1, 1, -1, 1) == doctest::Approx(a).epsilon(1e-12));           // inside
  CHECK(disc_rectangle_area(0, 0, r, 0, 1, -1, 1) == doctest::Approx(a / 2).epsilon(1e-12));        // half
  CHECK(disc_rectangle_area(0, 0, r, 0, 1, 0, 1) == doctest::Approx(a / 4).epsilon(1e-12));         // quadrant
  CHECK(disc_rectangle_area(0, 0, r, 2 * r, 1, -1, 1) == 0);                                       // outside
  // Segment beyond a chord at distance d: r^2 acos(d/r) - d sqrt(r^2 - d^2).
  const double d = 0.3 * r, seg = r * r * std::acos(d / r) - d * std::sqrt(r * r - d * d);
  CHECK(disc_rectangle_area(0, 0, r, d, 1, -1, 1) == doctest::Approx(seg).epsilon(1e-12));
  CHECK(disc_rectangle_area(0, 0, r, -1, -d, -1, 1) == doctest::Approx(seg).epsilon(1e-12));
  CHECK(disc_rectangle_area(0, 0, r, -1, 1, d, 1) == doctest::Approx(seg).epsilon(1e-12));
  // A strip |x| < d: the disc less two segments; and a corner square cut of a shifted disc.
  CHECK(disc_rectangle_area(0, 0, r, -d, d, -1, 1) == doctest::Approx(a - 2 * seg).epsilon(1e-12));
  CHECK(disc_rectangle_area(5e-3, 7e-3, r, 5e-3 + d, 1, 7e-3 + d, 1) ==
        doctest::Approx(disc_rectangle_area(0, 0, r, d, 1, d, 1)).epsilon(1e-9));
  // Inclusion-exclusion over the four quadrants of a cross through an off-centre point.
  double sum = 0;
  for (auto [x0, x1] : {std::pair{-1.0, 0.4 * r}, std::pair{0.4 * r, 1.0}})
    for (auto [y0, y1] : {std::pair{-1.0, -0.7 * r}, std::pair{-0.7 * r, 1.0}}) sum += disc_rectangle_area(0, 0, r, x0, x1, y0, y1);
  CHECK(sum == doctest::Approx(a).epsilon(1e-12));

  // On a vessel: inset 0 is porosity(); a region holding 1.5 of 3 discs by hand.
  simulation<genesis_model> sim;
  const auto v = add_vessel(sim, {.width = 10e-3, .height = 10e-3});
  sim.particles.add({5e-3, 5e-3}, 1e-3, 2650);  // inside the region
  sim.particles.add({2e-3, 5e-3}, 1e-3, 2650);  // centre on the region's edge x = 2 mm: half in
  sim.particles.add({0.9e-3, 0.9e-3}, 0.5e-3, 2650);  // fully in the boundary layer
  CHECK(porosity_interior(sim, v, 0) == doctest::Approx(porosity(sim, v)).epsilon(1e-12));
  CHECK(porosity_interior(sim, v, 2e-3) == doctest::Approx(1 - 1.5 * a / (6e-3 * 6e-3)).epsilon(1e-12));
  CHECK(message_of([&] { (void)porosity_interior(sim, v, 5e-3); }).find("'inset'") != std::string::npos);
}

TEST_CASE("genesis: floater seating puts a caged disc on the inscribed circle of its neighbours") {
  // Three discs of radius R at the corners of an equilateral triangle of side L: the circle
  // touching all three is at the centroid with radius L / sqrt(3) - R.
  const genesis_params p{.width = 20e-3, .height = 20e-3, .r_min = 0.3e-3, .ratio = 1.66};
  const double R = 0.45e-3, L = 1.4e-3, cx = 10e-3, cy = 10e-3, rho = L / std::sqrt(3.0) - R;
  REQUIRE(rho > 0.3e-3);
  REQUIRE(rho < p.ratio * p.r_min);
  auto make = [&](double x, double y, double r) {
    auto s = std::make_unique<simulation<genesis_model>>();
    auto v = add_vessel(*s, {.width = p.width, .height = p.height});
    for (int k = 0; k < 3; ++k) {
      const double t = hfdem::pi / 2 + 2 * hfdem::pi * k / 3;
      s->particles.add({cx + L / std::sqrt(3.0) * std::cos(t), cy + L / std::sqrt(3.0) * std::sin(t)}, R, 2650);
    }
    s->particles.add({x, y}, r, 2650);
    return std::pair{std::move(s), v};
  };
  {
    auto [s, v] = make(cx + 0.05e-3, cy - 0.04e-3, 0.3e-3);
    const double ov = 1e-10;
    const auto pass = enlarge_floaters(*s, v, p, {3}, ov);
    CHECK(pass.moved == 1);
    CHECK(s->particles.position[3].x() == doctest::Approx(cx).epsilon(1e-9));
    CHECK(s->particles.position[3].y() == doctest::Approx(cy).epsilon(1e-9));
    CHECK(s->particles.radius[3] == doctest::Approx(rho + ov).epsilon(1e-9));
    const auto n = near_contacts(*s, v, 0.5 * ov);  // each seat contact overlaps by ov
    CHECK(n[3] == 3);
  }
  {
    // A disc already larger than the seat is never shrunk; a seat larger than R_max is not used.
    auto [s, v] = make(cx, cy, rho * 1.01);
    CHECK(enlarge_floaters(*s, v, p, {3}, 0).moved == 0);
    genesis_params small = p;
    small.ratio = 1.1;  // R_max = 0.33 mm < rho
    auto [s2, v2] = make(cx, cy, 0.3e-3);
    const auto pass = enlarge_floaters(*s2, v2, small, {3}, 0);
    CHECK(pass.moved == 0);
    CHECK(pass.too_big == 1);
  }
  {
    // In a corner: tangent to two walls and one disc of radius R at (x0 + a, y0 + a).
    simulation<genesis_model> s;
    const auto v = add_vessel(s, {.width = p.width, .height = p.height});
    const double a = 1.1e-3;
    s.particles.add({a, a}, R, 2650);
    s.particles.add({0.35e-3, 0.35e-3}, 0.3e-3, 2650);
    REQUIRE(enlarge_floaters(s, v, p, {1}, 0).moved == 1);
    // Centre (c, c), radius c: sqrt(2) (a - c) = R + c.
    const double c = (std::sqrt(2.0) * a - R) / (std::sqrt(2.0) + 1);
    CHECK(s.particles.position[1].x() == doctest::Approx(c).epsilon(1e-9));
    CHECK(s.particles.position[1].y() == doctest::Approx(c).epsilon(1e-9));
    CHECK(s.particles.radius[1] == doctest::Approx(c).epsilon(1e-9));
  }
}

TEST_CASE("genesis: porosity, radii, wall stresses, bonds and floaters of a small specimen") {
  auto& s = shared_specimen();
  const auto& p = s.params;
  const double rmax = p.ratio * p.r_min;
  // The expansion takes the fixed vessel exactly to n_t + loose_margin (MODEL.md §6 step 1).
  CHECK(s.report.porosity_expanded == doctest::Approx(p.porosity + p.loose_margin).epsilon(1e-9));
  // Target porosity: the interior porosity (2 R_max in from the walls, PFC practice) is within
  // 0.005 of n_t, recomputed here from the final discs.
  const double n_in = porosity_interior(s.sim, s.vessel, 2 * rmax);
  CHECK(n_in == doctest::Approx(s.report.porosity_interior).epsilon(1e-12));
  CHECK(std::abs(n_in - p.porosity) <= 0.005);
  // The whole vessel includes the loose first layer at the walls: measured 0.176-0.188 for
  // 10 mm x 20 mm (0.164 for the 38.1 mm x 95.25 mm mortar specimen).
  const double n = porosity(s.sim, s.vessel);
  CHECK(n > n_in);
  CHECK(n < 0.20);
  // Independent porosity: disc areas over the box from the wall positions.
  const auto b = box_of(s.sim, s.vessel);
  double solid = 0, rmin = 1, rmx = 0, rsum = 0;
  for (double r : s.sim.particles.radius) {
    solid += hfdem::pi * r * r;
    rmin = std::min(rmin, r);
    rmx = std::max(rmx, r);
    rsum += r;
  }
  CHECK(n == doctest::Approx(1 - solid / ((b.x1 - b.x0) * (b.y1 - b.y0))));
  CHECK(rmin >= p.r_min * (1 - 1e-9));
  CHECK(rmx <= rmax * (1 + 1e-9));  // seated floaters stay within the radius range
  const double mean = 0.5 * (1 + p.ratio) * p.r_min;
  CHECK(std::abs(rsum / s.sim.particles.size() - mean) / mean < 0.03);  // ~330 draws: 3 sigma ~ 3 %
  CHECK(s.report.lost == 0);
  CHECK(s.report.bonds == s.sim.bond_count());
  CHECK(s.report.bonds > s.sim.particles.size());  // a connected bonded assembly: > 1 bond per disc
  // Floaters (MODEL.md §6 step 3): before the seating about 5 % of the discs have < 3 contacts
  // within the bond gap (walls included); after it fewer than 1 %, every disc counted (none removed).
  const auto nc = near_contacts(s.sim, s.vessel, p.bond_gap * p.r_min);
  std::size_t floaters = 0;
  for (int c : nc) floaters += c < p.floater_contacts;
  CHECK(floaters == s.report.floaters);
  CHECK(double(s.report.floaters_initial) / s.sim.particles.size() > 0.03);
  CHECK(double(floaters) / s.sim.particles.size() < 0.01);
  CHECK(s.report.particles == s.sim.particles.size());
  // The walls after the floater stage: each within the sigma_0 stage tolerance (5 %, 1 % slack
  // for the unconverged remainder), their mean within 2 %.
  const auto st = wall_stresses(s.sim, s.vessel);
  double sum = 0;
  for (double x : st) {
    CHECK(std::abs(x - p.sigma0) <= 0.06 * p.sigma0);
    sum += x;
  }
  CHECK(std::abs(sum / 4 - p.sigma0) <= 0.02 * p.sigma0);
}

TEST_CASE("genesis: a packing outside the porosity tolerance is drawn again") {
  // Seed 2 in 10 mm x 20 mm: the first packing jams at interior porosity 0.166 (> n_t + 0.005).
  auto run = [](int attempts) {
    simulation<genesis_model> sim;
    genesis_params p{.width = 10e-3, .height = 20e-3, .porosity_attempts = attempts, .seed = 2};
    genesis_report rep;
    const auto v = generate(sim, material_by_name("mortar"), p, rep);
    return std::pair{rep, porosity_interior(sim, v, 2 * p.ratio * p.r_min)};
  };
  const auto [one, n1] = run(1);
  CHECK(one.attempts == 1);
  CHECK(std::abs(n1 - 0.16) > 0.005);
  const auto [more, n2] = run(4);
  CHECK(more.attempts == 2);
  CHECK(std::abs(n2 - 0.16) <= 0.005);
  CHECK(more.cycles > one.cycles);  // both packings' cycles are counted
}

TEST_CASE("genesis: confinement reaches 1 MPa on every wall within 1 %") {
  auto& s = shared_specimen();
  const auto r = install_confinement(s.sim, s.vessel, 1e6, 1e6, s.params);
  CHECK(r.converged);
  const auto st = wall_stresses(s.sim, s.vessel);
  for (double x : st) CHECK(std::abs(x - 1e6) <= 0.01 * 1e6);
  CHECK(s.sim.cracks.events.empty());  // 1 MPa is far below the bond strengths
}

TEST_CASE("genesis: same seed gives the identical specimen, another seed a different one") {
  small_specimen a(11), b(11), c(12);
  REQUIRE(a.sim.particles.size() == b.sim.particles.size());
  bool same = true;
  for (std::size_t i = 0; i < a.sim.particles.size(); ++i)
    same = same && a.sim.particles.position[i] == b.sim.particles.position[i] &&
           a.sim.particles.radius[i] == b.sim.particles.radius[i];
  CHECK(same);
  CHECK(a.report.bonds == b.report.bonds);
  bool differ = a.sim.particles.size() != c.sim.particles.size();
  for (std::size_t i = 0; !differ && i < a.sim.particles.size(); ++i)
    differ = a.sim.particles.position[i] != c.sim.particles.position[i];
  CHECK(differ);
}

TEST_CASE("wellbore: removes exactly the discs whose centre is inside the circle") {
  small_specimen s(5);
  const wellbore_params w{.x = 5e-3, .y = 10e-3, .radius = 2e-3, .min_contacts = 0};
  std::size_t inside = 0;
  for (std::size_t i = 0; i < s.sim.particles.size(); ++i) {
    const auto& x = s.sim.particles.position[i];
    inside += (x - vec<dim2, double>(w.x, w.y)).norm() < w.radius;
  }
  const std::size_t n0 = s.sim.particles.size();
  const auto rep = carve_wellbore(s.sim, w);
  CHECK(inside > 0);
  CHECK(rep.removed_inside == inside);
  CHECK(s.sim.particles.size() == n0 - inside);
  for (std::size_t i = 0; i < s.sim.particles.size(); ++i)
    CHECK((s.sim.particles.position[i] - vec<dim2, double>(w.x, w.y)).norm() >= w.radius);
  // Then the loose rim discs (< 2 contacts) go, and none is left at the rim.
  const auto rep2 = carve_wellbore(s.sim, {.x = w.x, .y = w.y, .radius = w.radius, .min_contacts = 2});
  CHECK(rep2.removed_inside == 0);
  const auto n = contact_counts(s.sim);
  for (std::size_t i = 0; i < s.sim.particles.size(); ++i) {
    const auto& x = s.sim.particles.position[i];
    if ((x - vec<dim2, double>(w.x, w.y)).norm() - s.sim.particles.radius[i] < w.radius + 4 * 0.498e-3)
      CHECK(n[i] >= 2);
  }
}

TEST_CASE("notch: joints exactly on the contacts whose centre line crosses the segment") {
  small_specimen s(5);
  carve_wellbore(s.sim, {.x = 5e-3, .y = 10e-3, .radius = 1.5e-3});
  // Count independently: bonded contacts whose centre segment crosses the notch line.
  const notch_params np{.x = 5e-3, .y = 10e-3, .wellbore_radius = 1.5e-3, .length = 1.5e-3, .angle = 0};
  const double xa = np.x - 3e-3, xb = np.x + 3e-3, y = np.y;
  std::size_t expected = 0;
  s.sim.update_contacts(true);
  for (std::size_t c = 0; c < s.sim.contacts.size(); ++c) {
    const auto [i, j] = s.sim.contacts.pair[c];
    if (s.sim.pair_kinematics(i, j, 0).gap() > 0) continue;
    const auto& p = s.sim.particles.position[i];
    const auto& q = s.sim.particles.position[j];
    if ((p.y() - y) * (q.y() - y) >= 0) continue;
    const double xc = p.x() + (y - p.y()) * (q.x() - p.x()) / (q.y() - p.y());
    expected += xc > xa && xc < xb;
  }
  const auto r = install_notch(s.sim, np, notch_joint_params(material_by_name("mortar")));
  CHECK(expected > 0);
  CHECK(r.contacts == expected);
  CHECK(s.sim.joints.size() == expected);
  CHECK(s.sim.joint_sets[r.set].joint_normal.y() == doctest::Approx(1.0));
}

TEST_CASE("bad parameters throw invalid_parameter naming the parameter and value") {
  auto msg = [](genesis_params p) { return message_of([&] { p.validate(); }); };
  CHECK(msg({.ratio = 0.9}).find("'ratio' = 0.9") != std::string::npos);
  CHECK(msg({.r_min = 0}).find("'r_min' = 0") != std::string::npos);
  CHECK(msg({.r_min = -1e-3}).find("'r_min'") != std::string::npos);
  CHECK(msg({.porosity = 1.2}).find("'porosity' = 1.2") != std::string::npos);
  CHECK(msg({.porosity = 0}).find("'porosity' = 0") != std::string::npos);
  CHECK(msg({.porosity = std::nan("")}).find("'porosity' = nan") != std::string::npos);
  CHECK(msg({.width = std::nan("")}).find("'width'") != std::string::npos);
  CHECK(msg({.sigma0 = -1}).find("'sigma0'") != std::string::npos);
  CHECK(msg({.porosity_inset = -1}).find("'porosity_inset'") != std::string::npos);
  CHECK(msg({.width = 5e-3, .porosity_inset = 6}).find("'porosity_inset' = 6") != std::string::npos);
  CHECK(msg({.porosity_tolerance = 0}).find("'porosity_tolerance'") != std::string::npos);
  CHECK(msg({.porosity_attempts = 0}).find("'porosity_attempts' = 0") != std::string::npos);
  CHECK(msg({.floater_overlap = -0.1}).find("'floater_overlap'") != std::string::npos);
  CHECK(message_of([] { radius_params{.r_min = 1e-3, .ratio = 0.5}.validate(); }).find("'ratio' = 0.5") !=
        std::string::npos);
  CHECK(message_of([] { wellbore_params{.radius = 0}.validate(); }).find("'radius'") != std::string::npos);
  CHECK(message_of([] { (void)material_by_name(""); }).find("'material'") != std::string::npos);
}

TEST_CASE("genesis: floating-particle removal deletes exactly the discs that touch nothing") {
  using namespace hfdem::specimen;
  // Two runs of the same seed: one keeps every disc, one removes those with no near contact.
  auto run = [](int below) {
    simulation<genesis_model> sim;
    genesis_params p{.width = 8e-3, .height = 8e-3, .porosity_attempts = 1, .seed = 3, .floater_rounds = 0,
                     .remove_below_contacts = below};
    genesis_report rep;
    const auto v = generate(sim, material_by_name("mortar"), p, rep);
    const auto n = near_contacts(sim, v, p.bond_gap * p.r_min);
    std::size_t free_discs = 0;
    for (int c : n) free_discs += c == 0;
    return std::tuple{rep, sim.particles.size(), free_discs};
  };
  const auto [rep0, n0, free0] = run(0);
  const auto [rep1, n1, free1] = run(1);
  CHECK(rep0.floaters_removed == 0);
  CHECK(rep1.floaters_removed == free0);  // the same packing up to the removal
  CHECK(n1 == n0 - free0);
  CHECK(free1 == 0);
}
