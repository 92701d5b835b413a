// SPDX-License-Identifier: MIT
/// \file What a calibration parameter file carries, without a file format: `micro_fields`,
/// the one list of a material's micro-parameters under their PFC names (density, emod, fric,
/// kratio, pb_rmul, pb_emod, pb_ten, pb_ten_sd, pb_mcf, pb_coh, pb_coh_sd, pb_fa, pb_kratio,
/// rr_fric; SI units: Pa, kg/m^3, degrees) with their specimen::material members, and the
/// target macro-properties of a calibration (`calibration_targets`, `targets_of` a SPEC §2
/// row). The examples read and write these as TOML files (targets.toml, material.toml) with
/// toml++ in examples/common/parameter_toml.hpp; material_from, material_toml, the calibrate
/// example's `fitted_parameters` JSON and hf_params::params_text all loop over micro_fields.
#pragma once
#include <hfdem/specimen/materials.hpp>

#include <array>
#include <limits>
#include <string>
#include <string_view>

namespace hfdem::experiment {

/// One micro-parameter of specimen::material: its PFC name (the material.toml key under
/// `[micro]`, the JSON key), the member, and whether material_from requires it > 0 (true) or
/// >= 0 (false).
struct micro_field {
  std::string_view name;
  double specimen::material::*member;
  bool positive;
};

/// Every micro-parameter a material.toml may set, in file order (file comment).
inline constexpr std::array<micro_field, 14> micro_fields = {{
    {"density", &specimen::material::density, true},     // [kg/m^3]
    {"emod", &specimen::material::emod, true},           // [Pa]
    {"fric", &specimen::material::fric, false},          // [-]
    {"kratio", &specimen::material::kratio, true},       // [-]
    {"pb_rmul", &specimen::material::pb_rmul, true},     // [-]
    {"pb_emod", &specimen::material::pb_emod, true},     // [Pa]
    {"pb_ten", &specimen::material::pb_ten, false},      // [Pa]
    {"pb_ten_sd", &specimen::material::pb_ten_sd, false},  // [Pa]
    {"pb_mcf", &specimen::material::pb_mcf, false},      // [-]
    {"pb_coh", &specimen::material::pb_coh, false},      // [Pa]
    {"pb_coh_sd", &specimen::material::pb_coh_sd, false},  // [Pa]
    {"pb_fa", &specimen::material::pb_fa, false},        // [deg]
    {"pb_kratio", &specimen::material::pb_kratio, true},  // [-]
    {"rr_fric", &specimen::material::rr_fric, false},    // [-] rolling resistance (0: none)
}};

/// Target macro-properties of a calibration (SI units; NaN for optional ones not given).
struct calibration_targets {
  std::string material;          ///< base material (specimen size, first guess)
  double young = 0;              ///< E [Pa] > 0
  double poisson = 0;            ///< nu [-] in (0, 0.5)
  double ucs = 0;                ///< [Pa] > 0
  double cohesion = 0;           ///< [Pa] > 0
  double friction_angle = 0;     ///< [deg] in (0, 90)
  double tensile = std::numeric_limits<double>::quiet_NaN();    ///< [Pa] (optional)
  double brazilian = std::numeric_limits<double>::quiet_NaN();  ///< [Pa] (optional)
};

/// Targets of a SPEC.md §2 row (NaN targets of the table stay NaN; mortar's tensile figure is Brazilian).
inline calibration_targets targets_of(const specimen::material& m) {
  calibration_targets t;
  t.material = std::string(m.name);
  t.young = m.targets.young_modulus.value;
  t.poisson = m.targets.poisson_ratio.value;
  t.ucs = m.targets.ucs.value;
  t.cohesion = m.targets.cohesion.value;
  t.friction_angle = m.targets.friction_angle.value;
  if (m.name == "mortar") t.brazilian = m.targets.tensile_strength.value;
  else t.tensile = m.targets.tensile_strength.value;
  return t;
}

}  // namespace hfdem::experiment
