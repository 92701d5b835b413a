// SPDX-License-Identifier: MIT
// Rebuild time of the neighbour searches on a dense random 2D packing: jittered hexagonal
// lattice, radii uniform in [0.3, 0.5] mm, solid fraction 0.85 (porosity ~0.15), margin
// 0.02 mm; verlet_list with a 0.1 mm skin. items/s = particles per second of wall-clock time
// (UseRealTime: the rebuild runs on OpenMP threads, so the main thread's CPU time is not it).
#include <benchmark/benchmark.h>

#include "hfdem/search/brute_force.hpp"
#include "hfdem/search/cell_list.hpp"
#include "hfdem/search/verlet_list.hpp"
#include "search/packings.hpp"

using namespace hfdem;
using namespace hfdem::search;

namespace {
constexpr double r_lo = 0.3e-3, r_hi = 0.5e-3, margin = 0.02e-3, skin = 0.1e-3;

test::packing<dim2, double> dense(std::size_t n) {
  const double a = test::hex_spacing(r_lo, r_hi, 0.85);
  return test::jittered_hex(n, a, 0.05 * a, r_lo, r_hi, 12345);
}

template <class Search>
void run(benchmark::State& state, Search& s) {
  const auto p = dense(std::size_t(state.range(0)));
  s.rebuild(p.view(), margin);  // grow the buffers once
  for (auto _ : state) {
    s.rebuild(p.view(), margin);
    benchmark::DoNotOptimize(s.pairs().data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
  state.counters["pairs_per_particle"] = double(s.pairs().size()) / double(state.range(0));
}

void bm_brute_force(benchmark::State& state) {
  brute_force<dim2> s;
  run(state, s);
}
void bm_cell_list(benchmark::State& state) {
  cell_list<dim2> s;
  run(state, s);
}
void bm_verlet_list(benchmark::State& state) {
  verlet_list<dim2> s(verlet_list<dim2>::params{.skin = skin});
  run(state, s);
}
void bm_verlet_needs_rebuild(benchmark::State& state) {
  verlet_list<dim2> s(verlet_list<dim2>::params{.skin = skin});
  const auto p = dense(std::size_t(state.range(0)));
  s.rebuild(p.view(), margin);
  for (auto _ : state) benchmark::DoNotOptimize(s.needs_rebuild(p.view()));
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
}  // namespace

BENCHMARK(bm_brute_force)->Arg(1000)->Arg(5000)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(bm_cell_list)->Arg(1000)->Arg(5000)->Arg(20000)->Arg(80000)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(bm_verlet_list)->Arg(1000)->Arg(5000)->Arg(20000)->Arg(80000)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(bm_verlet_needs_rebuild)->Arg(1000)->Arg(80000)->Unit(benchmark::kMillisecond)->UseRealTime();

BENCHMARK_MAIN();
