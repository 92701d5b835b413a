// SPDX-License-Identifier: MIT
/// \file Rigid frictionless walls (MODEL.md §5): 2D line segments, 3D infinite planes, moved
/// by velocity control. A wall touches discs only; it records the force the discs exert on it.
#pragma once
#include <hfdem/core/error.hpp>
#include <hfdem/core/scalar.hpp>

#include <algorithm>
#include <cmath>
#include <string>

namespace hfdem::boundary {

template <Dimension D, Scalar S = double>
struct wall {
  vec<D, S> p0 = vec<D, S>::Zero();       ///< 2D: first end point; 3D: a point of the plane [m]
  vec<D, S> p1 = vec<D, S>::Zero();       ///< 2D: second end point (unused in 3D) [m]
  vec<D, S> normal = vec<D, S>::UnitY();  ///< 3D plane normal (2D: computed from the segment)
  vec<D, S> velocity = vec<D, S>::Zero(); ///< translation velocity [m/s]
  std::string name;

  // Filled every step by the simulation.
  vec<D, S> force = vec<D, S>::Zero();   ///< force the discs exert on the wall [N]
  S normal_force = 0;                    ///< sum of contact normal forces, compression + [N]
  int contacts = 0;                      ///< active (overlapping) contacts

  /// Closest point of the wall to x.
  vec<D, S> closest_point(const vec<D, S>& x) const {
    if constexpr (std::is_same_v<D, dim2>) {
      const vec<D, S> d = p1 - p0;
      const S len2 = d.squaredNorm();
      const S s = len2 > 0 ? std::clamp((x - p0).dot(d) / len2, S(0), S(1)) : S(0);
      return p0 + s * d;
    } else {
      return x - (x - p0).dot(normal) * normal;
    }
  }
  void translate(const vec<D, S>& dx) {
    p0 += dx;
    p1 += dx;
  }
  S length() const { return (p1 - p0).norm(); }
  /// Unit direction along a 2D segment.
  vec<D, S> direction() const { return (p1 - p0).normalized(); }
};

/// A 2D wall segment from a to b.
template <Scalar S = double>
wall<dim2, S> segment(const vec<dim2, S>& a, const vec<dim2, S>& b, std::string name = {}) {
  for (int k = 0; k < 2; ++k) {
    require_finite("wall end point", a[k]);
    require_finite("wall end point", b[k]);
  }
  if ((b - a).norm() <= 0) throw_invalid("wall length", 0, "(0, inf)");
  wall<dim2, S> w;
  w.p0 = a;
  w.p1 = b;
  w.name = std::move(name);
  return w;
}

/// A 3D wall plane through p with unit normal n.
template <Scalar S = double>
wall<dim3, S> plane(const vec<dim3, S>& p, const vec<dim3, S>& n, std::string name = {}) {
  for (int k = 0; k < 3; ++k) {
    require_finite("wall point", p[k]);
    require_finite("wall normal", n[k]);
  }
  if (!(n.norm() > 0)) throw_invalid("wall normal (norm)", n.norm(), "(0, inf)");
  wall<dim3, S> w;
  w.p0 = p;
  w.p1 = p;
  w.normal = n.normalized();
  w.name = std::move(name);
  return w;
}

}  // namespace hfdem::boundary
