// SPDX-License-Identifier: MIT
/// \file The specimen's own tensile strength for the classical breakdown criteria of a
/// hydraulic-fracturing run (issue 19 item 5, MODEL.md §10.2): the direct-tension twin
/// (lab/direct_tension.hpp, through the calibration suite with only its tension test) on
/// the run's micro-parameters, at its smallest radius and packing seed, on the material's SPEC §2
/// calibration specimen (width x height). Hubbert–Willis and Haimson–Fairhurst with this T say
/// what the bonded-particle model itself predicts from the linear-elastic criteria, so the DEM
/// breakdown can be compared with the model's own strength, not with the real rock's.
#pragma once
#include <hfdem/analysis/breakdown_criteria.hpp>
#include <hfdem_scenarios/calibration.hpp>
#include <hfdem_scenarios/hydraulic_fracture.hpp>

#include <chrono>
#include <cmath>

namespace hfdem::experiment {

/// Outcome of the twin.
struct hf_tension_twin {
  double tensile_strength = std::numeric_limits<double>::quiet_NaN();  ///< peak F / (W t) [Pa]
  double r_min = 0;          ///< smallest radius of the twin [m] (= the run's)
  std::uint64_t seed = 0;    ///< packing seed of the twin (= the run's)
  double width = 0, height = 0;  ///< twin specimen [m] (the material's calibration size)
  double wall_time = 0;      ///< [s]
};

/// \brief Runs the direct-tension twin of the hydraulic-fracturing run `p` (file comment) on
/// one thread (a seed fully determines it).
inline hf_tension_twin run_hf_tension_twin(const hf_params& p) {
  p.validate();
  const auto t0 = std::chrono::steady_clock::now();
  const specimen::material& mat = p.micro ? *p.micro : specimen::material_by_name(p.sample.material);
  calibration_params cp{};
  cp.tension = true;
  cp.ucs = cp.biaxial = cp.brazilian = false;
  cp.seeds = {p.seed};
  cp.r_min = p.resolved_r_min();
  cp.threads = 1;
  const auto res = run_calibration(mat, cp);
  hf_tension_twin out;
  out.tensile_strength = res.seeds.at(0).tensile;
  out.r_min = cp.r_min;
  out.seed = p.seed;
  out.width = mat.width;
  out.height = mat.height;
  out.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

/// The classical breakdown pressures of a run for a tensile strength T (MODEL.md §10.2, P_0 = 0:
/// the dry, drained specimen), and where a DEM breakdown sits against them.
struct hf_criteria {
  double tensile_strength = 0;   ///< T [Pa]
  double hubbert_willis = 0;     ///< 3 sigma_h - sigma_H + T [Pa] (fast / non-penetrating bound)
  double haimson_fairhurst = 0;  ///< (3 sigma_h - sigma_H + T) / (2 (1 - eta)) [Pa] (slow / penetrating bound)
  double over_hubbert_willis = std::numeric_limits<double>::quiet_NaN();     ///< P_b / HW [-]
  double over_haimson_fairhurst = std::numeric_limits<double>::quiet_NaN();  ///< P_b / HF [-]
  /// (P_b - HF) / (HW - HF) [-]: 0 on the slow bound, 1 on the fast one, > 1 above both.
  double between_bounds = std::numeric_limits<double>::quiet_NaN();
};

/// \brief hf_criteria of the stresses sigma_H >= sigma_h [Pa], tensile strength T [Pa], eta
/// (analysis::poroelastic_eta) and the DEM breakdown pressure `breakdown` [Pa] (NaN: no ratios).
inline hf_criteria classical_criteria(double sigma_H, double sigma_h, double tensile_strength, double eta,
                                      double breakdown) {
  const analysis::breakdown_params bp{.sigma_H = sigma_H, .sigma_h = sigma_h, .tensile_strength = tensile_strength};
  hf_criteria c;
  c.tensile_strength = tensile_strength;
  c.hubbert_willis = analysis::hubbert_willis(bp);
  c.haimson_fairhurst = analysis::haimson_fairhurst(bp, eta);
  if (std::isfinite(breakdown)) {
    c.over_hubbert_willis = breakdown / c.hubbert_willis;
    c.over_haimson_fairhurst = breakdown / c.haimson_fairhurst;
    if (c.hubbert_willis != c.haimson_fairhurst)
      c.between_bounds = (breakdown - c.haimson_fairhurst) / (c.hubbert_willis - c.haimson_fairhurst);
  }
  return c;
}

}  // namespace hfdem::experiment
