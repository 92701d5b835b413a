// SPDX-License-Identifier: MIT
// lap_shear: the simulated aluminium lap-shear test that calibrates the natural-fracture
// fillings (SPEC.md §5, MODEL.md §4.4, lab/lap_shear.hpp; docs/lap_shear.md).
//   lap_shear --filling brown_glue|black_glue|cement|white_glue [--out DIR] [--seed N]
//             [--seeds n] [--rate r] [--rate-check] [--fillings-dir D] [--quiet] [--overwrite]
// Exit status and the protected --out folder: docs/failure.md.
//   lap_shear --filling NAME --fit [--save] [--ten-ratio x] [--out DIR] [--seed N] ...
// Without --fit: runs the test with the filling's fitted file (D/NAME.toml, default
// examples/lap_shear/fillings) on the packing seeds N, N + 1, ... (--seeds n, default 5) and
// reports the mean tau = F_max / A against the filling's tau_0.
// --fit: finds sj_coh (sj_ten = --ten-ratio x sj_coh, default 1; sj_fric = 0.698, sj_fa = 0)
// whose mean lap-shear strength over the seeds is tau_0 within 5 % (Boost.Math bracket_and_solve_root on the
// measured tau, lab/lap_shear_fit.hpp); writes DIR/NAME.toml and, with --save, D/NAME.toml.
// --rate-check: the same joint again at half the rate; summary.json gets the change of tau.
// Writes DIR/summary.json (shear_strength_MPa, target_MPa, relative_error, joint, per_seed,
// settings), DIR/curves/force_displacement_seed<k>.csv, DIR/force_displacement.png
// (tools/lap_shear_plot.py), DIR/lap_shear.vtp and DIR/contacts.vtp (discs and contacts at
// the end of the first seed's test).
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <hfdem/io/atomic_file.hpp>
#include <hfdem/io/csv.hpp>
#include <hfdem/io/pictures.hpp>
#include <hfdem/io/simulation_output.hpp>
#include <hfdem/lab/filling.hpp>
#include <hfdem/lab/lap_shear.hpp>
#include <hfdem/lab/lap_shear_fit.hpp>

#include "cli_checks.hpp"
#include "exit_codes.hpp"
#include "filling_file.hpp"
#include "output_folder.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

using namespace hfdem;
namespace fs = std::filesystem;
using model = specimen::genesis_model;
using joint_params = contact::smooth_joint<dim2, double>::params;

namespace {

void write_history(const std::string& path, const lab::lap_shear_result& r) {
  io::csv_writer w(path, {"step", "displacement_mm", "force_kN", "shear_stress_MPa", "joint_force_kN", "interface_force_kN",
                          "joints_broken", "joints_slipping"});
  for (const auto& s : r.history)
    w.row(double(s.step), s.displacement * 1e3, s.force / 1e3, s.shear_stress / 1e6, s.joint_force / 1e3, s.interface_force / 1e3,
          double(s.joints_broken), double(s.joints_slipping));
  w.close();
}

nlohmann::json joint_json(const joint_params& j) {
  return {{"sj_kn", j.sj_kn},     {"sj_ks", j.sj_ks},     {"sj_ten", j.sj_ten},   {"sj_coh", j.sj_coh},
          {"sj_fa", j.sj_fa},     {"sj_fric", j.sj_fric}, {"sj_da", j.sj_da},     {"sj_rmul", j.sj_rmul},
          {"sj_bonded", j.sj_bonded}};
}

nlohmann::json test_json(const lab::lap_shear_result& r) {
  return {{"shear_strength_MPa", r.shear_strength / 1e6},
          {"peak_force_kN", r.peak_force / 1e3},
          {"peak_displacement_mm", r.peak_displacement * 1e3},
          {"joint_force_at_peak_kN", r.history[r.peak_index].joint_force / 1e3},
          {"interface_force_at_peak_kN", r.history[r.peak_index].interface_force / 1e3},
          {"stiffness_N_per_m", std::isfinite(r.stiffness) ? nlohmann::json(r.stiffness) : nlohmann::json()},
          {"joint_breaks_shear", r.joint_breaks_shear},
          {"joint_breaks_tension", r.joint_breaks_tension},
          {"plate_breaks", r.plate_breaks},
          {"first_joint_break_along_overlap", std::isfinite(r.first_break_along) ? nlohmann::json(r.first_break_along) : nlohmann::json()},
          {"stop_reason", lab::to_string(r.reason)},
          {"loading_cycles", r.steps}};
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Simulated lap-shear test of a natural-fracture filling (SPEC.md §5, docs/lap_shear.md)"};
  std::string filling_name, out = "lap_shear_out", fillings_dir = examples::default_fillings_dir().string();
  bool fit = false, save = false, rate_check = false, quiet = false, overwrite = false;
  lab::lap_shear_params p;
  double ten_ratio = 1;
  app.add_option("--filling", filling_name, "brown_glue, black_glue, cement or white_glue")->required();
  app.add_option("--out", out, "output directory (default lap_shear_out)");
  app.add_option("--seed", p.seed, "first packing seed (default 1)")->transform(example_cli::whole());
  unsigned seeds = 5;
  app.add_option("--seeds", seeds, "packing seeds seed, seed + 1, ... averaged (default 5)")->transform(example_cli::whole(1, 1000));
  app.add_option("--rate", p.rate, "grip separation per cycle / (sj_coh / sj_ks) (default 1e-4)");
  app.add_flag("--rate-check", rate_check, "also run at half the rate and report the change of tau");
  app.add_option("--fillings-dir", fillings_dir, "directory of the fitted NAME.toml files");
  app.add_flag("--fit", fit, "fit sj_coh (and sj_ten) to the filling's tau_0");
  app.add_flag("--save", save, "--fit: also write the fitted file into --fillings-dir");
  app.add_option("--ten-ratio", ten_ratio, "--fit: sj_ten / sj_coh (default 1)");
  app.add_flag("--quiet,-q", quiet, "no progress output");
  app.add_flag("--overwrite", overwrite, "clear the outputs of an earlier run in --out first");
  if (const int rc = example_exit::parse(app, argc, argv); rc != example_exit::go_on) return rc;

  return example_exit::run_main("lap_shear", [&]() -> int {
    const auto t_start = std::chrono::steady_clock::now();
    const auto& row = lab::filling_by_name(filling_name);
    p.validate();
    if (save && !fit) throw invalid_parameter("hfdem: parameter '--save' needs --fit");
    if (seeds < 1) throw_invalid("--seeds", seeds, "[1, inf)");
    const example_output::output_folder folder(out, "lap_shear", {.overwrite = overwrite});

    // The joint: the fitted file's, or the start of a fit (MODEL.md §4.4 stiffness of the
    // mortar matrix at this resolution, interface friction, sj_coh = tau_0 as a placeholder).
    joint_params joint{};
    lab::filling file{};
    if (!fit) {
      file = examples::load_filling(filling_name, fillings_dir);
      joint = file.joint;
    } else {
      const auto k = lab::matrix_joint_stiffness(specimen::material_by_name("mortar"), p.r_min, p.ratio);
      joint.sj_kn = k.sj_kn;
      joint.sj_ks = k.sj_ks;
      joint.sj_fric = lab::interface_friction;
      joint.sj_fa = 0;
      joint.sj_da = 0;
      joint.sj_coh = row.target;
      joint.sj_ten = ten_ratio * row.target;
      joint.sj_bonded = true;
    }

    // One prepared specimen per packing seed (seed, seed + 1, ...); the strengths do not change them.
    std::vector<simulation<model>> prepared(seeds);
    std::vector<lab::lap_shear_specimen> specs;
    for (unsigned k = 0; k < seeds; ++k) {
      auto pk = p;
      pk.seed = p.seed + k;
      specs.push_back(lab::build_lap_shear(prepared[k], pk, joint));
      if (!quiet)
        std::fprintf(stderr, "lap_shear %s: seed %llu: %zu discs, %zu joints (sum A_j / A = %.4f), %zu plate bonds\n",
                     filling_name.c_str(), (unsigned long long)pk.seed, prepared[k].particles.size(),
                     specs.back().joint_contacts, specs.back().joint_area / specs.back().overlap_area,
                     specs.back().plate_bonds);
    }

    std::optional<lab::lap_shear_fit_result> fitted;
    if (fit) {
      lab::lap_shear_fit_params fp{.target = row.target, .ten_ratio = ten_ratio};
      fitted = lab::fit_lap_shear(prepared, specs, p, fp, [&](const lab::lap_shear_evaluation& e) {
        if (!quiet)
          std::fprintf(stderr, "lap_shear --fit %s: sj_coh %.6g MPa sj_ten %.6g MPa -> mean tau %.6g MPa (target %.6g)\n",
                       filling_name.c_str(), e.sj_coh / 1e6, e.sj_ten / 1e6, e.shear_strength / 1e6, row.target / 1e6);
      });
      joint = fitted->joint;
    }

    // The reported runs (with --fit: the fitted joint again, bit-identical to its evaluation).
    std::vector<lab::lap_shear_result> runs;
    fs::create_directories(fs::path(out) / "curves");
    std::vector<std::string> csvs, labels;
    for (unsigned k = 0; k < seeds; ++k) {
      simulation<model> sim = prepared[k];
      const auto normal = sim.joint_sets[specs[k].joint_set].joint_normal;
      sim.joint_sets[specs[k].joint_set] = joint;
      sim.joint_sets[specs[k].joint_set].joint_normal = normal;
      runs.push_back(lab::run_lap_shear(sim, specs[k], p));
      const std::string tag = "seed" + std::to_string(p.seed + k);
      csvs.push_back((fs::path(out) / "curves" / ("force_displacement_" + tag + ".csv")).string());
      labels.push_back("seed " + std::to_string(p.seed + k));
      write_history(csvs.back(), runs.back());
      if (k == 0) {  // the discs and contacts at the end of the first seed's test
        io::particles_polydata(sim).write((fs::path(out) / "lap_shear.vtp").string());
        io::contacts_polydata(sim).write((fs::path(out) / "contacts.vtp").string());
      }
    }
    const double tau = lab::mean_shear_strength(runs);
    double sd = 0;
    for (const auto& r : runs) sd += (r.shear_strength - tau) * (r.shear_strength - tau);
    sd = seeds > 1 ? std::sqrt(sd / double(seeds - 1)) : 0.0;
    const double err = (tau - row.target) / row.target;

    nlohmann::json j;
    j["filling"] = filling_name;
    j["shear_strength_MPa"] = tau / 1e6;
    j["shear_strength_sd_MPa"] = sd / 1e6;
    j["target_MPa"] = row.target / 1e6;
    j["relative_error"] = err;
    j["within_5_percent"] = std::abs(err) <= 0.05;
    j["joint"] = joint_json(joint);
    j["seed"] = p.seed;
    j["seeds"] = seeds;
    nlohmann::json per = nlohmann::json::array();
    for (unsigned k = 0; k < seeds; ++k) {
      auto t = test_json(runs[k]);
      t["seed"] = p.seed + k;
      t["discs"] = specs[k].discs_bottom + specs[k].discs_top;
      t["joint_contacts"] = specs[k].joint_contacts;
      t["joint_area_ratio"] = specs[k].joint_area / specs[k].overlap_area;
      t["plate_bonds"] = specs[k].plate_bonds;
      t["genesis_cycles"] = specs[k].genesis.cycles;
      t["release_ufr"] = specs[k].release.ufr;
      per.push_back(t);
    }
    j["per_seed"] = per;
    j["settings"] = {{"overlap_length_m", p.overlap_length},   {"plate_length_m", p.plate_length},
                     {"plate_thickness_m", p.plate_thickness}, {"grip_length_m", p.grip_length},
                     {"r_min_m", p.r_min},                     {"ratio", p.ratio},
                     {"plate_emod_Pa", p.plate_emod},          {"plate_strength_Pa", p.plate_strength},
                     {"sigma0_Pa", p.sigma0},                  {"rate", p.rate},
                     {"ramp_steps", p.ramp_steps},             {"post_peak_fraction", p.post_peak_fraction},
                     {"record_interval", p.record_interval},   {"thickness_m", double(prepared[0].particles.thickness)}};
    if (fit) {
      nlohmann::json ev = nlohmann::json::array();
      for (const auto& e : fitted->evaluations) {
        nlohmann::json ps = nlohmann::json::array();
        for (double t : e.per_specimen) ps.push_back(t / 1e6);
        ev.push_back({{"sj_coh", e.sj_coh}, {"sj_ten", e.sj_ten}, {"shear_strength_MPa", e.shear_strength / 1e6},
                      {"per_seed_MPa", ps}});
      }
      j["fit"] = {{"evaluations", ev}, {"ten_ratio", ten_ratio}, {"accepted", fitted->accepted},
                  {"tolerance", 0.05}, {"solver", "boost::math::tools::bracket_and_solve_root (TOMS 748)"}};
    } else {
      j["filling_file"] = (fs::path(fillings_dir) / (filling_name + ".toml")).string();
    }
    if (rate_check) {
      auto half = p;
      half.rate = 0.5 * p.rate;
      const auto r2 = lab::run_lap_shear_set(prepared, specs, half, joint);
      const double tau2 = lab::mean_shear_strength(r2);
      nlohmann::json ps = nlohmann::json::array();
      for (const auto& r : r2) ps.push_back(r.shear_strength / 1e6);
      j["rate_check"] = {{"rate", p.rate},
                         {"shear_strength_MPa", tau / 1e6},
                         {"half_rate", half.rate},
                         {"half_rate_shear_strength_MPa", tau2 / 1e6},
                         {"half_rate_per_seed_MPa", ps},
                         {"relative_change", (tau2 - tau) / tau}};
    }
    j["wall_time_s"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
    io::write_file_atomic(folder.draft_summary(), j.dump(2) + "\n");  // summary.json at the end (commit_summary)

    if (fit) {
      lab::filling f{.name = filling_name, .joint = joint, .target = row.target, .shear_strength = tau,
                     .relative_error = err, .seed = p.seed, .per_seed = {}};
      for (const auto& r : runs) f.per_seed.push_back(r.shear_strength);
      const std::string note = "hfdem filling " + filling_name + ": smooth-joint parameters fitted by lap_shear --fit " +
                               "--seed " + std::to_string(p.seed) + " --seeds " + std::to_string(seeds) +
                               " (docs/lap_shear.md); PFC names, SI units";
      examples::write_filling(fs::path(out) / (filling_name + ".toml"), f, note);
      if (save) examples::write_filling(fs::path(fillings_dir) / (filling_name + ".toml"), f, note);
    }
    std::vector<std::string> args = csvs;  // the CSVs first: --labels takes every word after it
    args.push_back("--labels");
    args.insert(args.end(), labels.begin(), labels.end());
    args.insert(args.end(), {"--summary", folder.draft_summary(), "--out",
                             (fs::path(out) / "force_displacement.png").string()});
    io::make_picture(args,
                     {.script = std::string(HFDEM_SOURCE_DIR) + "/tools/lap_shear_plot.py", .quiet = quiet});

    std::printf("%s: mean tau over %u seeds = %.4f +- %.4f MPa (target %.4g MPa, error %+.2f %%), sj_coh %.6g MPa, sj_ten %.6g MPa%s\n",
                filling_name.c_str(), seeds, tau / 1e6, sd / 1e6, row.target / 1e6, 100 * err, joint.sj_coh / 1e6,
                joint.sj_ten / 1e6, fit ? (fitted->accepted ? "; fit accepted" : "; fit NOT accepted") : "");
    folder.commit_summary();
    // a fit that misses its tolerance is a run that did not reach its goal (docs/failure.md)
    return fit && !fitted->accepted ? int(example_exit::simulation_failed) : int(example_exit::done);
  });
}
