// SPDX-License-Identifier: MIT
// Canonical models used across the tests (STYLE C7.5).
#pragma once
#include <hfdem/model/simulation.hpp>
#include <hfdem/search/brute_force.hpp>
#include <hfdem/search/cell_list.hpp>

namespace hfdem::test {

/// Undamped model with a fixed step: impact and energy tests.
struct elastic_2d : default_policies<dim2, double> {
  using damping = integrate::no_damping;
  using timestep = integrate::fixed_timestep;
  using search = hfdem::search::brute_force<dim2, double>;
};

struct elastic_3d : default_policies<dim3, double> {
  using damping = integrate::no_damping;
  using timestep = integrate::fixed_timestep;
  using search = hfdem::search::brute_force<dim3, double>;
};

/// The default rock model (linear parallel bond, verlet list, local damping, critical step).
using rock_2d = default_policies<dim2, double>;

}  // namespace hfdem::test
