// SPDX-License-Identifier: MIT
/// \file hf_params: every setting of one hydraulic-fracturing run (hfdem_scenarios/hydraulic_fracture.hpp),
/// and `hf_fields`, its one field table (core/param_fields.hpp): each field is named once there,
/// with its check and how it enters the parameter text a checkpoint stores (params_text). The
/// coupling scheme's settings are the nested flow::staggered_params (flow/staggered_scheme.hpp,
/// table staggered_fields).
#pragma once
#include <hfdem/analysis/divergence_guard.hpp>
#include <hfdem/analysis/pressure_events.hpp>
#include <hfdem/core/error.hpp>
#include <hfdem/core/param_fields.hpp>
#include <hfdem_scenarios/hf_specimen.hpp>
#include <hfdem_scenarios/parameter_file.hpp>
#include <hfdem/flow/aperture/residual_closure.hpp>
#include <hfdem/flow/staggered_scheme.hpp>
#include <hfdem/specimen/materials.hpp>

#include <array>
#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace hfdem::experiment {

/// Every setting of one hydraulic-fracturing run. SI units. The ranges are in hf_fields.
struct hf_params {
  hf_sample sample = hf_samples[4];   ///< geometry, stresses, notch, permeability (SPEC.md §4)
  /// Micro-parameters replacing the SPEC §2 row of the sample's material (e.g. a calibrate
  /// --fit fitted.toml read with material_from); its name must be the sample's material.
  std::optional<specimen::material> micro{};
  double r_min = 0;                   ///< smallest radius [m]; 0 = coarse (hf_r_min), > 0 otherwise
  std::uint64_t seed = 1;             ///< packing seed
  /// Notch length beyond the wellbore wall [m], >= 0; 0 = the sample's (hf_sample::notch_length),
  /// and where that is 0 too, notch_diameters mean disc diameters (resolved_notch_length()).
  double notch_length = 0;
  /// Notch length in mean disc diameters [-], > 0, used only when neither notch_length nor the
  /// sample's notch_length is set (it then moves with the resolution).
  double notch_diameters = 1.5;
  std::optional<double> notch_angle_deg{};  ///< override the sample's notch direction [deg]
  /// Further notch lines (two wings each, the same length) through the wellbore [deg], e.g. {90}
  /// with a notch at 0 for SPEC R3b's 0/90 pair, {-45} with 45 for the +-45 pair; needs a notch.
  std::vector<double> extra_notch_angles_deg{};
  double injection_rate = spec_injection_rate;   ///< Q [m^3/s] (SPEC.md §4: 0.1 cc/min), > 0
  double fluid_bulk_modulus = spec_fluid_bulk_modulus;  ///< K_f [Pa], > 0
  /// Compliance of the injection system (pump, lines) per metre of thickness [m^3/Pa/m], >= 0,
  /// added to the wellbore's storage: (V_w / K_f + C) dP/dt (docs/hydraulic_fracture.md); 0 = none. A
  /// laboratory system's C_lab [m^3/Pa] enters as C_lab / open_length.
  double injection_compliance = 0;
  double viscosity = spec_viscosity;  ///< mu_f [Pa s], > 0
  /// Aperture law; unset = calibrate w0 on the confined specimen to the sample's permeability.
  std::optional<flow::residual_closure::params> aperture{};
  double tension_multiplier = 1.0;    ///< m_w [-] in [0, 1] when calibrating
  /// Further joints (natural fractures, hfdem_scenarios/hf_natural_fractures.hpp), installed after the
  /// notch and before the equilibrium: called with the simulation and the site; returns the
  /// fracture pipe aperture w_f of each joint set [m] (flow/aperture/per_joint_set.hpp; 0 or a
  /// set beyond the end: the matrix law). Unset: none. A restored run has them from its checkpoint.
  /// (A function, not a setting: not in hf_fields.)
  std::function<std::vector<double>(hf_simulation&, const hf_site&)> install_joints{};
  /// The staggered hydro-mechanical scheme (flow/staggered_scheme.hpp, docs/hydraulic_fracture.md).
  flow::staggered_params scheme{};
  std::uint64_t settle_cycles = 3000; ///< equilibrium cycles after carving the wellbore [-]
  // stopping
  double boundary_margin = 2.0;       ///< "reached the boundary": crack within this x R_max of a side [-], > 0
  /// A side counts as reached only by cracks formed after the wellbore pressure fell this
  /// fraction below its running peak [-], in [0, 1); 0 = any crack after the first wellbore
  /// crack (docs/hydraulic_fracture.md, stop). Natural-fracture runs use 0.1 (common/hf_scenario.hpp): shear
  /// cracks along a stressed natural fracture can reach a side before breakdown.
  double reach_pressure_drop = 0;
  double post_reach_fraction = 0.5;   ///< continue at least this fraction of the elapsed time after reaching [-], >= 0
  /// Stop at the latest this fraction of the elapsed time after reaching, stabilised or not [-],
  /// >= post_reach_fraction (= post_reach_fraction: a fixed post-reach time).
  double max_post_reach_fraction = 4.0;
  /// Plateau rule (docs/hydraulic_fracture.md, stop): window = this fraction of the post-reach time [-], (0, 1).
  double plateau_fraction = analysis::pressure_event_params{}.plateau_fraction;
  /// Plateau rule: allowed LS drift over the window / pressure rise to breakdown [-], (0, 1).
  double plateau_drift_tolerance = analysis::pressure_event_params{}.plateau_drift_tolerance;
  double max_time = 0;                ///< flow time cap before the fracture reaches a side [s]; 0 = 20 x the Hubbert-Willis ramp time (T = 5 MPa)
  std::uint64_t max_flow_steps = 20000;  ///< [-], >= 1
  /// Divergence guards checked after every flow step (analysis/divergence_guard.hpp), against
  /// the servo targets and P_ref with T the material's target tensile strength, else UCS / 12.
  analysis::divergence_limits divergence{};

  double resolved_r_min() const { return r_min > 0 ? r_min : hf_r_min(hf_resolution::coarse, sample.side, sample.height); }
  /// The notch length [m]: notch_length, else the sample's, else notch_diameters x 2 `mean_radius`.
  double resolved_notch_length(double mean_radius) const {
    if (notch_length > 0) return notch_length;
    if (sample.notch_length > 0) return sample.notch_length;
    return notch_diameters * 2 * mean_radius;
  }

  /// Every field of hf_fields, then the combinations (the notch ends inside the specimen, the
  /// packing fits); invalid_parameter naming the field.
  void validate() const;
  /// Every setting that changes the results, as "name=value" text (hf_fields order).
  std::string text() const;
};

namespace detail {
using hfp = hf_params;
using hf_field = param_field<hf_params>;
inline void append_none(const hfp&, std::string_view, std::string&) {}

inline void append_sample(const hfp& p, std::string_view n, std::string& t) {
  // append, not operator+: GCC 12 warns (-Wrestrict) on "literal" + std::string&& at -O3
  t.append(n).append("=").append(p.sample.name).append(" material=").append(p.sample.material).append(" ");
  append_number(t, "side", p.sample.side);
  if (p.sample.height > 0) append_number(t, "height", p.sample.height);  // rectangular specimens only
  append_number(t, "wellbore_diameter", p.sample.wellbore_diameter);
  append_number(t, "open_length", p.sample.open_length);
  append_number(t, "sigma_H", p.sample.sigma_H);
  append_number(t, "sigma_h", p.sample.sigma_h);
  append_number(t, "notch", double(static_cast<int>(p.sample.notch)));
  append_number(t, "permeability_md", p.sample.permeability_md);
}
inline void check_sample(const hfp& p, std::string_view) {
  require_positive("side", p.sample.side);
  require_positive("wellbore_diameter", p.sample.wellbore_diameter);
  require_non_negative("height", p.sample.height);
  if (!(p.sample.wellbore_diameter < 0.5 * p.sample.short_side()))
    throw_invalid("wellbore_diameter", p.sample.wellbore_diameter, "(0, side / 2): the wellbore must lie inside the specimen");
  require_positive("open_length", p.sample.open_length);
  require_non_negative("sigma_H", p.sample.sigma_H);
  require_non_negative("sigma_h", p.sample.sigma_h);
  require_non_negative("sample.notch_length", p.sample.notch_length);
}
inline void append_micro(const hfp& p, std::string_view n, std::string& t) {
  if (p.micro)
    for (const auto& f : micro_fields) append_number(t, n, (*p.micro).*(f.member));  // parameter_file.hpp order
}
inline void check_micro(const hfp& p, std::string_view n) {
  if (!p.micro) return;
  if (p.micro->name != p.sample.material)
    throw invalid_parameter("hfdem: parameter '" + std::string(n) + "' (micro-parameters of material '" +
                            std::string(p.micro->name) + "') does not match the sample's material '" +
                            std::string(p.sample.material) + "'");
  (void)specimen::contact_params(*p.micro);  // validates every micro-parameter
}
inline void append_r_min(const hfp& p, std::string_view n, std::string& t) { append_number(t, n, p.resolved_r_min()); }
inline void append_notch_length(const hfp& p, std::string_view n, std::string& t) {
  if (p.notch_length > 0 || p.sample.notch_length > 0) append_number(t, n, p.resolved_notch_length(0));
}
inline void append_notch_angle(const hfp& p, std::string_view n, std::string& t) {
  append_number(t, n, p.notch_angle_deg ? *p.notch_angle_deg : std::numeric_limits<double>::quiet_NaN());
}
inline void check_notch_angle(const hfp& p, std::string_view n) {
  if (p.notch_angle_deg) require_finite(n, *p.notch_angle_deg);
}
inline void append_extra_notches(const hfp& p, std::string_view n, std::string& t) {
  for (double a : p.extra_notch_angles_deg) append_number(t, n, a);
}
inline void check_extra_notches(const hfp& p, std::string_view n) {
  for (double a : p.extra_notch_angles_deg) require_finite(n, a);
  if (!p.extra_notch_angles_deg.empty() && p.sample.notch == notch_direction::none && !p.notch_angle_deg)
    throw invalid_parameter("hfdem: parameter '" + std::string(n) + "' needs a notch (sample.notch or notch_angle_deg)");
}
inline void append_aperture(const hfp& p, std::string_view, std::string& t) {
  if (!p.aperture) return;
  append_number(t, "w0", p.aperture->residual_aperture);
  append_number(t, "F0", p.aperture->half_closure_force);
  append_number(t, "m_w", p.aperture->tension_multiplier);
}
inline void check_aperture(const hfp& p, std::string_view) {
  if (p.aperture) p.aperture->validate();
}
inline void append_scheme(const hfp& p, std::string_view, std::string& t) {
  append_fields<flow::staggered_params>(p.scheme, flow::staggered_fields, t);
}
inline void check_scheme(const hfp& p, std::string_view) { p.scheme.validate(); }
inline void append_reach_drop(const hfp& p, std::string_view n, std::string& t) {
  if (p.reach_pressure_drop > 0) append_number(t, n, p.reach_pressure_drop);
}
inline void check_reach_drop(const hfp& p, std::string_view n) {
  if (!(p.reach_pressure_drop >= 0 && p.reach_pressure_drop < 1)) throw_invalid(n, p.reach_pressure_drop, "[0, 1)");
}
inline void append_max_post(const hfp& p, std::string_view n, std::string& t) {
  append_number(t, n, p.max_post_reach_fraction);
}
inline void check_max_post(const hfp& p, std::string_view n) {
  require_finite(n, p.max_post_reach_fraction);
  require_at_least(n, p.max_post_reach_fraction, p.post_reach_fraction);
}
inline void check_divergence(const hfp& p, std::string_view) { p.divergence.validate(); }
}  // namespace detail

/// The fields of hf_params (core/param_fields.hpp): name, check, parameter text.
inline constexpr std::array<param_field<hf_params>, 25> hf_fields = {{
    {"sample", detail::append_sample, detail::check_sample},
    {"micro", detail::append_micro, detail::check_micro},
    {"r_min", detail::append_r_min, [](const hf_params& p, std::string_view n) { require_non_negative(n, p.r_min); }},
    number_field<hf_params, &hf_params::seed>("seed"),
    number_field<hf_params, &hf_params::notch_diameters, {param_range::positive}>("notch_diameters"),
    {"notch_length", detail::append_notch_length,
     [](const hf_params& p, std::string_view n) { require_non_negative(n, p.notch_length); }},
    {"notch_angle_deg", detail::append_notch_angle, detail::check_notch_angle},
    {"extra_notch_angles_deg", detail::append_extra_notches, detail::check_extra_notches},
    number_field<hf_params, &hf_params::injection_rate, {param_range::positive}>("injection_rate"),
    number_field<hf_params, &hf_params::fluid_bulk_modulus, {param_range::positive}>("fluid_bulk_modulus"),
    number_field<hf_params, &hf_params::injection_compliance, {param_range::non_negative}>("injection_compliance"),
    number_field<hf_params, &hf_params::viscosity, {param_range::positive}>("viscosity"),
    {"aperture", detail::append_aperture, detail::check_aperture},
    number_field<hf_params, &hf_params::tension_multiplier, {param_range::closed, 0, 1}>("tension_multiplier"),
    {"scheme", detail::append_scheme, detail::check_scheme},
    number_field<hf_params, &hf_params::settle_cycles>("settle_cycles"),
    number_field<hf_params, &hf_params::boundary_margin, {param_range::positive}>("boundary_margin"),
    {"reach_pressure_drop", detail::append_reach_drop, detail::check_reach_drop},
    number_field<hf_params, &hf_params::post_reach_fraction, {param_range::non_negative}>("post_reach_fraction"),
    {"max_post_reach_fraction", detail::append_max_post, detail::check_max_post},
    number_field<hf_params, &hf_params::plateau_fraction, {param_range::open, 0, 1}>("plateau_fraction"),
    number_field<hf_params, &hf_params::plateau_drift_tolerance, {param_range::open, 0, 1}>("plateau_drift_tolerance"),
    number_field<hf_params, &hf_params::max_time, {param_range::non_negative}>("max_time"),
    number_field<hf_params, &hf_params::max_flow_steps, {param_range::at_least, 1}>("max_flow_steps"),
    {"divergence", detail::append_none, detail::check_divergence},
}};

inline void hf_params::validate() const {
  validate_fields<hf_params>(*this, hf_fields);
  // the notch must end inside the specimen
  const double r = resolved_r_min();
  const double rbar = 0.5 * (1 + 1.66) * r;
  const double reach = 0.5 * sample.wellbore_diameter + resolved_notch_length(rbar);
  if (!(reach < 0.5 * sample.short_side() - 2 * 1.66 * r)) {
    if (notch_length > 0) throw_invalid("notch_length", notch_length, "a notch that ends inside the specimen");
    if (sample.notch_length > 0)
      throw_invalid("sample.notch_length", sample.notch_length, "a notch that ends inside the specimen");
    throw_invalid("notch_diameters", notch_diameters, "a notch that ends inside the specimen");
  }
  specimen::genesis_params g{.width = sample.side, .height = sample.extent_y(), .r_min = r};
  g.validate();
}

inline std::string hf_params::text() const { return fields_text<hf_params>(*this, hf_fields); }

}  // namespace hfdem::experiment
