// SPDX-License-Identifier: MIT
/// \file The per-pipe value an aperture law reads (STYLE C1.2 "kinematics"): the contact's
/// normal force, surface gap, bond and joint flags and the pipe class. It is filled by the
/// caller (the mechanics coupling) once per flow step, one value per contact edge.
#pragma once
#include <hfdem/core/scalar.hpp>

#include <cstdint>

namespace hfdem::flow {

/// Which aperture family a pipe belongs to: rock matrix (bonded / touching discs) or a
/// natural fracture (smooth-joint contact). per_class<> picks its law by this flag.
enum class pipe_class : std::uint8_t { matrix = 0, natural_fracture = 1 };

/// What an ApertureLaw reads for one pipe.
template <Scalar S = double>
struct aperture_input {
  S normal_force = 0;   ///< total contact normal force F [N] (per thickness t), compression positive
  S gap = 0;            ///< surface gap g = d - R_A - R_B [m], negative when the discs overlap
  bool bond_intact = true;   ///< the contact still carries an intact bond
  bool joint = false;        ///< smooth-joint contact (F and g measured along the joint normal)
  pipe_class cls = pipe_class::matrix;  ///< matrix or natural-fracture pipe
  std::uint32_t joint_set = 0;  ///< joint set of a smooth-joint pipe (simulation::joint_sets index)
};

}  // namespace hfdem::flow
