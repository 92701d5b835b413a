// SPDX-License-Identifier: MIT
/// \file The benchmark specimen shared by bench_cycle.cpp and bench_coupled.cpp: a triangular
/// lattice of 141 x 164 slightly polydisperse discs (radii 0.97-1.0 x 0.5 mm), every neighbour
/// pair bonded, held by four servo walls at 1 MPa and settled for 300 steps (~23 000 discs).
#pragma once
#include <hfdem/core/random.hpp>
#include <hfdem/model/simulation.hpp>

#include <cmath>
#include <cstddef>

namespace bench {

/// Fills the empty simulation `s` with the bonded lattice specimen (see the file comment).
template <class Sim>
void build_bonded_lattice(Sim& s) {
  s.settings.contact.contact = {.emod = 18e9, .kratio = 0.9};
  s.settings.contact.bond = {.pb_emod = 18e9, .pb_kratio = 0.9, .pb_ten = 1e9, .pb_coh = 60e6, .pb_fa = 66};
  s.settings.search.skin = 0.1e-3;
  hfdem::rng g(42);
  const double rmax = 0.5e-3, a = 2 * rmax;
  const int nx = 141, ny = 164;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i)
      s.particles.add({(i + 0.5 * (j % 2)) * a, j * a * std::sqrt(3.0) / 2}, rmax * hfdem::uniform(g, 0.97, 1.0), 2650);
  const double x0 = -rmax, x1 = (nx - 0.5) * a + rmax, y0 = -rmax, y1 = (ny - 1) * a * std::sqrt(3.0) / 2 + rmax;
  const double e = 5 * a;
  s.add_wall(hfdem::boundary::segment<double>({x0 - e, y0}, {x1 + e, y0}, "bottom"));
  s.add_wall(hfdem::boundary::segment<double>({x1 + e, y1}, {x0 - e, y1}, "top"));
  s.add_wall(hfdem::boundary::segment<double>({x0, y1 + e}, {x0, y0 - e}, "left"));
  s.add_wall(hfdem::boundary::segment<double>({x1, y0 - e}, {x1, y1 + e}, "right"));
  const hfdem::vec<hfdem::dim2> in[4] = {{0, 1}, {0, -1}, {1, 0}, {-1, 0}};
  for (std::size_t w = 0; w < 4; ++w) {
    hfdem::boundary::servo<hfdem::dim2> sv;
    sv.p = {.target_stress = 1e6, .max_velocity = 0.05};
    sv.wall_index = w;
    sv.inward = in[w];
    sv.bound_a = w < 2 ? 2 : 0;
    sv.bound_b = w < 2 ? 3 : 1;
    s.servos.push_back(sv);
  }
  s.install_bonds(g, 0.04 * rmax);
  s.run(300);
}

}  // namespace bench
