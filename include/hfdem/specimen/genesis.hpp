// SPDX-License-Identifier: MIT
/// \file Bonded-disc specimen genesis in a rectangular servo vessel (MODEL.md §6, after
/// Potyondy & Cundall 2004): (1) radii for the target porosity n_t, placed at a reduced size
/// at random non-overlapping positions, expanded by m_R = sqrt((1 - n_t)/(1 - n_0)) and cycled
/// frictionless to equilibrium; (2) a small isotropic stress sigma_0 installed with the servo
/// walls (by radius change, then the servos); (3) floaters (< n_f contacts within the bond
/// gap) counted (optional enlargement, off by default); (4) parallel bonds installed with the
/// material's properties (MODEL.md §3.2); then, separately, the confinement of the test
/// installed with the servos (install_confinement). Each step is a free function on a
/// simulation<M>; generate() runs steps 1-4. Every random draw comes from one hfdem::rng seeded
/// by genesis_params::seed, so a seed fixes the specimen bit for bit.
///
/// Speed: quasi-static, so a model with integrate::density_scaling (dt = 1, time meaningless)
/// converges in far fewer cycles than the critical step; `genesis_model` is the default 2D
/// model with that one slot replaced. Walls speeds are set in radii per step whatever the
/// timestep policy.
#pragma once
#include <hfdem/core/error.hpp>
#include <hfdem/core/random.hpp>
#include <hfdem/model/policies.hpp>
#include <hfdem/model/simulation.hpp>
#include <hfdem/specimen/materials.hpp>
#include <hfdem/specimen/radii.hpp>
#include <hfdem/specimen/vessel.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string_view>
#include <vector>

namespace hfdem::specimen {

/// The default 2D rock model with density scaling (MODEL.md §1.5): the quasi-static genesis model.
struct genesis_model : default_policies<dim2, double> {
  using timestep = integrate::density_scaling;
};

/// Every setting of the genesis (MODEL.md §6). Lengths [m], stresses [Pa], compression +.
struct genesis_params {
  double width = 38.1e-3;     ///< vessel width [m], > 0
  double height = 95.25e-3;   ///< vessel height [m], > 0
  double r_min = 0.3e-3;      ///< smallest radius R_min [m], > 0 (SPEC.md §2)
  double ratio = 1.66;        ///< R_max / R_min [-], >= 1 (SPEC.md §2)
  /// Target porosity n_t [-] in (0, 1) that sets the disc count and the expansion (MODEL.md §6
  /// step 1, PFC2D practice 0.16). A frictionless packing cannot end below its jamming porosity
  /// (about 0.16-0.17 for this size range): the servo stage lets the box follow the packing.
  double porosity = 0.16;
  std::uint64_t seed = 1;     ///< seed of the one generator of the whole genesis
  double sigma0 = 0.1e6;      ///< isotropic locked-in stress sigma_0 [Pa], > 0 (MODEL.md §6 step 2)
  /// A disc with fewer contacts within the bond gap (walls included) is a floater n_f [-], >= 1.
  int floater_contacts = 3;
  int floater_rounds = 0;     ///< enlargement passes [-], >= 0 (0: floaters only counted)
  /// Floating-particle removal: discs with fewer than this many near contacts (walls
  /// included) after the floater stage are deleted [-], >= 0 (0, the default: none removed;
  /// 1: the discs that touch nothing, which no bond could hold — in small boxes near jamming
  /// these rattlers are many, and removing them raises the porosity by several per cent).
  int remove_below_contacts = 0;
  double initial_radius_factor = 0.5;  ///< size at placement / final size [-] in (0, 1] (P&C: 1/2)
  /// The expansion goes to n_t + loose_margin (a loose packing); the sigma_0 radius changes then
  /// bring it to jamming from below [-], >= 0, n_t + loose_margin < 1.
  double loose_margin = 0.0;
  double max_growth = 0.005;           ///< largest radius growth of one sigma_0 iteration [-] in (0, 0.1]
  int stress_iterations = 15;          ///< sigma_0 radius-change iterations [-], >= 0
  int placement_attempts = 200;        ///< random tries per disc before it is placed overlapping [-], >= 1
  int expansion_stages = 4;            ///< the radius expansion is done in this many equal steps [-], >= 1
  double ufr_tolerance = 1e-2;         ///< equilibrium: unbalanced force ratio below this [-] in (0, 1)
  /// Confinement stage (install_confinement): |sigma_w - sigma_req| <= this * sigma_req on every wall [-] in (0, 1).
  double stress_tolerance = 0.005;
  /// sigma_0 stages of the genesis (mean stress, then each wall): the same with this tolerance [-]
  /// in (0, 1). A frictionless packing near jamming has almost no shear stiffness, so the walls
  /// equalise slowly; the small locked-in stress need not be exact.
  double sigma0_tolerance = 0.05;
  std::uint64_t loose_cycles = 1000;  ///< cycles per stage while the packing is loose (expansion) [-], >= 1
  std::uint64_t stress_cycles = 800;  ///< cycle cap of each jammed sigma_0 radius iteration [-], >= 1
  std::uint64_t servo_cycles = 1000;  ///< cycle cap of the sigma_0 wall equalisation [-], >= 1
  /// Cycle cap of the confinement (install_confinement) [-], >= 1.
  std::uint64_t max_cycles = 20000;    ///< cycle cap of each equilibrium stage [-], >= 1
  std::uint64_t check_interval = 25;   ///< cycles between equilibrium checks [-], >= 1
  double servo_alpha = 0.5;            ///< servo relaxation alpha_s [-] in (0, 1] (MODEL.md §5)
  double servo_travel = 2e-3;          ///< servo speed cap: wall travel per cycle / R_min [-], > 0
  double skin = 0.2;                   ///< Verlet skin / R_min [-], >= 0
  double bond_gap = 1e-6;              ///< bonds where the surface gap <= this * R_min [-], >= 0 (MODEL.md §3.2)

  radius_params radii() const { return {.r_min = r_min, .ratio = ratio}; }

  void validate() const {
    require_positive("width", width);
    require_positive("height", height);
    require_positive("r_min", r_min);
    require_at_least("ratio", ratio, 1.0);
    require_open("porosity", porosity, 0, 1);
    require_positive("sigma0", sigma0);
    if (floater_contacts < 1) throw_invalid("floater_contacts", floater_contacts, "[1, inf)");
    if (floater_rounds < 0) throw_invalid("floater_rounds", floater_rounds, "[0, inf)");
    if (remove_below_contacts < 0) throw_invalid("remove_below_contacts", remove_below_contacts, "[0, inf)");
    require_open("initial_radius_factor", initial_radius_factor, 0, 1.0 + 1e-12);
    require_non_negative("loose_margin", loose_margin);
    if (!(porosity + loose_margin < 1)) throw_invalid("porosity + loose_margin", porosity + loose_margin, "(0, 1)");
    require_open("max_growth", max_growth, 0, 0.1 + 1e-12);
    if (stress_iterations < 0) throw_invalid("stress_iterations", stress_iterations, "[0, inf)");
    if (placement_attempts < 1) throw_invalid("placement_attempts", placement_attempts, "[1, inf)");
    if (expansion_stages < 1) throw_invalid("expansion_stages", expansion_stages, "[1, inf)");
    require_open("ufr_tolerance", ufr_tolerance, 0, 1);
    require_open("stress_tolerance", stress_tolerance, 0, 1);
    require_open("sigma0_tolerance", sigma0_tolerance, 0, 1);
    if (max_cycles < 1) throw_invalid("max_cycles", double(max_cycles), "[1, inf)");
    if (loose_cycles < 1) throw_invalid("loose_cycles", double(loose_cycles), "[1, inf)");
    if (stress_cycles < 1) throw_invalid("stress_cycles", double(stress_cycles), "[1, inf)");
    if (servo_cycles < 1) throw_invalid("servo_cycles", double(servo_cycles), "[1, inf)");
    if (check_interval < 1) throw_invalid("check_interval", double(check_interval), "[1, inf)");
    require_open("servo_alpha", servo_alpha, 0, 1.0 + 1e-12);
    require_positive("servo_travel", servo_travel);
    require_non_negative("skin", skin);
    require_non_negative("bond_gap", bond_gap);
    // The box must hold a few of the largest discs across.
    if (std::min(width, height) < 4 * ratio * r_min)
      throw_invalid("width, height (smaller side)", std::min(width, height), "[4 ratio r_min, inf)");
  }
};

/// Outcome of one equilibrium stage.
struct stage_report {
  std::uint64_t cycles = 0;
  double ufr = 0;                    ///< unbalanced force ratio at the end [-]
  std::array<double, 4> stress{};    ///< wall stresses at the end (bottom, right, top, left) [Pa]
  bool converged = false;
};

/// What the genesis did and reached.
struct genesis_report {
  std::size_t particles = 0;
  std::size_t overlapping_placements = 0;  ///< discs placed overlapping after placement_attempts tries
  double initial_porosity = 0;             ///< n_0 at the reduced size
  double expansion_multiplier = 0;         ///< m_R (MODEL.md §6 step 1)
  double radius_multiplier = 1;            ///< product of the sigma_0 radius changes (undone by scaling the assembly)
  double porosity_expanded = 0;            ///< after expansion, fixed vessel
  double porosity = 0;                     ///< after sigma_0 and floater elimination
  std::size_t floaters_initial = 0;        ///< before elimination
  std::size_t floaters = 0;                ///< after elimination
  std::size_t floaters_enlarged = 0;       ///< enlargements done (a disc may count in several rounds)
  std::size_t floaters_removed = 0;        ///< discs deleted by floating-particle removal
  std::size_t lost = 0;                    ///< discs found outside the vessel and removed
  std::size_t bonds = 0;
  std::uint64_t cycles = 0;                ///< all genesis cycles
  stage_report packing, stress;            ///< last packing stage, last sigma_0 stage
};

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
  /// Calls f(j) for every disc in the 3 x 3 cells around (x, y).
  template <class F>
  void near(double x, double y, F&& f) const {
    const int cx = ix(x), cy = iy(y);
    for (int b = std::max(0, cy - 1); b <= std::min(ny - 1, cy + 1); ++b)
      for (int a = std::max(0, cx - 1); a <= std::min(nx - 1, cx + 1); ++a)
        for (std::uint32_t j : cells[std::size_t(b) * nx + a]) f(j);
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

/// \brief Floater enlargement (MODEL.md §6 step 3): each floater's radius grows until its
/// n_f-th nearest neighbour surface (discs in the 3 x 3 cells of a 2 R_max grid, and the
/// vessel walls) is at gap -overlap [m], i.e. within the bond interval; capped at
/// R_max = ratio R_min. The added overlap is tiny, so the packing stays in equilibrium.
/// Returns the number of discs enlarged.
template <class M>
std::size_t enlarge_floaters(simulation<M>& sim, const rectangle_vessel& v, const genesis_params& p,
                             const std::vector<std::size_t>& floaters, double overlap) {
  if (floaters.empty()) return 0;
  const vessel_box b = box_of(sim, v);
  const double rmax = p.ratio * p.r_min;
  detail::disc_grid grid(b.x0, b.y0, b.x1, b.y1, 2 * rmax);
  for (std::size_t i = 0; i < sim.particles.size(); ++i)
    grid.insert(sim.particles.position[i].x(), sim.particles.position[i].y(), static_cast<std::uint32_t>(i));
  // One floater at a time, each seeing the radii already grown (two neighbouring floaters must
  // not both grow into the same gap).
  std::vector<double> gaps;
  std::size_t changed = 0;
  for (std::size_t i : floaters) {
    const auto& x = sim.particles.position[i];
    const double r = sim.particles.radius[i];
    gaps.clear();
    grid.near(x.x(), x.y(), [&](std::uint32_t j) {
      if (j != i) gaps.push_back((sim.particles.position[j] - x).norm() - r - sim.particles.radius[j]);
    });
    for (double w : {x.x() - b.x0, b.x1 - x.x(), x.y() - b.y0, b.y1 - x.y()}) gaps.push_back(w - r);
    const std::size_t kth = std::min<std::size_t>(std::size_t(p.floater_contacts), gaps.size()) - 1;
    std::nth_element(gaps.begin(), gaps.begin() + kth, gaps.end());
    const double r_new = std::min(rmax, r + std::max(0.0, gaps[kth] + overlap));
    if (r_new > r) {
      sim.particles.set_radius(i, r_new);
      ++changed;
    }
  }
  if (changed) sim.invalidate();
  return changed;
}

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

/// \brief Genesis steps 1-4 of MODEL.md §6 in an empty simulation: vessel, discs, expansion,
/// sigma_0, floaters, bonds. The contact settings are the material's (contact_params) with
/// friction 0 until the bonds are installed; the search skin is skin R_min. Returns the
/// vessel (servos active at sigma_0 at the end) and fills `report`. progress(stage, sim) is
/// called at every equilibrium check, stage one of "packing", "stress", "floaters".
template <class M, class Progress>
rectangle_vessel generate(simulation<M>& sim, const material& mat, const genesis_params& p, genesis_report& report,
                          Progress&& progress) {
  static_assert(std::is_same_v<typename M::dimension, dim2>, "specimen::generate: 2D only");
  p.validate();
  if (!sim.particles.empty() || !sim.walls.empty())
    throw_invalid("particles in the simulation before generate", double(sim.particles.size()), "[0, 0]");
  report = {};
  rng g(p.seed);

  auto settings = sim.settings;
  settings.contact = contact_params<typename M::scalar>(mat);
  settings.contact.contact.fric = 0;  // frictionless genesis (MODEL.md §6 step 1)
  settings.search.skin = p.skin * p.r_min;
  sim.configure(settings);

  rectangle_vessel v = add_vessel(sim, {.width = p.width, .height = p.height, .servo_alpha = p.servo_alpha});
  // Disc–wall stiffness for the servo gain before the first estimate: the ball-series value t E_c.
  for (std::size_t s : v.servo) sim.servos[s].kn_wall = mat.emod * double(sim.particles.thickness);

  // Step 1: reduced-size placement, staged expansion to n_t, frictionless cycling.
  report.overlapping_placements = place_discs(sim, v, p, mat.density, g);
  detail::inertia_floor(sim, std::max(mat.emod, mat.pb_emod));
  report.particles = sim.particles.size();
  report.initial_porosity = porosity(sim, v);
  const double n_loose = p.porosity + p.loose_margin;
  report.expansion_multiplier = expansion_multiplier(sim, v, n_loose);
  const double stage_m = std::pow(report.expansion_multiplier, 1.0 / p.expansion_stages);
  auto stage_progress = [&](const char* stage) {
    return [&progress, stage](const simulation<M>& s) { progress(std::string_view(stage), s); };
  };
  double radius_factor = p.initial_radius_factor;  // current radius / drawn radius
  for (int k = 0; k < p.expansion_stages; ++k) {
    const double m = k + 1 == p.expansion_stages ? expansion_multiplier(sim, v, n_loose) : stage_m;  // last: exact
    scale_radii(sim, m);
    radius_factor *= m;
    detail::inertia_floor(sim, std::max(mat.emod, mat.pb_emod));
    report.packing = equilibrate(sim, v, p, p.loose_cycles, p.sigma0_tolerance, stage_progress("packing"));
    report.cycles += report.packing.cycles;
  }
  report.porosity_expanded = porosity(sim, v);

  // Step 2: sigma_0 by radius change in the fixed vessel, then the assembly is scaled back so
  // the radii keep their distribution (stresses unchanged), then the servos equalise the walls.
  const double emod_floor = std::max(mat.emod, mat.pb_emod);
  report.radius_multiplier =
      install_stress_by_radius(sim, v, p, emod_floor, p.stress_iterations, report.stress, stage_progress("stress"));
  report.cycles += report.stress.cycles;
  radius_factor *= report.radius_multiplier;
  if (radius_factor != 1.0) scale_assembly(sim, v, 1.0 / radius_factor);
  detail::inertia_floor(sim, emod_floor);
  set_vessel_stress(sim, v, p.sigma0, p.sigma0);
  report.stress = equilibrate(sim, v, p, p.servo_cycles, p.sigma0_tolerance, stage_progress("stress"));
  report.cycles += report.stress.cycles;
  report.lost = remove_lost(sim, v);

  // Step 3: floaters, counted with the bond interval and enlarged to touch n_f neighbours.
  const double gap = p.bond_gap * p.r_min;
  auto floaters = find_floaters(sim, v, p.floater_contacts, gap);
  report.floaters_initial = floaters.size();
  for (int round = 0; round < p.floater_rounds && !floaters.empty(); ++round) {
    const std::size_t changed = enlarge_floaters(sim, v, p, floaters, 0.5 * gap);
    if (changed == 0) break;
    report.floaters_enlarged += changed;
    floaters = find_floaters(sim, v, p.floater_contacts, gap);
  }
  if (p.remove_below_contacts > 0) {
    // Floating-particle removal: a disc touching nothing carries no load and gets no bond.
    const auto loose = find_floaters(sim, v, p.remove_below_contacts, gap);
    if (!loose.empty()) {
      std::vector<bool> keep(sim.particles.size(), true);
      for (std::size_t i : loose) keep[i] = false;
      sim.remove_particles(keep);
      report.floaters_removed = loose.size();
      floaters = find_floaters(sim, v, p.floater_contacts, gap);
    }
  }
  detail::inertia_floor(sim, emod_floor);
  report.floaters = floaters.size();
  report.particles = sim.particles.size();
  report.porosity = porosity(sim, v);

  // Step 4: bonds with the material's properties (friction restored).
  sim.settings.contact = contact_params<typename M::scalar>(mat);
  report.bonds = sim.install_bonds(g, p.bond_gap * p.r_min);
  return v;
}

template <class M>
rectangle_vessel generate(simulation<M>& sim, const material& mat, const genesis_params& p, genesis_report& report) {
  return generate(sim, mat, p, report, [](std::string_view, const simulation<M>&) {});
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
