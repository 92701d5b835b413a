// SPDX-License-Identifier: MIT
/// \file Scalar and dimension vocabulary: dim2/dim3 tags, fixed-size vectors, the
/// rotation type (a scalar angle in 2D, an axis vector in 3D) and the 2D/3D cross
/// products of MODEL.md §0.
#pragma once
#include <Eigen/Core>
#include <cmath>
#include <concepts>
#include <type_traits>

namespace hfdem {

/// Two-dimensional model: discs of unit out-of-plane thickness (MODEL.md §0).
struct dim2 { static constexpr int value = 2; static constexpr int rot_dofs = 1; };
/// Three-dimensional model: spheres.
struct dim3 { static constexpr int value = 3; static constexpr int rot_dofs = 3; };

template <class D>
concept Dimension = std::same_as<D, dim2> || std::same_as<D, dim3>;

template <class S>
concept Scalar = std::floating_point<S>;

/// Position, velocity, force.
template <Dimension D, Scalar S = double>
using vec = Eigen::Matrix<S, D::value, 1>;

namespace detail {
template <class D, class S> struct rot_type { using type = S; };
template <class S> struct rot_type<dim3, S> { using type = Eigen::Matrix<S, 3, 1>; };
}  // namespace detail

/// Rotation, angular velocity, moment: scalar (about z) in 2D, vector in 3D.
template <Dimension D, Scalar S = double>
using rot = typename detail::rot_type<D, S>::type;

template <Dimension D, Scalar S>
constexpr rot<D, S> rot_zero() {
  if constexpr (std::is_same_v<D, dim2>) return S(0);
  else return rot<D, S>::Zero();
}

namespace detail {
/// a x b in 3D, written out: Eigen's MatrixBase::cross is only declared by <Eigen/Core> (its
/// definition lives in <Eigen/Geometry>, which this header does not include).
template <Scalar S>
inline vec<dim3, S> cross3(const vec<dim3, S>& a, const vec<dim3, S>& b) {
  return {a.y() * b.z() - a.z() * b.y(), a.z() * b.x() - a.x() * b.z(), a.x() * b.y() - a.y() * b.x()};
}
}  // namespace detail

/// omega x r: the velocity of a point at lever arm r on a body spinning at omega.
template <Scalar S>
inline vec<dim2, S> cross(S omega, const vec<dim2, S>& r) { return {-omega * r.y(), omega * r.x()}; }
template <Scalar S>
inline vec<dim3, S> cross(const vec<dim3, S>& omega, const vec<dim3, S>& r) { return detail::cross3(omega, r); }

/// r x F: the moment of force F applied at lever arm r (scalar in 2D).
template <Scalar S>
inline S moment_of(const vec<dim2, S>& r, const vec<dim2, S>& f) { return r.x() * f.y() - r.y() * f.x(); }
template <Scalar S>
inline vec<dim3, S> moment_of(const vec<dim3, S>& r, const vec<dim3, S>& f) { return detail::cross3(r, f); }

/// Component of a rotation along a unit axis n (2D: the rotation itself).
template <Scalar S>
inline S along(S theta, const vec<dim2, S>&) { return theta; }
template <Scalar S>
inline S along(const vec<dim3, S>& theta, const vec<dim3, S>& n) { return theta.dot(n); }

/// Squared norm of a rotation-type value.
template <Scalar S> inline S rot_norm(S a) { return std::abs(a); }
template <Scalar S> inline S rot_norm(const vec<dim3, S>& a) { return a.norm(); }

/// Disc (2D, thickness t) or sphere (3D) volume, mass uses it with the density.
template <Dimension D, Scalar S>
inline S particle_volume(S radius, S thickness = S(1)) {
  constexpr S pi = S(3.14159265358979323846);
  if constexpr (std::is_same_v<D, dim2>) return pi * radius * radius * thickness;
  else return S(4) / S(3) * pi * radius * radius * radius;
}
/// Moment of inertia about the centre: disc m R^2/2, sphere 2 m R^2/5 (MODEL.md §0).
template <Dimension D, Scalar S>
inline S particle_inertia(S mass, S radius) {
  if constexpr (std::is_same_v<D, dim2>) return S(0.5) * mass * radius * radius;
  else return S(0.4) * mass * radius * radius;
}

inline constexpr double pi = 3.14159265358979323846;

}  // namespace hfdem
