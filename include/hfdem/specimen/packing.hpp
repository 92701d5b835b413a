// SPDX-License-Identifier: MIT
/// \file Genesis step 1 and the equilibrium cycling of every genesis stage (MODEL.md §6,
/// specimen/genesis.hpp): discs placed at random in the vessel (`place_discs`), radius
/// expansion (`scale_radii`, `expansion_multiplier`), the network force ratio and `equilibrate`,
/// and the packing diagnostics used between stages (lost discs, near contacts, floaters,
/// mean overlap). Free functions on a simulation<M>; every draw from the caller's rng.
#pragma once
#include <hfdem/core/error.hpp>
#include <hfdem/core/random.hpp>
#include <hfdem/model/simulation.hpp>
#include <hfdem/specimen/genesis_params.hpp>
#include <hfdem/specimen/radii.hpp>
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

namespace detail {

/// Uniform grid over a box for point/disc queries (placement and floater neighbour search).
struct disc_grid {
  double x0 = 0, y0 = 0, cell = 1;
  int nx = 1, ny = 1;
  std::vector<std::vector<std::uint32_t>> cells;
  disc_grid(double xa, double ya, double xb, double yb, double cell_size) : x0(xa), y0(ya), cell(cell_size) {
    nx = std::max(1, int(std::ceil((xb - xa) / cell)));
    ny = std::max(1, int(std::ceil((yb - ya) / cell)));
    cells.resize(std::size_t(nx) * std::size_t(ny));
  }
  int ix(double x) const { return std::clamp(int(std::floor((x - x0) / cell)), 0, nx - 1); }
  int iy(double y) const { return std::clamp(int(std::floor((y - y0) / cell)), 0, ny - 1); }
  void insert(double x, double y, std::uint32_t i) { cells[std::size_t(iy(y)) * nx + ix(x)].push_back(i); }
  /// Calls f(j) for every disc in the (2 reach + 1)^2 cells around (x, y).
  template <class F>
  void near(double x, double y, int reach, F&& f) const {
    const int cx = ix(x), cy = iy(y);
    for (int b = std::max(0, cy - reach); b <= std::min(ny - 1, cy + reach); ++b)
      for (int a = std::max(0, cx - reach); a <= std::min(nx - 1, cx + reach); ++a)
        for (std::uint32_t j : cells[std::size_t(b) * nx + a]) f(j);
  }
  /// Calls f(j) for every disc in the 3 x 3 cells around (x, y).
  template <class F>
  void near(double x, double y, F&& f) const {
    near(x, y, 1, std::forward<F>(f));
  }
};

/// \brief Density scaling (MODEL.md §1.5) gives a contact-free disc its true mass, which is far
/// too light for dt = 1 if it meets a contact before the next estimate. After any radius
/// change, give every disc the scaled inertia of `contacts` contacts of stiffness t E_c as a
/// floor: m* = K (dt / f_s)^2, I* = 2 m* R^2. The next estimate overwrites it for discs in contact.
template <class M>
void inertia_floor(simulation<M>& sim, double emod, double contacts = 10) {
  if constexpr (std::is_same_v<typename M::timestep, integrate::density_scaling>) {
    const auto& ts = sim.settings.timestep;
    const double k = contacts * emod * double(sim.particles.thickness);
    const double m = k * (ts.dt / ts.safety) * (ts.dt / ts.safety);
    for (std::size_t i = 0; i < sim.particles.size(); ++i) {
      const double r = sim.particles.radius[i];
      sim.particles.inertial_mass[i] = std::max<double>(sim.particles.inertial_mass[i], m);
      sim.particles.inertial_moment[i] = std::max<double>(sim.particles.inertial_moment[i], 2 * m * r * r);
    }
  }
}

/// Wall speed cap for a travel of `travel` [m] per cycle with the current step.
template <class M>
void set_servo_speed(simulation<M>& sim, const rectangle_vessel& v, double travel) {
  if (!(sim.dt > 0)) sim.update_timestep();
  for (std::size_t s : v.servo) sim.servos[s].p.max_velocity = travel / double(sim.dt);
}

}  // namespace detail

/// \brief Adds the discs of a specimen to an empty vessel: radii at final size filling
/// (1 - n_t) of the box (draw_radii_for_area), placed at initial_radius_factor of that size at
/// uniform random positions inside the box, each retried up to placement_attempts times to
/// avoid overlaps and placed overlapping when all tries fail. Returns the overlapping count.
template <class M>
std::size_t place_discs(simulation<M>& sim, const rectangle_vessel& v, const genesis_params& p, double density, rng& g) {
  p.validate();
  require_positive("density", density);
  const vessel_box box = box_of(sim, v);
  const std::vector<double> radii = draw_radii_for_area(g, p.radii(), (1.0 - p.porosity) * box.area());
  const double f = p.initial_radius_factor;
  const double rmax = f * p.ratio * p.r_min;
  detail::disc_grid grid(box.x0, box.y0, box.x1, box.y1, 2 * rmax);
  sim.particles.reserve(sim.particles.size() + radii.size());
  std::size_t overlapping = 0;
  for (double r_final : radii) {
    const double r = f * r_final;
    double x = 0, y = 0;
    bool ok = false;
    for (int t = 0; t < p.placement_attempts && !ok; ++t) {
      x = uniform(g, box.x0 + r, box.x1 - r);
      y = uniform(g, box.y0 + r, box.y1 - r);
      ok = true;
      grid.near(x, y, [&](std::uint32_t j) {
        const auto& q = sim.particles.position[j];
        const double d = std::hypot(double(q.x()) - x, double(q.y()) - y);
        if (d < r + double(sim.particles.radius[j])) ok = false;
      });
    }
    overlapping += !ok;
    const std::size_t i = sim.particles.add({x, y}, r, density);
    grid.insert(x, y, static_cast<std::uint32_t>(i));
  }
  sim.invalidate();
  return overlapping;
}

/// Multiplies every radius by m (mass follows); call sim.invalidate() implicitly.
template <class M>
void scale_radii(simulation<M>& sim, double m) {
  require_positive("radius multiplier", m);
  for (std::size_t i = 0; i < sim.particles.size(); ++i) sim.particles.set_radius(i, sim.particles.radius[i] * m);
  sim.invalidate();
}

/// m_R = sqrt((1 - n_t) / (1 - n_0)) that takes the current porosity n_0 of the vessel to n_t (MODEL.md §6 step 1).
template <class M>
double expansion_multiplier(const simulation<M>& sim, const rectangle_vessel& v, double n_target) {
  require_open("porosity", n_target, 0, 1);
  const double n0 = porosity(sim, v);
  return std::sqrt((1.0 - n_target) / (1.0 - n0));  // MODEL.md §6 step 1
}

/// \brief Unbalanced force ratio of the load-bearing network: mean |F_unbalanced| over the free
/// discs with at least n_f active contacts, over the mean |F| of the loaded contacts. Floaters
/// (one or two contacts) carry no balanced load and would keep the plain ratio
/// (simulation::unbalanced_force_ratio) above about the floater fraction for ever.
template <class M>
double network_force_ratio(const simulation<M>& sim, int n_f) {
  const auto coord = sim.coordination();
  double fu = 0, fc = 0;
  std::size_t nu = 0, nc = 0;
  for (std::size_t i = 0; i < sim.particles.size(); ++i) {
    if (coord[i] < n_f || (sim.particles.fixity[i] & (fix_x | fix_y))) continue;
    fu += (sim.particles.force[i] + sim.particles.applied_force[i]).norm();
    ++nu;
  }
  auto add = [&](const auto& arr) {
    for (std::size_t c = 0; c < arr.size(); ++c)
      if (arr.force[c].squaredNorm() > 0) {
        fc += arr.force[c].norm();
        ++nc;
      }
  };
  add(sim.contacts);
  add(sim.joints);
  add(sim.wall_contacts);
  if (nu == 0 || nc == 0) return 0;
  return (fu / double(nu)) / (fc / double(nc));
}

/// \brief Cycles until the network force ratio (network_force_ratio) is below ufr_tolerance
/// and every active servo wall of the vessel is within `stress_tol` (relative) of its target;
/// at most `max_cycles`, checked every check_interval cycles. `progress(sim)` is called at
/// every check.
template <class M, class Progress>
stage_report equilibrate(simulation<M>& sim, const rectangle_vessel& v, const genesis_params& p,
                         std::uint64_t max_cycles, double stress_tol, Progress&& progress) {
  stage_report r;
  auto done = [&] {
    r.ufr = network_force_ratio(sim, p.floater_contacts);
    r.stress = wall_stresses(sim, v);
    if (!(r.ufr < p.ufr_tolerance)) return false;
    for (std::size_t k = 0; k < 4; ++k) {
      const auto& sv = sim.servos[v.servo[k]];
      if (!sv.active) continue;
      const double target = double(sv.p.target_stress);
      if (std::abs(r.stress[k] - target) > stress_tol * std::abs(target)) return false;
    }
    return true;
  };
  const double travel = p.servo_travel * p.r_min;
  while (r.cycles < max_cycles) {
    detail::set_servo_speed(sim, v, travel);
    const std::uint64_t n = std::min<std::uint64_t>(p.check_interval, max_cycles - r.cycles);
    sim.run(n);
    r.cycles += n;
    progress(sim);
    if (done()) {
      r.converged = true;
      break;
    }
  }
  if (!r.converged) done();  // final numbers
  return r;
}

/// equilibrate with max_cycles and stress_tolerance from the params, no progress callback.
template <class M>
stage_report equilibrate(simulation<M>& sim, const rectangle_vessel& v, const genesis_params& p) {
  return equilibrate(sim, v, p, p.max_cycles, p.stress_tolerance, [](const simulation<M>&) {});
}

/// Removes the discs whose centre left the vessel box (returns how many).
template <class M>
std::size_t remove_lost(simulation<M>& sim, const rectangle_vessel& v) {
  const vessel_box b = box_of(sim, v);
  std::vector<bool> keep(sim.particles.size(), true);
  std::size_t lost = 0;
  for (std::size_t i = 0; i < sim.particles.size(); ++i) {
    const auto& x = sim.particles.position[i];
    if (!(x.x() > b.x0 && x.x() < b.x1 && x.y() > b.y0 && x.y() < b.y1)) {
      keep[i] = false;
      ++lost;
    }
  }
  if (lost) sim.remove_particles(keep);
  return lost;
}

/// Contacts of every disc counted geometrically: disc–disc pairs and disc–wall pairs with
/// surface gap <= gap [m] (what install_bonds will bond), smooth joints always.
template <class M>
std::vector<int> near_contacts(simulation<M>& sim, const rectangle_vessel& v, double gap) {
  sim.update_contacts(true);
  std::vector<int> n(sim.particles.size(), 0);
  for (std::size_t c = 0; c < sim.contacts.size(); ++c) {
    if (sim.contacts.flags[c] & contact_replaced) continue;
    const auto [i, j] = sim.contacts.pair[c];
    if (sim.pair_kinematics(i, j, 0).gap() <= gap) { ++n[i]; ++n[j]; }
  }
  for (std::size_t c = 0; c < sim.joints.size(); ++c) { ++n[sim.joints.pair[c].i]; ++n[sim.joints.pair[c].j]; }
  const vessel_box b = box_of(sim, v);
  for (std::size_t i = 0; i < sim.particles.size(); ++i) {
    const auto& x = sim.particles.position[i];
    const double r = sim.particles.radius[i];
    for (double w : {x.x() - b.x0, b.x1 - x.x(), x.y() - b.y0, b.y1 - x.y()}) n[i] += (w - r) <= gap;
  }
  return n;
}

/// Indices of the floaters: discs with fewer than n_f near contacts (near_contacts with `gap`).
template <class M>
std::vector<std::size_t> find_floaters(simulation<M>& sim, const rectangle_vessel& v, int n_f, double gap) {
  const auto c = near_contacts(sim, v, gap);
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < c.size(); ++i)
    if (c[i] < n_f) out.push_back(i);
  return out;
}

/// Mean overlap (-gap) of the loaded disc–disc contacts [m] (0 when none).
template <class M>
double mean_overlap(simulation<M>& sim) {
  double s = 0;
  std::size_t n = 0;
  for (std::size_t c = 0; c < sim.contacts.size(); ++c) {
    if (!(sim.contacts.fn[c] > 0)) continue;
    const auto [i, j] = sim.contacts.pair[c];
    const double g = sim.pair_kinematics(i, j, 0).gap();
    if (g < 0) s -= g, ++n;
  }
  return n ? s / double(n) : 0.0;
}

}  // namespace hfdem::specimen
