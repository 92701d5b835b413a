// SPDX-License-Identifier: MIT
// rock_specimen: build the SPEC.md §2 calibration specimen of one material (MODEL.md §6
// genesis), install 1 MPa isotropic stress with the servo walls, write DIR/summary.json and
// DIR/specimen.vtp, the VTK series (particles/contacts/walls .pvd), the picture CSVs and
// DIR/specimen.png (when python3 with matplotlib is there; it says so when not).
//   rock_specimen --material mortar --out DIR [--seed N] [--rmin m] [--quiet] [--overwrite]
// Exit status, validation, the lock of DIR and --overwrite: docs/failure.md.
#include <CLI/CLI.hpp>

#include <hfdem/io/pictures.hpp>
#include <hfdem/io/progress.hpp>
#include <hfdem/io/simulation_output.hpp>
#include <hfdem/specimen/genesis.hpp>

#include "cli_checks.hpp"
#include "exit_codes.hpp"
#include "output_folder.hpp"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "json_output.hpp"

using example_json::json;
using example_json::write_json_atomic;

using namespace hfdem;

int main(int argc, char** argv) {
  CLI::App app{"Build a bonded-disc rock specimen (SPEC.md §2) and confine it at 1 MPa"};
  std::string material = "mortar", out = "rock_specimen_out";
  std::uint64_t seed = 1;
  double rmin = 0, confinement = 1e6;
  bool quiet = false, overwrite = false;
  app.add_option("--material", material, "lean_shale, rich_shale, sandstone1, sandstone2 or mortar");
  app.add_option("--out", out, "output directory")->required();
  app.add_option("--seed", seed, "packing seed")->transform(example_cli::whole());
  app.add_option("--rmin", rmin, "smallest radius [m] (default: the material's 0.3 mm)");
  app.add_option("--confinement", confinement, "isotropic confining stress [Pa]");
  app.add_flag("--quiet,-q", quiet, "no progress output");
  app.add_flag("--overwrite", overwrite, "clear a non-empty --out of an earlier run first (docs/failure.md)");
  if (const int rc = example_exit::parse(app, argc, argv); rc != example_exit::go_on) return rc;

  try {
    const auto& mat = example_cli::with_flag("--material", [&]() -> const specimen::material& {
      return specimen::material_by_name(material);
    });
    specimen::genesis_params p{.width = mat.width, .height = mat.height, .r_min = app.count("--rmin") ? rmin : mat.r_min,
                               .ratio = mat.ratio, .seed = seed};
    if (app.count("--rmin")) require_positive("--rmin", rmin);
    p.validate();
    require_positive("--confinement", confinement);
    const example_output::output_folder folder(out, "rock_specimen", {.overwrite = overwrite});
    const auto t0 = std::chrono::steady_clock::now();
    simulation<specimen::genesis_model> sim;
    specimen::genesis_report rep;
    io::progress_reporter progress({.total = double(4 * p.loose_cycles + p.stress_iterations * p.stress_cycles +
                                                    2 * p.servo_cycles),
                                    .quiet = quiet, .label = "rock_specimen " + material});
    auto v = specimen::generate(sim, mat, p, rep, [&](std::string_view, const auto& s) {
      progress.update(s.step_count, double(s.time));
    });
    progress.finish();
    const double t_genesis = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const auto st0 = specimen::wall_stresses(sim, v);  // at sigma_0, after the floater stage
    const auto conf = specimen::install_confinement(sim, v, confinement, confinement, p);
    const double wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const auto st = specimen::wall_stresses(sim, v);
    const auto box = specimen::box_of(sim, v);

    json j = json::object();
    j["material"] = std::string(mat.name);
    j["seed"] = double(seed);
    j["width"] = p.width;
    j["height"] = p.height;
    j["box_width"] = box.width();
    j["box_height"] = box.height();
    j["r_min"] = p.r_min;
    j["ratio"] = p.ratio;
    j["particles"] = double(sim.particles.size());
    j["contacts"] = double(specimen::active_contacts(sim));
    j["bonds"] = double(sim.bond_count());
    j["porosity"] = specimen::porosity(sim, v);
    j["porosity_interior"] = rep.porosity_interior;  // p.porosity_inset R_max in from the walls
    j["porosity_inset_rmax"] = p.porosity_inset;
    j["porosity_target"] = p.porosity;
    j["porosity_attempts"] = double(rep.attempts);
    j["floaters_initial"] = double(rep.floaters_initial);
    j["floaters_seated"] = double(rep.floaters_enlarged);
    j["floaters"] = double(rep.floaters);
    j["floaters_removed"] = double(rep.floaters_removed);
    j["floater_fraction"] = double(rep.floaters) / double(sim.particles.size());
    j["cracks_during_confinement"] = double(sim.cracks.events.size());
    auto ws0 = json::array();
    for (double s : st0) ws0.push_back(s / 1e6);
    j["wall_stress_sigma0_MPa"] = ws0;
    j["sigma0_MPa"] = p.sigma0 / 1e6;
    auto ws = json::array();
    for (double s : st) ws.push_back(s / 1e6);
    j["wall_stress_MPa"] = ws;
    j["confinement_MPa"] = confinement / 1e6;
    j["confinement_converged"] = conf.converged;
    j["cycles_genesis"] = double(rep.cycles);
    j["cycles_confinement"] = double(conf.cycles);
    j["wall_time_genesis_s"] = t_genesis;
    j["wall_time_s"] = wall_time;
    write_json_atomic(folder.draft_summary(), j);  // summary.json at the end (commit_summary)
    io::particles_polydata(sim).write(out + "/specimen.vtp");  // the same layer as the series' particles
    io::vtk_series series(out);  // particles, contacts/bonds and walls, one .pvd per layer
    series.write(sim, 0.0);
    io::write_picture_csvs(sim, out);
    if (io::make_picture({"specimen", "--particles", out + "/particles.csv", "--title",
                          std::string(mat.name) + " specimen, seed " + std::to_string(seed), "--out",
                          out + "/specimen.png"},
                         {.quiet = quiet}))
      if (!quiet) std::fprintf(stderr, "rock_specimen: wrote %s/specimen.png\n", out.c_str());
    folder.commit_summary();
    std::printf("%s seed %llu: %zu discs, %zu bonds, porosity %.4f (interior %.4f, attempt %d), floaters %zu -> %zu, "
                "walls at sigma_0 %.3f %.3f %.3f %.3f, confined %.3f %.3f %.3f %.3f MPa, %.1f s\n",
                std::string(mat.name).c_str(), (unsigned long long)seed, sim.particles.size(), sim.bond_count(),
                specimen::porosity(sim, v), rep.porosity_interior, rep.attempts, rep.floaters_initial, rep.floaters,
                st0[0] / 1e6, st0[1] / 1e6, st0[2] / 1e6, st0[3] / 1e6, st[0] / 1e6, st[1] / 1e6, st[2] / 1e6,
                st[3] / 1e6, wall_time);
  } catch (...) {
    return example_exit::status_of_current_exception("rock_specimen");
  }
  return 0;
}
