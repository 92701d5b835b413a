// SPDX-License-Identifier: MIT
// The OpenMP build gives the same pair list on 1 and 2 threads (and the oracle's list).
#include <doctest/doctest.h>

#include "hfdem/search/cell_list.hpp"
#include "hfdem/search/verlet_list.hpp"
#include "search/oracle.hpp"
#include "search/packings.hpp"

#include <vector>
#ifdef _OPENMP
#include <omp.h>
#endif

using namespace hfdem;
using namespace hfdem::search;
using namespace hfdem::search::test;

namespace {
template <class Search, Dimension D>
std::vector<pair_ij> pairs_with_threads(Search& s, const packing<D, double>& p, double margin,
                                        int threads) {
#ifdef _OPENMP
  const int before = omp_get_max_threads();
  omp_set_num_threads(threads);
#else
  (void)threads;
#endif
  s.rebuild(p.view(), margin);
#ifdef _OPENMP
  omp_set_num_threads(before);
#endif
  return {s.pairs().begin(), s.pairs().end()};
}
}  // namespace

TEST_CASE("cell_list and verlet_list: identical pairs on 1 and 2 OpenMP threads") {
  // N above the parallel threshold so the 2-thread run really splits the work.
  const double R = 1e-3;
  const auto p2 = jittered_hex(6000, hex_spacing(0.3e-3, 0.5e-3, 0.85), 0.05e-3, 0.3e-3, 0.5e-3, 301);
  const auto p3 = random_box<dim3>(4000, vec<dim3>(0.03, 0.03, 0.03), R, 1.66 * R, 302);
  const auto ref2 = oracle(p2.view(), 0.02e-3);
  const auto ref3 = oracle(p3.view(), 0.1 * R);
  REQUIRE(ref2.size() > 6000);
  REQUIRE(ref3.size() > 1000);
  {
    cell_list<dim2> c;
    const auto one = pairs_with_threads(c, p2, 0.02e-3, 1);
    const auto two = pairs_with_threads(c, p2, 0.02e-3, 2);
    CHECK(same_pairs(one, two));
    CHECK(same_pairs(one, ref2));
  }
  {
    cell_list<dim3> c;
    const auto one = pairs_with_threads(c, p3, 0.1 * R, 1);
    const auto two = pairs_with_threads(c, p3, 0.1 * R, 2);
    CHECK(same_pairs(one, two));
    CHECK(same_pairs(one, ref3));
  }
  {
    verlet_list<dim2> v(verlet_list<dim2>::params{.skin = 0.05e-3});
    const auto two = pairs_with_threads(v, p2, 0.0, 2);
    const auto one = pairs_with_threads(v, p2, 0.0, 1);
    CHECK(same_pairs(one, two));
    CHECK(same_pairs(one, oracle(p2.view(), 0.0 + 0.05e-3)));
  }
}

TEST_CASE("cell_list forced parallel on tiny sets (empty thread chunks) matches the oracle") {
  cell_list<dim2> c(cell_list<dim2>::params{.parallel_min_particles = 0});
  for (std::size_t n : {2u, 3u, 5u, 40u}) {
    const auto p = random_box<dim2>(n, vec<dim2>(0.01, 0.01), 1e-3, 1.66e-3, 400 + n);
    const auto ref = oracle(p.view(), 0.5e-3);
    CHECK(same_pairs(pairs_with_threads(c, p, 0.5e-3, 2), ref));
    CHECK(same_pairs(pairs_with_threads(c, p, 0.5e-3, 1), ref));
    CHECK(same_pairs(pairs_with_threads(c, p, 0.5e-3, 3), ref));  // n = 2: one chunk is empty
    if (n == 40) CHECK(ref.size() > 20);
  }
}
