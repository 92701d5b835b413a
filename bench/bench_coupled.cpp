// SPDX-License-Identifier: MIT
// The coupled cycle on a ~23 000-disc bonded specimen with pore-domain flow (issue 4 item 10):
// one mechanical step, one flow step (volumes, apertures, conductances, solver, pressure
// forces; explicit and implicit), the re-identification scan, and whole cycles of the lock-step
// and sub-cycled schedules, all on one thread. The flow share of a cycle is flow / (mech + flow).
// Specimen: the same triangular lattice as bench_cycle.cpp (141 x 164 discs, radii 0.97-1.0 x
// 0.5 mm, every neighbour pair bonded, four servo walls at 1 MPa), drained on all four sides,
// initial pore pressure 0.1 MPa, residual-closure apertures (w0 = 1 um, F0 = 1 kN), K_f = 1e7 Pa
// (the fluid spring K_f (2R)^2 / V_d stays well below the contact stiffness, so the staggered
// cycles stay stable for as many iterations as the benchmark takes).
// The implicit runs use implicit_solver's default (pcg); the *_ldlt ones pcg_ldlt, the *_direct
// ones its LDL^T solve.
// The BM_flow_step_* runs repeat a flow step on the same disc positions (invalidate_geometry:
// the geometry is recomputed, but the matrix of every step is the same); the *_moved ones make
// one untimed mechanical step before each flow step.
// Run: build/bench/bench_coupled --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
// Against another build, side by side: bench/side_by_side.py bench OLD/bench_coupled NEW/bench_coupled
#include <benchmark/benchmark.h>

#include <hfdem/flow/aperture/residual_closure.hpp>
#include <hfdem/flow/coupling.hpp>
#include <hfdem/flow/explicit_solver.hpp>
#include <hfdem/flow/implicit_solver.hpp>
#include <hfdem/model/simulation.hpp>

#include "bonded_lattice.hpp"
#ifdef _OPENMP
#include <omp.h>
#endif

#include <algorithm>
#include <memory>

namespace {

using model = hfdem::default_policies<hfdem::dim2, double>;
using sim_t = hfdem::simulation<model>;
using law = hfdem::flow::residual_closure;
using explicit_flow = hfdem::flow::coupled_flow<sim_t, law, hfdem::flow::explicit_solver<double>>;
using implicit_flow = hfdem::flow::coupled_flow<sim_t, law, hfdem::flow::implicit_solver<double>>;

void one_thread() {
#ifdef _OPENMP
  omp_set_num_threads(1);
#endif
}

/// The bonded specimen of bench_cycle.cpp (bonded_lattice.hpp), settled for 300 steps.
std::unique_ptr<sim_t> specimen() {
  one_thread();
  auto s = std::make_unique<sim_t>();
  bench::build_bonded_lattice(*s);
  return s;
}

hfdem::flow::coupling_params<double> flow_params(bool reidentify) {
  return {.fluid = {.bulk_modulus = 1e7, .viscosity = 1e-3},
          .initial_pressure = 1e5,
          .gap_tolerance = 1e-9,
          .reidentify = reidentify};
}
const law::params aperture{.residual_aperture = 1e-6, .half_closure_force = 1e3, .tension_multiplier = 1};

/// A specimen with its coupling (schedule given), built once per configuration.
template <class Flow>
struct rig {
  std::unique_ptr<sim_t> sim = specimen();
  std::unique_ptr<Flow> flow;
  rig(hfdem::flow::coupling_schedule sch, bool reidentify) {
    flow = std::make_unique<Flow>(*sim, flow_params(reidentify), aperture, sch);
    flow->advance(1e-6);   // first cycle (allocations, pattern analysis) outside the timing
  }
  template <class SP>
  rig(hfdem::flow::coupling_schedule sch, bool reidentify, const SP& solver_params) {
    flow = std::make_unique<Flow>(*sim, flow_params(reidentify), aperture, sch, solver_params);
    flow->advance(1e-6);
  }
};

rig<explicit_flow>& explicit_lock() {
  static rig<explicit_flow> r(hfdem::flow::lock_step{}, false);
  return r;
}
rig<explicit_flow>& explicit_lock_reid() {
  static rig<explicit_flow> r(hfdem::flow::lock_step{}, true);
  return r;
}
rig<implicit_flow>& implicit_sub() {
  static rig<implicit_flow> r(hfdem::flow::sub_cycled{.n_mech = 1}, false);
  return r;
}
// the same with the direct LDL^T solve instead of the default pcg (implicit_solver.hpp)
rig<implicit_flow>& implicit_sub_direct() {
  static rig<implicit_flow> r(hfdem::flow::sub_cycled{.n_mech = 1}, false,
                              hfdem::flow::implicit_params<double>{.method = hfdem::flow::implicit_method::direct});
  return r;
}

void counters(benchmark::State& state, const sim_t& sim, const hfdem::flow::domain_network<double>& net) {
  state.counters["particles"] = double(sim.particles.size());
  state.counters["contacts"] = double(sim.contacts.size());
  state.counters["domains"] = double(net.num_domains());
  state.counters["pipes"] = double(net.num_pipes());
}

void BM_mechanical_step(benchmark::State& state) {
  auto& r = explicit_lock();
  one_thread();
  for (auto _ : state) r.sim->step();
  counters(state, *r.sim, r.flow->network());
}
BENCHMARK(BM_mechanical_step)->Unit(benchmark::kMillisecond)->UseRealTime();

// Linear-solve counters of the implicit solver over the benchmark's steps (implicit_stats).
template <class Flow>
void solve_counters(benchmark::State& state, Flow& flow) {
  const auto& s = flow.solver().stats();
  const double n = double(std::max<std::uint64_t>(s.steps, 1));
  state.counters["cg_iterations"] = double(s.cg_iterations) / n;
  state.counters["fallbacks"] = double(s.fallbacks);
  if constexpr (requires { s.factorisations; }) state.counters["factorisations"] = double(s.factorisations) / n;
}

// A flow step repeated on the same disc positions (invalidate_geometry: the geometry is
// recomputed every time, the conductances stay those of one configuration).
template <class Rig>
void flow_step_same_positions(benchmark::State& state, Rig& r, double dt) {
  one_thread();
  if constexpr (requires { r.flow->solver().reset_stats(); }) r.flow->solver().reset_stats();
  for (auto _ : state) {
    r.flow->invalidate_geometry();
    r.flow->flow_step(dt > 0 ? dt : r.sim->dt);
  }
  counters(state, *r.sim, r.flow->network());
  if constexpr (requires { r.flow->solver().stats(); }) solve_counters(state, *r.flow);
}

// A flow step after the discs moved: volumes, apertures, conductances, solver, forces.
void BM_flow_step_explicit(benchmark::State& state) { flow_step_same_positions(state, explicit_lock(), 0); }
BENCHMARK(BM_flow_step_explicit)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_flow_step_explicit_reidentify(benchmark::State& state) {
  auto& r = explicit_lock_reid();
  one_thread();
  const double dt = r.sim->dt;
  for (auto _ : state) {
    r.flow->invalidate_geometry();
    r.flow->flow_step(dt);
  }
  counters(state, *r.sim, r.flow->network());
  state.counters["splits"] = double(r.flow->reidentification().splits);
  state.counters["skipped"] = double(r.flow->reidentification().skipped);
}
BENCHMARK(BM_flow_step_explicit_reidentify)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_flow_step_implicit(benchmark::State& state) { flow_step_same_positions(state, implicit_sub(), 1e-4); }
BENCHMARK(BM_flow_step_implicit)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_flow_step_implicit_direct(benchmark::State& state) { flow_step_same_positions(state, implicit_sub_direct(), 1e-4); }
BENCHMARK(BM_flow_step_implicit_direct)->Unit(benchmark::kMillisecond)->UseRealTime();

// The flow steps above with one mechanical step (not timed) before each: the discs moved, so the
// apertures and conductances are those of a new configuration (on this specimen 2-7 % of the
// pipes switch between the compression and the open branch of the residual-closure law every
// mechanical step: bonded neighbours with a gap near zero normal force, docs/flow.md).
template <class Rig>
void flow_step_after_mech(benchmark::State& state, Rig& r, double dt) {
  one_thread();
  if constexpr (requires { r.flow->solver().reset_stats(); }) r.flow->solver().reset_stats();
  for (auto _ : state) {
    state.PauseTiming();
    r.sim->step();
    state.ResumeTiming();
    r.flow->flow_step(dt > 0 ? dt : r.sim->dt);
  }
  counters(state, *r.sim, r.flow->network());
  if constexpr (requires { r.flow->solver().stats(); }) solve_counters(state, *r.flow);
}
void BM_flow_step_explicit_moved(benchmark::State& state) { flow_step_after_mech(state, explicit_lock(), 0); }
BENCHMARK(BM_flow_step_explicit_moved)->Unit(benchmark::kMillisecond)->UseRealTime();
void BM_flow_step_implicit_moved(benchmark::State& state) { flow_step_after_mech(state, implicit_sub(), 1e-4); }
BENCHMARK(BM_flow_step_implicit_moved)->Unit(benchmark::kMillisecond)->UseRealTime();
void BM_flow_step_implicit_direct_moved(benchmark::State& state) { flow_step_after_mech(state, implicit_sub_direct(), 1e-4); }
BENCHMARK(BM_flow_step_implicit_direct_moved)->Unit(benchmark::kMillisecond)->UseRealTime();
// pcg_ldlt (implicit_solver.hpp), on the same positions and after a mechanical step
rig<implicit_flow>& implicit_sub_ldlt() {
  static rig<implicit_flow> r(hfdem::flow::sub_cycled{.n_mech = 1}, false,
                              hfdem::flow::implicit_params<double>{.method = hfdem::flow::implicit_method::pcg_ldlt});
  return r;
}
void BM_flow_step_implicit_ldlt(benchmark::State& state) { flow_step_same_positions(state, implicit_sub_ldlt(), 1e-4); }
BENCHMARK(BM_flow_step_implicit_ldlt)->Unit(benchmark::kMillisecond)->UseRealTime();
void BM_flow_step_implicit_ldlt_moved(benchmark::State& state) { flow_step_after_mech(state, implicit_sub_ldlt(), 1e-4); }
BENCHMARK(BM_flow_step_implicit_ldlt_moved)->Unit(benchmark::kMillisecond)->UseRealTime();

// The implicit solve alone (pcg at its default tolerance, or direct) for flow steps of
// dt = Arg x 1e-6 s: CG iterations grow as sqrt(dt / dt_explicit) (implicit_solver.hpp).
template <hfdem::flow::implicit_method M>
void BM_part_implicit_solve(benchmark::State& state) {
  auto& r = explicit_lock();
  one_thread();
  const auto& net = r.flow->network();
  auto st = r.flow->state();
  hfdem::flow::implicit_solver<double> s({.method = M});
  const double dt = double(state.range(0)) * 1e-6;
  s.step(net, st, dt);   // pattern analysis outside the timing
  s.reset_stats();
  for (auto _ : state) {
    st.source[net.num_domains() / 2] = (s.stats().steps % 2 ? 1e-9 : -1e-9);   // the pressures change every step
    s.step(net, st, dt);
  }
  hfdem::flow::explicit_solver<double> ex;
  state.counters["dt_over_explicit"] = dt / ex.critical_dt(net, st);
  state.counters["cg_iterations"] = double(s.stats().cg_iterations) / double(std::max<std::uint64_t>(s.stats().steps, 1));
  state.counters["fallbacks"] = double(s.stats().fallbacks);
}
BENCHMARK(BM_part_implicit_solve<hfdem::flow::implicit_method::pcg>)->Arg(1)->Arg(10)->Arg(100)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_part_implicit_solve<hfdem::flow::implicit_method::direct>)->Arg(100)->Unit(benchmark::kMillisecond)->UseRealTime();

// Parts of the explicit flow step, on copies of the coupling's network and state.
void BM_part_volumes(benchmark::State& state) {
  auto& r = explicit_lock();
  one_thread();
  auto net = r.flow->network();
  const auto x = std::span<const hfdem::vec<hfdem::dim2>>(r.sim->particles.position);
  const auto rad = std::span<const double>(r.sim->particles.radius);
  for (auto _ : state) {
    net.update_volumes(x, rad);
    benchmark::DoNotOptimize(net.volumes().data());
  }
}
BENCHMARK(BM_part_volumes)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_part_conductances(benchmark::State& state) {
  auto& r = explicit_lock();
  one_thread();
  const auto& net = r.flow->network();
  auto st = r.flow->state();
  const auto x = std::span<const hfdem::vec<hfdem::dim2>>(r.sim->particles.position);
  const auto rad = std::span<const double>(r.sim->particles.radius);
  for (auto _ : state) {
    hfdem::flow::update_conductances<law>(net, st, aperture, r.flow->aperture_inputs(), x, rad);
    benchmark::DoNotOptimize(st.conductance.data());
  }
}
BENCHMARK(BM_part_conductances)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_part_explicit_solve(benchmark::State& state) {
  auto& r = explicit_lock();
  one_thread();
  const auto& net = r.flow->network();
  auto st = r.flow->state();
  hfdem::flow::explicit_solver<double> s;
  const double dt = r.sim->dt;
  for (auto _ : state) benchmark::DoNotOptimize(s.step(net, st, dt));
}
BENCHMARK(BM_part_explicit_solve)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_part_pressure_forces(benchmark::State& state) {
  auto& r = explicit_lock();
  one_thread();
  const auto& net = r.flow->network();
  const auto x = std::span<const hfdem::vec<hfdem::dim2>>(r.sim->particles.position);
  const auto rad = std::span<const double>(r.sim->particles.radius);
  std::vector<hfdem::vec<hfdem::dim2>> F(x.size(), hfdem::vec<hfdem::dim2>::Zero());
  for (auto _ : state) {
    hfdem::flow::add_pressure_forces<double>(net, x, rad, r.flow->state().pressure, F);
    benchmark::DoNotOptimize(F.data());
  }
}
BENCHMARK(BM_part_pressure_forces)->Unit(benchmark::kMillisecond)->UseRealTime();

// Whole cycles: lock_step (1 mechanical + 1 explicit flow step of the mechanical dt), and
// sub_cycled{1} with an implicit flow step of 1e-4 s.
void BM_cycle_lock_step_explicit(benchmark::State& state) {
  auto& r = explicit_lock();
  one_thread();
  for (auto _ : state) r.flow->advance();
  counters(state, *r.sim, r.flow->network());
}
BENCHMARK(BM_cycle_lock_step_explicit)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_cycle_lock_step_explicit_reidentify(benchmark::State& state) {
  auto& r = explicit_lock_reid();
  one_thread();
  for (auto _ : state) r.flow->advance();
  counters(state, *r.sim, r.flow->network());
}
BENCHMARK(BM_cycle_lock_step_explicit_reidentify)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_cycle_sub_cycled_implicit(benchmark::State& state) {
  auto& r = implicit_sub();
  one_thread();
  r.flow->solver().reset_stats();
  for (auto _ : state) r.flow->advance(1e-4);
  counters(state, *r.sim, r.flow->network());
  solve_counters(state, *r.flow);
}
BENCHMARK(BM_cycle_sub_cycled_implicit)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_cycle_sub_cycled_implicit_direct(benchmark::State& state) {
  auto& r = implicit_sub_direct();
  one_thread();
  for (auto _ : state) r.flow->advance(1e-4);
  counters(state, *r.sim, r.flow->network());
}
BENCHMARK(BM_cycle_sub_cycled_implicit_direct)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
