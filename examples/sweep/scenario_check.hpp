// SPDX-License-Identifier: MIT
/// \file `sweep validate`'s check of one run's scenario, the checks hydraulic_fracture makes
/// before it builds anything (examples/hydraulic_fracture/main.cpp): the sample row, the
/// [specimen]/[stress]/[run] values on hf_params (hf_scenario.hpp apply_scenario_specimen), the
/// shared options (hf_options.hpp; `--resolution`, `--rmin`, `--pressure-step`, `--seed`
/// from the options the sweep passes to every run, the rest at their defaults), the fillings by
/// name and the fracture geometry in the specimen (hf_fracture_traces), then
/// validate_hf_params. hydraulic_fracture checks its full command line again when it starts.
#pragma once
#include <hfdem_scenarios/hf_natural_fractures.hpp>
#include <hfdem_scenarios/hydraulic_fracture.hpp>

#include "cli_checks.hpp"
#include "hf_options.hpp"
#include "hf_scenario.hpp"
#include "scenario_file.hpp"

#include <cstdlib>
#include <string>
#include <vector>

namespace sweep {

/// Throws invalid_parameter (the scenario key or flag named) when hydraulic_fracture would refuse
/// scenario `s` with the options `hf_args`.
inline void check_run_scenario(const hfdem::examples::scenario& s, const std::vector<std::string>& hf_args) {
  namespace ex = hfdem::experiment;
  std::string sample = s.specimen.sample.value_or("mortar");
  example_hf::hf_options shared;
  if (s.specimen.resolution) shared.resolution = *s.specimen.resolution;
  if (s.specimen.seed) shared.seed = *s.specimen.seed;
  bool rmin_given = false;
  double rmin = 0, pstep = ex::hf_params{}.scheme.pressure_step;
  for (std::size_t k = 0; k + 1 < hf_args.size(); ++k) {
    const std::string& f = hf_args[k];
    const std::string& v = hf_args[k + 1];
    auto number = [&] {
      char* end = nullptr;
      const double x = std::strtod(v.c_str(), &end);
      if (end == v.c_str() || *end != '\0') throw hfdem::invalid_parameter("hfdem: parameter '" + f + "' = '" + v + "' is not a number");
      return x;
    };
    if (f == "--rmin") rmin = number(), rmin_given = true;
    else if (f == "--pressure-step") pstep = number();
    else if (f == "--resolution") shared.resolution = v;
    else if (f == "--sample") sample = v;
  }
  ex::hf_params p{.sample = example_cli::with_flag("specimen.sample", [&]() -> const ex::hf_sample& { return ex::hf_sample_by_name(sample); })};
  hfdem::examples::apply_scenario_specimen(s, p);
  example_hf::apply_hf_options(shared, p);
  if (rmin_given) p.r_min = rmin;
  p.scheme.pressure_step = pstep;
  const ex::hf_fracture_plan plan = hfdem::examples::fracture_plan(s);
  if (!plan.empty())
    (void)ex::hf_fracture_traces(plan, {0, 0, 0.5 * p.sample.wellbore_diameter, p.sample.side, p.resolved_r_min(), 0, p.sample.height});
  example_hf::validate_hf_params(p, rmin_given);
}

}  // namespace sweep
