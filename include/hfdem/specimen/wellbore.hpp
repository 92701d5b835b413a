// SPDX-License-Identifier: MIT
/// \file Wellbore carving (MODEL.md §6, hydraulic-fracturing specimens; SPEC.md §4): remove the
/// discs inside a circle, then, in a bounded number of passes, the discs at the hole left with
/// fewer than `min_contacts` contacts (they would fall into the hole). "Inside" is either the
/// centre inside the circle (default: the hole wall then cuts discs, as in a drilled bore whose
/// wall is the envelope of the remaining discs) or any overlap with the circle (a clean hole
/// of at least the nominal radius). A contact here is an intact bond, a smooth joint or a
/// disc–disc / disc–wall overlap.
#pragma once
#include <hfdem/core/error.hpp>
#include <hfdem/model/simulation.hpp>

#include <cmath>
#include <cstddef>
#include <vector>

namespace hfdem::specimen {

/// Which discs a carved hole removes.
enum class carve_rule {
  centre_inside,  ///< |x - c| < R_w
  overlapping     ///< |x - c| < R_w + r (the disc touches the circle)
};

struct wellbore_params {
  double x = 0;             ///< hole centre x [m]
  double y = 0;             ///< hole centre y [m]
  double radius = 3e-3;     ///< hole radius R_w [m], > 0 (SPEC.md §4: diameter 6-10 mm)
  carve_rule rule = carve_rule::centre_inside;
  int min_contacts = 2;     ///< discs at the hole with fewer contacts are removed too [-], >= 0
  /// "At the hole": the disc surface lies within rim_width of the hole circle [m], >= 0
  /// (0: two largest diameters).
  double rim_width = 0;
  int max_passes = 10;      ///< loose-disc removal passes [-], >= 0

  void validate() const {
    require_finite("x", x);
    require_finite("y", y);
    require_positive("radius", radius);
    if (min_contacts < 0) throw_invalid("min_contacts", min_contacts, "[0, inf)");
    require_non_negative("rim_width", rim_width);
    if (max_passes < 0) throw_invalid("max_passes", max_passes, "[0, inf)");
  }
};

struct wellbore_report {
  std::size_t removed_inside = 0;  ///< discs removed by the circle rule
  std::size_t removed_loose = 0;   ///< discs at the hole removed for too few contacts
  int passes = 0;
};

/// True if disc (x, r) is removed by the circle rule.
inline bool inside_hole(const wellbore_params& p, double x, double y, double r) {
  const double d = std::hypot(x - p.x, y - p.y);
  return p.rule == carve_rule::centre_inside ? d < p.radius : d < p.radius + r;
}

/// Contacts of every disc: intact bonds, joints and overlapping pairs / walls (geometric, so no
/// cycle is needed after a removal).
template <class M>
std::vector<int> contact_counts(simulation<M>& sim) {
  sim.update_contacts(true);
  std::vector<int> n(sim.particles.size(), 0);
  using law = typename simulation<M>::contact_law;
  for (std::size_t c = 0; c < sim.contacts.size(); ++c) {
    const auto [i, j] = sim.contacts.pair[c];
    if ((sim.contacts.flags[c] & contact_replaced) != 0) continue;
    if (law::intact(sim.contacts.state[c]) || sim.pair_kinematics(i, j, 0).overlap > 0) { ++n[i]; ++n[j]; }
  }
  for (std::size_t c = 0; c < sim.joints.size(); ++c) { ++n[sim.joints.pair[c].i]; ++n[sim.joints.pair[c].j]; }
  for (std::size_t c = 0; c < sim.wall_contacts.size(); ++c) {
    const auto [w, q] = sim.wall_contacts.pair[c];
    if (sim.wall_kinematics(w, q, 0).overlap > 0) ++n[q];
  }
  return n;
}

/// \brief Carves the hole (see the file comment) and removes the loose discs at its rim.
template <class M>
wellbore_report carve_wellbore(simulation<M>& sim, const wellbore_params& p) {
  static_assert(std::is_same_v<typename M::dimension, dim2>, "carve_wellbore: 2D only");
  p.validate();
  wellbore_report rep;
  double rmax = 0;
  for (std::size_t i = 0; i < sim.particles.size(); ++i) rmax = std::max<double>(rmax, sim.particles.radius[i]);
  const double rim = p.rim_width > 0 ? p.rim_width : 4 * rmax;
  std::vector<bool> keep(sim.particles.size(), true);
  for (std::size_t i = 0; i < sim.particles.size(); ++i)
    if (inside_hole(p, sim.particles.position[i].x(), sim.particles.position[i].y(), sim.particles.radius[i])) {
      keep[i] = false;
      ++rep.removed_inside;
    }
  if (rep.removed_inside) sim.remove_particles(keep);
  for (; rep.passes < p.max_passes && p.min_contacts > 0; ++rep.passes) {
    const auto n = contact_counts(sim);
    keep.assign(sim.particles.size(), true);
    std::size_t removed = 0;
    for (std::size_t i = 0; i < sim.particles.size(); ++i) {
      const auto& x = sim.particles.position[i];
      const double surface = std::hypot(x.x() - p.x, x.y() - p.y) - sim.particles.radius[i];
      if (surface <= p.radius + rim && n[i] < p.min_contacts) {
        keep[i] = false;
        ++removed;
      }
    }
    if (removed == 0) break;
    sim.remove_particles(keep);
    rep.removed_loose += removed;
  }
  sim.invalidate();
  return rep;
}

}  // namespace hfdem::specimen
