// SPDX-License-Identifier: MIT
// cell_list against the brute-force oracle on 2D/3D packings, degenerate input, pairs at
// exactly the cutoff, the grid cap, and allocation reuse.
#include <doctest/doctest.h>

#include "hfdem/search/cell_list.hpp"
#include "search/oracle.hpp"
#include "search/packings.hpp"

#include <vector>

using namespace hfdem;
using namespace hfdem::search;
using namespace hfdem::search::test;

namespace {
template <Dimension D, Scalar S>
void check_against_oracle(const packing<D, S>& p, S margin, std::size_t min_pairs = 1) {
  cell_list<D, S> c;
  c.rebuild(p.view(), margin);
  const auto ref = oracle(p.view(), margin);
  CHECK(ref.size() >= min_pairs);  // the case is not vacuous
  CHECK(strictly_sorted(c.pairs()));
  CHECK(same_pairs(c.pairs(), ref));
  CHECK(c.cell_count() <= c.max_cells(p.size()));
}
}  // namespace

TEST_CASE("cell_list == brute_force on random 2D packings") {
  const double R = 1e-3;  // 1 mm
  const double L = box_side<dim2>(1500, 1.33 * R, 0.8);
  SUBCASE("monodisperse") {
    const auto p = random_box<dim2>(1500, vec<dim2>(L, L), R, R, 1);
    for (double m : {0.0, 0.1 * R, 0.7 * R}) check_against_oracle(p, m, 100);
  }
  SUBCASE("polydisperse radii uniform in [R, 1.66R]") {
    const auto p = random_box<dim2>(1500, vec<dim2>(L, L), R, 1.66 * R, 2);
    for (double m : {0.0, 0.05 * R, 1.5 * R}) check_against_oracle(p, m, 100);
  }
  SUBCASE("clustered, mostly empty box") {
    // 8 tight clusters in a box 1000x the cluster size: the uncapped grid would have ~10^8 cells.
    const auto p = clusters<dim2>(1200, 8, 10.0, 0.01, R, 1.66 * R, 3);
    for (double m : {0.0, 0.2 * R}) check_against_oracle(p, m, 100);
  }
  SUBCASE("long thin strip 1000:1") {
    const double w = 20 * R;
    const auto p = random_box<dim2>(1500, vec<dim2>(1000 * w, w), R, 1.66 * R, 4);
    for (double m : {0.0, 3.0 * R}) check_against_oracle(p, m, 10);
  }
  SUBCASE("strip along y, and a wide single-row line") {
    const double w = 10 * R;
    const auto py = random_box<dim2>(1000, vec<dim2>(w, 1000 * w), R, 1.2 * R, 5);
    check_against_oracle(py, 2.0 * R, 10);
    auto line = random_box<dim2>(1000, vec<dim2>(1000 * w, 0.0), R, R, 6);  // all y = 0
    check_against_oracle(line, 0.5 * R, 10);
  }
  SUBCASE("far-apart pair of clusters, coordinates ~1e6 m") {
    auto p = clusters<dim2>(400, 2, 1e6, 0.005, R, R, 7);
    for (auto& x : p.position) x += vec<dim2>(1e6, -2e6);
    check_against_oracle(p, 0.1 * R, 100);
  }
}

TEST_CASE("cell_list == brute_force on random 3D packings") {
  const double R = 1e-3;
  const double L = box_side<dim3>(1500, 1.33 * R, 0.5);
  const auto mono = random_box<dim3>(1500, vec<dim3>(L, L, L), R, R, 11);
  const auto poly = random_box<dim3>(1500, vec<dim3>(L, L, L), R, 1.66 * R, 12);
  for (double m : {0.0, 0.3 * R}) {
    check_against_oracle(mono, m, 100);
    check_against_oracle(poly, m, 100);
  }
  const auto cl = clusters<dim3>(1000, 5, 1.0, 0.004, R, 1.66 * R, 13);
  check_against_oracle(cl, 0.1 * R, 100);
  const auto slab = random_box<dim3>(1000, vec<dim3>(500 * R, 20 * R, 4 * R), R, 1.3 * R, 14);
  check_against_oracle(slab, 0.5 * R, 50);
}

TEST_CASE("cell_list in float agrees with brute_force in float") {
  const auto p = random_box<dim2, float>(1000, vec<dim2>(0.05, 0.05), 1e-3, 1.66e-3, 21);
  check_against_oracle(p, 1e-4f, 100);
}

TEST_CASE("cell_list: 0, 1 and 2 particles, and coincident particles") {
  cell_list<dim2> c;
  std::vector<vec<dim2>> x;
  std::vector<double> r;
  c.rebuild({x, r}, 0.1);
  CHECK(c.pairs().empty());
  x.push_back({1.0, 2.0});
  r.push_back(0.5);
  c.rebuild({x, r}, 0.1);
  CHECK(c.pairs().empty());
  x.push_back({2.05, 2.0});  // gap 0.05 <= 0.1
  r.push_back(0.5);
  c.rebuild({x, r}, 0.1);
  REQUIRE(c.pairs().size() == 1);
  CHECK(c.pairs()[0] == pair_ij{0, 1});
  c.rebuild({x, r}, 0.01);  // gap 0.05 > 0.01
  CHECK(c.pairs().empty());
  x[1] = {50.0, -3.0};  // far apart
  c.rebuild({x, r}, 0.1);
  CHECK(c.pairs().empty());
  // 10 coincident particles: all 45 pairs, in order.
  std::vector<vec<dim2>> same(10, vec<dim2>(3.0, 3.0));
  std::vector<double> rs(10, 0.2);
  c.rebuild({same, rs}, 0.0);
  CHECK(c.pairs().size() == 45);
  CHECK(strictly_sorted(c.pairs()));
}

TEST_CASE("cell_list keeps pairs at exactly the cutoff (lattice on cell boundaries)") {
  // Square lattice, spacing 1.25 m, r = 0.5 m, margin 0.25 m: every lattice neighbour has gap
  // exactly 0.25 (all values exact in binary) and the cell edge is (1 + 1e-6) * 1.25, so the
  // discs sit right on cell boundaries. An n x n lattice has 2 n (n - 1) neighbour pairs;
  // diagonals (gap 1.25 sqrt 2 - 1 = 0.77) are out.
  const int n = 30;
  std::vector<vec<dim2>> x;
  for (int a = 0; a < n; ++a)
    for (int b = 0; b < n; ++b) x.push_back({1000.0 + 1.25 * a, -500.0 + 1.25 * b});
  std::vector<double> r(x.size(), 0.5);
  cell_list<dim2> c;
  c.rebuild({x, r}, 0.25);
  CHECK(c.pairs().size() == std::size_t(2 * n * (n - 1)));
  CHECK(same_pairs(c.pairs(), oracle<dim2, double>({x, r}, 0.25)));
  c.rebuild({x, r}, 0.25 * (1 - 1e-12));  // just inside: no pair
  CHECK(c.pairs().empty());

  // 3D simple cubic lattice: 3 n^2 (n - 1) pairs.
  const int m = 8;
  std::vector<vec<dim3>> y;
  for (int a = 0; a < m; ++a)
    for (int b = 0; b < m; ++b)
      for (int d = 0; d < m; ++d) y.push_back({1.25 * a, 64.0 + 1.25 * b, -1.25 * d});
  std::vector<double> ry(y.size(), 0.5);
  cell_list<dim3> c3;
  c3.rebuild({y, ry}, 0.25);
  CHECK(c3.pairs().size() == std::size_t(3 * m * m * (m - 1)));
}

TEST_CASE("cell_list caps the grid: cell edge grows instead of allocating empty cells") {
  // Two discs 1e6 m apart with r = 1 mm: an uncapped grid of 2 mm cells would need 5e8 cells.
  std::vector<vec<dim2>> x{{0.0, 0.0}, {1e6, 1e6}, {0.0021, 0.0}};
  std::vector<double> r(3, 1e-3);
  cell_list<dim2> c;
  c.rebuild({x, r}, 0.0);
  CHECK(c.cell_count() <= c.max_cells(3));
  CHECK(c.cell_size() >= 2e-3);
  CHECK(c.pairs().empty());  // 0-2 gap 0.1 mm > 0
  c.rebuild({x, r}, 1e-4);   // 0-2 gap 1e-4 (rounded): check with the oracle
  CHECK(same_pairs(c.pairs(), oracle<dim2, double>({x, r}, 1e-4)));

  // The default grid of a uniform dense box is not coarsened: edge = (2 r_max + margin)(1+1e-6)
  // within rounding.
  const auto p = random_box<dim2>(2000, vec<dim2>(0.05, 0.05), 1e-3, 1e-3, 31);
  c.rebuild(p.view(), 1e-4);
  CHECK(c.cell_size() == doctest::Approx(2.1e-3 * (1 + 1e-6)).epsilon(1e-9));
  CHECK(c.grid_shape()[0] == std::size_t(0.05 / c.cell_size()) + 1);
}

TEST_CASE("cell_list reuses its storage: a repeated rebuild does not reallocate the pair list") {
  const auto p = random_box<dim2>(3000, vec<dim2>(0.08, 0.08), 1e-3, 1.66e-3, 41);
  cell_list<dim2> c;
  c.rebuild(p.view(), 1e-4);
  const auto* data = c.pairs().data();
  const auto count = c.pairs().size();
  c.rebuild(p.view(), 1e-4);
  CHECK(c.pairs().data() == data);
  CHECK(c.pairs().size() == count);
  std::vector<pair_ij> seen;
  c.for_each_pair([&](index_t i, index_t j) { seen.push_back({i, j}); });
  CHECK(same_pairs(seen, c.pairs()));
}

TEST_CASE("cell_list rejects bad input with the parameter named") {
  std::vector<vec<dim2>> x{{0, 0}, {1, 0}, {2, 0}, {3, 0}};
  std::vector<double> r{0.5, 0.5, 0.5, 0.5};
  cell_list<dim2> c;
  CHECK_THROWS_WITH_AS(c.rebuild({x, r}, -0.1), doctest::Contains("'margin'"), invalid_parameter);
  CHECK_THROWS_WITH_AS(c.rebuild({x, r}, std::nan("")), doctest::Contains("'margin'"), invalid_parameter);
  r[3] = 0.0;
  CHECK_THROWS_WITH_AS(c.rebuild({x, r}, 0.1), doctest::Contains("'radius[3]' = 0"), invalid_parameter);
  r[3] = -2.5;
  CHECK_THROWS_WITH_AS(c.rebuild({x, r}, 0.1), doctest::Contains("'radius[3]' = -2.5"), invalid_parameter);
  r[3] = std::nan("");
  CHECK_THROWS_WITH_AS(c.rebuild({x, r}, 0.1), doctest::Contains("'radius[3]' = nan"), invalid_parameter);
  r[3] = 0.5;
  x[2].y() = std::numeric_limits<double>::infinity();
  CHECK_THROWS_WITH_AS(c.rebuild({x, r}, 0.1), doctest::Contains("'position[2][1]' = inf"), invalid_parameter);
  x[2].y() = 0;
  r.pop_back();
  CHECK_THROWS_WITH_AS(c.rebuild({x, r}, 0.1), doctest::Contains("radius.size()"), invalid_parameter);
  CHECK_THROWS_WITH_AS(cell_list<dim2>(cell_list<dim2>::params{.max_cells_per_particle = 0.5}),
                       doctest::Contains("'max_cells_per_particle'"), invalid_parameter);
  CHECK_NOTHROW(cell_list<dim2>(cell_list<dim2>::params{.max_cells_per_particle = 1.0}));
}
