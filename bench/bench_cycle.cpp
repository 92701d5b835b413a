// SPDX-License-Identifier: MIT
// One mechanical cycle of a ~20 000-disc bonded specimen under about 1 MPa confinement
// (issue 2 item 8): contact updates per second and particle-steps per second, 1 and 2 threads.
#include <benchmark/benchmark.h>
#include <hfdem/model/simulation.hpp>
#include <hfdem/core/random.hpp>
#ifdef _OPENMP
#include <omp.h>
#endif

namespace {

using model = hfdem::default_policies<hfdem::dim2, double>;

/// Jittered triangular lattice of polydisperse discs, bonded, inside four servo walls at 1 MPa.
hfdem::simulation<model>& specimen() {
  static hfdem::simulation<model> sim = [] {
    hfdem::simulation<model> s;
    s.settings.contact.contact = {.emod = 18e9, .kratio = 0.9};
    s.settings.contact.bond = {.pb_emod = 18e9, .pb_kratio = 0.9, .pb_ten = 1e9, .pb_coh = 60e6, .pb_fa = 66};
    s.settings.search.skin = 0.1e-3;
    hfdem::rng g(42);
    const double rmax = 0.5e-3, a = 2 * rmax * 0.98;  // spacing: neighbours overlap slightly
    const int nx = 141, ny = 164;                        // ~23 000 discs
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const double x = (i + 0.5 * (j % 2)) * a + hfdem::uniform(g, -0.01, 0.01) * a;
        const double y = j * a * std::sqrt(3.0) / 2;
        s.particles.add({x, y}, rmax * hfdem::uniform(g, 0.97, 1.0), 2650);
      }
    const double w = nx * a, h = ny * a * std::sqrt(3.0) / 2;
    s.add_wall(hfdem::boundary::segment<double>({-a, -a}, {w + a, -a}, "bottom"));
    s.add_wall(hfdem::boundary::segment<double>({w + a, h + a}, {-a, h + a}, "top"));
    s.install_bonds(g, 1e-6);
    s.run(10);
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
  state.counters["contacts"] = c;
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
