// SPDX-License-Identifier: MIT
/// \file Numerical twin of the direct (uniaxial) tension test (MODEL.md §7) on a specimen made
/// by specimen::generate: the vessel walls are parked out of reach and the specimen relaxes;
/// the discs in a band at each end become grips (all degrees of freedom fixed) that move apart
/// at a constant strain rate per cycle of the gauge length between them (speed ramped up
/// smoothly). Recorded with tension +: axial stress T = F / (W t) with F the mean pull on the
/// two grips (sum of the contact forces on the grip discs) and W the specimen width, axial
/// strain = change of grip separation / gauge length. Stops after the peak at a set drop.
#pragma once
#include <hfdem/core/crack_log.hpp>
#include <hfdem/core/error.hpp>
#include <hfdem/experiment/history.hpp>
#include <hfdem/experiment/rig.hpp>
#include <hfdem/model/simulation.hpp>
#include <hfdem/specimen/genesis.hpp>
#include <hfdem/specimen/vessel.hpp>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

namespace hfdem::experiment {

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
};

/// \brief Runs a direct tension test on the specimen in `vessel` (consumed: walls parked).
template <class M>
direct_tension_result run_direct_tension(simulation<M>& sim, const specimen::rectangle_vessel& v,
                                         const direct_tension_params& p) {
  static_assert(std::is_same_v<typename M::dimension, dim2>, "run_direct_tension: 2D only");
  using R = specimen::rectangle_vessel;
  using vec_t = vec<dim2, typename M::scalar>;
  p.validate();
  direct_tension_result out;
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
  std::vector<std::uint32_t> bottom, top;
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
  auto mean_y = [&](const std::vector<std::uint32_t>& ids) {
    double s = 0;
    for (auto i : ids) s += double(sim.particles.position[i].y());
    return s / double(ids.size());
  };
  const double sep0 = mean_y(top) - mean_y(bottom);
  out.gauge_length = (y1 - band) - (y0 + band);
  const double thickness = double(sim.particles.thickness);
  const std::size_t t0 = sim.cracks.count(failure_mode::tension), s0 = sim.cracks.count(failure_mode::shear);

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
  out.history.add(sample(0));
  const std::uint64_t k = run_loading(sim, p, out, out.gauge_length, [&](double vel) {
    for (auto i : top) sim.particles.velocity[i] = vec_t(0, vel);
    for (auto i : bottom) sim.particles.velocity[i] = vec_t(0, -vel);
  }, sample);
  for (auto* g : {&bottom, &top})
    for (auto i : *g) sim.particles.velocity[i].setZero();
  out.steps = k;
  out.tensile_strength = out.history.peak_axial_stress();
  out.peak_force = out.history.samples[out.history.peak_index].force;
  return out;
}

}  // namespace hfdem::experiment
