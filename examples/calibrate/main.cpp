// SPDX-License-Identifier: MIT
// calibrate: the rock calibration suite of SPEC.md §2 (R1) for one material: direct tension,
// UCS, biaxial at 10/15/20/25 MPa and Brazilian twins on 5 packing seeds; writes
// DIR/summary.json (mean, sd, unit of E_GPa, nu, UCS_MPa, tensile_MPa, brazilian_MPa,
// cohesion_MPa, friction_deg), DIR/curves/*.csv (stress–strain records), DIR/mohr.json and
// PNG pictures (stress–strain curves per test, Mohr circles with the fitted envelope).
//   calibrate --material mortar --tests tension,ucs,biaxial,brazilian --seeds 5 --out DIR
//             [--params fitted.toml] [--size-factor f] [--rate r] [--increment de [--hold-ufr u]]
//             [--threads n] [--plane-strain] [--checkpoint-every N] [--restart DIR/checkpoint.hfdem]
//             [--stop-after-cycles N]
//
// --checkpoint-every N: DIR/checkpoint.hfdem lists the generated specimens (each kept in
// checkpoint.hfdem.seed<k>) and the finished tests with their results; a running test saves
// its simulation and loading state to checkpoint.hfdem.job<j> every N loading cycles
// (experiment/calibration.hpp calibration_checkpointing). --restart FILE (same options; the
// thread count may differ) skips the finished tests, continues the running ones from their
// last checkpoint and runs the rest: summary.json (but wall_time_s) and every CSV equal those
// of an uninterrupted run. --stop-after-cycles N ends the process at once (exit status 3, as
// if killed) after loading cycle N of a test: the deterministic interruption of tests/restart.
#include <CLI/CLI.hpp>

#include <hfdem/experiment/calibration.hpp>
#include <hfdem/experiment/parameter_file.hpp>
#include <hfdem/io/csv.hpp>
#include <hfdem/io/json.hpp>
#include <hfdem/io/pictures.hpp>

#include "checkpointing.hpp"

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

using namespace hfdem;

namespace {

void write_curve(const std::string& path, const experiment::test_history& h) {
  io::csv_writer w(path, {"step", "axial_strain", "lateral_strain", "axial_stress_MPa", "lateral_stress_MPa", "force_N",
                          "cracks_tension", "cracks_shear"});
  for (const auto& s : h.samples)
    w.row(double(s.step), s.axial_strain, s.lateral_strain, s.axial_stress / 1e6, s.lateral_stress / 1e6, s.force,
          double(s.cracks_tension), double(s.cracks_shear));
  w.close();
}

io::json_value stat_json(const experiment::property_stat& s, double scale, const char* unit) {
  io::json_value j = io::json_value::object();
  j["mean"] = s.mean / scale;
  j["sd"] = s.sd / scale;
  j["unit"] = std::string(unit);
  j["n"] = double(s.n);
  return j;
}

io::json_value target_json(const specimen::quoted_value& q, double scale) {
  io::json_value j = io::json_value::object();
  j["value"] = q.value / scale;
  j["spread"] = q.spread / scale;
  return j;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Rock calibration suite (SPEC.md §2 R1): tension, UCS, biaxial, Brazilian over packing seeds"};
  std::string material = "mortar", tests = "tension,ucs,biaxial,brazilian", out = "calibrate_out", params_file;
  std::string target_file;
  unsigned seeds = 5, threads = 2;
  double size_factor = 1.0, rate = 0, rmin = 0, increment = 0, hold_ufr = 0;
  bool plane_strain = false, quiet = false, fit = false;
  std::string every, restart;
  std::uint64_t stop_after = 0;
  app.add_option("--material", material, "lean_shale, rich_shale, sandstone1, sandstone2 or mortar");
  app.add_option("--tests", tests, "comma-separated subset of tension,ucs,biaxial,brazilian");
  app.add_option("--seeds", seeds, "number of packing seeds (1..N)");
  app.add_option("--out", out, "output directory")->required();
  app.add_option("--params", params_file, "material.toml with micro-parameters (e.g. a fitted.toml)");
  app.add_option("--target-file", target_file, "targets.toml (checked; used by --fit)");
  app.add_option("--size-factor", size_factor, "specimen width and height x this (1 = SPEC size)");
  app.add_option("--rmin", rmin, "smallest radius [m] (default: the material's 0.3 mm)");
  app.add_option("--rate", rate, "axial strain per cycle (default 1e-7)");
  app.add_option("--increment", increment,
                 "UCS/biaxial: strain-controlled, platens close by this strain then hold to equilibrium (0: continuous)");
  app.add_option("--hold-ufr", hold_ufr, "with --increment: a hold ends below this network force ratio (default 1e-2)");
  app.add_option("--threads", threads, "worker threads (seeds and tests in parallel)");
  app.add_flag("--plane-strain", plane_strain, "report E and nu under plane strain (default: plane stress)");
  app.add_flag("--fit", fit, "automatic calibration of the micro-parameters (not available yet)");
  app.add_flag("--quiet,-q", quiet, "no progress output");
  app.add_option("--checkpoint-every", every, "checkpoint a running test every N loading cycles (DIR/checkpoint.hfdem*)");
  app.add_option("--restart", restart, "continue the suite saved in this checkpoint (same options)");
  app.add_option("--stop-after-cycles", stop_after,
                 "exit at once (status 3, as if killed) after loading cycle N of a test (restart tests)");
  CLI11_PARSE(app, argc, argv);

  try {
    specimen::material mat = params_file.empty() ? specimen::material_by_name(material)
                                                 : experiment::material_from(experiment::read_toml_subset(params_file));
    experiment::calibration_targets targets = experiment::targets_of(mat);
    if (!target_file.empty()) targets = experiment::targets_from(experiment::read_toml_subset(target_file));
    if (fit)
      throw invalid_parameter("hfdem: parameter '--fit' is not implemented in this version of calibrate "
                              "(issue 5 item 5); run the suite without it");
    experiment::calibration_params p;
    p.tension = p.ucs = p.biaxial = p.brazilian = false;
    std::stringstream ss(tests);
    for (std::string t; std::getline(ss, t, ',');) {
      if (t == "tension") p.tension = true;
      else if (t == "ucs") p.ucs = true;
      else if (t == "biaxial") p.biaxial = true;
      else if (t == "brazilian") p.brazilian = true;
      else throw invalid_parameter("hfdem: parameter '--tests' has the unknown test '" + t +
                                   "'; valid: tension, ucs, biaxial, brazilian");
    }
    if (seeds < 1) throw_invalid("--seeds", seeds, "[1, inf)");
    p.seeds.clear();
    for (unsigned s = 1; s <= seeds; ++s) p.seeds.push_back(s);
    p.size_factor = size_factor;
    p.r_min = rmin;
    if (rate > 0) p.loading.strain_rate = rate;
    p.loading.increment = increment;
    if (hold_ufr > 0) p.loading.hold_ufr = hold_ufr;
    p.threads = threads;
    if (plane_strain) p.fit.convention = analysis::plane_convention::plane_strain;
    std::filesystem::create_directories(out + "/curves");

    // checkpoints: every option that changes the results must match on restart (not --threads)
    experiment::calibration_checkpointing ck;
    if (!every.empty()) {
      const auto e = example_checkpoint::parse_every(every);
      if (e.seconds > 0)
        throw invalid_parameter("hfdem: parameter '--checkpoint-every' = '" + every +
                                "': calibrate checkpoints every N loading cycles (no simulated seconds)");
      ck.every = e.steps;
    }
    if (!every.empty() || !restart.empty() || stop_after > 0) {
      ck.path = restart.empty() ? out + "/checkpoint.hfdem" : restart;
      ck.resume = !restart.empty();
      auto num = [](double x) {
        char b[32];
        std::snprintf(b, sizeof b, "%.17g", x);
        return std::string(b);
      };
      ck.options = "calibrate material=" + material + " params=" +
                   (params_file.empty() ? std::string("-") : io::read_file(params_file)) + " tests=" + tests +
                   " seeds=" + std::to_string(seeds) + " size_factor=" + num(size_factor) + " rmin=" + num(rmin) +
                   " rate=" + num(rate) + " increment=" + num(increment) + " hold_ufr=" + num(hold_ufr);
      if (stop_after > 0)
        ck.after_sample = [&](const std::string& what, std::uint64_t cycles) {
          if (cycles < stop_after) return;
          std::fprintf(stderr, "calibrate: stopped in %s after loading cycle %llu (--stop-after-cycles); continue with "
                       "--restart %s\n", what.c_str(), (unsigned long long)cycles, ck.path.c_str());
          std::fflush(nullptr);
          std::_Exit(3);
        };
    }

    const auto res = experiment::run_calibration(mat, p, [&](std::size_t done, std::size_t total, const std::string& w) {
      if (!quiet) std::fprintf(stderr, "calibrate %s: [%zu/%zu] %s\n", std::string(mat.name).c_str(), done, total, w.c_str());
    }, ck);

    // CSV curves.
    std::vector<std::string> ucs_csv, tension_csv, brazilian_csv, biaxial_csv, ucs_lab, biax_lab;
    for (const auto& r : res.seeds) {
      const std::string sfx = "_seed" + std::to_string(r.seed) + ".csv";
      if (r.ucs) {
        ucs_csv.push_back(out + "/curves/ucs" + sfx);
        ucs_lab.push_back("seed " + std::to_string(r.seed));
        write_curve(ucs_csv.back(), r.ucs->history);
      }
      if (r.tension) write_curve((tension_csv.emplace_back(out + "/curves/tension" + sfx)), r.tension->history);
      if (r.brazilian) write_curve((brazilian_csv.emplace_back(out + "/curves/brazilian" + sfx)), r.brazilian->history);
      for (const auto& b : r.biaxial) {
        const std::string f = out + "/curves/biaxial_" + std::to_string(int(b.confinement / 1e6 + 0.5)) + "MPa" + sfx;
        write_curve(f, b.history);
        if (r.seed == res.seeds.front().seed) {
          biaxial_csv.push_back(f);
          biax_lab.push_back("σ3 = " + std::to_string(int(b.confinement / 1e6 + 0.5)) + " MPa");
        }
      }
    }

    // Mohr circles of the mean peaks.
    io::json_value mohr = io::json_value::object();
    io::json_value mt = io::json_value::array();
    auto mean_peak = [&](auto get) {
      std::vector<double> xs;
      for (const auto& r : res.seeds) xs.push_back(get(r));
      return experiment::stat_of(xs).mean;
    };
    if (p.ucs) {
      io::json_value t = io::json_value::object();
      t["sigma3_MPa"] = 0.0;
      t["sigma1_MPa"] = mean_peak([](const experiment::seed_run& r) { return r.ucs_stress; }) / 1e6;
      mt.push_back(t);
    }
    for (std::size_t c = 0; p.biaxial && c < p.confinements.size(); ++c) {
      io::json_value t = io::json_value::object();
      t["sigma3_MPa"] = p.confinements[c] / 1e6;
      t["sigma1_MPa"] = mean_peak([&](const experiment::seed_run& r) { return r.biaxial[c].peak_stress; }) / 1e6;
      mt.push_back(t);
    }
    mohr["tests"] = mt;
    if (std::isfinite(res.cohesion.mean)) {
      mohr["cohesion_MPa"] = res.cohesion.mean / 1e6;
      mohr["friction_angle_deg"] = res.friction_angle.mean;
    }
    io::write_json_atomic(out + "/mohr.json", mohr);

    // summary.json
    io::json_value j = io::json_value::object();
    j["material"] = std::string(mat.name);
    j["E_GPa"] = stat_json(res.young, 1e9, "GPa");
    j["nu"] = stat_json(res.poisson, 1, "-");
    j["UCS_MPa"] = stat_json(res.ucs, 1e6, "MPa");
    j["tensile_MPa"] = stat_json(res.tensile, 1e6, "MPa");
    j["brazilian_MPa"] = stat_json(res.brazilian, 1e6, "MPa");
    j["cohesion_MPa"] = stat_json(res.cohesion, 1e6, "MPa");
    j["friction_deg"] = stat_json(res.friction_angle, 1, "deg");
    j["E_2d_GPa"] = stat_json(res.young_2d, 1e9, "GPa");
    j["nu_2d"] = stat_json(res.poisson_2d, 1, "-");
    j["plane_convention"] = std::string(plane_strain ? "plane_strain" : "plane_stress");
    io::json_value tg = io::json_value::object();
    tg["E_GPa"] = target_json(mat.targets.young_modulus, 1e9);
    tg["nu"] = target_json(mat.targets.poisson_ratio, 1);
    tg["UCS_MPa"] = target_json(mat.targets.ucs, 1e6);
    tg["tensile_MPa"] = target_json(mat.targets.tensile_strength, 1e6);
    tg["cohesion_MPa"] = target_json(mat.targets.cohesion, 1e6);
    tg["friction_deg"] = target_json(mat.targets.friction_angle, 1);
    j["targets"] = tg;
    io::json_value seeds_j = io::json_value::array();
    for (const auto& r : res.seeds) {
      io::json_value s = io::json_value::object();
      s["seed"] = double(r.seed);
      s["particles"] = double(r.genesis.particles);
      s["bonds"] = double(r.genesis.bonds);
      s["porosity"] = r.genesis.porosity;
      s["E_GPa"] = r.young / 1e9;
      s["nu"] = r.poisson;
      s["UCS_MPa"] = r.ucs_stress / 1e6;
      s["tensile_MPa"] = r.tensile / 1e6;
      s["brazilian_MPa"] = r.brazilian_strength / 1e6;
      s["cohesion_MPa"] = r.cohesion / 1e6;
      s["friction_deg"] = r.friction_angle;
      io::json_value bp = io::json_value::array();
      for (const auto& b : r.biaxial) bp.push_back(b.peak_stress / 1e6);
      s["biaxial_peak_MPa"] = bp;
      s["wall_time_s"] = r.wall_time;
      seeds_j.push_back(s);
    }
    j["seeds"] = seeds_j;
    io::json_value set = io::json_value::object();
    set["strain_rate_per_cycle"] = p.loading.strain_rate;
    set["elastic_speedup"] = p.loading.elastic_speedup;
    set["increment"] = p.loading.increment;
    set["hold_ufr"] = p.loading.hold_ufr;
    set["size_factor"] = p.size_factor;
    set["threads"] = double(p.threads);
    set["fit_window"] = io::json_value::array({p.fit.lower_fraction, p.fit.upper_fraction});
    j["settings"] = set;
    j["wall_time_s"] = res.wall_time;
    io::write_json_atomic(out + "/summary.json", j);

    // Pictures.
    io::picture_options po{.quiet = quiet};
    auto plot = [&](const std::vector<std::string>& csvs, const std::vector<std::string>& labels, const std::string& png,
                    const std::string& ylabel_col) {
      if (csvs.empty()) return;
      std::vector<std::string> args = {"stress-strain"};
      args.insert(args.end(), csvs.begin(), csvs.end());
      if (!labels.empty()) {
        args.push_back("--labels");
        args.insert(args.end(), labels.begin(), labels.end());
      }
      args.insert(args.end(), {"--y", ylabel_col, "--out", out + "/" + png});
      io::make_picture(args, po);
    };
    plot(ucs_csv, ucs_lab, "ucs.png", "axial_stress_MPa");
    plot(biaxial_csv, biax_lab, "biaxial.png", "axial_stress_MPa");
    plot(tension_csv, ucs_lab, "tension.png", "axial_stress_MPa");
    plot(brazilian_csv, ucs_lab, "brazilian.png", "axial_stress_MPa");
    if (p.ucs || p.biaxial) io::make_picture({"mohr", out + "/mohr.json", "--out", out + "/mohr.png"}, po);

    std::printf("%s: E %.2f ± %.2f GPa, nu %.3f ± %.3f, UCS %.1f ± %.1f MPa, tension %.2f ± %.2f MPa, "
                "Brazilian %.2f ± %.2f MPa, c %.1f ± %.1f MPa, phi %.1f ± %.1f deg; %.0f s\n",
                std::string(mat.name).c_str(), res.young.mean / 1e9, res.young.sd / 1e9, res.poisson.mean,
                res.poisson.sd, res.ucs.mean / 1e6, res.ucs.sd / 1e6, res.tensile.mean / 1e6, res.tensile.sd / 1e6,
                res.brazilian.mean / 1e6, res.brazilian.sd / 1e6, res.cohesion.mean / 1e6, res.cohesion.sd / 1e6,
                res.friction_angle.mean, res.friction_angle.sd, res.wall_time);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "calibrate: %s\n", e.what());
    return 1;
  }
  return 0;
}
