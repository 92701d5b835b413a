// SPDX-License-Identifier: MIT
/// \file Numerical twin of the uniaxial (UCS) and biaxial (confined) compression tests
/// (MODEL.md §7, SPEC.md §2) on a specimen made by specimen::generate. The bottom and top
/// walls of the vessel become platens closing at a constant axial strain rate per cycle (each
/// moves half of it, the speed ramped up smoothly; density-scaled quasi-static cycling,
/// MODEL.md §1.5); the lateral walls are servo-held at sigma_3 (biaxial) or parked out of
/// reach (UCS, sigma_3 = 0). Measured: sigma_1 = mean platen force / (current width x t),
/// epsilon_1 = -dH/H_0 from the platen positions, epsilon_2 = -dW/W_0 from the lateral walls
/// (biaxial) or from gauge discs, the discs that touched the lateral walls when they were
/// removed (UCS). Stops after the peak at a set drop of sigma_1 - sigma_3 (stop_params).
/// Checkpoint / restart of the loading loop: the `loading_checkpoint` hook (history.hpp);
/// put_result / get_result store a finished test's outcome.
#pragma once
#include <hfdem/core/crack_log.hpp>
#include <hfdem/core/error.hpp>
#include <hfdem/lab/guards.hpp>
#include <hfdem/lab/history.hpp>
#include <hfdem/lab/rig.hpp>
#include <hfdem/model/simulation.hpp>
#include <hfdem/specimen/genesis.hpp>
#include <hfdem/specimen/vessel.hpp>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace hfdem::lab {

/// Settings of a UCS / biaxial test. Stresses [Pa] compression +.
struct uniaxial_params {
  double confinement = 0;    ///< sigma_3 [Pa], >= 0; 0: UCS (lateral walls removed)
  loading_params loading{};  ///< platen strain rate per cycle and its ramp
  stop_params stop{};        ///< post-peak drop, strain and cycle caps, recording interval
  /// Servo speed cap of the lateral walls while loading: wall travel per cycle / R_min [-], > 0.
  double lateral_travel = 2e-3;
  /// Cycle cap of the release (UCS: lateral walls removed) before loading [-], >= 0.
  std::uint64_t release_cycles = 3000;
  /// Equilibrium settings (tolerances, cycle caps, servo speed cap, R_min) of the confinement
  /// and release stages; r_min must be the specimen's smallest radius.
  specimen::genesis_params equilibrium{};
  /// sigma_1 - sigma_3 this test is expected to peak at [Pa] >= 0, for the peak-strain scaling
  /// of the rate (loading_params::cycles_to_peak); 0: unknown, the plain rate. Only the loading
  /// speed depends on it, never a measured figure directly.
  double expected_peak_deviator = 0;

  void validate() const {
    require_non_negative("confinement", confinement);
    require_non_negative("expected_peak_deviator", expected_peak_deviator);
    loading.validate();
    stop.validate();
    require_positive("lateral_travel", lateral_travel);
    equilibrium.validate();
  }
};

/// Outcome of a UCS / biaxial test.
struct uniaxial_result {
  test_history history;          ///< stress–strain record from the start of loading
  stop_reason reason = stop_reason::step_cap;
  double confinement = 0;        ///< requested sigma_3 [Pa]
  double peak_stress = 0;        ///< peak sigma_1 [Pa] (UCS when sigma_3 = 0)
  double initial_height = 0;     ///< H_0 at the start of loading [m]
  double initial_width = 0;      ///< W_0 at the start of loading [m]
  std::size_t cracks_before = 0; ///< bonds broken before loading (confinement, release) [-]
  specimen::stage_report preparation{};  ///< the confinement (biaxial) or release (UCS) stage
  std::uint64_t steps = 0;       ///< loading cycles
  /// Maxima of the divergence guards' quantities over the loading (guards.hpp), since its start
  /// or, for a resumed test, its resume (not checkpointed).
  guard_margins divergence{};
};

/// A test's outcome in checkpoint sections `name.*` (and back).
inline void put_result(io::archive_writer& w, const std::string& name, const uniaxial_result& o) {
  put_history(w, name + ".history", o.history);
  w.put(name + ".values", std::vector<double>{double(static_cast<int>(o.reason)), o.confinement, o.peak_stress,
                                              o.initial_height, o.initial_width, double(o.cracks_before),
                                              double(o.steps)});
  w.put_scalar(name + ".preparation", o.preparation);
}
inline void get_result(const io::archive_reader& r, const std::string& name, uniaxial_result& o) {
  o.history = get_history(r, name + ".history");
  const auto v = r.get<double>(name + ".values");
  if (v.size() != 7) throw io::checkpoint_error("hfdem: checkpoint '" + r.path() + "' refused: bad '" + name + "'");
  o.reason = static_cast<stop_reason>(int(v[0]));
  o.confinement = v[1];
  o.peak_stress = v[2];
  o.initial_height = v[3];
  o.initial_width = v[4];
  o.cracks_before = std::size_t(v[5]);
  o.steps = std::uint64_t(v[6]);
  o.preparation = r.get_scalar<specimen::stage_report>(name + ".preparation");
}

/// The platen rate factor after the first crack (loading_params::peak_rate_factor) fixed at
/// this sample, the first recorded one that shows a crack.
inline double rate_factor_at(const uniaxial_params& p, const test_sample& s) {
  return p.loading.peak_rate_factor(p.expected_peak_deviator, s.axial_stress - p.confinement, s.axial_strain);
}
/// The rate factor a finished (or running) test with these settings loaded at after its first
/// crack, read from its record (1 before any crack or without the scaling).
inline double rate_factor_of(const test_history& h, const uniaxial_params& p) {
  for (const auto& s : h.samples)
    if (s.cracks_tension + s.cracks_shear > 0) return rate_factor_at(p, s);
  return 1.0;
}

/// \brief Runs a UCS (confinement 0) or biaxial test on the specimen in `vessel` (from
/// specimen::generate: servos active at sigma_0). The simulation is consumed: afterwards the
/// platen servos are detached (rig.hpp detach_servo). `ck`: checkpoint hook / resume
/// (history.hpp loading_checkpoint).
template <class M>
uniaxial_result run_uniaxial(simulation<M>& sim, const specimen::rectangle_vessel& v, const uniaxial_params& p,
                             const loading_checkpoint& ck = {}) {
  static_assert(std::is_same_v<typename M::dimension, dim2>, "run_uniaxial: 2D only");
  using R = specimen::rectangle_vessel;
  using vec_t = vec<dim2, typename M::scalar>;
  p.validate();
  uniaxial_result out;
  out.confinement = p.confinement;
  const bool ucs = !(p.confinement > 0);
  const double r_min = p.equilibrium.r_min;
  std::vector<std::uint32_t> gauge_left, gauge_right;
  double w_release = 0;
  // loop state (checkpointed)
  double h0 = 0, w0 = 0, gauge0 = 0;
  std::size_t t0 = 0, s0 = 0;
  std::uint64_t k = 0;
  std::uint64_t moving = 0;  // cycles with the platens moving (the ramp counts these)
  double applied = 0;        // strain applied in the current increment (incremental loading)
  if (ck.resume) {
    const auto& r = *ck.resume;
    get_result(r, "test.result", out);
    gauge_left = r.get<std::uint32_t>("test.gauge_left");
    gauge_right = r.get<std::uint32_t>("test.gauge_right");
    const auto x = r.get<double>("test.values");
    const auto n = r.get<std::uint64_t>("test.counts");
    if (x.size() != 4 || n.size() != 4 || (ucs && (gauge_left.empty() || gauge_right.empty())))
      throw io::checkpoint_error("hfdem: checkpoint '" + r.path() + "' refused: bad 'test.*' of a uniaxial test");
    h0 = x[0], w0 = x[1], gauge0 = x[2], applied = x[3];
    k = n[0], moving = n[1], t0 = std::size_t(n[2]), s0 = std::size_t(n[3]);
  } else if (ucs) {
    // Gauge discs: those touching the lateral walls now (MODEL.md §7 "gauge discs when no walls").
    for (std::size_t c = 0; c < sim.wall_contacts.size(); ++c) {
      if (!(sim.wall_contacts.fn[c] > 0)) continue;
      const auto [w, i] = sim.wall_contacts.pair[c];
      if (w == v.wall[R::left]) gauge_left.push_back(i);
      if (w == v.wall[R::right]) gauge_right.push_back(i);
    }
    if (gauge_left.empty() || gauge_right.empty())
      throw_invalid("discs touching the lateral walls (UCS gauges)", double(std::min(gauge_left.size(), gauge_right.size())),
                    "[1, inf)");
    w_release = specimen::box_of(sim, v).width();
    specimen::freeze_vessel(sim, v);
    const double far = 0.5 * specimen::box_of(sim, v).width();
    park_wall(sim, v, R::left, far);
    park_wall(sim, v, R::right, far);
    out.preparation = relax(sim, v, p.equilibrium, p.release_cycles);
  } else {
    out.preparation = specimen::install_confinement(sim, v, p.confinement, p.confinement, p.equilibrium);
  }
  if (!ck.resume) out.cracks_before = sim.cracks.size();

  auto mean_x = [&](const std::vector<std::uint32_t>& ids) {
    double s = 0;
    for (auto i : ids) s += double(sim.particles.position[i].x());
    return s / double(ids.size());
  };
  auto width_now = [&] {
    return ucs ? mean_x(gauge_right) - mean_x(gauge_left) : wall_x(sim, v, R::right) - wall_x(sim, v, R::left);
  };
  if (!ck.resume) {
    h0 = wall_y(sim, v, R::top) - wall_y(sim, v, R::bottom);
    w0 = ucs ? w_release : width_now();  // UCS: the vessel width at release
    gauge0 = width_now();
    out.initial_height = h0;
    out.initial_width = w0;
    for (std::size_t s : {R::bottom, R::top}) detach_servo(sim, v, s);
    if (!ucs) {
      for (std::size_t s : {R::left, R::right}) {
        auto& sv = sim.servos[v.servo[s]];
        sv.active = true;
        sv.p.target_stress = p.confinement;
        sv.p.max_velocity = p.lateral_travel * r_min / double(sim.dt > 0 ? sim.dt : 1);
      }
    }
    out.history.reference = p.confinement;
    t0 = sim.cracks.count(failure_mode::tension);
    s0 = sim.cracks.count(failure_mode::shear);
  }
  // The deviator starts near 0 in a confined test: its noise must not count as a peak.
  stop_params stop = p.stop;
  stop.min_peak = std::max(stop.min_peak, p.confinement);
  const double thickness = double(sim.particles.thickness);

  auto sample = [&](std::uint64_t k) {
    test_sample s;
    s.step = k;
    const double h = wall_y(sim, v, R::top) - wall_y(sim, v, R::bottom);
    s.axial_strain = (h0 - h) / h0;  // MODEL.md §7 epsilon_1 = dH/H_0 (shortening +)
    const double wn = width_now();
    s.lateral_strain = -(wn - gauge0) / w0;  // MODEL.md §7 epsilon_2 = dW/W_0 (widening -)
    const double width = w0 + (wn - gauge0);
    s.force = platen_force(sim, v);
    s.axial_stress = s.force / (width * thickness);  // MODEL.md §7 sigma_1 = mean platen stress
    if (!ucs)
      s.lateral_stress = 0.5 * (double(sim.walls[v.wall[R::left]].normal_force) +
                                double(sim.walls[v.wall[R::right]].normal_force)) / (h * thickness);
    s.cracks_tension = sim.cracks.count(failure_mode::tension) - t0;
    s.cracks_shear = sim.cracks.count(failure_mode::shear) - s0;
    return s;
  };
  if (!ck.resume) out.history.add(sample(0));
  out.reason = stop_reason::step_cap;
  const auto& lp = p.loading;
  // Rate factor after the first crack (loading_params::cycles_to_peak), fixed at the first
  // recorded sample that shows a crack; a resumed test finds the same sample in its record.
  double after_crack = 1.0;
  bool factor_fixed = false;
  auto fix_factor = [&](const test_sample& s) {
    if (factor_fixed || s.cracks_tension + s.cracks_shear == 0) return;
    after_crack = rate_factor_at(p, s);
    factor_fixed = true;
  };
  for (const auto& s : out.history.samples) fix_factor(s);
  auto set_platens = [&](double strain_per_cycle) {
    const double dt = double(sim.dt > 0 ? sim.dt : 1);
    const double vel = 0.5 * h0 * strain_per_cycle / dt;  // each end moves half
    sim.walls[v.wall[R::top]].velocity = vec_t(0, -vel);
    sim.walls[v.wall[R::bottom]].velocity = vec_t(0, vel);
  };
  auto state = [&](io::archive_writer& w) {
    put_result(w, "test.result", out);
    w.put("test.gauge_left", gauge_left);
    w.put("test.gauge_right", gauge_right);
    w.put("test.values", std::vector<double>{h0, w0, gauge0, applied});
    w.put("test.counts", std::vector<std::uint64_t>{k, moving, t0, s0});
  };
  guard_watch watch;  // divergence guards at every sample (guards.hpp)
  watch.start(sim);
  while (k < stop.max_steps) {
    const bool cracked = sim.cracks.size() > out.cracks_before;
    const double rate = lp.rate(moving, cracked) * (cracked ? after_crack : 1.0);
    if (!lp.incremental()) {
      set_platens(rate);
      sim.step();
      ++k;
      ++moving;
      if (k % stop.record_interval != 0) continue;
    } else {
      // Strain-controlled: close by `increment`, then hold until the network is in equilibrium.
      const double d = std::min(rate, lp.increment - applied);
      set_platens(d);
      sim.step();
      ++k;
      ++moving;
      applied += d;
      if (applied < lp.increment * (1 - 1e-9)) continue;
      applied = 0;
      set_platens(0);
      for (std::uint64_t held = 0; held < lp.hold_cycles && k < stop.max_steps;) {
        const std::uint64_t n = std::min({lp.hold_check, lp.hold_cycles - held, stop.max_steps - k});
        sim.run(n);
        k += n;
        held += n;
        if (specimen::network_force_ratio(sim, p.equilibrium.floater_contacts) < lp.hold_ufr) break;
      }
    }
    out.history.add(sample(k));
    watch.at_sample(sim, stop.divergence, ucs ? "UCS" : "biaxial", k, out.history.samples.back(), p.confinement,
                    [&] { return specimen::network_force_ratio(sim, p.equilibrium.floater_contacts); });
    out.divergence = watch.margins;
    fix_factor(out.history.samples.back());
    if (out.history.dropped(stop)) {
      out.reason = stop_reason::post_peak_drop;
      break;
    }
    if (out.history.samples.back().axial_strain >= stop.max_strain) {
      out.reason = stop_reason::strain_cap;
      break;
    }
    if (ck.at_sample) ck.at_sample(k, state);
  }
  for (std::size_t s : {R::bottom, R::top}) sim.walls[v.wall[s]].velocity.setZero();
  out.steps = k;
  out.peak_stress = out.history.peak_axial_stress();
  return out;
}

}  // namespace hfdem::lab
