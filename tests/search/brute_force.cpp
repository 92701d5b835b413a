// SPDX-License-Identifier: MIT
// brute_force: the oracle itself, checked against hand-computed pair sets.
#include <doctest/doctest.h>

#include "hfdem/search/brute_force.hpp"

#include <vector>

using namespace hfdem;
using namespace hfdem::search;

TEST_CASE("brute_force finds the hand-computed pairs, sorted, with the cutoff inclusive") {
  // Discs on the x axis. Gaps (|dx| - ri - rj):
  //  0-1: 1.25 - 0.5 - 0.5 = 0.25   (exactly the margin: kept)
  //  1-2: 1.0  - 0.5 - 0.25 = 0.25  (kept)
  //  0-2: 2.25 - 0.5 - 0.25 = 1.5   (dropped)
  //  3 is far away; 4 overlaps 0 (gap < 0: kept).
  std::vector<vec<dim2>> x{{0.0, 0.0}, {1.25, 0.0}, {2.25, 0.0}, {100.0, 0.0}, {0.5, 0.0}};
  std::vector<double> r{0.5, 0.5, 0.25, 1.0, 0.5};
  brute_force<dim2> s(brute_force<dim2>::params{});
  s.rebuild({x, r}, 0.25);
  const std::vector<pair_ij> expected{{0, 1}, {0, 4}, {1, 2}, {1, 4}};
  // 1-4: 0.75 - 1.0 = -0.25 (overlap: kept); 2-4: 1.75 - 0.75 = 1.0 dropped.
  REQUIRE(s.pairs().size() == expected.size());
  for (std::size_t k = 0; k < expected.size(); ++k) CHECK(s.pairs()[k] == expected[k]);

  // Just below the margin the two exact-cutoff pairs 0-1 and 1-2 disappear.
  s.rebuild({x, r}, 0.25 * (1 - 1e-12));
  const std::vector<pair_ij> tighter{{0, 4}, {1, 4}};
  REQUIRE(s.pairs().size() == tighter.size());
  for (std::size_t k = 0; k < tighter.size(); ++k) CHECK(s.pairs()[k] == tighter[k]);

  CHECK(s.skin() == 0.0);
  CHECK(s.needs_rebuild({x, r}));
}

TEST_CASE("brute_force in 3D uses the full 3D distance") {
  // Touching along the space diagonal: |d| = sqrt(3) * 0.5 ... use a 2-3-6-7 triangle: |(2,3,6)| = 7.
  std::vector<vec<dim3>> x{{0, 0, 0}, {2, 3, 6}, {2, 3, 0}};
  std::vector<double> r{3.0, 4.0, 0.5};
  brute_force<dim3> s;
  s.rebuild({x, r}, 0.0);  // 0-1: gap 7 - 7 = 0 kept; 0-2: sqrt(13) - 3.5 > 0; 1-2: 6 - 4.5 > 0
  REQUIRE(s.pairs().size() == 1);
  CHECK(s.pairs()[0] == pair_ij{0, 1});
  s.rebuild({x, r}, 0.11);  // 0-2: sqrt(13) - 3.5 = 0.1056 now within
  REQUIRE(s.pairs().size() == 2);
  CHECK(s.pairs()[1] == pair_ij{0, 2});
}
