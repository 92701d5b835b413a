// SPDX-License-Identifier: MIT
// compose_experiment: the hydraulic-fracture scenario (examples/scenarios, hydraulic_fracture.hpp)
// with a model of its own. basic_hydraulic_fracture is a template on a bundle of policies
// (hf_policies: model, matrix aperture law, pressure solver, coupling scheme); this example swaps
// one slot, the model, for discs joined by flat joints (contact::flat_joint, docs/flat_joint.md)
// instead of parallel bonds, and injects into a small notched specimen: a 3 cm mortar square,
// 6 mm wellbore, sigma_H = 8 MPa along x, sigma_h = 2 MPa, R_min 0.6 mm (about 360 discs).
// Before the first crack the wellbore is nearly a rigid hole filled at Q per metre of thickness,
// so its pressure rises at about K_f Q / V_w (MODEL.md §8.5); the wellbore's fluid balance
//   injected + void = storage + outflow
// holds at every step (docs/hydraulic_fracture.md). Writes DIR/summary.json with both checks and
// the breakdown; tests/examples/check_compose_experiment.py reads them.
//   compose_experiment --out DIR [--seed N] [--overwrite]
// Exit status, validation, the lock of DIR and --overwrite: docs/failure.md.
#include <CLI/CLI.hpp>

#include <hfdem/analysis/pressure_events.hpp>
#include <hfdem/specimen/genesis.hpp>
#include <hfdem_scenarios/hydraulic_fracture.hpp>

#include "exit_codes.hpp"
#include "json_output.hpp"
#include "output_folder.hpp"

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

using namespace hfdem;

// ---- the model: the default policies of the experiment but one ---------------------------
struct flat_joint_rock : experiment::hf_policies {
  using model = specimen::flat_joint_model;  // flat joints between the discs (the one line)
};
using flat_joint_fracture = experiment::basic_hydraulic_fracture<flat_joint_rock>;

int main(int argc, char** argv) {
  CLI::App app{"The hydraulic-fracture scenario with a flat-joint model: a small notched injection"};
  std::string out;
  std::uint64_t seed = 1;
  bool overwrite = false;
  app.add_option("--out", out, "output directory")->required();
  app.add_option("--seed", seed, "packing seed, >= 1");
  app.add_flag("--overwrite", overwrite, "clear a non-empty --out of an earlier run first (docs/failure.md)");
  if (const int rc = example_exit::parse(app, argc, argv); rc != example_exit::go_on) return rc;
  return example_exit::run_main("compose_experiment", [&] {
    if (seed < 1) throw_invalid("--seed", double(seed), ">= 1");
    const example_output::output_folder folder(out, "compose_experiment", {.overwrite = overwrite});

    experiment::hf_params p{};
    p.sample = {"small", "mortar", 0.03, 6e-3, 0.02, 8e6, 2e6, experiment::notch_direction::along_sigma_H, 0.02, 0.15};
    p.r_min = 0.6e-3;
    p.seed = seed;
    p.settle_cycles = 1000;
    p.max_time = 200;
    p.aperture = flow::residual_closure::params{.residual_aperture = 1e-6, .half_closure_force = 100.0};
    flat_joint_fracture hf(p);
    hf.build();
    const auto& net = hf.flow().network();
    const double v_w = net.volume(net.wellbore());  // the wellbore's pore area before injection [m^2]
    double dv_early = 0;  // wellbore area change over the first three flow steps [m^2]
    hf.inject([&](const flat_joint_fracture& h, const experiment::hf_record&) {
      if (h.records().size() == 3) dv_early = h.flow().state().last_volume[net.wellbore()] - v_w;
    });

    const auto& rec = hf.records();
    if (rec.size() < 3) throw simulation_error("compose_experiment: fewer than 3 flow steps");
    std::vector<double> t{0.0}, P{0.0};
    for (const auto& r : rec) t.push_back(r.time), P.push_back(r.pressure);
    const auto ev = analysis::find_pressure_events(t, P, hf.pressure_event_settings());
    const double q = p.injection_rate / p.sample.open_length, kf = p.fluid_bulk_modulus;
    const auto& last = rec.back();
    std::size_t flat_joints = 0;
    for (const auto& s : hf.sim().contacts.state) flat_joints += flat_joint_rock::model::contact_law::installed(s);

    example_json::json j = example_json::json::object();
    j["model"] = "hf_policies with model = specimen::flat_joint_model";
    j["discs"] = double(hf.sim().particles.size());
    j["flat_joints"] = double(flat_joints);
    j["rigid_hole_rate_Pa_s"] = kf * q / v_w;                      // K_f Q / V_w
    j["early_rate_Pa_s"] = rec[2].pressure / rec[2].time;          // the first three flow steps
    // the wall is not rigid: dV_w < 0 (the specimen still settles) raises the rate, dV_w > 0 and
    // the outflow lower it; storage alone then gives K_f (Q t - dV_w - outflow) / (V_w t)
    j["early_wellbore_area_change_fraction"] = dv_early / rec[2].injected;
    j["early_outflow_fraction"] = rec[2].wellbore_outflow / rec[2].injected;
    j["wellbore_balance_relative"] =
        (last.injected + last.wellbore_void - last.wellbore_storage - last.wellbore_outflow) / last.injected;
    const auto& L = hf.flow().state().ledger;
    j["ledger_imbalance_relative"] = L.imbalance() / L.scale();
    j["breakdown_MPa"] = ev.breakdown_pressure / 1e6;
    j["cracks"] = double(hf.sim().cracks.size());
    j["flow_steps"] = double(hf.flow_steps());
    j["stop_reason"] = hf.stop_reason();
    example_json::write_json_atomic(folder.draft_summary(), j);
    folder.commit_summary();
    std::printf("compose_experiment: %zu discs, %zu flat joints; early dP/dt %.4g Pa/s (rigid hole K_f Q / V_w: %.4g); "
                "breakdown %.3f MPa, %zu cracks, %s\n",
                hf.sim().particles.size(), flat_joints, rec[2].pressure / rec[2].time, kf * q / v_w,
                ev.breakdown_pressure / 1e6, hf.sim().cracks.size(), hf.stop_reason().c_str());
    return int(example_exit::done);
  });
}
