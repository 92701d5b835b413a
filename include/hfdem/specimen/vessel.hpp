// SPDX-License-Identifier: MIT
/// \file The rectangular vessel of the genesis and of the confined specimens (MODEL.md §5, §6):
/// four frictionless wall segments (bottom, right, top, left) with one servo each, wired with
/// their inward directions and the two walls bounding their loaded length. Measurements from
/// the current wall positions: the box, its area, the porosity 1 - sum(pi R^2) / A
/// (MODEL.md §6 step 1) and the four wall stresses sum(F_n) / (L_w t) (MODEL.md §5).
#pragma once
#include <hfdem/boundary/servo.hpp>
#include <hfdem/boundary/wall.hpp>
#include <hfdem/core/error.hpp>
#include <hfdem/model/simulation.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>

namespace hfdem::specimen {

/// Geometry and servo settings of a rectangular vessel [x0, x0 + width] x [y0, y0 + height].
struct vessel_params {
  double width = 38.1e-3;    ///< [m], > 0
  double height = 95.25e-3;  ///< [m], > 0
  double x0 = 0;             ///< lower-left corner x [m]
  double y0 = 0;             ///< lower-left corner y [m]
  /// Each wall extends this far beyond the corners so the box stays closed while walls move [m], >= 0
  /// (0: 10 % of the shorter side).
  double overhang = 0;
  double servo_alpha = 0.5;  ///< servo relaxation factor alpha_s [-] in (0, 1] (MODEL.md §5)
  double max_velocity = 1.0; ///< servo speed cap [m/s] (density scaling: m per step)

  void validate() const {
    require_positive("width", width);
    require_positive("height", height);
    require_finite("x0", x0);
    require_finite("y0", y0);
    require_non_negative("overhang", overhang);
    require_open("servo_alpha", servo_alpha, 0, 1.0 + 1e-12);
    require_positive("max_velocity", max_velocity);
  }
};

/// Indices of the four walls and their servos, in the order bottom, right, top, left.
struct rectangle_vessel {
  enum side : std::size_t { bottom = 0, right = 1, top = 2, left = 3 };
  std::array<std::size_t, 4> wall{};
  std::array<std::size_t, 4> servo{};
};

/// Current box of a vessel from its wall positions [m].
struct vessel_box {
  double x0, x1, y0, y1;
  double width() const { return x1 - x0; }
  double height() const { return y1 - y0; }
  double area() const { return width() * height(); }
};

/// \brief Adds the four walls and four (inactive, target 0) servos of a rectangular vessel.
/// Servo inward directions point into the box; each servo's loaded length is the distance
/// between the two walls across it (bottom/top: left-right; left/right: bottom-top).
template <class M>
rectangle_vessel add_vessel(simulation<M>& sim, const vessel_params& p) {
  static_assert(std::is_same_v<typename M::dimension, dim2>, "add_vessel: 2D only");
  using vec_t = vec<dim2, typename M::scalar>;
  p.validate();
  const double e = p.overhang > 0 ? p.overhang : 0.1 * std::min(p.width, p.height);
  const double x0 = p.x0, x1 = p.x0 + p.width, y0 = p.y0, y1 = p.y0 + p.height;
  rectangle_vessel v;
  v.wall[rectangle_vessel::bottom] = sim.add_wall(boundary::segment<double>({x0 - e, y0}, {x1 + e, y0}, "bottom"));
  v.wall[rectangle_vessel::right] = sim.add_wall(boundary::segment<double>({x1, y0 - e}, {x1, y1 + e}, "right"));
  v.wall[rectangle_vessel::top] = sim.add_wall(boundary::segment<double>({x0 - e, y1}, {x1 + e, y1}, "top"));
  v.wall[rectangle_vessel::left] = sim.add_wall(boundary::segment<double>({x0, y0 - e}, {x0, y1 + e}, "left"));
  const std::array<vec_t, 4> inward = {vec_t(0, 1), vec_t(-1, 0), vec_t(0, -1), vec_t(1, 0)};
  for (std::size_t s = 0; s < 4; ++s) {
    boundary::servo<dim2, typename M::scalar> sv;
    sv.p = {.target_stress = 0, .alpha = p.servo_alpha, .max_velocity = p.max_velocity};
    sv.wall_index = v.wall[s];
    sv.inward = inward[s];
    const bool horizontal = s == rectangle_vessel::bottom || s == rectangle_vessel::top;
    sv.bound_a = horizontal ? v.wall[rectangle_vessel::left] : v.wall[rectangle_vessel::bottom];
    sv.bound_b = horizontal ? v.wall[rectangle_vessel::right] : v.wall[rectangle_vessel::top];
    sv.active = false;
    v.servo[s] = sim.servos.size();
    sim.servos.push_back(sv);
  }
  return v;
}

/// The box spanned by the vessel's walls now.
template <class M>
vessel_box box_of(const simulation<M>& sim, const rectangle_vessel& v) {
  using R = rectangle_vessel;
  return {double(sim.walls[v.wall[R::left]].p0.x()), double(sim.walls[v.wall[R::right]].p0.x()),
          double(sim.walls[v.wall[R::bottom]].p0.y()), double(sim.walls[v.wall[R::top]].p0.y())};
}

/// Sum of the disc areas pi R^2 (2D, per unit thickness) [m^2].
template <class M>
double solid_area(const simulation<M>& sim) {
  double s = 0;
  for (std::size_t i = 0; i < sim.particles.size(); ++i) s += double(sim.particles.radius[i]) * sim.particles.radius[i];
  return hfdem::pi * s;
}

/// Porosity n = 1 - sum(pi R^2) / A_vessel, overlaps not subtracted (MODEL.md §6 step 1).
template <class M>
double porosity(const simulation<M>& sim, const rectangle_vessel& v) {
  return 1.0 - solid_area(sim) / box_of(sim, v).area();
}

namespace detail {

/// \brief Exact area of the disc (centre (cx, cy), radius r) inside the axis-aligned rectangle
/// [x0, x1] x [y0, y1] [m^2]: the integral over x of the chord clipped to [y0, y1], split where
/// the chord ends cross y0 or y1 and integrated with the antiderivative of sqrt(r^2 - t^2).
inline double disc_rectangle_area(double cx, double cy, double r, double x0, double x1, double y0, double y1) {
  const double a = std::max(x0 - cx, -r), b = std::min(x1 - cx, r);
  const double c = y0 - cy, d = y1 - cy;
  if (!(b > a) || !(d > c) || c >= r || d <= -r) return 0;
  const double r2 = r * r;
  auto h = [&](double t) { return std::sqrt(std::max(0.0, r2 - t * t)); };
  // Antiderivative of sqrt(r^2 - t^2).
  auto H = [&](double t) { return 0.5 * (t * h(t) + r2 * std::asin(std::clamp(t / r, -1.0, 1.0))); };
  double cut[6] = {a, b, 0, 0, 0, 0};
  int n = 2;
  for (double y : {c, d})
    if (std::abs(y) < r) {
      const double t = std::sqrt(r2 - y * y);
      for (double s : {-t, t})
        if (s > a && s < b) cut[n++] = s;
    }
  std::sort(cut, cut + n);
  double area = 0;
  for (int k = 0; k + 1 < n; ++k) {
    const double t0 = cut[k], t1 = cut[k + 1];
    if (!(t1 > t0)) continue;
    const double hm = h(0.5 * (t0 + t1));  // the clipping is the same over the whole piece
    const bool top_h = hm < d, bottom_h = -hm > c;
    if ((top_h ? hm : d) <= (bottom_h ? -hm : c)) continue;
    const double hint = H(t1) - H(t0), len = t1 - t0;
    area += (top_h ? hint : d * len) - (bottom_h ? -hint : c * len);
  }
  return area;
}

}  // namespace detail

/// \brief Porosity of the interior region of the vessel, the box shrunk by `inset` [m] on every
/// side: 1 - (disc area inside the region, exact disc–rectangle intersections) / region area
/// (overlaps not subtracted). The PFC practice of measuring porosity away from the walls,
/// which loosen the packing next to them; inset = 0 gives porosity().
template <class M>
double porosity_interior(const simulation<M>& sim, const rectangle_vessel& v, double inset) {
  require_non_negative("inset", inset);
  const vessel_box b = box_of(sim, v);
  const double x0 = b.x0 + inset, x1 = b.x1 - inset, y0 = b.y0 + inset, y1 = b.y1 - inset;
  if (!(x1 > x0 && y1 > y0)) throw_invalid("inset", inset, "[0, half the shorter side of the box)");
  double solid = 0;
  for (std::size_t i = 0; i < sim.particles.size(); ++i) {
    const auto& x = sim.particles.position[i];
    solid += detail::disc_rectangle_area(double(x.x()), double(x.y()), double(sim.particles.radius[i]), x0, x1, y0, y1);
  }
  return 1.0 - solid / ((x1 - x0) * (y1 - y0));
}

/// Stress on each wall (bottom, right, top, left) from the last step: sum of its contact
/// normal forces over its loaded length times thickness, compression + [Pa] (MODEL.md §5).
template <class M>
std::array<double, 4> wall_stresses(const simulation<M>& sim, const rectangle_vessel& v) {
  std::array<double, 4> s{};
  for (std::size_t k = 0; k < 4; ++k) {
    const auto& sv = sim.servos[v.servo[k]];
    const double area = double(sv.loaded_length(sim.walls)) * double(sim.particles.thickness);
    s[k] = double(sim.walls[v.wall[k]].normal_force) / area;
  }
  return s;
}

/// Servo targets: sigma_x on the left and right walls, sigma_y on bottom and top [Pa]
/// (compression +); activates the four servos.
template <class M>
void set_vessel_stress(simulation<M>& sim, const rectangle_vessel& v, double sigma_x, double sigma_y) {
  require_finite("sigma_x", sigma_x);
  require_finite("sigma_y", sigma_y);
  for (std::size_t k = 0; k < 4; ++k) {
    auto& sv = sim.servos[v.servo[k]];
    const bool horizontal = k == rectangle_vessel::bottom || k == rectangle_vessel::top;
    sv.p.target_stress = horizontal ? sigma_y : sigma_x;
    sv.active = true;
  }
}

/// Stops the four servos (walls keep their place).
template <class M>
void freeze_vessel(simulation<M>& sim, const rectangle_vessel& v) {
  for (std::size_t k = 0; k < 4; ++k) {
    sim.servos[v.servo[k]].active = false;
    sim.walls[v.wall[k]].velocity.setZero();
  }
}

}  // namespace hfdem::specimen
