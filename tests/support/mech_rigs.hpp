// SPDX-License-Identifier: MIT
/// \file Rigs for the mechanics tests (contact, integrate, boundary, core): small models with
/// one policy swapped, hand-made contact kinematics for calling a law alone, prescribed motion of
/// a particle, lattice and random packings, a servo-controlled box, and independent
/// (test-side) geometry helpers.
#pragma once
#include "support/models.hpp"

#include <hfdem/core/random.hpp>

#include <cmath>
#include <cstdint>
#include <vector>

namespace hfdem::test::mech {

/// Undamped, critical step, brute-force search: time-step stability rigs.
struct critical_undamped_2d : default_policies<dim2, double> {
  using damping = integrate::no_damping;
  using timestep = integrate::critical_timestep;
  using search = hfdem::search::brute_force<dim2, double>;
};

/// Local damping with a fixed step: damping rigs.
struct local_fixed_2d : default_policies<dim2, double> {
  using timestep = integrate::fixed_timestep;
  using search = hfdem::search::brute_force<dim2, double>;
};

/// Local damping with density scaling (quasi-static packings, servo).
struct scaled_2d : default_policies<dim2, double> {
  using timestep = integrate::density_scaling;
};

using vec2 = vec<dim2, double>;
using vec3 = vec<dim3, double>;

/// |a - b| <= tol |b|: relative agreement with the expected value b.
inline bool rel_close(double a, double b, double tol) { return std::abs(a - b) <= tol * std::abs(b); }

/// Kinematics of a disc-disc contact in 2D for calling a law alone (MODEL.md §0): B moves by
/// dcentre relative to A, no spin, so dnormal/dshear are the parts of dcentre along/normal to n.
inline contact_kinematics<dim2, double> kin2(const vec2& normal, double overlap, const vec2& dcentre,
                                             double ra = 1e-3, double rb = 1e-3, double dt = 1e-7,
                                             double mass = 1e-2) {
  contact_kinematics<dim2, double> k;
  k.normal = normal;
  k.overlap = overlap;
  k.point = (ra - 0.5 * overlap) * normal;  // A at the origin
  k.dcentre = dcentre;
  k.dnormal = dcentre.dot(normal);
  k.dshear = dcentre - k.dnormal * normal;
  k.dtheta = 0;
  k.radius_a = ra;
  k.radius_b = rb;
  k.mass = mass;
  k.dt = dt;
  return k;
}

/// Prescribe the motion of particle i: every degree of freedom fixed, velocity and spin set.
template <class Sim>
void prescribe(Sim& sim, std::size_t i, const typename Sim::vec_t& v,
               typename Sim::rot_t w = rot_zero<typename Sim::D, double>()) {
  sim.particles.fixity[i] = fix_all;
  sim.particles.velocity[i] = v;
  sim.particles.spin[i] = w;
}

/// Hexagonal strip/block of equal touching discs: nx per row, ny rows, first centre at origin.
template <class Sim>
void hex_block(Sim& sim, int nx, int ny, double r, double rho = 2650) {
  for (int row = 0; row < ny; ++row)
    for (int c = 0; c < nx; ++c)
      sim.particles.add({(2 * c + (row % 2)) * r, row * std::sqrt(3.0) * r}, r, rho);
}

/// Non-overlapping random discs on a jittered grid of nx x ny cells of edge `cell` starting at
/// origin: radius uniform in [rmin, rmax] (rmax < cell/2), centre jittered by what is left.
template <class Sim>
void jittered_grid(Sim& sim, int nx, int ny, double cell, double rmin, double rmax, rng& g,
                   double rho = 2650, vec2 origin = vec2::Zero()) {
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const double r = uniform(g, rmin, rmax);
      const double room = 0.5 * cell - r;
      const vec2 c{origin.x() + (i + 0.5) * cell + uniform(g, -room, room),
                   origin.y() + (j + 0.5) * cell + uniform(g, -room, room)};
      sim.particles.add(c, r, rho);
    }
}

/// Box of four frictionless walls around [x0, x1] x [y0, y1] with a servo on each; walls are
/// extended by `ext` beyond the corners. Order: 0 left, 1 right, 2 bottom, 3 top. Stresses are
/// compression positive: sx on the left/right walls, sy on the bottom/top walls.
template <class Sim>
void servo_box(Sim& sim, double x0, double y0, double x1, double y1, double sx, double sy, double ext,
               double vmax) {
  sim.add_wall(boundary::segment<double>({x0, y0 - ext}, {x0, y1 + ext}, "left"));
  sim.add_wall(boundary::segment<double>({x1, y0 - ext}, {x1, y1 + ext}, "right"));
  sim.add_wall(boundary::segment<double>({x0 - ext, y0}, {x1 + ext, y0}, "bottom"));
  sim.add_wall(boundary::segment<double>({x0 - ext, y1}, {x1 + ext, y1}, "top"));
  const vec2 inward[4] = {vec2::UnitX(), -vec2::UnitX(), vec2::UnitY(), -vec2::UnitY()};
  for (std::size_t w = 0; w < 4; ++w) {
    boundary::servo<dim2, double> s;
    s.p = {.target_stress = w < 2 ? sx : sy, .alpha = 0.5, .max_velocity = vmax};
    s.wall_index = w;
    s.inward = inward[w];
    s.bound_a = w < 2 ? 2 : 0;  // the loaded length of a side wall is the bottom-top distance
    s.bound_b = w < 2 ? 3 : 1;
    sim.servos.push_back(s);
  }
}

/// Test-side proper intersection of segments p1p2 and q1q2 (parametric solve, independent of
/// the engine's orientation test).
inline bool segments_cross(const vec2& p1, const vec2& p2, const vec2& q1, const vec2& q2) {
  const vec2 r = p2 - p1, s = q2 - q1;
  const double den = r.x() * s.y() - r.y() * s.x();
  if (std::abs(den) < 1e-300) return false;
  const vec2 d = q1 - p1;
  const double t = (d.x() * s.y() - d.y() * s.x()) / den;
  const double u = (d.x() * r.y() - d.y() * r.x()) / den;
  return t > 0 && t < 1 && u > 0 && u < 1;
}

}  // namespace hfdem::test::mech
