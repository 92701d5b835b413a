// SPDX-License-Identifier: MIT
/// \file The five reference rocks of SPEC.md §2 in one table: PFC2D micro-parameters (particle
/// density, E_c, friction, kn/ks; parallel-bond modulus, strengths, kn/ks), the specimen size
/// and particle-size distribution of the calibration tests, and the real-rock macro targets
/// (E, nu, UCS, tensile strength, cohesion, friction angle; NaN where the study gives none).
/// `material_by_name()` looks a rock up (invalid_parameter listing the names otherwise);
/// `contact_params()` turns a row into the linear_parallel_bond params of the disc contacts,
/// `flat_joint_params()` into flat-joint params (the bond columns read as the joint's,
/// docs/flat_joint.md), `law_params<Law>()` picks the one of a model's contact law.
#pragma once
#include <hfdem/contact/flat_joint.hpp>
#include <hfdem/contact/linear_parallel_bond.hpp>
#include <hfdem/core/error.hpp>

#include <array>
#include <limits>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>

namespace hfdem::specimen {

/// A real-rock property: value and the +- spread the study quotes (NaN when not given).
struct quoted_value {
  double value = std::numeric_limits<double>::quiet_NaN();
  double spread = std::numeric_limits<double>::quiet_NaN();
};

/// Laboratory macro-properties of the real rock (SPEC.md §2 "Targets"), SI units.
struct rock_targets {
  quoted_value tensile_strength;  ///< [Pa] (mortar: Brazilian)
  quoted_value ucs;               ///< [Pa]
  quoted_value young_modulus;     ///< E [Pa]
  quoted_value poisson_ratio;     ///< nu [-]
  quoted_value cohesion;          ///< [Pa]
  quoted_value friction_angle;    ///< [deg]
};

/// One row of SPEC.md §2: micro-parameters (PFC2D names), specimen geometry and targets.
struct material {
  std::string_view name;
  // particles and their linear contacts (MODEL.md §2)
  double density = 0;     ///< ba_rho [kg/m^3]
  double emod = 0;        ///< particle E_c, ba_Ec [Pa]
  double fric = 0;        ///< particle friction coefficient ba_fric [-]
  double kratio = 0;      ///< particle kn/ks ba_krat [-]
  bool kratio_assumed = false;  ///< true when the study gives no value (rich shale: 1.5 used)
  double rr_fric = 0;     ///< rolling-resistance coefficient rr_fric [-] (PFC rrlinear; SPEC: 0, none)
  // parallel bonds (MODEL.md §3)
  double pb_rmul = 1;     ///< bond radius multiplier [-]
  double pb_emod = 0;     ///< bond E_c pb_Ec [Pa]
  double pb_ten = 0;      ///< bond normal (tensile) strength, mean [Pa]
  double pb_ten_sd = 0;   ///< its standard deviation [Pa]
  double pb_mcf = 1;      ///< moment contribution factor [-]
  double pb_coh = 0;      ///< bond cohesion, mean [Pa] (standard deviation 0)
  double pb_coh_sd = 0;   ///< [Pa]
  double pb_fa = 0;       ///< bond friction angle [deg]
  double pb_kratio = 0;   ///< bond kn/ks pb_krat [-]
  /// Elements per flat joint fj_nr (used only by a flat-joint model, which reads the bond
  /// columns above as fj_emod, fj_kratio, fj_ten, fj_coh, fj_fa, fj_rmul and fric as fj_fric).
  int fj_nr = 2;
  // calibration specimen (SPEC.md §2)
  double width = 0;       ///< [m]
  double height = 0;      ///< [m]
  double r_min = 0.3e-3;  ///< smallest radius R_min [m]
  double ratio = 1.66;    ///< R_max / R_min [-]
  rock_targets targets{};
};

namespace detail {
inline constexpr double nan = std::numeric_limits<double>::quiet_NaN();
inline constexpr double MPa = 1e6, GPa = 1e9;
}  // namespace detail

/// E target of sandstone 2 [Pa]. SPEC.md §2 prints 73.5 GPa; read as 7.35 GPa because the
/// study's own micro-parameters give the two sandstones the same E / E_c (14.71 / 11 = 1.337,
/// 7.35 / 5.5 = 1.336; same kn/ks, friction and bond radius), E/UCS = 173 is a sandstone's
/// (73.5 GPa would be 1 725, stiffer than quartzite), and a bonded-disc assembly of E_c 5.5 GPa
/// cannot reach 73.5 GPa (docs/calibration.md "Sandstone 2: the E target").
inline constexpr double sandstone2_young_modulus_target = 7.35 * detail::GPa;
/// The figure as printed in SPEC.md §2 [Pa], kept for the record (not a target).
inline constexpr double sandstone2_young_modulus_printed = 73.5 * detail::GPa;

/// SPEC.md §2, micro-parameter and target tables (stresses converted to Pa).
inline constexpr std::array<material, 5> materials = {{
    {.name = "lean_shale", .density = 2400, .emod = 10.5 * detail::GPa, .fric = 0.8, .kratio = 1.5,
     .pb_rmul = 1, .pb_emod = 10.5 * detail::GPa, .pb_ten = 145 * detail::MPa, .pb_ten_sd = 0, .pb_mcf = 1,
     .pb_coh = 85 * detail::MPa, .pb_coh_sd = 0, .pb_fa = 60, .pb_kratio = 1.5,
     .width = 30e-3, .height = 60e-3,
     .targets = {.tensile_strength = {13 * detail::MPa, 1 * detail::MPa},
                 .ucs = {125 * detail::MPa, 25 * detail::MPa},
                 .young_modulus = {16 * detail::GPa, 2 * detail::GPa},
                 .poisson_ratio = {0.20, detail::nan},
                 .cohesion = {28 * detail::MPa, 7 * detail::MPa},
                 .friction_angle = {40.5, 0.5}}},
    {.name = "rich_shale", .density = 1800, .emod = 3.5 * detail::GPa, .fric = 2, .kratio = 1.5,
     .kratio_assumed = true,
     .pb_rmul = 1, .pb_emod = 3 * detail::GPa, .pb_ten = 40 * detail::MPa, .pb_ten_sd = 0, .pb_mcf = 1,
     .pb_coh = 40 * detail::MPa, .pb_coh_sd = 0, .pb_fa = 5, .pb_kratio = 2,
     .width = 30e-3, .height = 60e-3,
     .targets = {.tensile_strength = {9.5 * detail::MPa, 1.5 * detail::MPa},
                 .ucs = {50 * detail::MPa, 30 * detail::MPa},
                 .young_modulus = {4.5 * detail::GPa, 0.5 * detail::GPa},
                 .poisson_ratio = {0.35, detail::nan},
                 .cohesion = {28 * detail::MPa, 7 * detail::MPa},
                 .friction_angle = {20, detail::nan}}},
    {.name = "sandstone1", .density = 2650, .emod = 11 * detail::GPa, .fric = 0, .kratio = 1.5,
     .pb_rmul = 1, .pb_emod = 11 * detail::GPa, .pb_ten = 1000 * detail::MPa, .pb_ten_sd = 0, .pb_mcf = 1,
     .pb_coh = 51 * detail::MPa, .pb_coh_sd = 0, .pb_fa = 80, .pb_kratio = 1.5,
     .width = 38.1e-3, .height = 95.25e-3,
     .targets = {.tensile_strength = {},
                 .ucs = {41.37 * detail::MPa, detail::nan},
                 .young_modulus = {14.71 * detail::GPa, detail::nan},
                 .poisson_ratio = {0.31, detail::nan},
                 .cohesion = {6.73 * detail::MPa, detail::nan},
                 .friction_angle = {54, detail::nan}}},
    {.name = "sandstone2", .density = 2650, .emod = 5.5 * detail::GPa, .fric = 0, .kratio = 1.5,
     .pb_rmul = 1, .pb_emod = 5.5 * detail::GPa, .pb_ten = 800 * detail::MPa, .pb_ten_sd = 0, .pb_mcf = 1,
     .pb_coh = 30 * detail::MPa, .pb_coh_sd = 0, .pb_fa = 64, .pb_kratio = 1.5,
     .width = 38.1e-3, .height = 95.25e-3,
     .targets = {.tensile_strength = {},
                 .ucs = {42.60 * detail::MPa, detail::nan},
                 // SPEC prints 73.5 GPa; the target is 7.35 GPa, a decimal-point slip by the
                 // evidence in docs/calibration.md "Sandstone 2: the E target"
                 .young_modulus = {sandstone2_young_modulus_target, detail::nan},
                 .poisson_ratio = {0.33, detail::nan},
                 .cohesion = {9.90 * detail::MPa, detail::nan},
                 .friction_angle = {40.28, detail::nan}}},
    {.name = "mortar", .density = 2650, .emod = 18 * detail::GPa, .fric = 0, .kratio = 0.9,
     .pb_rmul = 1, .pb_emod = 18 * detail::GPa, .pb_ten = 1000 * detail::MPa, .pb_ten_sd = 0, .pb_mcf = 1,
     .pb_coh = 60 * detail::MPa, .pb_coh_sd = 0, .pb_fa = 66, .pb_kratio = 0.9,
     .width = 38.1e-3, .height = 95.25e-3,
     .targets = {.tensile_strength = {3.5 * detail::MPa, 1.4 * detail::MPa},
                 .ucs = {79.5 * detail::MPa, detail::nan},
                 .young_modulus = {27.7 * detail::GPa, detail::nan},
                 .poisson_ratio = {0.20, detail::nan},
                 .cohesion = {17.4 * detail::MPa, detail::nan},
                 .friction_angle = {44.3, detail::nan}}},
}};

/// Further mortar data quoted in SPEC.md §2 (not part of the calibration targets).
struct mortar_extras {
  static constexpr double fracture_toughness = 0.78e6;    ///< K_IC [Pa m^0.5]
  static constexpr double porosity = 0.147;               ///< [-]
  static constexpr double permeability = 0.018 * 9.869233e-16;  ///< [m^2] (0.018 md)
  static constexpr double interface_friction = 0.698;     ///< natural-interface friction coefficient [-]
};

/// "lean_shale, rich_shale, sandstone1, sandstone2, mortar".
inline std::string material_names() {
  std::string s;
  for (const auto& m : materials) {
    if (!s.empty()) s += ", ";
    s += m.name;
  }
  return s;
}

/// The row called `name`; invalid_parameter naming the parameter, the value and the valid names.
inline const material& material_by_name(std::string_view name) {
  for (const auto& m : materials)
    if (m.name == name) return m;
  throw invalid_parameter("hfdem: parameter 'material' = '" + std::string(name) +
                          "' is not a known material; valid names: " + material_names());
}

/// Disc–disc contact params of a material (PFC "linearpbond", MODEL.md §2.2a ball-series rule
/// and §3.1): linear part emod/kratio/fric, bond part pb_* from the table.
template <Scalar S = double>
typename contact::linear_parallel_bond<dim2, S>::params contact_params(const material& m) {
  typename contact::linear_parallel_bond<dim2, S>::params p{};
  p.contact.emod = S(m.emod);
  p.contact.kratio = S(m.kratio);
  p.contact.fric = S(m.fric);
  p.contact.rr_fric = S(m.rr_fric);
  p.contact.rule = contact::stiffness_rule::ball_series;
  p.bond.pb_emod = S(m.pb_emod);
  p.bond.pb_kratio = S(m.pb_kratio);
  p.bond.pb_ten = S(m.pb_ten);
  p.bond.pb_ten_sd = S(m.pb_ten_sd);
  p.bond.pb_coh = S(m.pb_coh);
  p.bond.pb_coh_sd = S(m.pb_coh_sd);
  p.bond.pb_fa = S(m.pb_fa);
  p.bond.pb_mcf = S(m.pb_mcf);
  p.bond.pb_rmul = S(m.pb_rmul);
  p.validate();
  return p;
}

/// Disc–disc contact params of a material for the flat-joint law (docs/flat_joint.md "Material
/// rows"): the linear part as contact_params (contacts never bonded), the joint from the bond
/// columns, fj_emod = pb_emod, fj_kratio = pb_kratio, fj_ten = pb_ten, fj_coh = pb_coh,
/// fj_fa = pb_fa, fj_rmul = pb_rmul, fj_fric = fric (broken elements rub like the particles).
/// pb_mcf has no flat-joint counterpart (the elements' own stresses replace the moment term).
template <Scalar S = double>
typename contact::flat_joint<dim2, S>::params flat_joint_params(const material& m) {
  typename contact::flat_joint<dim2, S>::params p{};
  p.contact = contact_params<S>(m).contact;
  p.fj_emod = S(m.pb_emod);
  p.fj_kratio = S(m.pb_kratio);
  p.fj_ten = S(m.pb_ten);
  p.fj_ten_sd = S(m.pb_ten_sd);
  p.fj_coh = S(m.pb_coh);
  p.fj_coh_sd = S(m.pb_coh_sd);
  p.fj_fa = S(m.pb_fa);
  p.fj_fric = S(m.fric);
  p.fj_rmul = S(m.pb_rmul);
  p.fj_nr = m.fj_nr;
  p.validate();
  return p;
}

/// The params of contact law `Law` for a material row: flat_joint_params for a flat joint,
/// contact_params otherwise.
template <class Law>
typename Law::params law_params(const material& m) {
  using S = std::remove_cvref_t<decltype(std::declval<typename Law::params>().contact.emod)>;
  if constexpr (std::is_same_v<Law, contact::flat_joint<dim2, S>>) return flat_joint_params<S>(m);
  else return contact_params<S>(m);
}

}  // namespace hfdem::specimen
