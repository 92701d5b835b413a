// SPDX-License-Identifier: MIT
/// \file Numerical twin of the Brazilian disc test (MODEL.md §7, ISRM) on a specimen made by
/// specimen::generate: a disc of diameter D is carved from the rectangle (every disc not
/// wholly inside the circle, or beyond the optional flats, is removed; then rim discs left on
/// fewer than two bonds), the lateral walls are parked out of reach, the bottom and top walls
/// are brought into touch with the disc and become platens with friction, closing at a
/// constant rate (diametral strain per cycle, speed ramped up smoothly). Recorded: axial stress
/// = 2F/(pi D t) (the ISRM tensile stress at the centre, F = mean platen force; x Wang et al.'s
/// k with flats), axial strain = platen approach / D. Stops after the peak at a set drop (the
/// split); the Brazilian tensile strength is the peak of the record. Checkpoint / restart of
/// the loading loop: the `loading_checkpoint` hook (history.hpp); put_result / get_result
/// store a finished test's outcome.
#pragma once
#include <hfdem/analysis/macro_properties.hpp>
#include <hfdem/core/crack_log.hpp>
#include <hfdem/core/error.hpp>
#include <hfdem/lab/history.hpp>
#include <hfdem/lab/rig.hpp>
#include <hfdem/model/simulation.hpp>
#include <hfdem/specimen/genesis.hpp>
#include <hfdem/specimen/vessel.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace hfdem::lab {

/// Settings of a Brazilian test.
struct brazilian_params {
  /// Disc diameter D as a fraction of the shorter side of the specimen [-] in (0, 1].
  double diameter_fraction = 1.0;
  /// Loading angle 2a of a flattened disc [deg] in [0, 60] (Wang et al. 2004): the discs beyond
  /// two flats at y = +-(D/2) cos a are removed too, so each platen bears on a band of discs
  /// instead of the one or two extreme ones. 0: the round disc of the ISRM formula (the
  /// default; with platen friction it needs no flats, docs/calibration.md).
  double loading_angle = 0;
  /// Friction coefficient of the platens [-] >= 0 (the walls' linear law `fric`; the vessel's
  /// walls are frictionless; steel on rock 0.2-0.6). Frictionless platens leave the disc free
  /// to roll and slide on its one or two extreme discs: the force then falls without a bond
  /// breaking, and the strength scattered 3-10x between seeds (docs/calibration.md "Brazilian
  /// test: platen friction, loose rim discs and the stop").
  double platen_friction = 0.5;
  /// After carving, discs with fewer intact bonds than this are removed (repeatedly) [-] >= 0:
  /// a rim disc on one bond under a platen turns away and drops the load with no bond broken
  /// (remove_loose_discs). 0 keeps every carved disc.
  int rim_min_bonds = 2;
  loading_params loading{};  ///< diametral strain rate per cycle and its ramp
  /// Stops after a 20 % drop with at least 10 bonds broken in it: the split of the disc (a
  /// crack across a fifth of the about 50 discs of a SPEC-size diameter at least). The discs
  /// under the platens break a few bonds before the split, each a drop of a few per cent (a 5 %
  /// rule stopped there), and a disc giving way under a platen can drop the load by 20 % with
  /// two or three breaks; flat platens keep loading the two halves after the split, so the
  /// rule must not wait long.
  stop_params stop{.post_peak_fraction = 0.8, .min_breaks_in_drop = 10};
  std::uint64_t release_cycles = 3000;  ///< cycle cap of the relaxation after carving [-], >= 0
  specimen::genesis_params equilibrium{};

  void validate() const {
    require_open("diameter_fraction", diameter_fraction, 0, 1.0 + 1e-12);
    require_closed("loading_angle", loading_angle, 0, 60);
    require_non_negative("platen_friction", platen_friction);
    if (rim_min_bonds < 0) throw_invalid("rim_min_bonds", rim_min_bonds, "[0, inf)");
    loading.validate();
    stop.validate();
    equilibrium.validate();
  }
};

/// Outcome of a Brazilian test.
struct brazilian_result {
  test_history history;   ///< axial_stress = 2F/(pi D t), axial_strain = platen approach / D
  stop_reason reason = stop_reason::step_cap;
  double diameter = 0;           ///< D [m]
  double peak_force = 0;         ///< [N]
  double tensile_strength = 0;   ///< k 2 F_peak/(pi D t) [Pa] (analysis::brazilian_tensile_strength, k of the flats)
  std::size_t discs = 0;         ///< discs in the carved disc [-]
  std::size_t loose_removed = 0;  ///< discs removed after carving: fewer than rim_min_bonds bonds [-]
  std::size_t cracks_before = 0;
  specimen::stage_report preparation{};
  std::uint64_t steps = 0;
  /// Maxima of the divergence guards' quantities over the loading (guards.hpp), since its start
  /// or, for a resumed test, its resume (not checkpointed).
  guard_margins divergence{};
};

/// A test's outcome in checkpoint sections `name.*` (and back).
inline void put_result(io::archive_writer& w, const std::string& name, const brazilian_result& o) {
  put_history(w, name + ".history", o.history);
  w.put(name + ".values", std::vector<double>{double(static_cast<int>(o.reason)), o.diameter, o.peak_force,
                                              o.tensile_strength, double(o.discs), double(o.cracks_before),
                                              double(o.steps)});
  w.put_scalar(name + ".preparation", o.preparation);
}
inline void get_result(const io::archive_reader& r, const std::string& name, brazilian_result& o) {
  o.history = get_history(r, name + ".history");
  const auto v = r.get<double>(name + ".values");
  if (v.size() != 7) throw io::checkpoint_error("hfdem: checkpoint '" + r.path() + "' refused: bad '" + name + "'");
  o.reason = static_cast<stop_reason>(int(v[0]));
  o.diameter = v[1];
  o.peak_force = v[2];
  o.tensile_strength = v[3];
  o.discs = std::size_t(v[4]);
  o.cracks_before = std::size_t(v[5]);
  o.steps = std::uint64_t(v[6]);
  o.preparation = r.get_scalar<specimen::stage_report>(name + ".preparation");
}

/// Removes, until none is left, every disc with fewer than `min_bonds` intact bonds to other
/// discs (carving cuts the bonds of rim discs to their removed neighbours; a rim disc hanging on
/// one bond under a platen turns out of the way and the load falls with no bond broken). Laws
/// without bonds: none removed. Returns the count removed.
template <class M>
std::size_t remove_loose_discs(simulation<M>& sim, int min_bonds) {
  using law = typename simulation<M>::contact_law;
  if constexpr (!requires(const typename law::state& st) { { law::intact(st) } -> std::convertible_to<bool>; }) {
    (void)sim, (void)min_bonds;
    return 0;
  } else {
    std::size_t removed = 0;
    for (;;) {
      std::vector<int> bonds(sim.particles.size(), 0);
      for (std::size_t c = 0; c < sim.contacts.size(); ++c)  // a replaced contact's state is not used
        if (!(sim.contacts.flags[c] & contact_replaced) && law::intact(sim.contacts.state[c]))
          ++bonds[sim.contacts.pair[c].i], ++bonds[sim.contacts.pair[c].j];
      std::vector<bool> keep(sim.particles.size());
      std::size_t drop = 0;
      for (std::size_t i = 0; i < keep.size(); ++i) drop += !(keep[i] = bonds[i] >= min_bonds);
      if (drop == 0 || drop == keep.size()) return removed;
      sim.remove_particles(keep);
      removed += drop;
    }
  }
}

/// \brief Carves the disc and runs the Brazilian test (the simulation is consumed). `ck`:
/// checkpoint hook / resume (history.hpp loading_checkpoint).
template <class M>
brazilian_result run_brazilian(simulation<M>& sim, const specimen::rectangle_vessel& v, const brazilian_params& p,
                               const loading_checkpoint& ck = {}) {
  static_assert(std::is_same_v<typename M::dimension, dim2>, "run_brazilian: 2D only");
  using R = specimen::rectangle_vessel;
  using vec_t = vec<dim2, typename M::scalar>;
  p.validate();
  brazilian_result out;
  double gap0 = 0;
  std::size_t t0 = 0, s0 = 0;
  std::uint64_t k0 = 0;
  if (ck.resume) {
    const auto& r = *ck.resume;
    get_result(r, "test.result", out);
    const auto x = r.get<double>("test.values");
    const auto n = r.get<std::uint64_t>("test.counts");
    if (x.size() != 1 || n.size() != 3)
      throw io::checkpoint_error("hfdem: checkpoint '" + r.path() + "' refused: bad 'test.*' of a Brazilian test");
    gap0 = x[0];
    k0 = n[0], t0 = std::size_t(n[1]), s0 = std::size_t(n[2]);
  } else {
    const auto box = specimen::box_of(sim, v);
    const double cx = 0.5 * (box.x0 + box.x1), cy = 0.5 * (box.y0 + box.y1);
    const double radius = 0.5 * p.diameter_fraction * std::min(box.width(), box.height());
    out.diameter = 2 * radius;
    constexpr double deg = 3.14159265358979323846 / 180.0;
    const double flat = radius * std::cos(0.5 * p.loading_angle * deg);  // half the distance between the flats
    specimen::freeze_vessel(sim, v);
    std::vector<bool> keep(sim.particles.size());
    for (std::size_t i = 0; i < sim.particles.size(); ++i) {
      const double dx = double(sim.particles.position[i].x()) - cx, dy = double(sim.particles.position[i].y()) - cy;
      const double r = double(sim.particles.radius[i]);
      keep[i] = std::hypot(dx, dy) + r <= radius && std::abs(dy) + r <= flat;
    }
    sim.remove_particles(keep);
    out.loose_removed = remove_loose_discs(sim, p.rim_min_bonds);
    if constexpr (requires { sim.settings.wall.fric; }) sim.settings.wall.fric = p.platen_friction;
    else if (p.platen_friction > 0) throw_invalid("platen_friction (the wall law has no fric)", p.platen_friction, "0");
    out.discs = sim.particles.size();
    park_wall(sim, v, R::left, box.width());
    park_wall(sim, v, R::right, box.width());
    double y0 = std::numeric_limits<double>::infinity(), y1 = -y0;
    for (std::size_t i = 0; i < sim.particles.size(); ++i) {
      const double y = sim.particles.position[i].y(), r = sim.particles.radius[i];
      y0 = std::min(y0, y - r);
      y1 = std::max(y1, y + r);
    }
    // Platens touching the extreme discs, no load yet.
    sim.walls[v.wall[R::bottom]].translate(vec_t(0, y0 - wall_y(sim, v, R::bottom)));
    sim.walls[v.wall[R::top]].translate(vec_t(0, y1 - wall_y(sim, v, R::top)));
    sim.invalidate();
    out.preparation = relax(sim, v, p.equilibrium, p.release_cycles);
    out.cracks_before = sim.cracks.size();
    for (std::size_t s : {R::bottom, R::top}) detach_servo(sim, v, s);

    gap0 = wall_y(sim, v, R::top) - wall_y(sim, v, R::bottom);
    t0 = sim.cracks.count(failure_mode::tension);
    s0 = sim.cracks.count(failure_mode::shear);
  }
  const double thickness = double(sim.particles.thickness);
  constexpr double pi = 3.14159265358979323846;
  const double k_flat = analysis::flattened_brazilian_factor(p.loading_angle);
  auto sample = [&](std::uint64_t k) {
    test_sample s;
    s.step = k;
    s.axial_strain = (gap0 - (wall_y(sim, v, R::top) - wall_y(sim, v, R::bottom))) / out.diameter;
    s.force = platen_force(sim, v);
    // MODEL.md §7 (ISRM) T = 2F/(pi D t), times Wang et al.'s (2004) k for the flats
    s.axial_stress = k_flat * 2.0 * s.force / (pi * out.diameter * thickness);
    s.cracks_tension = sim.cracks.count(failure_mode::tension) - t0;
    s.cracks_shear = sim.cracks.count(failure_mode::shear) - s0;
    return s;
  };
  if (!ck.resume) out.history.add(sample(0));
  std::uint64_t kk = 0;
  const loading_checkpoint::state_writer state = [&](io::archive_writer& w) {
    put_result(w, "test.result", out);
    w.put("test.values", std::vector<double>{gap0});
    w.put("test.counts", std::vector<std::uint64_t>{kk, t0, s0});
  };
  const std::uint64_t k = run_loading(sim, p, "Brazilian", out, out.diameter, [&](double vel) {
    sim.walls[v.wall[R::top]].velocity = vec_t(0, -vel);
    sim.walls[v.wall[R::bottom]].velocity = vec_t(0, vel);
  }, sample, k0, [&](std::uint64_t kc) {
    kk = kc;
    if (ck.at_sample) ck.at_sample(kc, state);
  });
  for (std::size_t s : {R::bottom, R::top}) sim.walls[v.wall[s]].velocity.setZero();
  out.steps = k;
  out.peak_force = out.history.samples[out.history.peak_index].force;
  out.tensile_strength = out.history.peak_axial_stress();
  return out;
}

}  // namespace hfdem::lab
