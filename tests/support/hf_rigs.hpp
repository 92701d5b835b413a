// SPDX-License-Identifier: MIT
// The small hydraulic-fracturing rig shared by the flow tests (test_hf_experiment,
// test_hf_breakdown_model, test_notch_pairs): a 3 cm mortar square with a 6 mm wellbore at
// R_min 0.6 mm (about 360 discs), stepped as the recorded figures of those tests were made.
// Each test sets what it varies (settle cycles, aperture, seed, time cap) on the result.
#pragma once
#include <hfdem_scenarios/hf_params.hpp>

namespace hfdem::test {

/// The 3 cm mortar rig under sigma_H (along x) and sigma_h [Pa] with the given notch (open
/// wellbore length 2 cm, matrix permeability 0.02 md, porosity 0.15; experiment/
/// hydraulic_fracture_samples.hpp hf_sample), R_min 0.6 mm, pressure step
/// 0.1 MPa and force relaxation omega = 0.5: the recorded figures of the flow tests were made
/// with these (4x faster than the 0.025 MPa default step; the library default omega is 0.25).
inline experiment::hf_params small_hf_rig(double sigma_H, double sigma_h, experiment::notch_direction notch) {
  experiment::hf_params p{};
  p.sample = {"test", "mortar", 0.03, 6e-3, 0.02, sigma_H, sigma_h, notch, 0.02, 0.15};
  p.r_min = 0.6e-3;
  p.scheme.pressure_step = 0.1e6;
  p.scheme.force_relaxation = 0.5;
  return p;
}

}  // namespace hfdem::test
