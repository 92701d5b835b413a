// SPDX-License-Identifier: MIT
/// \file Genesis step 2 and the confinement of a test (MODEL.md §6, specimen/genesis.hpp): the
/// mean contact stress in the vessel, scaling the whole assembly, sigma_0 installed by radius
/// changes (`install_stress_by_radius`), the servo confinement (`install_confinement`) and the
/// count of force-carrying contacts.
#pragma once
#include <hfdem/core/error.hpp>
#include <hfdem/model/simulation.hpp>
#include <hfdem/specimen/genesis_params.hpp>
#include <hfdem/specimen/packing.hpp>
#include <hfdem/specimen/vessel.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string_view>
#include <utility>
#include <vector>

namespace hfdem::specimen {

/// \brief Mean stress p = tr(sigma)/2 of the disc–disc contacts in the vessel box,
/// sigma = (1/A) sum_c F^c (x) l^c (MODEL.md §6 step 2), compression + [Pa].
template <class M>
double mean_stress(const simulation<M>& sim, const rectangle_vessel& v) {
  const auto s = sim.contact_stress_sum();
  return 0.5 * double(s.trace()) / (box_of(sim, v).area() * double(sim.particles.thickness));
}

/// \brief Scales the whole assembly (disc centres, radii, vessel walls) by `f` about the
/// vessel's lower-left corner. With size-independent 2D contact stiffness (MODEL.md §2.2a) the
/// overlaps, forces and branch vectors scale together and the stresses are unchanged.
template <class M>
void scale_assembly(simulation<M>& sim, const rectangle_vessel& v, double f) {
  require_positive("scale factor", f);
  using vec_t = typename simulation<M>::vec_t;
  const vessel_box b = box_of(sim, v);
  const vec_t o(b.x0, b.y0);
  for (std::size_t i = 0; i < sim.particles.size(); ++i) {
    sim.particles.position[i] = o + (sim.particles.position[i] - o) * f;
    sim.particles.reference[i] = sim.particles.position[i];
    sim.particles.set_radius(i, sim.particles.radius[i] * f);
  }
  for (std::size_t w : v.wall) {
    sim.walls[w].p0 = o + (sim.walls[w].p0 - o) * f;
    sim.walls[w].p1 = o + (sim.walls[w].p1 - o) * f;
  }
  sim.invalidate();
}

/// \brief MODEL.md §6 step 2 by uniform radius changes in the fixed vessel (Potyondy & Cundall):
/// measure the mean stress p, change every radius by m = 1 + (sigma_0 - p) / K with
/// K = sum_c kn (R_A + R_B)^2 / (2A) over the loaded contacts (the linear response of p to m,
/// positions fixed), cycle to equilibrium, repeat until |p - sigma_0| <= stress_tolerance
/// sigma_0 (sigma0_tolerance). Growth per change is capped at 1 + max_growth (a loose packing grows by that). Returns the product of the
/// multipliers; at most `iterations` radius changes.
template <class M, class Progress>
double install_stress_by_radius(simulation<M>& sim, const rectangle_vessel& v, const genesis_params& p,
                                double emod, int iterations, stage_report& last, Progress&& progress) {
  double total = 1;
  bool jammed = false;
  std::uint64_t cycles = 0;
  const double tol = p.sigma0_tolerance;
  for (int it = 0; it <= iterations; ++it) {
    // An unjammed packing never has a meaningful force balance: cycle it briefly only.
    last = equilibrate(sim, v, p, jammed ? p.stress_cycles : p.loose_cycles, tol, progress);
    cycles += last.cycles;
    double pm = mean_stress(sim, v);
    if (!jammed && pm >= 0.5 * p.sigma0) {
      jammed = true;
      last = equilibrate(sim, v, p, p.stress_cycles, tol, progress);
      cycles += last.cycles;
      pm = mean_stress(sim, v);
    }
    if (std::abs(pm - p.sigma0) <= tol * p.sigma0) break;
    if (it == iterations) break;
    double k = 0;
    for (std::size_t c = 0; c < sim.contacts.size(); ++c) {
      if (!(sim.contacts.fn[c] > 0)) continue;
      const auto [i, j] = sim.contacts.pair[c];
      const auto kin = sim.pair_kinematics(i, j, 0);
      const double kn = simulation<M>::contact_law::stiffness(sim.settings.contact, sim.contacts.state[c], kin).kn;
      const double l = double(sim.particles.radius[i] + sim.particles.radius[j]);
      k += kn * l * l;
    }
    k /= 2 * box_of(sim, v).area() * double(sim.particles.thickness);
    const double m = k > 0 ? std::clamp(1.0 + (p.sigma0 - pm) / k, 0.97, 1.0 + p.max_growth) : 1.0 + p.max_growth;
    scale_radii(sim, m);
    detail::inertia_floor(sim, emod);
    total *= m;
  }
  last.cycles = cycles;
  return total;
}

/// \brief Servo the vessel to sigma_x (left/right walls) and sigma_y (bottom/top) [Pa] and
/// cycle to equilibrium (the target confinement of a test, e.g. 1 MPa isotropic).
template <class M, class Progress>
stage_report install_confinement(simulation<M>& sim, const rectangle_vessel& v, double sigma_x, double sigma_y,
                                 const genesis_params& p, Progress&& progress) {
  p.validate();
  set_vessel_stress(sim, v, sigma_x, sigma_y);
  return equilibrate(sim, v, p, p.max_cycles, p.stress_tolerance, progress);
}

template <class M>
stage_report install_confinement(simulation<M>& sim, const rectangle_vessel& v, double sigma_x, double sigma_y,
                                 const genesis_params& p) {
  return install_confinement(sim, v, sigma_x, sigma_y, p, [](const simulation<M>&) {});
}

/// Disc–disc contacts carrying force (bonded or touching) plus joint contacts carrying force.
template <class M>
std::size_t active_contacts(const simulation<M>& sim) {
  std::size_t n = 0;
  for (std::size_t c = 0; c < sim.contacts.size(); ++c) n += sim.contacts.force[c].squaredNorm() > 0;
  for (std::size_t c = 0; c < sim.joints.size(); ++c) n += sim.joints.force[c].squaredNorm() > 0;
  return n;
}

}  // namespace hfdem::specimen
