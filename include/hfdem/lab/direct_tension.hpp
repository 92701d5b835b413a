// SPDX-License-Identifier: MIT
/// \file Numerical twin of the direct (uniaxial) tension test (MODEL.md §7) on a specimen made
/// by specimen::generate: the vessel walls are parked out of reach and the specimen relaxes;
/// the discs in a band at each end become grips (all degrees of freedom fixed) that move apart
/// at a constant strain rate per cycle of the gauge length between them (speed ramped up
/// smoothly). Recorded with tension +: axial stress T = F / (W t) with F the mean pull on the
/// two grips (sum of the contact forces on the grip discs) and W the specimen width, axial
/// strain = change of grip separation / gauge length. Stops after the peak at a set drop.
/// Checkpoint / restart of the loading loop: the `loading_checkpoint` hook (history.hpp);
/// put_result / get_result store a finished test's outcome.
#pragma once
#include <hfdem/core/crack_log.hpp>
#include <hfdem/core/error.hpp>
#include <hfdem/lab/history.hpp>
#include <hfdem/lab/rig.hpp>
#include <hfdem/model/simulation.hpp>
#include <hfdem/specimen/genesis.hpp>
#include <hfdem/specimen/vessel.hpp>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace hfdem::lab {

/// Settings of a direct tension test.
struct direct_tension_params {
  /// Thickness of each grip band as a fraction of the specimen height [-] in (0, 0.4].
  double grip_fraction = 0.1;
  loading_params loading{};  ///< strain rate of the gauge length per cycle and its ramp
  stop_params stop{};        ///< post-peak drop, caps, recording interval
  std::uint64_t release_cycles = 3000;  ///< cycle cap of the release from the vessel [-], >= 0
  specimen::genesis_params equilibrium{};  ///< equilibrium tolerances of the release (r_min of the specimen)

  void validate() const {
    require_open("grip_fraction", grip_fraction, 0, 0.4 + 1e-12);
    loading.validate();
    stop.validate();
    equilibrium.validate();
  }
};

/// Outcome of a direct tension test.
struct direct_tension_result {
  test_history history;       ///< tension +: axial_stress = F/(W t), axial_strain = extension
  stop_reason reason = stop_reason::step_cap;
  double tensile_strength = 0;  ///< peak F/(W t) [Pa] (analysis::direct_tensile_strength)
  double peak_force = 0;        ///< [N]
  double width = 0;             ///< W [m]
  double gauge_length = 0;      ///< distance between the grips at the start [m]
  std::size_t grip_discs = 0;   ///< discs in both grips [-]
  std::size_t cracks_before = 0;
  specimen::stage_report preparation{};
  std::uint64_t steps = 0;
  /// Maxima of the divergence guards' quantities over the loading (guards.hpp), since its start
  /// or, for a resumed test, its resume (not checkpointed).
  guard_margins divergence{};
};

/// A test's outcome in checkpoint sections `name.*` (and back).
inline void put_result(io::archive_writer& w, const std::string& name, const direct_tension_result& o) {
  put_history(w, name + ".history", o.history);
  w.put(name + ".values", std::vector<double>{double(static_cast<int>(o.reason)), o.tensile_strength, o.peak_force,
                                              o.width, o.gauge_length, double(o.grip_discs), double(o.cracks_before),
                                              double(o.steps)});
  w.put_scalar(name + ".preparation", o.preparation);
}
inline void get_result(const io::archive_reader& r, const std::string& name, direct_tension_result& o) {
  o.history = get_history(r, name + ".history");
  const auto v = r.get<double>(name + ".values");
  if (v.size() != 8) throw io::checkpoint_error("hfdem: checkpoint '" + r.path() + "' refused: bad '" + name + "'");
  o.reason = static_cast<stop_reason>(int(v[0]));
  o.tensile_strength = v[1];
  o.peak_force = v[2];
  o.width = v[3];
  o.gauge_length = v[4];
  o.grip_discs = std::size_t(v[5]);
  o.cracks_before = std::size_t(v[6]);
  o.steps = std::uint64_t(v[7]);
  o.preparation = r.get_scalar<specimen::stage_report>(name + ".preparation");
}

/// \brief Runs a direct tension test on the specimen in `vessel` (consumed: walls parked).
/// `ck`: checkpoint hook / resume (history.hpp loading_checkpoint).
template <class M>
direct_tension_result run_direct_tension(simulation<M>& sim, const specimen::rectangle_vessel& v,
                                         const direct_tension_params& p, const loading_checkpoint& ck = {}) {
  static_assert(std::is_same_v<typename M::dimension, dim2>, "run_direct_tension: 2D only");
  using R = specimen::rectangle_vessel;
  using vec_t = vec<dim2, typename M::scalar>;
  p.validate();
  direct_tension_result out;
  std::vector<std::uint32_t> bottom, top;
  double sep0 = 0;
  std::size_t t0 = 0, s0 = 0;
  std::uint64_t k0 = 0;
  if (ck.resume) {
    const auto& r = *ck.resume;
    get_result(r, "test.result", out);
    bottom = r.get<std::uint32_t>("test.grip_bottom");
    top = r.get<std::uint32_t>("test.grip_top");
    const auto x = r.get<double>("test.values");
    const auto n = r.get<std::uint64_t>("test.counts");
    if (x.size() != 1 || n.size() != 3 || bottom.empty() || top.empty())
      throw io::checkpoint_error("hfdem: checkpoint '" + r.path() + "' refused: bad 'test.*' of a direct tension test");
    sep0 = x[0];
    k0 = n[0], t0 = std::size_t(n[1]), s0 = std::size_t(n[2]);
  }
  auto mean_y = [&](const std::vector<std::uint32_t>& ids) {
    double s = 0;
    for (auto i : ids) s += double(sim.particles.position[i].y());
    return s / double(ids.size());
  };
  if (!ck.resume) {
    const auto box = specimen::box_of(sim, v);
    out.width = box.width();
    specimen::freeze_vessel(sim, v);
    for (std::size_t s : {R::bottom, R::right, R::top, R::left}) park_wall(sim, v, s, box.height());
    out.preparation = relax(sim, v, p.equilibrium, p.release_cycles);
    out.cracks_before = sim.cracks.size();

    double y0 = std::numeric_limits<double>::infinity(), y1 = -y0;
    for (std::size_t i = 0; i < sim.particles.size(); ++i) {
      const double y = sim.particles.position[i].y(), r = sim.particles.radius[i];
      y0 = std::min(y0, y - r);
      y1 = std::max(y1, y + r);
    }
    const double band = p.grip_fraction * (y1 - y0);
    for (std::uint32_t i = 0; i < sim.particles.size(); ++i) {
      const double y = sim.particles.position[i].y(), r = sim.particles.radius[i];
      if (y - r < y0 + band) bottom.push_back(i);
      else if (y + r > y1 - band) top.push_back(i);
    }
    if (bottom.empty() || top.empty()) throw_invalid("discs in a grip band", 0, "[1, inf)");
    for (auto* g : {&bottom, &top})
      for (auto i : *g) {
        sim.particles.fixity[i] |= std::uint8_t(fix_x | fix_y | fix_rotation);
        sim.particles.spin[i] = 0;
      }
    out.grip_discs = bottom.size() + top.size();
    sep0 = mean_y(top) - mean_y(bottom);
    out.gauge_length = (y1 - band) - (y0 + band);
    t0 = sim.cracks.count(failure_mode::tension);
    s0 = sim.cracks.count(failure_mode::shear);
  }
  const double thickness = double(sim.particles.thickness);

  auto sample = [&](std::uint64_t k) {
    test_sample s;
    s.step = k;
    s.axial_strain = (mean_y(top) - mean_y(bottom) - sep0) / out.gauge_length;  // extension +
    double f_top = 0, f_bottom = 0;
    for (auto i : top) f_top -= double(sim.particles.force[i].y());     // the specimen pulls the top grip down
    for (auto i : bottom) f_bottom += double(sim.particles.force[i].y());
    s.force = 0.5 * (f_top + f_bottom);
    s.axial_stress = s.force / (out.width * thickness);  // MODEL.md §7 T = F/(W t)
    s.cracks_tension = sim.cracks.count(failure_mode::tension) - t0;
    s.cracks_shear = sim.cracks.count(failure_mode::shear) - s0;
    return s;
  };
  if (!ck.resume) out.history.add(sample(0));
  std::uint64_t kk = 0;
  const loading_checkpoint::state_writer state = [&](io::archive_writer& w) {
    put_result(w, "test.result", out);
    w.put("test.grip_bottom", bottom);
    w.put("test.grip_top", top);
    w.put("test.values", std::vector<double>{sep0});
    w.put("test.counts", std::vector<std::uint64_t>{kk, t0, s0});
  };
  const std::uint64_t k = run_loading(sim, p, "direct tension", out, out.gauge_length, [&](double vel) {
    for (auto i : top) sim.particles.velocity[i] = vec_t(0, vel);
    for (auto i : bottom) sim.particles.velocity[i] = vec_t(0, -vel);
  }, sample, k0, [&](std::uint64_t kc) {
    kk = kc;
    if (ck.at_sample) ck.at_sample(kc, state);
  });
  for (auto* g : {&bottom, &top})
    for (auto i : *g) sim.particles.velocity[i].setZero();
  out.steps = k;
  out.tensile_strength = out.history.peak_axial_stress();
  out.peak_force = out.history.samples[out.history.peak_index].force;
  return out;
}

}  // namespace hfdem::lab
