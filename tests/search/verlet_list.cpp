// SPDX-License-Identifier: MIT
// verlet_list: equality with the oracle (skin 0 and margin + skin), superset with a skin,
// the rebuild criterion 2 max|dx| + 2 max dr > skin, and the guarantee it protects.
#include <doctest/doctest.h>

#include "hfdem/search/cell_list.hpp"
#include "hfdem/search/verlet_list.hpp"
#include "search/oracle.hpp"
#include "search/packings.hpp"

#include <cmath>
#include <vector>

using namespace hfdem;
using namespace hfdem::search;
using namespace hfdem::search::test;

namespace {
template <Dimension D>
void check_verlet(const packing<D, double>& p, double margin, double skin) {
  verlet_list<D> v(typename verlet_list<D>::params{.skin = skin});
  v.rebuild(p.view(), margin);
  CHECK(v.skin() == skin);
  CHECK(strictly_sorted(v.pairs()));
  const auto exact = oracle(p.view(), margin);
  const auto wide = oracle(p.view(), margin + skin);
  CHECK(!exact.empty());
  CHECK(same_pairs(v.pairs(), wide));  // margin + skin as the oracle's margin: identical
  CHECK(includes(v.pairs(), exact));   // with a skin: a superset of the exact set
  if (skin == 0) CHECK(same_pairs(v.pairs(), exact));
  else CHECK(v.pairs().size() > exact.size());  // the skin added pairs in these dense sets
}
}  // namespace

TEST_CASE("verlet_list == brute_force(margin + skin), superset of brute_force(margin)") {
  const double R = 1e-3;
  const double L = box_side<dim2>(1500, 1.33 * R, 0.8);
  const auto mono = random_box<dim2>(1500, vec<dim2>(L, L), R, R, 101);
  const auto poly = random_box<dim2>(1500, vec<dim2>(L, L), R, 1.66 * R, 102);
  const auto clus = clusters<dim2>(1200, 6, 5.0, 0.01, R, 1.66 * R, 103);
  const auto strip = random_box<dim2>(1500, vec<dim2>(20000 * R, 20 * R), R, 1.66 * R, 104);
  for (double skin : {0.0, 0.1 * R, 0.5 * R}) {
    check_verlet(mono, 0.05 * R, skin);
    check_verlet(poly, 0.0, skin);
    check_verlet(clus, 0.02 * R, skin);
    check_verlet(strip, 0.5 * R, skin);
  }
  const double L3 = box_side<dim3>(1200, 1.33 * R, 0.5);
  const auto p3 = random_box<dim3>(1200, vec<dim3>(L3, L3, L3), R, 1.66 * R, 105);
  for (double skin : {0.0, 0.2 * R}) check_verlet(p3, 0.1 * R, skin);
}

TEST_CASE("verlet_list with 0, 1, 2 particles") {
  verlet_list<dim2> v(verlet_list<dim2>::params{.skin = 0.5});
  std::vector<vec<dim2>> x;
  std::vector<double> r;
  CHECK(v.needs_rebuild({x, r}));  // never built
  v.rebuild({x, r}, 0.0);
  CHECK(v.pairs().empty());
  CHECK_FALSE(v.needs_rebuild({x, r}));
  x.push_back({0, 0});
  r.push_back(1.0);
  CHECK(v.needs_rebuild({x, r}));  // count changed 0 -> 1
  v.rebuild({x, r}, 0.0);
  CHECK(v.pairs().empty());
  x.push_back({2.4, 0});  // gap 0.4: outside margin 0, inside margin + skin 0.5
  r.push_back(1.0);
  v.rebuild({x, r}, 0.0);
  REQUIRE(v.pairs().size() == 1);
  CHECK(v.pairs()[0] == pair_ij{0, 1});
}

TEST_CASE("verlet_list::needs_rebuild flips exactly when 2 max displacement crosses the skin") {
  // Exact binary values: skin 0.5, a displacement of 0.25 = skin/2 keeps the list, the next
  // double above 0.25 invalidates it.
  const double skin = 0.5;
  verlet_list<dim2> v(verlet_list<dim2>::params{.skin = skin});
  std::vector<vec<dim2>> x{{1.0, 1.0}, {4.0, 1.0}, {1.0, 6.0}};
  std::vector<double> r{1.0, 1.0, 1.0};
  v.rebuild({x, r}, 0.0);
  CHECK_FALSE(v.needs_rebuild({x, r}));

  auto y = x;
  y[1].x() = 4.25;  // |dx| = 0.25 = skin / 2
  CHECK_FALSE(v.needs_rebuild({y, r}));
  y[1].x() = std::nextafter(4.25, 5.0);
  CHECK(v.needs_rebuild({y, r}));
  y[1].x() = 3.75;  // backwards, same magnitude
  CHECK_FALSE(v.needs_rebuild({y, r}));
  y = x;
  y[2] = {1.15, 6.2};  // |(0.15, 0.2)| = 0.25 up to rounding of 0.15: compare with the formula
  const double d = (y[2] - x[2]).norm();
  CHECK(v.needs_rebuild({y, r}) == (2 * d > skin));

  // Radius growth counts twice too: 0.25 growth alone keeps, more invalidates; shrinking is free.
  auto q = r;
  q[0] = 1.25;
  CHECK_FALSE(v.needs_rebuild({x, q}));
  q[0] = std::nextafter(1.25, 2.0);
  CHECK(v.needs_rebuild({x, q}));
  q[0] = 0.1;
  CHECK_FALSE(v.needs_rebuild({x, q}));
  // Displacement 0.125 and growth 0.125: 2 (0.125 + 0.125) = skin, still valid; a bit more: stale.
  y = x;
  y[0].y() = 1.125;
  q = r;
  q[2] = 1.125;
  CHECK_FALSE(v.needs_rebuild({y, q}));
  q[2] = 1.126;
  CHECK(v.needs_rebuild({y, q}));
  // NaN input reports stale (the rebuild then throws).
  y = x;
  y[1].x() = std::nan("");
  CHECK(v.needs_rebuild({y, r}));
  // Particle count changed.
  y = x;
  y.push_back({9, 9});
  auto r4 = r;
  r4.push_back(1.0);
  CHECK(v.needs_rebuild({y, r4}));

  // After a rebuild at the moved configuration the reference is the new one.
  y = x;
  y[1].x() = 5.0;
  CHECK(v.needs_rebuild({y, r}));
  v.rebuild({y, r}, 0.0);
  CHECK_FALSE(v.needs_rebuild({y, r}));
  CHECK(v.needs_rebuild({x, r}));  // back by 1.0

  // Skin 0: any motion is stale, none is not.
  verlet_list<dim2> v0;
  v0.rebuild({x, r}, 0.0);
  CHECK_FALSE(v0.needs_rebuild({x, r}));
  y = x;
  y[0].x() = std::nextafter(1.0, 2.0);
  CHECK(v0.needs_rebuild({y, r}));
}

TEST_CASE("verlet_list keeps every pair within the margin while needs_rebuild is false") {
  // Random motion below the criterion: the stored list (gap <= margin + skin at rebuild) must
  // contain every pair with gap <= margin now.
  const double R = 1e-3, margin = 0.05 * R, skin = 0.4 * R;
  const double L = box_side<dim2>(1500, 1.33 * R, 0.8);
  const auto p0 = random_box<dim2>(1500, vec<dim2>(L, L), R, 1.66 * R, 201);
  verlet_list<dim2> v(verlet_list<dim2>::params{.skin = skin});
  v.rebuild(p0.view(), margin);
  rng g(202);
  int checked = 0;
  for (int trial = 0; trial < 6; ++trial) {
    auto p = p0;
    const double amp = (0.5 + 0.1 * trial) * 0.5 * skin;  // up to ~skin/2 per component
    for (std::size_t i = 0; i < p.size(); ++i) {
      const double ang = 2 * hfdem::pi * uniform01(g);
      const double s = amp * uniform01(g);
      p.position[i] += vec<dim2>(s * std::cos(ang), s * std::sin(ang));
      p.radius[i] += 0.1 * amp * uniform01(g);
    }
    if (v.needs_rebuild(p.view())) continue;
    ++checked;
    CHECK(includes(v.pairs(), oracle(p.view(), margin)));
  }
  CHECK(checked >= 2);
}

TEST_CASE("verlet_list rejects bad params and input with the parameter named") {
  CHECK_THROWS_WITH_AS(verlet_list<dim2>(verlet_list<dim2>::params{.skin = -1e-4}),
                       doctest::Contains("'skin'"), invalid_parameter);
  CHECK_THROWS_WITH_AS(verlet_list<dim3>(verlet_list<dim3>::params{.skin = std::nan("")}),
                       doctest::Contains("'skin'"), invalid_parameter);
  CHECK_THROWS_WITH_AS(
      verlet_list<dim2>(verlet_list<dim2>::params{.skin = 0.1, .grid = {.max_cells_per_particle = 0}}),
      doctest::Contains("'max_cells_per_particle'"), invalid_parameter);
  verlet_list<dim2> v(verlet_list<dim2>::params{.skin = 0.1});
  std::vector<vec<dim2>> x{{0, 0}, {1, 0}};
  std::vector<double> r{0.5, 0.5};
  // A negative margin is rejected even when margin + skin >= 0.
  CHECK_THROWS_WITH_AS(v.rebuild({x, r}, -0.05), doctest::Contains("'margin'"), invalid_parameter);
  r[1] = -1;
  CHECK_THROWS_WITH_AS(v.rebuild({x, r}, 0.0), doctest::Contains("'radius[1]' = -1"), invalid_parameter);
}
