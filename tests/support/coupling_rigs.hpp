// SPDX-License-Identifier: MIT
/// \file Rigs for the flow-coupling tests: a damped fixed-step model with a Verlet list, a rigid
/// model, a square lattice of equal discs, bonding and walls around a lattice patch.
#pragma once
#include "support/models.hpp"

#include <hfdem/boundary/wall.hpp>
#include <hfdem/core/random.hpp>
#include <hfdem/model/simulation.hpp>

#include <cmath>

namespace hfdem::test::coupling {

using vec2 = vec<dim2, double>;

/// Local damping 0.7, fixed step, Verlet list (rebuild counting).
struct damped_2d : default_policies<dim2, double> {
  using timestep = integrate::fixed_timestep;
};
/// No damping, fixed step: rigid discs for pure flow.
struct rigid_2d : default_policies<dim2, double> {
  using damping = integrate::no_damping;
  using timestep = integrate::fixed_timestep;
};

/// Contact and bond parameters that validate: E = 1 GPa discs, strong bonds (pb_ten, pb_coh [Pa]).
template <class Sim>
void rock_params(Sim& sim, double dt, double pb_ten = 1e12, double pb_coh = 1e12) {
  sim.settings.contact.contact = {.emod = 1e9, .kratio = 1.0, .fric = 0.5};
  sim.settings.contact.bond = {.pb_emod = 1e9, .pb_kratio = 1.0, .pb_ten = pb_ten, .pb_coh = pb_coh, .pb_fa = 30};
  sim.settings.timestep.dt = dt;
}

/// nx x ny touching discs of radius R, centres (R + 2R i, R + 2R j): the patch spans
/// [0, 2R nx] x [0, 2R ny]. Index of disc (i, j) = j nx + i.
template <class Sim>
void square_lattice(Sim& sim, int nx, int ny, double R, bool fixed = false, double rho = 2650) {
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const std::size_t k = sim.particles.add(vec2(R + 2 * R * i, R + 2 * R * j), R, rho);
      if (fixed) sim.particles.fixity[k] = fix_all;
    }
}

/// Four walls touching the patch [0, w] x [0, h]: left, right, bottom, top (indices 0..3).
template <class Sim>
void box_walls(Sim& sim, double w, double h) {
  const double e = 0.1 * (w + h);
  sim.add_wall(boundary::segment<double>(vec2(0, -e), vec2(0, h + e), "left"));
  sim.add_wall(boundary::segment<double>(vec2(w, h + e), vec2(w, -e), "right"));
  sim.add_wall(boundary::segment<double>(vec2(w + e, 0), vec2(-e, 0), "bottom"));
  sim.add_wall(boundary::segment<double>(vec2(-e, h), vec2(w + e, h), "top"));
}

}  // namespace hfdem::test::coupling
