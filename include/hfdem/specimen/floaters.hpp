// SPDX-License-Identifier: MIT
/// \file Genesis step 3 (MODEL.md §6, specimen/genesis.hpp): floater elimination by seating each
/// floater in its cage, the largest empty circle tangent to three of its bounds
/// (`enlarge_floaters`, `detail::tangent_circles`).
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

namespace detail {

/// A bound of an empty circle around a floater: a disc (centre c, radius r) or a wall line
/// {x : n . x = e} with n the unit normal into the box. Coordinates relative to the floater.
struct cage_bound {
  bool wall = false;
  double cx = 0, cy = 0, r = 0;  // disc
  double nx = 0, ny = 0, e = 0;  // wall
  /// Clearance of the circle (x, y, rho) from this bound (< 0: overlap) [m].
  double clearance(double x, double y, double rho) const {
    return wall ? nx * x + ny * y - e - rho : std::hypot(x - cx, y - cy) - r - rho;
  }
  /// Unit normal of the bound at its closest point to (x, y), pointing to (x, y).
  void normal(double x, double y, double& ox, double& oy) const {
    if (wall) {
      ox = nx, oy = ny;
    } else {
      const double d = std::hypot(x - cx, y - cy);
      ox = (x - cx) / d, oy = (y - cy) / d;
    }
  }
  /// The tangency condition as a row a . (x, y) + a_rho rho = b, linear after subtracting the
  /// disc bound `d` (for a wall it is linear already).
  void row(const cage_bound& d, double& ax, double& ay, double& ar, double& b) const {
    if (wall) {
      ax = nx, ay = ny, ar = -1, b = e;
    } else {
      ax = 2 * (cx - d.cx), ay = 2 * (cy - d.cy), ar = 2 * (r - d.r);
      b = cx * cx + cy * cy - d.cx * d.cx - d.cy * d.cy - r * r + d.r * d.r;
    }
  }
};

/// \brief Circles tangent (externally) to three bounds, at least one of them a disc
/// (Apollonius): two tangency rows minus the disc's give (x, y) linear in rho, the disc's
/// equation |x - c|^2 = (r + rho)^2 then a quadratic in rho. Calls f(x, y, rho) per root rho > 0
/// that is a stable seat: the three contact normals (bound to circle) span the plane
/// positively, so pushes along them balance with all three in compression (the circle is wedged).
template <class F>
void tangent_circles(const cage_bound& a, const cage_bound& b, const cage_bound& c, F&& f) {
  const cage_bound* d = !a.wall ? &a : !b.wall ? &b : !c.wall ? &c : nullptr;
  if (!d) return;
  const cage_bound* o[2];
  int k = 0;
  for (const cage_bound* q : {&a, &b, &c})
    if (q != d) o[k++] = q;
  double m[2][2], ar[2], rhs[2];
  for (int i = 0; i < 2; ++i) o[i]->row(*d, m[i][0], m[i][1], ar[i], rhs[i]);
  const double det = m[0][0] * m[1][1] - m[0][1] * m[1][0];
  const double scale = std::abs(m[0][0] * m[1][1]) + std::abs(m[0][1] * m[1][0]);
  if (!(std::abs(det) > 1e-9 * scale)) return;
  // (x, y) = A + B rho from m (x, y) = rhs - ar rho.
  const double ax = (rhs[0] * m[1][1] - m[0][1] * rhs[1]) / det, ay = (m[0][0] * rhs[1] - rhs[0] * m[1][0]) / det;
  const double bx = -(ar[0] * m[1][1] - m[0][1] * ar[1]) / det, by = -(m[0][0] * ar[1] - ar[0] * m[1][0]) / det;
  const double px = ax - d->cx, py = ay - d->cy;
  const double qa = bx * bx + by * by - 1, qb = 2 * (bx * px + by * py - d->r), qc = px * px + py * py - d->r * d->r;
  auto emit = [&](double rho) {
    if (!(rho > 0 && std::isfinite(rho))) return;
    const double x = ax + bx * rho, y = ay + by * rho;
    double n[3][2];
    a.normal(x, y, n[0][0], n[0][1]);
    b.normal(x, y, n[1][0], n[1][1]);
    c.normal(x, y, n[2][0], n[2][1]);
    const double s0 = n[0][0] * n[1][1] - n[0][1] * n[1][0];
    const double s1 = n[1][0] * n[2][1] - n[1][1] * n[2][0];
    const double s2 = n[2][0] * n[0][1] - n[2][1] * n[0][0];
    if ((s0 > 0 && s1 > 0 && s2 > 0) || (s0 < 0 && s1 < 0 && s2 < 0)) f(x, y, rho);
  };
  if (std::abs(qa) < 1e-12) {
    if (qb != 0) emit(-qc / qb);
    return;
  }
  const double disc = qb * qb - 4 * qa * qc;
  if (disc < 0) return;
  const double s = std::sqrt(disc);
  const double q = -0.5 * (qb + std::copysign(s, qb));  // stable roots q / qa and qc / q
  emit(q / qa);
  if (q != 0) emit(qc / q);
}

}  // namespace detail

/// What one floater pass did.
struct floater_pass {
  std::size_t moved = 0;    ///< floaters given the largest empty circle of their cage
  std::size_t too_big = 0;  ///< floaters whose nearest 3-contact circle is larger than R_max (left as they were)
  std::size_t stuck = 0;    ///< floaters with no such circle at least their size nearby (left as they were)
};

/// \brief Floater elimination (MODEL.md §6 step 3) by enlarging and nudging: each floater in
/// turn (seeing the floaters already placed) is moved to the nearest circle (within 2 R_max)
/// that touches three of its bounds (neighbour discs within two 2 R_max grid cells, vessel
/// walls), is wedged by them (detail::tangent_circles) and overlaps none
/// (the Apollonius circles of every triple of its 12 nearest bounds), and given that radius
/// plus `overlap` [m], so it has exactly three contacts with that overlap. Circles smaller than
/// the floater (it never shrinks) or larger than R_max = ratio R_min (the radius range is kept)
/// are not used; the floater then stays. The neighbours do not move, so the network and its
/// stress are untouched up to the small added contact forces.
template <class M>
floater_pass enlarge_floaters(simulation<M>& sim, const rectangle_vessel& v, const genesis_params& p,
                              const std::vector<std::size_t>& floaters, double overlap) {
  require_non_negative("overlap", overlap);
  floater_pass out;
  if (floaters.empty()) return out;
  const vessel_box b = box_of(sim, v);
  const double rmax = p.ratio * p.r_min;
  detail::disc_grid grid(b.x0, b.y0, b.x1, b.y1, 2 * rmax);
  for (std::size_t i = 0; i < sim.particles.size(); ++i)
    grid.insert(sim.particles.position[i].x(), sim.particles.position[i].y(), static_cast<std::uint32_t>(i));
  constexpr std::size_t nearest = 12;
  std::vector<detail::cage_bound> bounds;
  std::vector<std::pair<double, std::size_t>> order;
  for (std::size_t i : floaters) {
    const double xi = sim.particles.position[i].x(), yi = sim.particles.position[i].y();
    const double ri = sim.particles.radius[i];
    bounds.clear();
    grid.near(xi, yi, 2, [&](std::uint32_t j) {
      if (j == i) return;
      bounds.push_back({.cx = double(sim.particles.position[j].x()) - xi, .cy = double(sim.particles.position[j].y()) - yi,
                        .r = double(sim.particles.radius[j])});
    });
    bounds.push_back({.wall = true, .nx = 1, .ny = 0, .e = b.x0 - xi});
    bounds.push_back({.wall = true, .nx = -1, .ny = 0, .e = -(b.x1 - xi)});
    bounds.push_back({.wall = true, .nx = 0, .ny = 1, .e = b.y0 - yi});
    bounds.push_back({.wall = true, .nx = 0, .ny = -1, .e = -(b.y1 - yi)});
    order.clear();
    for (std::size_t k = 0; k < bounds.size(); ++k) order.push_back({bounds[k].clearance(0, 0, 0), k});
    const std::size_t nb = std::min(nearest, order.size());
    std::partial_sort(order.begin(), order.begin() + nb, order.end());
    const double tol = 1e-9 * p.r_min;  // tangency round-off allowed
    double best_d = std::numeric_limits<double>::infinity(), bx = 0, by = 0, brho = 0;
    bool too_big = false;
    for (std::size_t a = 0; a < nb; ++a)
      for (std::size_t c = a + 1; c < nb; ++c)
        for (std::size_t e = c + 1; e < nb; ++e)
          detail::tangent_circles(bounds[order[a].second], bounds[order[c].second], bounds[order[e].second],
                                  [&](double x, double y, double rho) {
                                    if (rho < ri) return;
                                    // Within 2 R_max, a seat (radius <= R_max) lies inside the searched cells.
                                    const double d = std::hypot(x, y);
                                    if (d >= best_d || d > 2 * rmax) return;
                                    for (const auto& q : bounds)
                                      if (q.clearance(x, y, rho) < -tol) return;
                                    if (rho + overlap > rmax) {
                                      too_big = true;
                                      return;
                                    }
                                    best_d = d, bx = x, by = y, brho = rho;
                                  });
    if (!std::isfinite(best_d)) {
      ++(too_big ? out.too_big : out.stuck);
      continue;
    }
    sim.particles.position[i] = {xi + bx, yi + by};
    sim.particles.reference[i] = sim.particles.position[i];
    sim.particles.velocity[i].setZero();
    sim.particles.set_radius(i, brho + overlap);
    ++out.moved;
  }
  if (out.moved) sim.invalidate();
  return out;
}

}  // namespace hfdem::specimen
