// SPDX-License-Identifier: MIT
/// \file Structure-of-arrays particle storage: one contiguous array per field (position,
/// velocity, rotation, spin, radius, mass, inertia, force, moment, fixity), accessed by
/// name, never by position (STYLE C1.6). 2D discs have unit out-of-plane thickness by
/// default (MODEL.md §0); 3D particles are spheres.
#pragma once
#include <hfdem/core/error.hpp>
#include <hfdem/core/scalar.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace hfdem {

/// Degrees of freedom a particle can have fixed (bit flags in particle_store::fixity).
enum fixity_flag : std::uint8_t { fix_none = 0, fix_x = 1, fix_y = 2, fix_z = 4, fix_rotation = 8,
                                  fix_all = 15 };

template <Dimension D, Scalar S = double>
struct particle_store {
  using dimension = D;
  using scalar = S;
  using vec_t = vec<D, S>;
  using rot_t = rot<D, S>;

  std::vector<vec_t> position;        ///< centre [m]
  std::vector<vec_t> reference;       ///< centre when created or last reset, for displacement [m]
  std::vector<vec_t> velocity;        ///< translational velocity (mid-step) [m/s]
  std::vector<vec_t> force;           ///< contact force sum of the current step [N]
  std::vector<vec_t> applied_force;   ///< external force (fluid pressure, loads) [N], kept between steps
  std::vector<rot_t> rotation;        ///< accumulated rotation [rad]
  std::vector<rot_t> spin;            ///< angular velocity [rad/s]
  std::vector<rot_t> moment;          ///< contact moment sum of the current step [N m]
  std::vector<rot_t> applied_moment;  ///< external moment [N m]
  std::vector<S> radius;              ///< [m]
  std::vector<S> density;             ///< [kg/m^3]
  std::vector<S> mass;                ///< true mass [kg] (2D: per thickness t)
  std::vector<S> inertia;             ///< true moment of inertia [kg m^2]
  std::vector<S> inertial_mass;       ///< mass used by the integrator (density scaling may change it) [kg]
  std::vector<S> inertial_moment;     ///< moment of inertia used by the integrator [kg m^2]
  std::vector<std::uint8_t> fixity;   ///< fixity_flag bits
  std::vector<std::uint32_t> id;      ///< persistent identifier (survives removals)
  S thickness = S(1);                 ///< 2D out-of-plane thickness t [m]
  std::uint32_t next_id = 0;

  std::size_t size() const noexcept { return radius.size(); }
  bool empty() const noexcept { return radius.empty(); }

  /// Reserve every array (avoids reallocation while a specimen is generated).
  void reserve(std::size_t n) {
    for_each_array([n](auto& a) { a.reserve(n); });
  }

  /// Add one particle at rest; returns its index. Throws invalid_parameter on a bad radius,
  /// density or position.
  std::size_t add(const vec_t& x, S r, S rho) {
    require_positive("radius", r);
    require_positive("density", rho);
    for (int k = 0; k < D::value; ++k) require_finite("position", x[k]);
    position.push_back(x);
    reference.push_back(x);
    velocity.push_back(vec_t::Zero());
    force.push_back(vec_t::Zero());
    applied_force.push_back(vec_t::Zero());
    rotation.push_back(rot_zero<D, S>());
    spin.push_back(rot_zero<D, S>());
    moment.push_back(rot_zero<D, S>());
    applied_moment.push_back(rot_zero<D, S>());
    radius.push_back(r);
    density.push_back(rho);
    mass.push_back(0);
    inertia.push_back(0);
    inertial_mass.push_back(0);
    inertial_moment.push_back(0);
    fixity.push_back(fix_none);
    id.push_back(next_id++);
    update_mass(size() - 1);
    return size() - 1;
  }

  /// Recompute mass and inertia of particle i from its radius and density (MODEL.md §0:
  /// m = rho pi R^2 t, I = m R^2 / 2 in 2D). Resets the inertial values to the true ones.
  void update_mass(std::size_t i) {
    mass[i] = density[i] * particle_volume<D, S>(radius[i], thickness);
    inertia[i] = particle_inertia<D, S>(mass[i], radius[i]);
    inertial_mass[i] = mass[i];
    inertial_moment[i] = inertia[i];
  }

  /// Set the radius of particle i (keeps density; mass follows).
  void set_radius(std::size_t i, S r) {
    require_positive("radius", r);
    radius[i] = r;
    update_mass(i);
  }

  vec_t displacement(std::size_t i) const { return position[i] - reference[i]; }

  /// Remove the particles for which keep[i] is false; returns the map old index -> new index
  /// (or UINT32_MAX for removed ones). Order of the kept particles is preserved.
  std::vector<std::uint32_t> compact(const std::vector<bool>& keep) {
    std::vector<std::uint32_t> map(size(), UINT32_MAX);
    std::size_t n = 0;
    for (std::size_t i = 0; i < size(); ++i)
      if (keep[i]) map[i] = static_cast<std::uint32_t>(n++);
    for_each_array([&](auto& a) {
      std::size_t k = 0;
      for (std::size_t i = 0; i < a.size(); ++i)
        if (keep[i]) a[k++] = a[i];
      a.resize(k);
    });
    return map;
  }

  /// Visit every per-particle array (for compaction, checkpoints, reserve).
  template <class F>
  void for_each_array(F&& f) {
    f(position); f(reference); f(velocity); f(force); f(applied_force);
    f(rotation); f(spin); f(moment); f(applied_moment);
    f(radius); f(density); f(mass); f(inertia); f(inertial_mass); f(inertial_moment);
    f(fixity); f(id);
  }
};

}  // namespace hfdem
