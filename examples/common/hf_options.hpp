// SPDX-License-Identifier: MIT
/// \file The command-line options that every hydraulic-fracturing example
/// (examples/hydraulic_fracture, examples/hf_isotropic) shares, declared once: the coupling
/// switches (relaxation, |dV|/V cap, cavitation void, drained split), the stop rule (post-reach
/// time, plateau rule; hfdem_scenarios/hydraulic_fracture.hpp "Stop"), the packing seed and the
/// resolution, the pressure-force form and the model preset (`--model study`: the study's own
/// model, see apply_model_preset). add_hf_options() puts them on a CLI::App, apply_hf_options() writes the parsed
/// values into hf_params (after the sample geometry is set: R_min follows the side).
/// validate_hf_params() checks the parameters before the first step and names the flag the user
/// wrote (docs/failure.md "Validation"): the library's own checks (hf_params::validate) with
/// the field renamed to its flag, and the ranges and combinations of the flags.
#pragma once
#include <CLI/CLI.hpp>

#include <hfdem/analysis/breakdown_criteria.hpp>
#include <hfdem/core/error.hpp>
#include <hfdem_scenarios/hydraulic_fracture.hpp>
#include <hfdem/specimen/materials.hpp>

#include "cli_checks.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <string_view>
#include <utility>

namespace example_hf {

/// Parsed values of the shared options (defaults: the library's).
struct hf_options {
  std::uint64_t seed = 1;             ///< packing seed
  std::string resolution = "coarse";  ///< coarse or spec (experiment::hf_resolution_by_name)
  double relaxation = hfdem::flow::staggered_params{}.force_relaxation;  ///< omega of the relaxed pressure forces [-]
  double volume_cap = hfdem::experiment::hf_params{}.scheme.volume_change_cap;  ///< |dV|/V booked per flow step [-]
  bool no_cavitation_void = false;  ///< plain P >= 0 floor
  bool drained_split = false;       ///< pressure forces frozen during the mechanical sub-steps
  double post_reach_fraction = hfdem::experiment::hf_params{}.post_reach_fraction;  ///< [-]
  double max_post_reach_fraction = hfdem::experiment::hf_params{}.max_post_reach_fraction;  ///< [-]
  double plateau_fraction = hfdem::experiment::hf_params{}.plateau_fraction;  ///< [-]
  double plateau_drift_tolerance = hfdem::experiment::hf_params{}.plateau_drift_tolerance;  ///< [-]
  /// Pressure-force form, "exact" or "thesis" (flow/pressure_forces.hpp); empty = the model's
  /// (default: exact; study: thesis).
  std::string pressure_force = {};
  std::string model = "default";  ///< "default" or "study" (apply_model_preset)
  double notch_length_mm = 0;     ///< notch length [mm]; 0 = the sample's (hf_sample::notch_length)
  bool study() const { return model == "study"; }
};

/// The study preset (`--model study`, docs/validation.md): everything the study's own model
/// used, i.e. the arc form of the pressure forces (thesis eq. 4-6), the SPEC §2 micro-parameters
/// (no --params) and the SPEC §4 injection convention (0.1 cc/min over the open wellbore length,
/// no injection-system compliance). Call it after every other setting: a setting that contradicts
/// the preset throws (invalid_parameter naming it). "default" leaves `p` as it is.
inline void apply_model_preset(const hf_options& o, hfdem::experiment::hf_params& p) {
  namespace ex = hfdem::experiment;
  if (o.model == "default") return;
  if (!o.study())
    throw hfdem::invalid_parameter("hfdem: parameter 'model' = '" + o.model + "' is not a model; valid: default, study");
  if (!o.pressure_force.empty() && o.pressure_force != "thesis")
    throw hfdem::invalid_parameter("hfdem: parameter 'pressure_force' = '" + o.pressure_force +
                                   "' contradicts --model study (thesis, or leave it unset)");
  if (p.micro)
    throw hfdem::invalid_parameter("hfdem: parameter 'params' (micro-parameters of '" + std::string(p.micro->name) +
                                   "') contradicts --model study (the SPEC §2 table)");
  if (p.injection_rate != ex::spec_injection_rate)
    hfdem::throw_invalid("rate (with --model study)", p.injection_rate, "the SPEC value 1.6667e-9 m^3/s");
  if (p.injection_compliance != 0)
    hfdem::throw_invalid("injection_compliance (with --model study)", p.injection_compliance, "0");
  p.scheme.pressure_force = hfdem::flow::pressure_force_form::thesis;
}

/// Adds --seed, --resolution, --relaxation, --volume-cap, --no-cavitation-void, --drained-split,
/// --post-reach-fraction, --max-post-reach-fraction, --plateau-fraction, --plateau-drift,
/// --pressure-force, --notch-length, --model to `app`.
inline void add_hf_options(CLI::App& app, hf_options& o) {
  app.add_option("--seed", o.seed, "packing seed")->transform(example_cli::whole());
  app.add_option("--resolution", o.resolution, "coarse (default) or spec (R_min 0.3 mm)");
  app.add_option("--relaxation", o.relaxation,
                 "omega of the relaxed pressure forces, (0, 1] (default 0.25)");
  app.add_option("--volume-cap", o.volume_cap,
                 "|dV|/V booked per flow step, the rest carried (0: none; hydraulic_fracture.hpp)");
  app.add_flag("--no-cavitation-void", o.no_cavitation_void,
               "plain P >= 0 floor instead of the cavitation void (docs/hydraulic_fracture.md)");
  app.add_flag("--drained-split", o.drained_split,
               "pressure forces frozen during the mechanical sub-steps instead of the undrained split (docs/hydraulic_fracture.md)");
  app.add_option("--post-reach-fraction", o.post_reach_fraction,
                 "after the fracture reached a side, run at least this fraction of the elapsed time (default 0.5)");
  app.add_option("--max-post-reach-fraction", o.max_post_reach_fraction,
                 "... and at most this fraction, stabilised or not (default 4; = --post-reach-fraction: a fixed "
                 "post-reach time)");
  app.add_option("--plateau-fraction", o.plateau_fraction,
                 "stabilised pressure: window = this fraction of the post-reach record, (0, 1) (default 0.2)");
  app.add_option("--plateau-drift", o.plateau_drift_tolerance,
                 "stabilised pressure: allowed LS drift over the window / pressure rise, (0, 1) (default 0.05)");
  app.add_option("--pressure-force", o.pressure_force,
                 "pressure-force form on the discs: exact (default; polygon resultant) or thesis (P r theta)");
  app.add_option("--notch-length", o.notch_length_mm,
                 "notch length beyond the wellbore wall [mm] (default: the sample's, 3.0 mm on 10 cm, 1.5 mm on 5 cm)");
  app.add_option("--model", o.model,
                 "default, or study: thesis force form, SPEC §2 micro-parameters, SPEC injection convention");
}

/// Adds --params and --fitted-dir, the micro-parameter choice of every hydraulic-fracturing
/// example (common/fitted_params.hpp choose_micro): `params` empty = the material's fitted file
/// in `fitted_dir`, else the SPEC §2 row; "spec" = the SPEC §2 row; otherwise a material.toml.
inline void add_micro_options(CLI::App& app, std::string& params, std::string& fitted_dir) {
  app.add_option("--params", params,
                 "micro-parameters: a material.toml (e.g. calibrate --fit's fitted.toml), or 'spec' for the SPEC §2 row "
                 "(default: the material's fitted file in --fitted-dir, else the SPEC §2 row)");
  app.add_option("--fitted-dir", fitted_dir, "folder of the fitted files <material>.toml (+ <material>.fit.json)")
      ->check(CLI::ExistingDirectory);
}

/// Writes the parsed options into `p` (hf_params validates them when the experiment is made);
/// r_min from the resolution and p.sample.side, so call it after the sample geometry is set.
inline void apply_hf_options(const hf_options& o, hfdem::experiment::hf_params& p) {
  namespace ex = hfdem::experiment;
  p.seed = o.seed;
  p.r_min = ex::hf_r_min(example_cli::with_flag("--resolution", [&] { return ex::hf_resolution_by_name(o.resolution); }),
                         p.sample.side, p.sample.height);
  p.scheme.force_relaxation = o.relaxation;
  p.scheme.volume_change_cap = o.volume_cap;
  p.scheme.cavitation_void = !o.no_cavitation_void;
  p.scheme.undrained_split = !o.drained_split;
  p.post_reach_fraction = o.post_reach_fraction;
  p.max_post_reach_fraction = o.max_post_reach_fraction;
  p.plateau_fraction = o.plateau_fraction;
  p.plateau_drift_tolerance = o.plateau_drift_tolerance;
  if (o.notch_length_mm != 0) {
    hfdem::require_positive("notch_length", o.notch_length_mm * 1e-3);
    p.notch_length = o.notch_length_mm * 1e-3;
  }
  if (!o.pressure_force.empty()) p.scheme.pressure_force = hfdem::flow::pressure_force_form_by_name(o.pressure_force);
  apply_model_preset(o, p);
}

/// The flag of each hf_params field the examples set from a flag (hf_params::validate names the field).
inline constexpr std::pair<std::string_view, std::string_view> hf_flag_names[] = {
    {"r_min", "--rmin"},
    {"injection_rate", "--rate"},
    {"fluid_bulk_modulus", "--fluid-bulk-modulus"},
    {"injection_compliance", "--injection-compliance"},
    {"mech_steps", "--mech-steps"},
    {"ufr_tolerance", "--ufr"},
    {"pressure_step", "--pressure-step"},
    {"force_relaxation", "--relaxation"},
    {"volume_change_cap", "--volume-cap"},
    {"post_reach_fraction", "--post-reach-fraction"},
    {"max_post_reach_fraction", "--max-post-reach-fraction"},
    {"plateau_fraction", "--plateau-fraction"},
    {"plateau_drift_tolerance", "--plateau-drift"},
};

/// Upper end of --rate [m^3/s]: 1e-5 m^3/s = 600 cc/min, 6000 x SPEC R3's 0.1 cc/min and more than
/// a laboratory injection pump delivers into a 10 cm sample.
inline constexpr double hf_max_injection_rate = 1e-5;
/// Flow steps a pressure step must leave to the expected breakdown: initiation and breakdown
/// are read from the per-step record (analysis/pressure_events.hpp), which needs a resolved rise.
inline constexpr double hf_min_steps_to_breakdown = 20;
/// Mean disc diameters across the wellbore at the coarsest R_min: fewer, and the wellbore wall
/// is a handful of discs (pi * 2 = 6 at two diameters) rather than a hole (the coarse
/// resolution of the SPEC samples has 2.9-4.5).
inline constexpr double hf_wellbore_diameters = 2;
/// Longest time the injection-system compliance alone may take to the expected breakdown [s]:
/// 1e6 s (11.6 days), far beyond a laboratory test of minutes to hours (SPEC §4: 0.1 cc/min).
inline constexpr double hf_max_ramp_time = 1e6;
/// Finest R_min relative to the side: side / 2000 (5e-5 m in the 10 cm samples, ~10^6 discs;
/// SPEC's resolution is side / 333).
inline constexpr double hf_min_r_min_fraction = 1.0 / 2000;

/// The tensile strength the classical criteria use when none is given: the material's target,
/// else UCS / 12 (SPEC §2 gives none for some rocks; as the hydraulic_fracture summary).
inline double hf_default_tensile_strength(const hfdem::specimen::material& m) {
  const double t = m.targets.tensile_strength.value;
  return std::isfinite(t) ? t : m.targets.ucs.value / 12.0;
}

/// The breakdown pressure to expect: Hubbert–Willis P_b = 3 sigma_h - sigma_H + T (MODEL.md
/// §10.2, thesis eq. 2-1), at least T.
inline double hf_expected_breakdown(const hfdem::experiment::hf_params& p, double tensile_strength) {
  namespace an = hfdem::analysis;
  const an::breakdown_params bp{.sigma_H = p.sample.sigma_H, .sigma_h = p.sample.sigma_h,
                                .tensile_strength = tensile_strength};
  return std::max(an::hubbert_willis(bp), tensile_strength);
}

/// \brief Checks `p` before anything is built or written, naming the flags: hf_params::validate
/// with the fields renamed to their flags (hf_flag_names), then the ranges of --rate and
/// --rmin and the combinations: the pressure step against the expected breakdown (at least
/// hf_min_steps_to_breakdown steps to it) and R_min against the wellbore (hf_wellbore_diameters)
/// and the notch (the notch of notch_diameters mean diameters must end inside the specimen, as
/// hf_params::validate requires).
/// \param rmin_given whether --rmin set p.r_min (else --resolution did).
/// \param tensile_strength T of the expected breakdown [Pa] (--tensile-strength); NaN: the material's.
inline void validate_hf_params(const hfdem::experiment::hf_params& p, bool rmin_given,
                               double tensile_strength = std::nan("")) {
  using hfdem::throw_invalid;
  auto fmt = [](double v) { return hfdem::detail::format_value(v); };
  hfdem::require_positive("--rate", p.injection_rate);
  if (p.injection_rate > hf_max_injection_rate) throw_invalid("--rate", p.injection_rate, "(0, " + fmt(hf_max_injection_rate) + "] m^3/s");
  const double r = p.resolved_r_min();
  const char* rname = rmin_given ? "--rmin" : "--resolution (R_min)";
  hfdem::require_positive(rname, r);
  // hf_params::validate: wellbore radius + notch_diameters * 2 * rbar < side / 2 - 2 R_max,
  // rbar = (1 + 1.66) / 2 R_min, R_max = 1.66 R_min
  const double r_notch = 0.5 * (p.sample.short_side() - p.sample.wellbore_diameter) / (2.66 * p.notch_diameters + 3.32);
  // the wellbore at least hf_wellbore_diameters mean disc diameters (2.66 R_min) across
  const double r_well = p.sample.wellbore_diameter / (hf_wellbore_diameters * 2.66);
  const double r_fine = hf_min_r_min_fraction * p.sample.side;
  if (!(r >= r_fine && r < std::min(r_notch, r_well)))
    throw_invalid(rname, r, "[" + fmt(r_fine) + ", " + fmt(std::min(r_notch, r_well)) +
                                ") m: at least side/2000, a wellbore of at least " + fmt(hf_wellbore_diameters) +
                                " mean disc diameters, and room for the notch of " + fmt(p.notch_diameters) +
                                " disc diameters between the wellbore and the side");
  try {
    p.validate();
  } catch (const hfdem::invalid_parameter& e) {
    const std::string m = e.what();
    for (const auto& [field, flag] : hf_flag_names)
      if (m.find("parameter '" + std::string(field) + "'") != std::string::npos)
        throw hfdem::invalid_parameter(example_cli::name_flag(m, flag));
    throw;
  }
  const auto& mat = p.micro ? *p.micro : hfdem::specimen::material_by_name(p.sample.material);
  const double pb =
      hf_expected_breakdown(p, std::isnan(tensile_strength) ? hf_default_tensile_strength(mat) : tensile_strength);
  const double max_step = pb / hf_min_steps_to_breakdown;
  if (p.scheme.pressure_step > max_step)
    throw_invalid("--pressure-step", p.scheme.pressure_step,
                  "(0, " + fmt(max_step) + "] Pa: at least " + fmt(hf_min_steps_to_breakdown) +
                      " steps to the expected breakdown, Hubbert-Willis " + fmt(pb / 1e6) + " MPa");
  // the compliance C alone stores C P_b at the breakdown, filled at Q / open_length: no more
  // than hf_max_ramp_time for that (issue 23: C = 1 m^3/Pa/m put the breakdown at 1.6e14 s)
  const double max_c = hf_max_ramp_time * (p.injection_rate / p.sample.open_length) / pb;
  if (p.injection_compliance > max_c)
    throw_invalid("--injection-compliance", p.injection_compliance,
                  "[0, " + fmt(max_c) + "] m^3/Pa/m: the injection system alone takes C P_b / (Q / open length) <= " +
                      fmt(hf_max_ramp_time) + " s to the expected breakdown, Hubbert-Willis " + fmt(pb / 1e6) + " MPa");
}

}  // namespace example_hf
