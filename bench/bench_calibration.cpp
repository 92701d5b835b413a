// SPDX-License-Identifier: MIT
// The calibration suite's cost (issue 5 item 6, docs/performance.md "Calibration"): one
// mechanical cycle of a mortar specimen made by specimen::generate under biaxial loading
// (sigma_3 = 10 MPa, platens closing at the suite's 1e-7 per cycle), at half and at SPEC size,
// single-threaded as each job of experiment::run_calibration runs; and one whole half-size
// UCS test of the suite (its cycle count, peak and CPU time). Setup (genesis) is not timed; the
// SPEC-size specimen takes about 15 s of CPU to make. Not registered with ctest.
//   build/bench/bench_calibration --benchmark_repetitions=3
#include <benchmark/benchmark.h>
#include <hfdem_scenarios/calibration.hpp>

#include <map>
#ifdef _OPENMP
#include <omp.h>
#endif

namespace {

using model = hfdem::specimen::genesis_model;

struct made {
  hfdem::simulation<model> sim;
  hfdem::specimen::rectangle_vessel vessel{};
  hfdem::specimen::genesis_params gp{};
};

/// The suite's specimen of mortar, seed 1, at size factor percent/100, made once.
made& specimen(int percent) {
  static std::map<int, made> cache;
  auto it = cache.find(percent);
  if (it != cache.end()) return it->second;
  made& m = cache[percent];
  const auto& mat = hfdem::specimen::material_by_name("mortar");
  const double f = percent / 100.0;
  m.gp = {.width = mat.width * f, .height = mat.height * f, .r_min = mat.r_min, .ratio = mat.ratio};
  m.gp.seed = 1;
  hfdem::specimen::genesis_report rep;
  m.vessel = hfdem::specimen::generate(m.sim, mat, m.gp, rep);
  return m;
}

void single_thread() {
#ifdef _OPENMP
  omp_set_num_threads(1);  // as inside each job of run_calibration
#endif
}

/// One cycle under biaxial loading: a copy of the specimen is confined at 10 MPa and loaded for
/// 2 000 cycles by the suite's uniaxial twin (setup), then cycled with the platens closing.
void BM_biaxial_cycle(benchmark::State& state) {
  single_thread();
  using R = hfdem::specimen::rectangle_vessel;
  const made& m = specimen(int(state.range(0)));
  hfdem::simulation<model> sim = m.sim;
  const hfdem::experiment::calibration_params cp;
  const auto res = hfdem::lab::run_uniaxial(
      sim, m.vessel, {.confinement = 10e6, .loading = cp.loading, .stop = {.max_steps = 2000}, .equilibrium = m.gp});
  const double h0 = res.initial_height;
  for (auto _ : state) {
    const double vel = 0.5 * h0 * cp.loading.strain_rate / double(sim.dt);  // each platen half
    sim.walls[m.vessel.wall[R::top]].velocity = hfdem::vec<hfdem::dim2, double>(0, -vel);
    sim.walls[m.vessel.wall[R::bottom]].velocity = hfdem::vec<hfdem::dim2, double>(0, vel);
    sim.step();
  }
  state.counters["particles"] = double(sim.particles.size());
  state.counters["contacts"] = double(sim.contacts.size());
  state.counters["particle_cycles_per_s"] =
      benchmark::Counter(double(sim.particles.size()) * double(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_biaxial_cycle)->ArgName("size_percent")->Arg(50)->Arg(100)->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime();

/// A whole UCS test of the suite (defaults of calibration_params) at half size, seed 1.
void BM_ucs_test_half_size(benchmark::State& state) {
  single_thread();
  const made& m = specimen(50);
  const hfdem::experiment::calibration_params cp;
  hfdem::lab::uniaxial_result r;
  for (auto _ : state) {
    hfdem::simulation<model> sim = m.sim;
    r = hfdem::lab::run_uniaxial(
        sim, m.vessel, {.confinement = 0, .loading = cp.loading, .stop = cp.ucs_stop, .equilibrium = m.gp});
  }
  state.counters["cycles"] = double(r.steps + r.preparation.cycles);
  state.counters["peak_MPa"] = r.peak_stress / 1e6;
}
BENCHMARK(BM_ucs_test_half_size)->Iterations(1)->Unit(benchmark::kSecond)->MeasureProcessCPUTime();

}  // namespace

BENCHMARK_MAIN();
