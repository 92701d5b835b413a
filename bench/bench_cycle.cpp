// SPDX-License-Identifier: MIT
// One mechanical cycle of a ~20 000-disc bonded specimen under about 1 MPa confinement
// (issue 2 item 8): contact updates per second and particle-steps per second, 1 and 2 threads.
// `contacts` counts the candidate pairs the law is evaluated on every step (Verlet list with a
// 0.1 mm skin); `loaded_contacts` those carrying force.
#include <benchmark/benchmark.h>
#include <hfdem/model/simulation.hpp>

#include "bonded_lattice.hpp"
#ifdef _OPENMP
#include <omp.h>
#endif

namespace {

using model = hfdem::default_policies<hfdem::dim2, double>;

/// The bonded lattice of bonded_lattice.hpp, built once.
hfdem::simulation<model>& specimen() {
  static hfdem::simulation<model> sim = [] {
    hfdem::simulation<model> s;
    bench::build_bonded_lattice(s);
    return s;
  }();
  return sim;
}

void BM_mechanical_cycle(benchmark::State& state) {
#ifdef _OPENMP
  omp_set_num_threads(int(state.range(0)));
#else
  if (state.range(0) > 1) { state.SkipWithError("built without OpenMP"); return; }
#endif
  auto& sim = specimen();
  for (auto _ : state) sim.step();
  const double c = double(sim.contacts.size() + sim.joints.size());
  double loaded = 0;
  for (std::size_t k = 0; k < sim.contacts.size(); ++k) loaded += sim.contacts.force[k].squaredNorm() > 0;
  state.counters["contacts"] = c;  // candidate pairs evaluated each step (Verlet list, skin 0.1 mm)
  state.counters["loaded_contacts"] = loaded;
  state.counters["loaded_contact_updates_per_s"] =
      benchmark::Counter(loaded * double(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["particles"] = double(sim.particles.size());
  state.counters["contact_updates_per_s"] =
      benchmark::Counter(c * double(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["particle_steps_per_s"] =
      benchmark::Counter(double(sim.particles.size()) * double(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_mechanical_cycle)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_contact_rebuild(benchmark::State& state) {
#ifdef _OPENMP
  omp_set_num_threads(int(state.range(0)));
#endif
  auto& sim = specimen();
  for (auto _ : state) sim.update_contacts(true);
  state.counters["particles"] = double(sim.particles.size());
}
BENCHMARK(BM_contact_rebuild)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
