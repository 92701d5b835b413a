// SPDX-License-Identifier: MIT
/// \file Shared pieces of the test rigs built on a generated specimen's rectangular vessel
/// (specimen/vessel.hpp, MODEL.md §5, §7): park a wall out of reach (lateral walls of a UCS or
/// Brazilian test, all walls of a direct tension test), hand a platen over from its servo to
/// velocity control, the mean normal force of two platens, and the settings every
/// quasi-static test shares (equilibrium tolerances, R_min for the servo speed cap), and the
/// continuous loading loop (resumable from a checkpoint, history.hpp loading_checkpoint).
#pragma once
#include <hfdem/boundary/servo.hpp>
#include <hfdem/core/error.hpp>
#include <hfdem/lab/guards.hpp>
#include <hfdem/lab/history.hpp>
#include <hfdem/model/simulation.hpp>
#include <hfdem/specimen/genesis.hpp>
#include <hfdem/specimen/vessel.hpp>

#include <cstddef>
#include <limits>

namespace hfdem::lab {

/// \brief Stops the servo of a vessel wall and moves the wall `distance` [m] away from the
/// specimen (against its inward direction) so no disc can touch it again.
template <class M>
void park_wall(simulation<M>& sim, const specimen::rectangle_vessel& v, std::size_t side, double distance) {
  require_positive("distance", distance);
  auto& sv = sim.servos[v.servo[side]];
  sv.active = false;
  auto& w = sim.walls[v.wall[side]];
  w.velocity.setZero();
  using vec_t = vec<typename M::dimension, typename M::scalar>;
  w.translate(vec_t(-typename M::scalar(distance) * sv.inward));
  sim.invalidate();
}

/// \brief Hands a vessel wall over to velocity control: its servo is detached (wall index set
/// to npos, so the simulation no longer overwrites the wall velocity; measurements through
/// specimen::wall_stresses are no longer valid for this vessel afterwards) and the wall is
/// left at rest.
template <class M>
void detach_servo(simulation<M>& sim, const specimen::rectangle_vessel& v, std::size_t side) {
  auto& sv = sim.servos[v.servo[side]];
  sv.active = false;
  sv.wall_index = boundary::servo<typename M::dimension, typename M::scalar>::npos;
  sim.walls[v.wall[side]].velocity.setZero();
}

/// Mean normal force on the bottom and top walls of the vessel (compression +) [N].
template <class M>
double platen_force(const simulation<M>& sim, const specimen::rectangle_vessel& v) {
  using R = specimen::rectangle_vessel;
  return 0.5 * (double(sim.walls[v.wall[R::bottom]].normal_force) + double(sim.walls[v.wall[R::top]].normal_force));
}

/// Vertical position of a horizontal vessel wall [m].
template <class M>
double wall_y(const simulation<M>& sim, const specimen::rectangle_vessel& v, std::size_t side) {
  return double(sim.walls[v.wall[side]].p0.y());
}
/// Horizontal position of a vertical vessel wall [m].
template <class M>
double wall_x(const simulation<M>& sim, const specimen::rectangle_vessel& v, std::size_t side) {
  return double(sim.walls[v.wall[side]].p0.x());
}

/// \brief Cycles until the load-bearing network is in equilibrium (specimen::equilibrate with
/// no servo targets left), at most `cycles`; returns the stage report.
template <class M>
specimen::stage_report relax(simulation<M>& sim, const specimen::rectangle_vessel& v,
                             const specimen::genesis_params& eq, std::uint64_t cycles) {
  return specimen::equilibrate(sim, v, eq, cycles, eq.stress_tolerance, [](const simulation<M>&) {});
}

/// \brief The continuous loading loop shared by the displacement-driven tests: each cycle
/// `drive(speed)` sets the loading speed [m per unit time] of each moving end (half of the
/// rate × `length`), the simulation steps, every record_interval cycles `sample(k)` is added to
/// `out.history`, and the loop stops after the post-peak drop, at the strain cap or at
/// max_steps (out.reason). Returns the cycles run. The loop starts at cycle `k` (a resumed
/// test) and calls at_sample(k) after each recorded sample that does not stop it (checkpoints).
/// Every sample is checked by the divergence guards (guards.hpp, p.stop.divergence; `test`
/// names the test in their message), their maxima kept in out.divergence.
template <class M, class P, class Out, class Drive, class Sample, class AtSample>
std::uint64_t run_loading(simulation<M>& sim, const P& p, const char* test, Out& out, double length, Drive&& drive,
                          Sample&& sample, std::uint64_t k, AtSample&& at_sample) {
  guard_watch watch;
  watch.start(sim);
  while (k < p.stop.max_steps) {
    const double dt = double(sim.dt > 0 ? sim.dt : 1);
    drive(0.5 * length * p.loading.rate(k, sim.cracks.size() > out.cracks_before) / dt);  // each end moves half
    sim.step();
    ++k;
    if (k % p.stop.record_interval != 0) continue;
    out.history.add(sample(k));
    watch.at_sample(sim, p.stop.divergence, test, k, out.history.samples.back(), 0.0,
                    [&] { return specimen::network_force_ratio(sim, p.equilibrium.floater_contacts); });
    out.divergence = watch.margins;
    if (out.history.dropped(p.stop)) {
      out.reason = stop_reason::post_peak_drop;
      break;
    }
    if (out.history.samples.back().axial_strain >= p.stop.max_strain) {
      out.reason = stop_reason::strain_cap;
      break;
    }
    at_sample(k);
  }
  return k;
}
template <class M, class P, class Out, class Drive, class Sample>
std::uint64_t run_loading(simulation<M>& sim, const P& p, const char* test, Out& out, double length, Drive&& drive,
                          Sample&& sample) {
  return run_loading(sim, p, test, out, length, drive, sample, 0, [](std::uint64_t) {});
}

}  // namespace hfdem::lab
