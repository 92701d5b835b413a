// SPDX-License-Identifier: MIT
/// \file Bonded-disc specimen genesis in a rectangular servo vessel (MODEL.md §6, after
/// Potyondy & Cundall 2004): (1) radii for the target porosity n_t, placed at a reduced size
/// at random non-overlapping positions, expanded by m_R = sqrt((1 - n_t)/(1 - n_0)) and cycled
/// frictionless to equilibrium; (2) a small isotropic stress sigma_0 installed with the servo
/// walls (by radius change, then the servos); (3) floaters (< n_f contacts within the bond
/// gap) eliminated by seating each in its cage (enlarge and nudge, enlarge_floaters); steps
/// 1-3 drawn again while the interior porosity misses n_t by more than the tolerance;
/// (4) parallel bonds installed with the material's properties (MODEL.md §3.2); then,
/// separately, the confinement of the test installed with the servos (install_confinement).
/// Each step is a free function on a simulation<M>; generate() runs steps 1-4. Every random
/// draw comes from one hfdem::rng seeded by genesis_params::seed, so a seed fixes the
/// specimen bit for bit.
///
/// Speed: quasi-static, so a model with integrate::density_scaling (dt = 1, time meaningless)
/// converges in far fewer cycles than the critical step; `genesis_model` is the default 2D
/// model with that one slot replaced. Walls speeds are set in radii per step whatever the
/// timestep policy.
///
/// The steps live in their own headers, included here: settings and reports
/// (genesis_params.hpp), step 1 and equilibrium cycling (packing.hpp), step 2 and the
/// confinement (stress_installation.hpp), step 3 (floaters.hpp); this header holds generate().
#pragma once
#include <hfdem/core/error.hpp>
#include <hfdem/core/random.hpp>
#include <hfdem/model/simulation.hpp>
#include <hfdem/specimen/floaters.hpp>
#include <hfdem/specimen/genesis_params.hpp>
#include <hfdem/specimen/materials.hpp>
#include <hfdem/specimen/packing.hpp>
#include <hfdem/specimen/radii.hpp>
#include <hfdem/specimen/stress_installation.hpp>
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

/// \brief Genesis steps 1-4 of MODEL.md §6 in an empty simulation: vessel, discs, expansion,
/// sigma_0, floaters, bonds. The contact settings are the material's (contact_params) with
/// friction 0 until the bonds are installed; the search skin is skin R_min. Steps 1-3 are one
/// packing attempt; when its interior porosity (porosity_interior, inset porosity_inset R_max)
/// is more than porosity_tolerance from n_t, the packing is drawn again from the same
/// generator (up to porosity_attempts packings; the closest is kept). Returns the vessel
/// (servos active at sigma_0 at the end) and fills `report`. progress(stage, sim) is called at
/// every equilibrium check, stage one of "packing", "stress", "floaters".
template <class M, class Progress>
rectangle_vessel generate(simulation<M>& sim, const material& mat, const genesis_params& p, genesis_report& report,
                          Progress&& progress) {
  static_assert(std::is_same_v<typename M::dimension, dim2>, "specimen::generate: 2D only");
  p.validate();
  if (!sim.particles.empty() || !sim.walls.empty())
    throw_invalid("particles in the simulation before generate", double(sim.particles.size()), "[0, 0]");
  rng g(p.seed);

  auto settings = sim.settings;
  settings.contact = law_params<typename simulation<M>::contact_law>(mat);
  settings.contact.contact.fric = 0;  // frictionless genesis (MODEL.md §6 step 1)
  settings.contact.contact.rr_fric = 0;
  settings.search.skin = p.skin * p.r_min;
  sim.configure(settings);
  const simulation<M> blank = sim;  // the empty, configured simulation each attempt starts from
  const double emod_floor = std::max(mat.emod, mat.pb_emod);
  const double rmax = p.ratio * p.r_min;
  const double gap = p.bond_gap * p.r_min;
  auto stage_progress = [&](const char* stage) {
    return [&progress, stage](const simulation<M>& s) { progress(std::string_view(stage), s); };
  };

  // Steps 1-3 in the empty simulation `sim`; returns the vessel and fills `r`.
  auto attempt = [&](genesis_report& r) {
    rectangle_vessel v = add_vessel(sim, {.width = p.width, .height = p.height, .servo_alpha = p.servo_alpha});
    // Disc–wall stiffness for the servo gain before the first estimate: the ball-series value t E_c.
    for (std::size_t s : v.servo) sim.servos[s].kn_wall = mat.emod * double(sim.particles.thickness);

    // Step 1: reduced-size placement, staged expansion to n_t, frictionless cycling.
    r.overlapping_placements = place_discs(sim, v, p, mat.density, g);
    detail::inertia_floor(sim, emod_floor);
    r.particles = sim.particles.size();
    r.initial_porosity = porosity(sim, v);
    const double n_loose = p.porosity + p.loose_margin;
    r.expansion_multiplier = expansion_multiplier(sim, v, n_loose);
    const double stage_m = std::pow(r.expansion_multiplier, 1.0 / p.expansion_stages);
    double radius_factor = p.initial_radius_factor;  // current radius / drawn radius
    for (int k = 0; k < p.expansion_stages; ++k) {
      const double m = k + 1 == p.expansion_stages ? expansion_multiplier(sim, v, n_loose) : stage_m;  // last: exact
      scale_radii(sim, m);
      radius_factor *= m;
      detail::inertia_floor(sim, emod_floor);
      r.packing = equilibrate(sim, v, p, p.loose_cycles, p.sigma0_tolerance, stage_progress("packing"));
      r.cycles += r.packing.cycles;
    }
    r.porosity_expanded = porosity(sim, v);

    // Step 2: sigma_0 by radius change in the fixed vessel, then the assembly is scaled back so
    // the radii keep their distribution (stresses unchanged), then the servos equalise the walls.
    r.radius_multiplier =
        install_stress_by_radius(sim, v, p, emod_floor, p.stress_iterations, r.stress, stage_progress("stress"));
    r.cycles += r.stress.cycles;
    radius_factor *= r.radius_multiplier;
    if (radius_factor != 1.0) scale_assembly(sim, v, 1.0 / radius_factor);
    detail::inertia_floor(sim, emod_floor);
    set_vessel_stress(sim, v, p.sigma0, p.sigma0);
    r.stress = equilibrate(sim, v, p, p.servo_cycles, p.sigma0_tolerance, stage_progress("stress"));
    r.cycles += r.stress.cycles;
    r.lost = remove_lost(sim, v);
    r.porosity_sigma0 = porosity(sim, v);
    r.porosity_interior_sigma0 = porosity_interior(sim, v, p.porosity_inset * rmax);

    // Step 3: floaters (< n_f contacts within the bond interval) seated in their cages. Each
    // pass seats every floater; between passes the servos re-equilibrate at sigma_0 (at this
    // tiny stress the network creeps by a few overlaps, so a few seated floaters come loose
    // and are seated again); the last pass is not cycled: the bonds (step 4) lock it in.
    auto floaters = find_floaters(sim, v, p.floater_contacts, gap);
    r.floaters_initial = floaters.size();
    for (int round = 0; round < p.floater_rounds && !floaters.empty(); ++round) {
      const auto pass = enlarge_floaters(sim, v, p, floaters, p.floater_overlap * mean_overlap(sim));
      r.floaters_too_big = pass.too_big;
      r.floaters_stuck = pass.stuck;
      r.floaters_enlarged += pass.moved;
      if (pass.moved == 0) break;
      detail::inertia_floor(sim, emod_floor);
      if (round + 1 < p.floater_rounds) {
        r.stress = equilibrate(sim, v, p, p.servo_cycles, p.sigma0_tolerance, stage_progress("floaters"));
        r.cycles += r.stress.cycles;
        r.lost += remove_lost(sim, v);
      }
      floaters = find_floaters(sim, v, p.floater_contacts, gap);
    }
    if (p.remove_below_contacts > 0) {
      // Floating-particle removal: a disc touching nothing carries no load and gets no bond.
      const auto loose = find_floaters(sim, v, p.remove_below_contacts, gap);
      if (!loose.empty()) {
        std::vector<bool> keep(sim.particles.size(), true);
        for (std::size_t i : loose) keep[i] = false;
        sim.remove_particles(keep);
        r.floaters_removed = loose.size();
        floaters = find_floaters(sim, v, p.floater_contacts, gap);
      }
    }
    detail::inertia_floor(sim, emod_floor);
    r.floaters = floaters.size();
    r.particles = sim.particles.size();
    r.porosity = porosity(sim, v);
    r.porosity_interior = porosity_interior(sim, v, p.porosity_inset * rmax);
    return v;
  };

  // Re-targeting: a packing jams at its own porosity (about n_t +- 0.005 interior for a few
  // hundred discs, whatever the expansion target), so a packing outside the tolerance is
  // drawn again; the closest attempt is kept (rebuilt from its generator state).
  std::uint64_t cycles = 0;
  rectangle_vessel v{};
  rng best_state = g;
  double best_miss = std::numeric_limits<double>::infinity();
  int best_attempt = 0;
  for (int a = 1; a <= p.porosity_attempts; ++a) {
    if (a > 1) sim = blank;
    const rng state = g;
    report = {};
    v = attempt(report);
    cycles += report.cycles;
    const double miss = std::abs(report.porosity_interior - p.porosity);
    if (miss < best_miss) best_miss = miss, best_state = state, best_attempt = a;
    if (miss <= p.porosity_tolerance) break;
    if (a == p.porosity_attempts && best_attempt != a) {  // rebuild the closest one
      sim = blank;
      g = best_state;
      report = {};
      v = attempt(report);
      cycles += report.cycles;
    }
  }
  report.attempts = best_attempt;
  report.cycles = cycles;

  // Step 4: bonds with the material's properties (friction restored).
  sim.settings.contact = law_params<typename simulation<M>::contact_law>(mat);
  report.bonds = sim.install_bonds(g, p.bond_gap * p.r_min);
  return v;
}

template <class M>
rectangle_vessel generate(simulation<M>& sim, const material& mat, const genesis_params& p, genesis_report& report) {
  return generate(sim, mat, p, report, [](std::string_view, const simulation<M>&) {});
}

}  // namespace hfdem::specimen
