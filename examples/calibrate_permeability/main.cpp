// SPDX-License-Identifier: MIT
// calibrate_permeability (issue 4 item 7; MODEL.md §8.9): find the aperture parameters (w0, F0,
// m_w of the residual-closure law, MODEL.md §8.3) that give a bonded, confined specimen the
// target permeability, measured by a simulated steady-state permeameter
// (lab/permeameter.hpp: left reservoir at P, right at 0, top and bottom sealed, Darcy).
//
//   build/examples/calibrate_permeability --material mortar --target-md 0.02 --out DIR
//       [--sample NAME] [--side m] [--rmin m | --resolution coarse|spec] [--sigma-x Pa] [--sigma-y Pa] [--seed N]
//
// Defaults follow a SPEC R3 sample: `--sample NAME` (its material, side, stresses and
// permeability), else the first confined sample made of the material (mortar: 10 cm,
// 13.79 / 6.89 MPa; sandstone1: sandstone1.1, 10 cm, 13.79 / 6.89 MPa; sandstone2:
// sandstone2.7, 5 cm, 6.89 / 3.45 MPa — the unconfined sandstone2.5 only when asked for: the
// permeability is measured under the stresses the fracture test will hold) at the coarse
// resolution. Writes DIR/aperture.toml (read by hydraulic_fracture --aperture) and
// DIR/summary.json (the search history). Exit status, validation, the lock of DIR and
// --overwrite: docs/failure.md.
#include <CLI/CLI.hpp>

#include <hfdem_scenarios/hf_specimen.hpp>
#include <hfdem/lab/permeameter.hpp>
#include <hfdem/io/atomic_file.hpp>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>

#include "cli_checks.hpp"
#include "exit_codes.hpp"
#include "output_folder.hpp"
#include "json_output.hpp"
#include "parameter_toml.hpp"

using example_json::json;
using example_json::write_json_atomic;

using namespace hfdem;
namespace ex = hfdem::experiment;
namespace lab = hfdem::lab;

int main(int argc, char** argv) {
  CLI::App app{"Calibrate the pipe apertures to a target permeability (MODEL.md §8.9)"};
  std::string material = "mortar", sample, out, resolution = "coarse";
  double target_md = 0, side = 0, rmin = 0, sx = -1, sy = -1, tol = 0.01;
  std::uint64_t seed = 1;
  bool overwrite = false;
  app.add_option("--material", material, "sandstone1, sandstone2, mortar (any SPEC §2 material)");
  app.add_option("--sample", sample, "SPEC R3 sample whose material, side, stresses and permeability are the defaults");
  app.add_option("--target-md", target_md, "target permeability [md] (default: the material's SPEC R3 value)");
  app.add_option("--out", out, "output directory")->required();
  app.add_option("--side", side, "square specimen side [m]");
  app.add_option("--rmin", rmin, "smallest radius [m] (overrides --resolution)");
  app.add_option("--resolution", resolution, "coarse | spec");
  app.add_option("--sigma-x", sx, "confinement of the left/right walls [Pa]");
  app.add_option("--sigma-y", sy, "confinement of the bottom/top walls [Pa]");
  app.add_option("--tolerance", tol, "relative permeability tolerance");
  app.add_option("--seed", seed, "packing seed")->transform(example_cli::whole());
  app.add_flag("--overwrite", overwrite, "clear a non-empty --out of an earlier run first (docs/failure.md)");
  if (const int rc = example_exit::parse(app, argc, argv); rc != example_exit::go_on) return rc;
  try {
    // the flags as written, before the defaults fill in what was not given
    if (app.count("--target-md")) require_positive("--target-md", target_md);
    if (app.count("--side")) require_positive("--side", side);
    if (app.count("--rmin")) require_positive("--rmin", rmin);
    if (app.count("--sigma-x")) require_non_negative("--sigma-x", sx);
    if (app.count("--sigma-y")) require_non_negative("--sigma-y", sy);
    require_open("--tolerance", tol, 0.0, 1.0);
    // the named SPEC R3 sample, else the first confined one of this material, sets the defaults
    const ex::hf_sample* smp = sample.empty() ? nullptr : &example_cli::with_flag("--sample", [&]() -> const ex::hf_sample& { return ex::hf_sample_by_name(sample); });
    if (smp) material = std::string(smp->material);
    const auto& mat = example_cli::with_flag("--material", [&]() -> const specimen::material& {
      return specimen::material_by_name(material);
    });
    for (const auto& s : ex::hf_samples)
      if (!smp && s.material == mat.name && s.sigma_H > 0) smp = &s;
    if (side <= 0) side = smp ? smp->side : 0.05;
    if (target_md <= 0) {
      if (!smp) throw invalid_parameter("hfdem: parameter 'target-md' is required for " + std::string(mat.name));
      target_md = smp->permeability_md;
    }
    if (sx < 0) sx = smp ? smp->sigma_H : 1e6;
    if (sy < 0) sy = smp ? smp->sigma_h : 1e6;
    if (rmin <= 0) rmin = ex::hf_r_min(ex::hf_resolution_by_name(resolution), side);
    const auto t0 = std::chrono::steady_clock::now();
    ex::hf_simulation sim;
    ex::hf_specimen_report srep;
    const auto g = ex::hf_genesis_params(side, rmin, seed);
    const example_output::output_folder folder(out, "calibrate_permeability", {.overwrite = overwrite});
    const auto v = ex::build_hf_specimen(sim, mat, g, sx, sy, srep, [](const auto&) {});
    const double t_spec = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const auto box = specimen::box_of(sim, v);
    lab::aperture_calibration_params cp{.target_permeability = target_md * lab::millidarcy, .tolerance = tol};
    const auto cal = lab::calibrate_aperture(sim, box.x0, box.x1, box.y0, box.y1, cp);
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

    example_params::aperture_record rec{.material = std::string(mat.name),
                                        .target_md = target_md,
                                        .measured_md = cal.permeability / lab::millidarcy,
                                        .r_min = rmin,
                                        .side = side,
                                        .sigma_x = sx,
                                        .sigma_y = sy,
                                        .seed = seed,
                                        .law = cal.law};
    io::write_file_atomic(out + "/aperture.toml", example_params::aperture_toml(rec));
    json j = json::object();
    j["material"] = std::string(mat.name);
    j["target_md"] = target_md;
    j["measured_md"] = cal.permeability / lab::millidarcy;
    j["relative_error"] = cal.relative_error;
    j["converged"] = cal.converged;
    j["residual_aperture_m"] = cal.law.residual_aperture;
    j["half_closure_force_N"] = cal.law.half_closure_force;
    j["tension_multiplier"] = cal.law.tension_multiplier;
    j["first_guess_m"] = cal.runs.front().residual_aperture;
    auto runs = json::array();
    for (const auto& r : cal.runs) {
      json o = json::object();
      o["residual_aperture_m"] = r.residual_aperture;
      o["permeability_md"] = r.permeability / lab::millidarcy;
      runs.push_back(o);
    }
    j["runs"] = runs;
    j["permeameter_runs"] = double(cal.runs.size());
    j["sample"] = smp ? std::string(smp->name) : std::string();
    j["side_m"] = side;
    j["r_min_m"] = rmin;
    j["particles"] = double(sim.particles.size());
    j["domains"] = double(cal.last.domains);
    j["pipes"] = double(cal.last.pipes);
    j["sigma_x_MPa"] = srep.sigma_x / 1e6;
    j["sigma_y_MPa"] = srep.sigma_y / 1e6;
    j["mean_aperture_m"] = cal.last.mean_aperture;
    j["wall_time_specimen_s"] = t_spec;
    j["wall_time_s"] = wall;
    write_json_atomic(folder.draft_summary(), j);
    folder.commit_summary();  // the last file: summary.json
    std::printf("%s: k target %.4g md, measured %.4g md after %zu permeameter runs; w0 = %.4g m, F0 = %.4g N, "
                "m_w = %.2g (%zu discs, %.1f s)\n",
                std::string(mat.name).c_str(), target_md, cal.permeability / lab::millidarcy, cal.runs.size(),
                cal.law.residual_aperture, cal.law.half_closure_force, cal.law.tension_multiplier,
                sim.particles.size(), wall);
  } catch (...) {
    return example_exit::status_of_current_exception("calibrate_permeability");
  }
  return 0;
}
