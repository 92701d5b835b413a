// SPDX-License-Identifier: MIT
/// \file The values a contact law reads (contact_kinematics), the value it returns
/// (contact_force, with its elastic, bond and damping parts, STYLE C1.8), and the stiffness it
/// reports for the critical-timestep estimate (contact_stiffness). Conventions of MODEL.md §0:
/// normal from A to B, compression positive, opening displacement positive.
#pragma once
#include <hfdem/core/scalar.hpp>

#include <cmath>
#include <cstdint>

namespace hfdem {

/// Why a bond or bonded joint failed (MODEL.md §3.5, §9).
enum class failure_mode : std::uint8_t { none = 0, tension = 1, shear = 2 };

/// Kinematics of one contact over one step (MODEL.md §0).
template <Dimension D, Scalar S = double>
struct contact_kinematics {
  vec<D, S> normal;      ///< unit normal from A to B
  vec<D, S> point;       ///< contact point x_c = x_A + (R_A - U/2) n [m]
  vec<D, S> dshear;      ///< tangential relative displacement increment of B w.r.t. A at x_c [m]
  vec<D, S> dcentre;     ///< relative displacement increment of the centres (v_B - v_A) dt [m]
  rot<D, S> dtheta;      ///< relative rotation increment (omega_B - omega_A) dt [rad]
  S overlap;             ///< U = R_A + R_B - d [m], positive when overlapping
  S dnormal;             ///< normal relative displacement increment, opening positive [m]
  S radius_a;            ///< [m] (0 for a wall)
  S radius_b;            ///< [m]
  S mass;                ///< effective mass m_A m_B/(m_A + m_B) (wall: m_B) [kg]
  S dt;                  ///< step [s]
  S thickness = S(1);    ///< 2D out-of-plane thickness t [m]
  bool wall = false;     ///< A is a wall

  S gap() const { return -overlap; }
  S centre_distance() const { return radius_a + radius_b - overlap; }
};

/// What a law returns: the total force on B (A receives the opposite), a pure couple on B (A
/// receives the opposite) and the parts of the normal force for reporting.
template <Dimension D, Scalar S = double>
struct contact_force {
  vec<D, S> force = vec<D, S>::Zero();  ///< total force on B [N]
  rot<D, S> couple = rot_zero<D, S>();  ///< pure couple on B (bond moment) [N m]
  S fn = 0;                             ///< total normal force, compression + [N]
  S fn_linear = 0;                      ///< elastic part from the linear springs [N]
  S fn_bond = 0;                        ///< parallel-bond part [N]
  S fn_damping = 0;                     ///< dashpot part [N]
  S fs = 0;                             ///< magnitude of the total shear force [N]
  failure_mode failure = failure_mode::none;  ///< set in the step a bond/bonded joint breaks
  bool slipping = false;                ///< Coulomb limit reached this step
  bool torque_free = false;             ///< force acts through the centres (smooth joint, MODEL.md §4.2)
};

/// Stiffness seen by the critical-timestep estimate (MODEL.md §1.4): translational normal and
/// shear stiffness including bond terms, and the rotational stiffness of the bond.
template <Scalar S = double>
struct contact_stiffness {
  S kn = 0;    ///< [N/m]
  S ks = 0;    ///< [N/m]
  S krot = 0;  ///< [N m / rad]
};

/// Turn a stored shear vector into the plane normal to n, keeping its magnitude (the
/// vector form of PFC's "rotate the shear force into the new contact plane", MODEL.md §0).
template <Dimension D, Scalar S>
inline void rotate_into_plane(vec<D, S>& fs, const vec<D, S>& n) {
  const S before = fs.squaredNorm();
  if (before == S(0)) return;
  fs -= fs.dot(n) * n;
  const S after = fs.squaredNorm();
  if (after > S(0)) fs *= std::sqrt(before / after);
}

}  // namespace hfdem
