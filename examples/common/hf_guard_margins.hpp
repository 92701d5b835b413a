// SPDX-License-Identifier: MIT
/// \file How far a hydraulic-fracturing run stayed from its divergence guards
/// (analysis/divergence_guard.hpp, docs/failure.md "Divergence guards"): the maximum of each
/// guard's quantity over the run, rebuilt from the experiment's per-step records with the state
/// the guards checked after each flow step (hydraulic_fracture.hpp check_divergence_guards), so
/// a restarted run (its records restored from the checkpoint) reports the same maxima as an
/// uninterrupted one. Written to summary.json as `divergence_margins` beside the limits.
#pragma once
#include <hfdem/analysis/divergence_guard.hpp>
#include <hfdem_scenarios/hydraulic_fracture.hpp>

#include "json_output.hpp"

#include <cmath>
#include <cstddef>

namespace example_hf {

/// The maxima of analysis::divergence_margins over every flow step of `h` (after inject()).
/// Bonds intact before step k: the bonds intact at the end plus the cracks after step k-1
/// (bonds are removed only by breaking, each break one crack).
inline hfdem::analysis::divergence_margins hf_divergence_margins(const hfdem::experiment::hydraulic_fracture& h) {
  namespace an = hfdem::analysis;
  const auto& rec = h.records();
  const auto& p = h.params();
  const auto& mat = h.material();
  const double t_target = mat.targets.tensile_strength.value;
  const double t = std::isfinite(t_target) ? t_target : mat.targets.ucs.value / 12;  // as the guards
  const an::divergence_reference ref{.sigma_x_target = p.sample.sigma_H, .sigma_y_target = p.sample.sigma_h,
                                     .reference_pressure = an::kirsch_reference_pressure(p.sample.sigma_H, p.sample.sigma_h, t)};
  an::divergence_margins m;
  const std::size_t cracks_end = rec.empty() ? 0 : rec.back().cracks;
  const std::size_t bonds_end = h.sim().bond_count();
  for (std::size_t k = 0; k < rec.size(); ++k) {
    const auto& r = rec[k];
    const std::size_t before = k ? rec[k - 1].cracks : 0;
    m.observe(ref, {.step = k + 1, .time = r.time, .wellbore_pressure = r.pressure,
                    .pressure_rise = r.pressure - (k ? rec[k - 1].pressure : 0.0),
                    .sigma_x = r.sigma_x, .sigma_y = r.sigma_y,
                    .intact_before = bonds_end + (cracks_end - before), .broken = r.cracks - before,
                    .force_ratio = r.ufr, .injected = r.injected,
                    .ledger_error = r.injected + r.wellbore_void - r.wellbore_storage - r.wellbore_outflow});
  }
  return m;
}

/// `divergence_margins` of summary.json: each maximum with its limit (the guard's parameter).
inline example_json::json divergence_margins_json(const hfdem::analysis::divergence_margins& m,
                                                  const hfdem::analysis::divergence_limits& lim) {
  using example_json::json;
  json j = json::object();
  auto one = [&](const char* key, double value, double limit) {
    json e = json::object();
    e["max"] = value;
    e["limit"] = limit;
    j[key] = e;
  };
  one("pressure_over_P_ref", m.pressure, lim.pressure_factor);
  one("pressure_rise_over_P_ref", m.pressure_rise, lim.pressure_rise_fraction);  // limit 0: guard off
  one("wall_stress_offset_over_P_ref", m.wall_stress, lim.wall_stress_factor);
  one("bonds_broken_in_a_step_fraction", m.bond_breakage, lim.bond_break_fraction);
  one("force_ratio", m.force_ratio, lim.force_ratio_limit);
  one("ledger_error_over_injected", m.ledger, lim.ledger_tolerance);
  j["most_bonds_broken_in_a_step"] = double(m.most_broken);
  j["guards_enabled"] = lim.enabled;
  return j;
}

}  // namespace example_hf
