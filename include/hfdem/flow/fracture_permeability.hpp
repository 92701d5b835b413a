// SPDX-License-Identifier: MIT
/// \file From a natural fracture's permeability to the aperture of its pipes (SPEC.md §6:
/// "natural-fracture permeability K_n sets the aperture of the pipes along it").
///
/// Rule (docs/flow.md "Natural-fracture permeability"):
///  1. The fracture is a parallel-plate channel of hydraulic aperture w_h whose permeability is
///     k_f = w_h^2 / 12 (cubic law, Witherspoon et al. 1980; Zimmerman & Bodvarsson 1996), so
///     w_h = sqrt(12 k_f); its transmissivity per unit depth is k_f w_h = w_h^3 / 12.
///  2. In the pore network the fracture is the chain of domains its line crosses, joined in
///     series by the pipes of the contacts it cuts (every such contact is a smooth joint of the
///     fracture's set, MODEL.md §4.3). Each pipe has the cubic-law conductance
///     w^3 t / (12 mu L_p) with L_p = R_A + R_B (MODEL.md §8.3-8.4), so the chain's resistance is
///     12 mu sum(L_p) / (w^3 t), while a straight channel of aperture w_h over the fracture's
///     length L_f has 12 mu L_f / (w_h^3 t). Equal resistances give the pipe aperture
///        w_f = w_h (sum(L_p) / L_f)^(1/3).
///     sum(L_p) / L_f (about 1-2) is a property of the packing along the line, computed from the
///     installed joints, not fitted.
/// The permeameter measures the result (lab/permeameter.hpp measure_fracture_permeability).
#pragma once
#include <hfdem/core/error.hpp>

#include <cmath>
#include <cstddef>

namespace hfdem::flow {

/// Hydraulic aperture of a parallel-plate fracture of permeability k_f [m^2]: w_h = sqrt(12 k_f) [m].
inline double hydraulic_aperture(double fracture_permeability) {
  require_positive("fracture_permeability", fracture_permeability);
  return std::sqrt(12 * fracture_permeability);
}

/// Sum of the pipe lengths L_p = R_A + R_B (MODEL.md §8.3) of the joint contacts of set `set` [m].
template <class Sim>
double joint_chain_length(const Sim& sim, std::size_t set) {
  if (set >= sim.joint_sets.size()) throw_invalid("joint set", double(set), "[0, number of joint sets)");
  double s = 0;
  for (std::size_t c = 0; c < sim.joints.size(); ++c)
    if (sim.joint_set_of[c] == set) {
      const auto& k = sim.joints.pair[c];
      s += double(sim.particles.radius[k.i]) + double(sim.particles.radius[k.j]);
    }
  return s;
}

/// Pipe aperture w_f = w_h (sum L_p / L_f)^(1/3) of a fracture of permeability k_f [m^2] whose
/// pipes' lengths add up to chain_length [m] along a fracture of length fracture_length [m]
/// (file comment, rule 2).
inline double fracture_pipe_aperture(double fracture_permeability, double chain_length, double fracture_length) {
  require_positive("chain_length", chain_length);
  require_positive("fracture_length", fracture_length);
  return hydraulic_aperture(fracture_permeability) * std::cbrt(chain_length / fracture_length);
}

}  // namespace hfdem::flow
