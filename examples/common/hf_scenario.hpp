// SPDX-License-Identifier: MIT
// A scenario (scenario_file.hpp) applied to a hydraulic-fracture run (docs/natural_fractures.md
// "Scenario files"):
//  * apply_scenario_specimen: the [specimen], [stress] and [run] values onto hf_params (call it
//    after the sample row is set and before apply_hf_options: R_min follows the side). Notch
//    names: sample (the sample's), none, sigma_H (0 deg), sigma_h (90 deg), orthogonal_pairs
//    (SPEC §5: two orthogonal pairs of small notches on the wellbore wall, notch lines at 0 and
//    90 deg, the sample's notch length). t_max_s is hf_params::max_time, the flow-time cap
//    before the fracture reaches a side; reach_pressure_drop (default 0.1 with natural
//    fractures) is hf_params::reach_pressure_drop.
//  * fracture_plan: the [[fracture]], [[fracture_pair]] and [[fracture_set]] tables as an
//    experiment::hf_fracture_plan, fillings read by name (filling_file.hpp), permeabilities in
//    md. A fracture pair (SPEC §6) is two fractures of length l centred at (+b, 0) and (-b, 0),
//    both at alpha from the sigma_h (y) direction: trace direction 90 - alpha deg from +x.
#pragma once
#include <hfdem_scenarios/hf_natural_fractures.hpp>
#include <hfdem_scenarios/hydraulic_fracture.hpp>

#include "filling_file.hpp"
#include "scenario_file.hpp"

#include <string>

namespace hfdem::examples {

inline void apply_scenario_specimen(const scenario& s, experiment::hf_params& p) {
  namespace ex = experiment;
  const auto& o = s.specimen;
  if (o.side_m) p.sample.side = *o.side_m;
  if (o.height_m) p.sample.height = *o.height_m;
  if (o.wellbore_diameter_m) p.sample.wellbore_diameter = *o.wellbore_diameter_m;
  if (o.open_length_m) p.sample.open_length = *o.open_length_m;
  if (!(p.sample.wellbore_diameter < p.sample.short_side()))
    throw_invalid("specimen.wellbore_diameter_m (scenario)", p.sample.wellbore_diameter, "(0, min(side, height))");
  if (s.stress.sigma_H_Pa) p.sample.sigma_H = *s.stress.sigma_H_Pa;
  if (s.stress.sigma_h_Pa) p.sample.sigma_h = *s.stress.sigma_h_Pa;
  if (s.run.t_max_s) p.max_time = *s.run.t_max_s;
  // natural fractures: shear cracks along a stressed fracture can reach a side before the
  // hydraulic fracture breaks down; only cracks after the pressure fell 10 % below its peak
  // count for the stop (hf_params::reach_pressure_drop)
  p.reach_pressure_drop = s.run.reach_pressure_drop.value_or(s.has_natural_fractures() ? 0.1 : 0.0);
  if (o.notch && *o.notch != "sample") {
    p.extra_notch_angles_deg.clear();
    p.notch_angle_deg.reset();
    if (*o.notch == "none") p.sample.notch = ex::notch_direction::none;
    else if (*o.notch == "sigma_H") p.sample.notch = ex::notch_direction::along_sigma_H;
    else if (*o.notch == "sigma_h") p.sample.notch = ex::notch_direction::along_sigma_h;
    else if (*o.notch == "orthogonal_pairs") {
      p.sample.notch = ex::notch_direction::along_sigma_H;
      p.extra_notch_angles_deg = {90.0};
    } else
      throw_invalid("specimen.notch (scenario)", 0, "sample, none, sigma_H, sigma_h, orthogonal_pairs");
  }
}

inline experiment::hf_fracture_material fracture_material(const std::string& filling, std::optional<double> k_md) {
  return {load_filling(filling), k_md ? *k_md * lab::millidarcy : 0.0};
}

inline experiment::hf_fracture_plan fracture_plan(const scenario& s) {
  experiment::hf_fracture_plan plan;
  for (const auto& f : s.fractures) {
    plan.fractures.push_back({.x = f.x_m, .y = f.y_m, .angle = f.angle_deg, .length = f.length_m.value_or(0),
                              .through = f.through});
    plan.fracture_materials.push_back(fracture_material(f.filling, f.permeability_md));
  }
  for (const auto& q : s.fracture_pairs)
    for (double side : {1.0, -1.0}) {
      plan.fractures.push_back({.x = side * q.distance_m, .y = 0, .angle = 90 - q.alpha_deg, .length = q.length_m});
      plan.fracture_materials.push_back(fracture_material(q.filling, q.permeability_md));
    }
  for (const auto& q : s.fracture_sets) {
    specimen::fracture_set fs;
    fs.angle = q.angle_deg;
    fs.spacing = q.spacing_m;
    fs.count = int(q.count);
    fs.offset = q.offset_m;
    fs.through = q.through;
    fs.length = q.length_m;
    fs.law = q.length_law == "uniform"     ? specimen::length_law::uniform
             : q.length_law == "normal"    ? specimen::length_law::normal
             : q.length_law == "lognormal" ? specimen::length_law::lognormal
                                           : specimen::length_law::fixed;
    fs.length_sd = q.length_sd_m;
    fs.random_centre = q.random_centre;
    fs.seed = q.seed;
    plan.sets.push_back(fs);
    plan.set_materials.push_back(fracture_material(q.filling, q.permeability_md));
  }
  return plan;
}

}  // namespace hfdem::examples
