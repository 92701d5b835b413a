// SPDX-License-Identifier: MIT
// The same work as bench/compare/lammps_granular.in, for a side-by-side timing with LAMMPS
// (docs/performance.md): 23 124 equal discs (R = 0.5 mm) on a triangular lattice with 0.1 %
// overlap, linear spring contacts (kn = 1.8e10 N/m, ks = kn/0.9 ... see the .in file), Coulomb
// friction 0.5, no damping, fixed step 1e-8 s, neighbour skin 0.1 mm, 1 000 steps per iteration.
#include <benchmark/benchmark.h>
#include <hfdem/model/simulation.hpp>
#ifdef _OPENMP
#include <omp.h>
#endif

namespace {
struct granular : hfdem::default_policies<hfdem::dim2, double> {
  using contact_law = hfdem::contact::linear<hfdem::dim2, double>;
  using damping = hfdem::integrate::no_damping;
  using timestep = hfdem::integrate::fixed_timestep;
};

void BM_granular_1000_steps(benchmark::State& state) {
#ifdef _OPENMP
  omp_set_num_threads(int(state.range(0)));
#endif
  for (auto _ : state) {
    state.PauseTiming();
    hfdem::simulation<granular> sim;
    sim.settings.contact = {.fric = 0.5, .kn = 1.8e10, .ks = 2e10, .rule = hfdem::contact::stiffness_rule::direct};
    sim.settings.timestep.dt = 1e-8;
    sim.settings.search.skin = 1e-4;
    const double r = 5e-4, a = 2 * r * 0.999;
    for (int j = 0; j < 164; ++j)
      for (int i = 0; i < 141; ++i) sim.particles.add({(i + 0.5 * (j % 2)) * a, j * a * std::sqrt(3.0) / 2}, r, 2500);
    sim.step();
    state.ResumeTiming();
    sim.run(1000);
    benchmark::DoNotOptimize(sim.particles.position.data());
  }
  state.counters["particles"] = 23124;
  state.counters["particle_steps_per_s"] =
      benchmark::Counter(23124.0 * 1000 * double(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_granular_1000_steps)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);
}  // namespace

BENCHMARK_MAIN();
