// SPDX-License-Identifier: MIT
/// \file The command-line options that every hydraulic-fracturing example
/// (examples/hydraulic_fracture, examples/hf_isotropic) shares, declared once: the coupling
/// switches (relaxation, |dV|/V cap, cavitation void, drained split), the stop rule (post-reach
/// time, plateau rule; experiment/hydraulic_fracture.hpp "Stop"), the packing seed and the
/// resolution, the pressure-force form and the model preset (`--model study`: the study's own
/// model, see apply_model_preset). add_hf_options() puts them on a CLI::App, apply_hf_options() writes the parsed
/// values into hf_params (after the sample geometry is set: R_min follows the side).
#pragma once
#include <CLI/CLI.hpp>

#include <hfdem/experiment/hydraulic_fracture.hpp>

#include <cstdint>
#include <string>

namespace example_hf {

/// Parsed values of the shared options (defaults: the examples', not always the library's).
struct hf_options {
  std::uint64_t seed = 1;             ///< packing seed
  std::string resolution = "coarse";  ///< coarse or spec (experiment::hf_resolution_by_name)
  /// omega of the relaxed pressure forces; 0.25 in the examples (sandstone1.2 diverged with the
  /// library's 0.5, docs/validation.md)
  double relaxation = 0.25;
  double volume_cap = hfdem::experiment::hf_params{}.volume_change_cap;  ///< |dV|/V booked per flow step [-]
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
  p.pressure_force = hfdem::flow::pressure_force_form::thesis;
}

/// Adds --seed, --resolution, --relaxation, --volume-cap, --no-cavitation-void, --drained-split,
/// --post-reach-fraction, --max-post-reach-fraction, --plateau-fraction, --plateau-drift,
/// --pressure-force, --notch-length, --model to `app`.
inline void add_hf_options(CLI::App& app, hf_options& o) {
  app.add_option("--seed", o.seed, "packing seed");
  app.add_option("--resolution", o.resolution, "coarse (default) or spec (R_min 0.3 mm)");
  app.add_option("--relaxation", o.relaxation,
                 "omega of the relaxed pressure forces, (0, 1] (default 0.25; the library default is 0.5)");
  app.add_option("--volume-cap", o.volume_cap,
                 "|dV|/V booked per flow step, the rest carried (0: none; hydraulic_fracture.hpp)");
  app.add_flag("--no-cavitation-void", o.no_cavitation_void,
               "plain P >= 0 floor instead of the cavitation void (hydraulic_fracture.hpp)");
  app.add_flag("--drained-split", o.drained_split,
               "pressure forces frozen during the mechanical sub-steps (before the undrained split; hydraulic_fracture.hpp)");
  app.add_option("--post-reach-fraction", o.post_reach_fraction,
                 "after the fracture reached a side, run at least this fraction of the elapsed time (default 0.5)");
  app.add_option("--max-post-reach-fraction", o.max_post_reach_fraction,
                 "... and at most this fraction, stabilised or not (default 4; = --post-reach-fraction: the fixed "
                 "post-reach time of before)");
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

/// Writes the parsed options into `p` (hf_params validates them when the experiment is made);
/// r_min from the resolution and p.sample.side, so call it after the sample geometry is set.
inline void apply_hf_options(const hf_options& o, hfdem::experiment::hf_params& p) {
  namespace ex = hfdem::experiment;
  p.seed = o.seed;
  p.r_min = ex::hf_r_min(ex::hf_resolution_by_name(o.resolution), p.sample.side);
  p.force_relaxation = o.relaxation;
  p.volume_change_cap = o.volume_cap;
  p.cavitation_void = !o.no_cavitation_void;
  p.undrained_split = !o.drained_split;
  p.post_reach_fraction = o.post_reach_fraction;
  p.max_post_reach_fraction = o.max_post_reach_fraction;
  p.plateau_fraction = o.plateau_fraction;
  p.plateau_drift_tolerance = o.plateau_drift_tolerance;
  if (o.notch_length_mm != 0) {
    hfdem::require_positive("notch_length", o.notch_length_mm * 1e-3);
    p.notch_length = o.notch_length_mm * 1e-3;
  }
  if (!o.pressure_force.empty()) p.pressure_force = hfdem::flow::pressure_force_form_by_name(o.pressure_force);
  apply_model_preset(o, p);
}

}  // namespace example_hf
