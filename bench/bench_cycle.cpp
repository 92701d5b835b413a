// SPDX-License-Identifier: MIT
// One mechanical cycle of a ~20 000-disc bonded specimen under about 1 MPa confinement
// (issue 2 item 8): contact updates per second and particle-steps per second, 1 and 2 threads.
// `contacts` counts the candidate pairs the law is evaluated on every step (Verlet list with a
// 0.1 mm skin); `loaded_contacts` those carrying force.
#include <benchmark/benchmark.h>
#include <hfdem/model/simulation.hpp>
#include <hfdem/core/random.hpp>
#ifdef _OPENMP
#include <omp.h>
#endif

namespace {

using model = hfdem::default_policies<hfdem::dim2, double>;

/// Triangular lattice of slightly polydisperse discs (radii 0.97-1.0 R), every neighbour pair
/// bonded, held by four servo walls at 1 MPa (a stable bonded specimen of ~23 000 discs).
hfdem::simulation<model>& specimen() {
  static hfdem::simulation<model> sim = [] {
    hfdem::simulation<model> s;
    s.settings.contact.contact = {.emod = 18e9, .kratio = 0.9};
    s.settings.contact.bond = {.pb_emod = 18e9, .pb_kratio = 0.9, .pb_ten = 1e9, .pb_coh = 60e6, .pb_fa = 66};
    s.settings.search.skin = 0.1e-3;
    hfdem::rng g(42);
    const double rmax = 0.5e-3, a = 2 * rmax;
    const int nx = 141, ny = 164;
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i)
        s.particles.add({(i + 0.5 * (j % 2)) * a, j * a * std::sqrt(3.0) / 2}, rmax * hfdem::uniform(g, 0.97, 1.0), 2650);
    const double x0 = -rmax, x1 = (nx - 0.5) * a + rmax, y0 = -rmax, y1 = (ny - 1) * a * std::sqrt(3.0) / 2 + rmax;
    const double e = 5 * a;
    s.add_wall(hfdem::boundary::segment<double>({x0 - e, y0}, {x1 + e, y0}, "bottom"));
    s.add_wall(hfdem::boundary::segment<double>({x1 + e, y1}, {x0 - e, y1}, "top"));
    s.add_wall(hfdem::boundary::segment<double>({x0, y1 + e}, {x0, y0 - e}, "left"));
    s.add_wall(hfdem::boundary::segment<double>({x1, y0 - e}, {x1, y1 + e}, "right"));
    const hfdem::vec<hfdem::dim2> in[4] = {{0, 1}, {0, -1}, {1, 0}, {-1, 0}};
    for (std::size_t w = 0; w < 4; ++w) {
      hfdem::boundary::servo<hfdem::dim2> sv;
      sv.p = {.target_stress = 1e6, .max_velocity = 0.05};
      sv.wall_index = w;
      sv.inward = in[w];
      sv.bound_a = w < 2 ? 2 : 0;
      sv.bound_b = w < 2 ? 3 : 1;
      s.servos.push_back(sv);
    }
    s.install_bonds(g, 0.04 * rmax);
    s.run(300);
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
