// SPDX-License-Identifier: MIT
/// \file Natural-fracture fillings (SPEC.md §5, R4): the four filling materials of the study
/// with their laboratory lap-shear strengths tau_0 (brown glue 0.5 MPa, black glue 1 MPa,
/// cement 2 MPa, white glue 26 MPa) and the interface friction 0.698, and a `filling`: the
/// smooth-joint parameters (MODEL.md §4) a natural fracture of that filling gets, as fitted by
/// the lap-shear twin (lab/lap_shear.hpp, docs/lap_shear.md). The joint stiffness follows the
/// matrix the fracture cuts (MODEL.md §4.4 suggestion, matrix_joint_stiffness); the strengths
/// are the filling's. Files: examples/common/filling_file.hpp reads and writes them.
#pragma once
#include <hfdem/contact/smooth_joint.hpp>
#include <hfdem/core/error.hpp>
#include <hfdem/specimen/materials.hpp>

#include <array>
#include <cmath>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace hfdem::lab {

/// A filling of SPEC.md §5: name and laboratory lap-shear strength tau_0 [Pa].
struct filling_row {
  std::string_view name;
  double target = 0;  ///< tau_0 [Pa]
};

/// SPEC.md §5: the four fillings and their lap-shear strengths.
inline constexpr std::array<filling_row, 4> filling_rows = {{
    {"brown_glue", 0.5e6},
    {"black_glue", 1.0e6},
    {"cement", 2.0e6},
    {"white_glue", 26e6},
}};

/// Interface friction coefficient of the natural fractures, SPEC.md §5 (0.698).
inline constexpr double interface_friction = specimen::mortar_extras::interface_friction;

/// "brown_glue, black_glue, cement, white_glue".
inline std::string filling_names() {
  std::string s;
  for (const auto& f : filling_rows) {
    if (!s.empty()) s += ", ";
    s += f.name;
  }
  return s;
}

/// The row called `name`; invalid_parameter naming the parameter, the value and the valid names.
inline const filling_row& filling_by_name(std::string_view name) {
  for (const auto& f : filling_rows)
    if (f.name == name) return f;
  throw invalid_parameter("hfdem: parameter 'filling' = '" + std::string(name) +
                          "' is not a known filling; valid names: " + filling_names());
}

/// Normal and shear stiffness per unit area of a joint in a matrix [Pa/m] (MODEL.md §4.4:
/// k_n^j ~ the matrix bond stiffness pb_Ec / (R_A + R_B) at the mean radius, k_s^j = k_n^j / pb_kratio).
struct joint_stiffness {
  double sj_kn = 0;
  double sj_ks = 0;
};

/// MODEL.md §4.4 for a matrix of material m packed with radii in [r_min, ratio r_min] (mean
/// radius (1 + ratio) r_min / 2, the uniform distribution of specimen/radii.hpp).
inline joint_stiffness matrix_joint_stiffness(const specimen::material& m, double r_min, double ratio) {
  require_positive("r_min", r_min);
  require_at_least("ratio", ratio, 1.0);
  require_positive("pb_emod", m.pb_emod);
  require_positive("pb_kratio", m.pb_kratio);
  const double r_mean = 0.5 * (1.0 + ratio) * r_min;
  const double kn = m.pb_emod / (2.0 * r_mean);
  return {kn, kn / m.pb_kratio};
}

/// \brief A fitted filling: its name, the smooth-joint parameters of a fracture filled with it
/// (bonded; strengths sj_ten, sj_coh; sj_fric the interface friction) and the lap-shear record
/// of the fit (target, the mean measured strength over the packing seeds, each seed's).
struct filling {
  std::string name;
  contact::smooth_joint<dim2, double>::params joint{};
  double target = 0;          ///< tau_0 of SPEC.md §5 [Pa]
  double shear_strength = 0;  ///< mean tau = F_max / A of the lap-shear twin with `joint` over the seeds [Pa]
  double relative_error = 0;  ///< (shear_strength - target) / target [-]
  std::uint64_t seed = 1;     ///< first packing seed of the lap-shear twin [-]
  std::vector<double> per_seed;  ///< tau of seeds seed, seed + 1, ... [Pa] (mean: shear_strength)

  /// The joint parameters are valid and bonded, the record is consistent.
  void validate() const {
    (void)filling_by_name(name);
    joint.validate();
    if (!joint.sj_bonded) throw_invalid("sj_bonded", 0, "[1, 1] (a filling is a bonded joint)");
    require_positive("sj_coh", joint.sj_coh);
    require_positive("target", target);
    require_positive("shear_strength", shear_strength);
    require_finite("relative_error", relative_error);
    if (per_seed.empty()) throw_invalid("per_seed (count)", 0, "[1, inf)");
    double mean = 0;
    for (double t : per_seed) {
      require_positive("per_seed", t);
      mean += t / double(per_seed.size());
    }
    if (std::abs(mean - shear_strength) > 1e-9 * shear_strength)
      throw_invalid("shear_strength (the mean of per_seed)", shear_strength, "[mean of per_seed]");
  }

  /// The joint parameters with the stiffness of the matrix the fracture cuts (MODEL.md §4.4),
  /// strengths and friction unchanged: what a natural fracture of this filling gets in a
  /// specimen of material m and radii [r_min, ratio r_min].
  contact::smooth_joint<dim2, double>::params joint_in(const specimen::material& m, double r_min,
                                                       double ratio) const {
    auto p = joint;
    const auto k = matrix_joint_stiffness(m, r_min, ratio);
    p.sj_kn = k.sj_kn;
    p.sj_ks = k.sj_ks;
    return p;
  }
};

}  // namespace hfdem::lab
