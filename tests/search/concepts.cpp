// SPDX-License-Identifier: MIT
// NeighborSearch: positive checks for every policy, negative checks naming each atom.
#include <doctest/doctest.h>

#include "hfdem/search/brute_force.hpp"
#include "hfdem/search/cell_list.hpp"
#include "hfdem/search/concepts.hpp"
#include "hfdem/search/verlet_list.hpp"

#include <span>

using namespace hfdem;
using namespace hfdem::search;

static_assert(NeighborSearch<brute_force<dim2, double>, dim2, double>);
static_assert(NeighborSearch<brute_force<dim3, double>, dim3, double>);
static_assert(NeighborSearch<cell_list<dim2, double>, dim2, double>);
static_assert(NeighborSearch<cell_list<dim3, double>, dim3, double>);
static_assert(NeighborSearch<cell_list<dim2, float>, dim2, float>);
static_assert(NeighborSearch<verlet_list<dim2, double>, dim2, double>);
static_assert(NeighborSearch<verlet_list<dim3, float>, dim3, float>);
static_assert(NeighborSearch<cell_list<dim2>>);  // defaults dim2, double
// A policy is for one dimension and scalar.
static_assert(!NeighborSearch<cell_list<dim2, double>, dim3, double>);
static_assert(!NeighborSearch<cell_list<dim2, double>, dim2, float>);

namespace {
// A complete stub, then one stub per missing atom.
struct full_stub {
  struct params { void validate() const {} };
  explicit full_stub(const params&) {}
  void rebuild(particle_view<dim2, double>, double) {}
  bool needs_rebuild(particle_view<dim2, double>) const { return true; }
  std::span<const pair_ij> pairs() const { return {}; }
  template <class F> void for_each_pair(F&&) const {}
  double skin() const { return 0; }
};
struct no_pairs {  // everything but pairs()
  struct params { void validate() const {} };
  explicit no_pairs(const params&) {}
  void rebuild(particle_view<dim2, double>, double) {}
  bool needs_rebuild(particle_view<dim2, double>) const { return true; }
  template <class F> void for_each_pair(F&&) const {}
  double skin() const { return 0; }
};
struct implicit_ctor : full_stub {  // constructible by implicit conversion from params
  implicit_ctor(const params& p) : full_stub(p) {}
};
struct int_staleness : full_stub {  // needs_rebuild returns int
  using full_stub::full_stub;
  int needs_rebuild(particle_view<dim2, double>) const { return 1; }
};
struct non_aggregate_params {
  struct params { params() {} virtual ~params() = default; void validate() const {} };
  explicit non_aggregate_params(const params&) {}
};
}  // namespace

static_assert(NeighborSearch<full_stub, dim2, double>);
static_assert(!ExposesPairs<no_pairs>);
static_assert(!NeighborSearch<no_pairs, dim2, double>);
static_assert(!ConstructibleFromParams<implicit_ctor>);
static_assert(!NeighborSearch<implicit_ctor, dim2, double>);
static_assert(!ReportsStaleness<int_staleness, dim2, double>);
static_assert(!HasSearchParams<non_aggregate_params>);
static_assert(!HasSearchParams<int>);

TEST_CASE("NeighborSearch concept atoms (checked at compile time)") {
  // The static_asserts above are the test; this records them in the suite report.
  CHECK(NeighborSearch<cell_list<dim3>, dim3, double>);
  CHECK_FALSE(NeighborSearch<no_pairs, dim2, double>);
}
