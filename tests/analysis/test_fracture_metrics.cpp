// SPDX-License-Identifier: MIT
// Fracture geometry from crack positions (analysis/fracture_metrics.hpp) on constructed patterns.
#include <doctest/doctest.h>

#include <hfdem/analysis/fracture_metrics.hpp>
#include <hfdem/core/crack_log.hpp>
#include <hfdem/core/error.hpp>
#include <hfdem/core/random.hpp>

#include <array>
#include <cmath>
#include <vector>

using namespace hfdem::analysis;

namespace {
constexpr double pi = 3.14159265358979323846;
constexpr double deg = pi / 180;

// Cracks every 1 mm from r0 to r1 along the direction a [rad] from the centre c.
void wing(std::vector<point2>& pts, point2 c, double a, double r0, double r1) {
  for (double r = r0; r <= r1 + 1e-12; r += 1e-3) pts.push_back({c.x + r * std::cos(a), c.y + r * std::sin(a)});
}
}  // namespace

TEST_CASE("fracture_wings: two straight wings at 30 deg give the axis, the wing directions and the tips") {
  const point2 c{0.05, 0.05};
  std::vector<point2> pts;
  wing(pts, c, 30 * deg, 4e-3, 30e-3);    // 27 cracks, tip 30 mm
  wing(pts, c, 210 * deg, 4e-3, 20e-3);   // 17 cracks, tip 20 mm
  const auto g = fracture_wings(pts, c);
  CHECK(g.axis == doctest::Approx(30 * deg).epsilon(1e-9));
  CHECK(g.wing[0].cracks == 27);
  CHECK(g.wing[1].cracks == 17);
  CHECK(g.wing[0].azimuth == doctest::Approx(30 * deg).epsilon(1e-9));
  CHECK(g.wing[1].azimuth == doctest::Approx(-150 * deg).epsilon(1e-9));
  CHECK(angle_to_reference(g.wing[1].azimuth) == doctest::Approx(30 * deg).epsilon(1e-9));
  CHECK(g.wing[0].tip_distance == doctest::Approx(30e-3).epsilon(1e-9));
  CHECK(g.wing[1].tip_distance == doctest::Approx(20e-3).epsilon(1e-9));
}

TEST_CASE("fracture_axis: noisy cracks about the x axis stay within a degree; vertical gives 90 deg") {
  hfdem::rng g(7);
  const point2 c{0, 0};
  std::vector<point2> pts;
  for (int k = 0; k < 400; ++k) {
    const double x = hfdem::uniform(g, -0.04, 0.04);
    pts.push_back({x, 0.5e-3 * hfdem::standard_normal(g)});
  }
  CHECK(std::abs(fracture_axis(pts, c)) < 1 * deg);
  std::vector<point2> v = {{0, 0.01}, {0, 0.02}, {0, -0.015}};
  CHECK(fracture_axis(v, c) == doctest::Approx(90 * deg).epsilon(1e-12));   // in (-90, 90]
  CHECK(angle_to_reference(100 * deg) == doctest::Approx(-80 * deg).epsilon(1e-12));
  CHECK(angle_to_reference(-95 * deg) == doctest::Approx(85 * deg).epsilon(1e-12));
}

TEST_CASE("fluid_front and lag: the farthest wet point inside the wing band") {
  const point2 c{0, 0};
  // wet points along +x up to 12 mm, one off-band at 25 mm (y = 5 mm), one on the other wing
  const std::vector<point2> wet = {{2e-3, 0}, {8e-3, 0.5e-3}, {12e-3, -0.5e-3}, {25e-3, 5e-3}, {-18e-3, 0}};
  CHECK(fluid_front(wet, c, 0.0, 1e-3) == doctest::Approx(std::hypot(12e-3, 0.5e-3)).epsilon(1e-12));
  CHECK(fluid_front(wet, c, pi, 1e-3) == doctest::Approx(18e-3).epsilon(1e-12));
  CHECK(fluid_front(wet, c, 0.5 * pi, 1e-3) == 0.0);   // nothing wet along +y
  // tip 20 mm -> lag = 20 - 12.01 mm
  const double lag = 20e-3 - fluid_front(wet, c, 0.0, 1e-3);
  CHECK(lag == doctest::Approx(20e-3 - std::hypot(12e-3, 0.5e-3)).epsilon(1e-12));
  CHECK_THROWS_WITH_AS(fluid_front(wet, c, 0.0, -1.0), doctest::Contains("band"), hfdem::invalid_parameter);
}

TEST_CASE("fracture_length_history: wing tips grow with the crack times") {
  const point2 c{0, 0};
  const double rw = 3e-3;
  // wing +x: cracks at 4, 6, 8 mm at t = 1, 2, 3 s; wing -x: 5 mm at t = 2 s, 9 mm at t = 4 s
  const std::vector<point2> pts = {{4e-3, 0}, {6e-3, 0}, {8e-3, 0}, {-5e-3, 0}, {-9e-3, 0}};
  const std::vector<double> ct = {1, 2, 3, 2, 4};
  const std::vector<double> t = {0.5, 1, 2, 3, 4, 10};
  const auto L = fracture_length_history(pts, ct, c, 0.0, rw, t);
  REQUIRE(L.size() == t.size());
  CHECK(L[0] == 0.0);
  CHECK(L[1] == doctest::Approx(1e-3).epsilon(1e-9));             // 4 - 3
  CHECK(L[2] == doctest::Approx(3e-3 + 2e-3).epsilon(1e-9));      // (6 - 3) + (5 - 3)
  CHECK(L[3] == doctest::Approx(5e-3 + 2e-3).epsilon(1e-9));
  CHECK(L[4] == doctest::Approx(5e-3 + 6e-3).epsilon(1e-9));
  CHECK(L[5] == doctest::Approx(L[4]).epsilon(1e-12));
  const std::vector<double> bad = {1, 2};
  CHECK_THROWS_WITH_AS(fracture_length_history(pts, bad, c, 0.0, rw, t), doctest::Contains("crack_times"),
                       hfdem::invalid_parameter);
}

// Issue 20/21: the stop rule's "reached a side" counts matrix cracks only. A broken filling of a
// natural fracture at a side (on_joint, as the R5b set members' fillings broke where they cut the
// edges) must not end the injection; a matrix crack at the same place must.
TEST_CASE("matrix_crack_near_boundary: a broken filling at a side is not the fracture reaching it") {
  using event = hfdem::crack_event<hfdem::dim2, double>;
  struct box { double x0, x1, y0, y1; } b{0.0, 0.10, 0.0, 0.05};
  const double margin = 2e-3;
  auto at = [](double x, double y, bool on_joint) {
    event e;
    e.position = hfdem::vec<hfdem::dim2, double>(x, y);
    e.on_joint = on_joint;
    return e;
  };
  std::vector<event> ev{at(0.050, 0.025, false), at(0.0995, 0.030, true), at(0.020, 0.0492, true)};
  CHECK_FALSE(matrix_crack_near_boundary(ev, b, margin, 0));  // fillings 0.5 mm and 0.8 mm from a side
  ev.push_back(at(0.0505, 0.0015, false));                    // a matrix crack 1.5 mm from the bottom
  CHECK(matrix_crack_near_boundary(ev, b, margin, 0));
  CHECK_FALSE(matrix_crack_near_boundary(ev, b, margin, 4));  // only from index 4 on (nothing there)
  CHECK_FALSE(matrix_crack_near_boundary(ev, b, 1.4e-3, 0));  // 1.5 mm is not closer than 1.4 mm
  // each side, with the filling flag off, just inside the margin
  const std::array<std::array<double, 2>, 4> near_sides{{{0.0015, 0.02}, {0.0985, 0.02}, {0.05, 0.0015}, {0.05, 0.0485}}};
  for (const auto& p : near_sides) {
    CHECK(matrix_crack_near_boundary(std::vector<event>{at(p[0], p[1], false)}, b, margin, 0));
    CHECK_FALSE(matrix_crack_near_boundary(std::vector<event>{at(p[0], p[1], true)}, b, margin, 0));
  }
}
