// SPDX-License-Identifier: MIT
// Interaction classifier (SPEC §5 classes; docs/natural_fractures.md): constructed crack
// patterns (lines of crack events with seeded position noise) and joint states for every
// class, at least two positive cases each and near misses, and the pressures at
// intersection and re-initiation and the rebound on a constructed pressure series.
#include <doctest/doctest.h>
#include "support/invalid_input.hpp"

#include <hfdem/analysis/interaction_classifier.hpp>
#include <hfdem/core/random.hpp>

#include <cmath>
#include <vector>

using namespace hfdem;
using namespace hfdem::analysis;
using ic = interaction_class;
using test::throws_named;

namespace {

constexpr double d = 0.5e-3;   // mean particle diameter [m]
constexpr double X = 25e-3;    // the natural fracture crosses the wing axis at x = X
constexpr double deg = 3.14159265358979323846 / 180;

/// A constructed run: wellbore at the origin (R_w 3.5 mm), wing 0 along +x, one natural
/// fracture through (X, 0) at angle beta to the wing, joints every 0.8 d along it.
struct scene {
  interaction_input in;
  rng g{1};
  double beta;
  point2 t{}, n{};  // fracture direction, normal pointing away from the wellbore
  point2 a{};       // fracture end a (s = 0)

  /// A fracture of half-lengths lo (towards a) and hi from the crossing point, tips if finite.
  explicit scene(double beta_deg, std::uint64_t seed = 1, double lo = 0.05, double hi = 0.05, bool tips = false)
      : g(seed), beta(beta_deg * deg) {
    in.wellbore_radius = 3.5e-3;
    in.mean_diameter = d;
    t = {std::cos(beta), std::sin(beta)};
    n = {t.y, -t.x};
    if (n.x < 0) n = {-n.x, -n.y};
    a = {X - lo * t.x, -lo * t.y};
    in.fractures.push_back({a, {X + hi * t.x, hi * t.y}, tips, tips});
    for (double s = 0; s <= lo + hi; s += 0.8 * d) in.joints.push_back({0, {a.x + s * t.x, a.y + s * t.y}});
  }
  /// The point at distance s along the fracture from the crossing point and h across it.
  point2 at(double s, double h) const { return {X + s * t.x + h * n.x, s * t.y + h * n.y}; }
  /// Crack events every 0.6 d from p to q, times t0..t1, positions with 0.15 d noise.
  void path(point2 p, point2 q, double t0, double t1) {
    const double len = std::hypot(q.x - p.x, q.y - p.y);
    const int m = std::max(1, int(len / (0.6 * d)));
    for (int k = 0; k <= m; ++k) {
      const double f = double(k) / m;
      in.cracks.push_back({t0 + f * (t1 - t0),
                           {p.x + f * (q.x - p.x) + 0.15 * d * standard_normal(g), p.y + f * (q.y - p.y) + 0.15 * d * standard_normal(g)}});
    }
  }
  /// The wing from the wellbore wall along +x to `h_end` across the fracture (negative: short of it).
  void approach(double h_end, double t_end = 40) {
    const double x_end = X + h_end / n.x;  // the wing line y = 0 meets h = h_end there
    path({in.wellbore_radius + 0.5 * d, 0}, {x_end, 0}, 0, t_end);
  }
  /// A continuation on the far side along +x, 15 mm long, on the line through the point s of
  /// the fracture (s from the crossing point), starting h0 = 1.5 d beyond the fracture.
  void continuation(double s, double t0 = 60, double h0 = 1.5 * d, double length = 15e-3) {
    const point2 p{at(s, 0).x + h0 / n.x, at(s, 0).y};
    path(p, {p.x + length, p.y}, t0, t0 + 20);
  }
  /// Joint slip on s0 <= s - s_cross <= s1 (s from the crossing point).
  void slip(double s0, double s1, double value, bool at_limit = false) {
    for (auto& j : in.joints) {
      const double s = (j.position.x - X) * t.x + j.position.y * t.y;
      if (s >= s0 && s <= s1) {
        j.slip = value;
        j.at_slip_limit = at_limit;
      }
    }
  }
  wing_interaction classify(const interaction_params& p = {}) const { return classify_wing(in, 0, p); }
};

}  // namespace

TEST_CASE("interaction classifier: no intersection when the wing stops short, runs parallel, or misses a tip") {
  for (double beta : {90.0, 60.0}) {
    CAPTURE(beta);
    scene s(beta, 3);
    s.approach(-2 * d);  // stops 2 d short of the fracture
    // Scattered cracks near the fracture, not connected to the wing: not an arrival.
    s.path(s.at(8 * d, -0.3 * d), s.at(9 * d, -0.3 * d), 10, 11);
    const auto r = s.classify();
    CHECK(r.primary == ic::no_intersection);
    CHECK(r.also.empty());
    CHECK(r.fracture == -1);
    CHECK(std::isnan(r.intersection_time));
  }
  {  // a fracture parallel to the wing, 20 d beside it
    scene s(0.0);
    s.in.fractures[0] = {{0, 10e-3}, {0.05, 10e-3}, false, false};
    s.path({4e-3, 0}, {45e-3, 0}, 0, 40);
    CHECK(s.classify().primary == ic::no_intersection);
  }
  {  // a finite fracture whose tip the wing passes 2 d away
    scene s(90.0, 4, -3 * d, 0.02, true);  // from y = 3 d up to y = 20 mm
    s.path({4e-3, d}, {45e-3, d}, 0, 40);  // the wing at y = d, 2 d below the tip
    CHECK(s.classify().primary == ic::no_intersection);
  }
  // The other wing has no cracks at all.
  scene s(90.0);
  s.approach(-0.6 * d);
  const auto both = classify_interactions(s.in);
  CHECK(both[0].primary == ic::arrest);
  CHECK(both[1].primary == ic::no_intersection);
  CHECK(both[1].wing == 1);
}

TEST_CASE("interaction classifier: arrest, and near misses that stay arrest") {
  for (double beta : {90.0, 60.0}) {
    CAPTURE(beta);
    scene s(beta, 5);
    s.approach(-0.6 * d);
    auto r = s.classify();
    CHECK(r.primary == ic::arrest);
    CHECK(r.also.empty());
    CHECK(r.fracture == 0);
    CHECK(std::isnan(r.offset));
    CHECK(std::abs(r.intersection.x - X) < 0.7 * d / std::sin(beta * deg));
    CHECK(std::abs(r.intersection.y) < 0.7 * d);
    CHECK(r.approach_angle == doctest::Approx(beta).epsilon(0.1));
    CHECK(r.intersection_time <= 40);
    CHECK(r.intersection_time > 35);
    CHECK(std::isnan(r.reinitiation_time));
    // Two cracks beyond it are too few for a continuation ...
    scene s2 = s;
    s2.path(s.at(0, 1.5 * d), s.at(0, 2.1 * d), 50, 51);
    CHECK(s2.classify().primary == ic::arrest);
    // ... and a far-side cluster that reaches only 2 d beyond is no continuation either.
    scene s3 = s;
    s3.path(s.at(0, 1.3 * d), s.at(0, 2.0 * d), 50, 51);
    s3.path(s.at(0.6 * d, 1.3 * d), s.at(0.6 * d, 2.0 * d), 50, 51);
    CHECK(s3.classify().primary == ic::arrest);
    // Band growth along the fracture of 2 d is no parallel propagation.
    scene s4 = s;
    s4.path(s.at(0, -0.3 * d), s.at(2 * d, -0.3 * d), 45, 46);
    r = s4.classify();
    CHECK(r.primary == ic::arrest);
    CHECK(r.parallel_length < 4 * d);
    // Cracks 3 d from the fracture, along it, are outside its band.
    scene s5 = s;
    s5.path(s.at(0, -3 * d), s.at(10 * d, -3 * d), 45, 46);
    CHECK(s5.classify().primary == ic::arrest);
  }
}

TEST_CASE("interaction classifier: straight cross, and a continuation displaced less than the threshold") {
  for (double beta : {90.0, 60.0}) {
    for (double shift : {0.0, 2.0 * d}) {
      CAPTURE(beta);
      CAPTURE(shift);
      scene s(beta, 7);
      s.approach(-0.6 * d);
      s.continuation(shift);
      const auto r = s.classify();
      CHECK(r.primary == ic::straight_cross);
      CHECK(r.also.empty());
      CHECK(std::abs(r.offset - shift) < 0.5 * d);
      CHECK(r.reinitiation_time == doctest::Approx(60));
    }
  }
}

TEST_CASE("interaction classifier: offset cross reports the offset") {
  for (auto [beta, shift] : {std::pair{90.0, 8 * d}, std::pair{60.0, -6 * d}, std::pair{90.0, -4 * d}}) {
    CAPTURE(beta);
    CAPTURE(shift);
    scene s(beta, 11);
    s.approach(-0.6 * d);
    s.continuation(shift);
    const auto r = s.classify();
    CHECK(r.primary == ic::offset_cross);
    CHECK(r.offset == doctest::Approx(std::abs(shift)).epsilon(0.5 * d / std::abs(shift)));
    CHECK(r.tip == fracture_tip::none);
  }
}

TEST_CASE("interaction classifier: tip start at the near or far tip") {
  // A finite fracture from s = -8 d to s = +32 d about the crossing: for beta = 90 the end at
  // -8 d (y = -4 mm) is 25.3 mm from the wellbore centre, the one at +32 d 29.7 mm.
  SUBCASE("far tip, then across: tip_start (far), also offset_cross") {
    for (double beta : {90.0, 60.0}) {
      CAPTURE(beta);
      scene s(beta, 13, 8 * d, 32 * d, true);
      s.approach(-0.6 * d);
      s.continuation(32.5 * d, 60, 0.3 * d);  // starts just beyond the far tip
      const auto r = s.classify();
      CHECK(r.primary == ic::tip_start);
      CHECK(r.tip == fracture_tip::far);
      CHECK(r.shows(ic::offset_cross));
      CHECK(r.offset == doctest::Approx(32.5 * d).epsilon(0.03));
      CHECK(r.reinitiation_time == doctest::Approx(60));
    }
  }
  SUBCASE("near tip") {
    scene s(90.0, 17, 8 * d, 32 * d, true);
    s.approach(-0.6 * d);
    s.continuation(-8.5 * d, 60, 0.3 * d);
    const auto r = s.classify();
    CHECK(r.primary == ic::tip_start);
    CHECK(r.tip == fracture_tip::near);
  }
  SUBCASE("a crack at the tip that does not cross: tip_start without a continuation") {
    scene s(90.0, 19, 8 * d, 32 * d, true);
    s.approach(-0.6 * d);
    s.path(s.at(32.5 * d, 0.2 * d), s.at(34 * d, -1.5 * d), 60, 61);  // grows out of the tip, back towards the wellbore side
    const auto r = s.classify();
    CHECK(r.primary == ic::tip_start);
    CHECK(r.tip == fracture_tip::far);
    CHECK(r.reinitiation_time == doctest::Approx(60));
  }
  SUBCASE("near misses: a continuation 6 d from the tip is an offset cross; a crossing next to a tip is straight") {
    scene s(90.0, 23, 8 * d, 32 * d, true);
    s.approach(-0.6 * d);
    s.continuation(26 * d);
    auto r = s.classify();
    CHECK(r.primary == ic::offset_cross);
    CHECK(!r.shows(ic::tip_start));
    scene s2(90.0, 29, 2 * d, 32 * d, true);  // the wing meets the fracture 2 d from its tip
    s2.approach(-0.6 * d);
    s2.continuation(0);
    r = s2.classify();
    CHECK(r.primary == ic::straight_cross);
    CHECK(!r.shows(ic::tip_start));
  }
}

TEST_CASE("interaction classifier: parallel propagation reports the length along the fracture") {
  for (auto [beta, len] : {std::pair{90.0, 12 * d}, std::pair{60.0, 10 * d}, std::pair{90.0, -9 * d}}) {
    CAPTURE(beta);
    CAPTURE(len);
    scene s(beta, 31);
    s.approach(-0.6 * d);
    s.path(s.at(0, -0.3 * d), s.at(len, -0.3 * d), 45, 55);  // along the fracture in its band
    const auto r = s.classify();
    CHECK(r.primary == ic::parallel_propagation);
    CHECK(r.parallel_length == doctest::Approx(std::abs(len)).epsilon(1.5 * d / std::abs(len)));
    CHECK(std::isnan(r.offset));
  }
  // Along the fracture and then across it: an offset cross that also shows parallel growth.
  scene s(90.0, 37);
  s.approach(-0.6 * d);
  s.path(s.at(0, -0.3 * d), s.at(10 * d, -0.3 * d), 45, 55);
  s.continuation(10 * d);
  const auto r = s.classify();
  CHECK(r.primary == ic::offset_cross);
  CHECK(r.shows(ic::parallel_propagation));
  CHECK(r.offset == doctest::Approx(10 * d).epsilon(0.05));
}

TEST_CASE("interaction classifier: shear slippage from the joint states") {
  SUBCASE("arrest with slip over 10 d: shear_slippage, also arrest") {
    scene s(90.0, 41);
    s.approach(-0.6 * d);
    s.slip(-5 * d, 5 * d, 0.02 * d);
    const auto r = s.classify();
    CHECK(r.primary == ic::shear_slippage);
    CHECK(r.also == std::vector<ic>{ic::arrest});
    CHECK(r.slipped_length == doctest::Approx(10 * d).epsilon(0.1));
  }
  SUBCASE("60 degrees, joints at the slip limit over 6 d") {
    scene s(60.0, 43);
    s.approach(-0.6 * d);
    s.slip(0, 6 * d, 0, true);
    const auto r = s.classify();
    CHECK(r.primary == ic::shear_slippage);
    CHECK(r.slipped_length == doctest::Approx(6 * d).epsilon(0.15));
  }
  SUBCASE("a straight cross with slip also shows shear slippage") {
    scene s(90.0, 47);
    s.approach(-0.6 * d);
    s.continuation(0);
    s.slip(-4 * d, 4 * d, 0.05 * d);
    const auto r = s.classify();
    CHECK(r.primary == ic::straight_cross);
    CHECK(r.also == std::vector<ic>{ic::shear_slippage});
  }
  SUBCASE("near misses: 2 d of slip, or slip below the threshold, stay arrest") {
    scene s(90.0, 53);
    s.approach(-0.6 * d);
    scene s1 = s;
    s1.slip(0, 2 * d, 0.02 * d);
    CHECK(s1.classify().primary == ic::arrest);
    scene s2 = s;
    s2.slip(-5 * d, 5 * d, 0.004 * d);
    const auto r = s2.classify();
    CHECK(r.primary == ic::arrest);
    CHECK(r.slipped_length == 0);
  }
  SUBCASE("opened, debonded and pressurised lengths") {
    scene s(90.0, 59);
    s.approach(-0.6 * d);
    for (auto& j : s.in.joints) {
      const double y = j.position.y;
      j.opening = std::abs(y) <= 4 * d ? 1e-6 : 0;
      j.bond_broken = std::abs(y) <= 2 * d;
      j.pressure = y >= 0 && y <= 6 * d ? 1e6 : 0;
    }
    const auto r = s.classify();
    CHECK(r.opened_length == doctest::Approx(8 * d).epsilon(0.15));
    CHECK(r.debonded_length == doctest::Approx(4 * d).epsilon(0.25));
    CHECK(r.pressurised_length == doctest::Approx(6 * d).epsilon(0.2));
  }
}

TEST_CASE("interaction classifier: pressures at intersection and re-initiation, and the rebound") {
  // P(t): ramp to 20 MPa at 20 s, breakdown drop to 12 MPa at 25 s, flat to the arrival at
  // 40 s, decline to 9 MPa at 45 s, rebound to 15 MPa at the re-initiation (60 s), drop.
  const std::vector<double> tt = {0, 20, 25, 40, 45, 60, 65, 100};
  const std::vector<double> pp = {0, 20e6, 12e6, 12e6, 9e6, 15e6, 10e6, 10e6};
  std::vector<double> t, p;
  for (double x = 0; x <= 100; x += 0.5) {  // sampled every 0.5 s
    t.push_back(x);
    p.push_back(analysis::detail::interpolate(tt, pp, x));
  }
  scene s(90.0, 61);
  s.in.time = t;
  s.in.pressure = p;
  s.approach(-0.6 * d, 40);
  scene cross = s;
  cross.continuation(0, 60);
  auto r = cross.classify();
  REQUIRE(r.primary == ic::straight_cross);
  CHECK(r.intersection_time <= 40);
  CHECK(r.intersection_time > 39);
  CHECK(r.intersection_pressure == doctest::Approx(12e6));
  CHECK(r.reinitiation_time == doctest::Approx(60));
  CHECK(r.reinitiation_pressure == doctest::Approx(15e6));
  CHECK(r.pressure_rebound == doctest::Approx(6e6));
  // Arrest: the rebound runs to the end of the record (9 -> 15 MPa as well), no re-initiation.
  r = s.classify();
  REQUIRE(r.primary == ic::arrest);
  CHECK(std::isnan(r.reinitiation_pressure));
  CHECK(r.pressure_rebound == doctest::Approx(6e6));
  // No series: pressures are NaN, the class is the same.
  scene bare(90.0, 61);
  bare.approach(-0.6 * d, 40);
  r = bare.classify();
  CHECK(r.primary == ic::arrest);
  CHECK(std::isnan(r.intersection_pressure));
  CHECK(std::isnan(r.pressure_rebound));
  // The helper itself: the largest rise after the window's minimum.
  CHECK(analysis::detail::rebound(tt, pp, 40, 100) == doctest::Approx(6e6));
  CHECK(analysis::detail::rebound(tt, pp, 60, 100) == doctest::Approx(0));
  CHECK(analysis::detail::rebound(tt, pp, 20, 42) == doctest::Approx(0));
}

TEST_CASE("interaction classifier: position noise and the seed do not change the class") {
  // The same constructed patterns with 20 seeds each.
  int wrong = 0;
  for (std::uint64_t seed = 100; seed < 120; ++seed) {
    scene a(75.0, seed);
    a.approach(-0.6 * d);
    wrong += a.classify().primary != ic::arrest;
    scene b(75.0, seed);
    b.approach(-0.6 * d);
    b.continuation(0);
    wrong += b.classify().primary != ic::straight_cross;
    scene c(75.0, seed);
    c.approach(-0.6 * d);
    c.continuation(9 * d);
    wrong += c.classify().primary != ic::offset_cross;
    scene e(75.0, seed);
    e.approach(-2 * d);
    wrong += e.classify().primary != ic::no_intersection;
  }
  CHECK(wrong == 0);
}

TEST_CASE("interaction classifier: bad input and parameters are named errors") {
  scene s(90.0);
  s.approach(-0.6 * d);
  const interaction_params ok{};
  test::rejects(ok, [](interaction_params& p) { p.reach = 0; }, "reach", "0");
  test::rejects(ok, [](interaction_params& p) { p.approach_length = 0.5; }, "approach_length", "0.5");
  test::rejects(ok, [](interaction_params& p) { p.reinitiation_band = 1; }, "reinitiation_band", "1");
  test::rejects(ok, [](interaction_params& p) { p.min_cracks = 0; }, "min_cracks", "0");
  test::rejects(ok, [](interaction_params& p) { p.min_line_angle = 95; }, "min_line_angle", "95");
  test::rejects(ok, [](interaction_params& p) { p.slip_threshold = -1; }, "slip_threshold", "-1");
  auto bad = [&](auto change, const char* name, const char* value) {
    interaction_input in = s.in;
    change(in);
    throws_named([&] { (void)classify_wing(in, 0); }, name, value);
  };
  bad([](interaction_input& in) { in.mean_diameter = 0; }, "mean_diameter", "0");
  bad([](interaction_input& in) { in.joints[0].fracture = 3; }, "joints.fracture", "3");
  bad([](interaction_input& in) { in.cracks[0].time = std::nan(""); }, "cracks.time", "nan");
  bad([](interaction_input& in) { in.fractures[0].b = in.fractures[0].a; }, "fractures (length)", "0");
  bad([](interaction_input& in) { in.time = {0, 2, 1}; in.pressure = {0, 0, 0}; }, "time (non-decreasing)", "1");
  bad([](interaction_input& in) { in.time = {0, 1}; in.pressure = {0}; }, "pressure.size()", "1");
  throws_named([&] { (void)classify_wing(s.in, 2); }, "wing", "2");
}
