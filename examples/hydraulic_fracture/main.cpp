// SPDX-License-Identifier: MIT
// hydraulic_fracture (SPEC.md §4, R3; issue 6 item 5): one SPEC sample, from genesis to the
// fracture reaching the boundary (hfdem_scenarios/hydraulic_fracture.hpp), and its measurements
// (analysis/pressure_events.hpp, analysis/fracture_metrics.hpp, analysis/breakdown_criteria.hpp).
//
//   build/examples/hydraulic_fracture --sample mortar --out DIR [--resolution coarse|spec]
//       [--scenario FILE.toml] (specimen, stresses, notch and natural fractures, common/scenario_file.hpp;
//       with natural fractures summary.json gets `wings` and `classifier`, nf_output.hpp)
//       [--classifier-<key> V] (the interaction classifier's thresholds, common/classifier_options.hpp)
//       [--aperture DIR/aperture.toml] [--fluid-bulk-modulus Pa] [--mech-steps N] [--seed N]
//       [--tensile-strength Pa] [--quiet] [--checkpoint-every N|Ts] [--restart DIR/checkpoint.hfdem]
//       [--stop-after-steps N] [--post-reach-fraction f] [--max-post-reach-fraction f]
//       [--plateau-fraction f] [--plateau-drift f] (these four, --seed, --resolution, --relaxation,
//       --volume-cap, --no-cavitation-void, --drained-split, --pressure-force exact|thesis,
//       --notch-length mm, --model default|study: common/hf_options.hpp)
//       [--no-specimen-tension] [--specimen-tensile-strength Pa] (the direct-tension twin for
//       the *_specimen criteria keys, hfdem_scenarios/hf_tension_twin.hpp)
//
// The run ends once the wellbore pressure has stabilised after the fracture reached a side
// (docs/hydraulic_fracture.md, "Stop rule"); summary.json's stop_reason says why it ended, and the
// stabilised pressure is read with the stop rule's own settings (pressure_event_settings()).
//
// --checkpoint-every writes DIR/checkpoint.hfdem (the previous one kept as .prev) every N flow
// steps or each time the flow clock passes a multiple of T seconds: the whole run
// (hydraulic_fracture::save_checkpoint: discs, contacts with their histories, bonds, joints,
// walls and servos, pore network and flow state, crack log, the experiment's own state) and
// the output cursors (bytes of pressure_time.csv, VTK snapshot count, the captured
// initiation/breakdown frames, the running peak). --restart FILE (same options otherwise)
// continues without rebuilding the specimen, and every output file and summary.json (but the
// wall_time_* fields) equal those of an uninterrupted run. --stop-after-steps N ends the run
// after flow step N as if it had been killed there (no summary; exit status 5): the
// deterministic interruption of tests/restart.
//
// Exit status, the validation before the first step, the lock of DIR and --overwrite:
// docs/failure.md (common/exit_codes.hpp, common/hf_options.hpp, common/output_folder.hpp).
//
// Writes DIR/summary.json, DIR/pressure_time.csv (+ pressure.csv for the picture insets),
// DIR/pressure_time.png (initiation, breakdown and the pressure rebounds marked),
// DIR/frames/{initiation,breakdown,end}/ (particles.csv, cracks.csv, domains.csv, pressure.csv,
// specimen.png in the study's style: the injection's matrix cracks red with their counts by mode
// in the legend, broken natural-fracture fillings (cracks.csv on_joint = 1) green, natural fractures dashed, pressure circles, pressure-time inset) and the VTK series
// DIR/vtk/*.pvd; with natural fractures also DIR/fractures.csv, DIR/fracture_pressure.csv and
// DIR/network.png (nf_output.hpp) and DIR/classifier_input.json (common/classifier_input_file.hpp).
#include <CLI/CLI.hpp>

#include <hfdem/analysis/breakdown_criteria.hpp>
#include <hfdem/analysis/fracture_metrics.hpp>
#include <hfdem/analysis/fracture_pressurisation.hpp>
#include <hfdem/analysis/pressure_events.hpp>
#include <hfdem_scenarios/hf_tension_twin.hpp>
#include <hfdem_scenarios/hydraulic_fracture.hpp>
#include <hfdem_scenarios/parameter_file.hpp>
#include <hfdem/io/csv.hpp>
#include <hfdem/io/pictures.hpp>
#include <hfdem/io/simulation_output.hpp>

#include "checkpointing.hpp"
#include "classifier_input_file.hpp"
#include "classifier_options.hpp"
#include "cli_checks.hpp"
#include "exit_codes.hpp"
#include "hf_guard_margins.hpp"
#include "hf_options.hpp"
#include "hf_scenario.hpp"
#include "nf_output.hpp"
#include "output_folder.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "json_output.hpp"
#include "fitted_params.hpp"
#include "parameter_toml.hpp"

using example_json::json;
using example_json::write_json_atomic;

using namespace hfdem;
namespace ex = hfdem::experiment;
namespace lab = hfdem::lab;
namespace an = hfdem::analysis;
namespace fs = std::filesystem;
namespace ck = example_checkpoint;

namespace {

constexpr double rad2deg = 180.0 / 3.14159265358979323846;
/// Hysteresis of the wellbore-pressure rebounds (analysis::pressure_rebounds) as a fraction of
/// the breakdown pressure: rises of 5 % (about 1.5 MPa at 30 MPa) count, step noise does not.
constexpr double rebound_hysteresis = 0.05;

/// A picture set kept in memory (particles, cracks so far, domain pressures, pressure so far).
struct frame {
  double time = 0, pressure = 0;
  std::vector<double> x, y, r;
  std::size_t cracks = 0;
  std::vector<double> dx, dy, dp;
  bool set = false;
};

frame capture(const ex::hydraulic_fracture& hf) {
  frame f;
  const auto& s = hf.sim();
  for (std::size_t i = 0; i < s.particles.size(); ++i) {
    f.x.push_back(s.particles.position[i].x());
    f.y.push_back(s.particles.position[i].y());
    f.r.push_back(s.particles.radius[i]);
  }
  f.cracks = s.cracks.events.size();
  const auto& net = hf.flow().network();
  const auto xs = std::span<const vec<dim2, double>>(s.particles.position);
  for (std::size_t d = 0; d < net.num_domains(); ++d) {
    const auto c = net.centroid(d, xs);
    f.dx.push_back(c.x());
    f.dy.push_back(c.y());
    f.dp.push_back(hf.flow().state().pressure[d]);
  }
  f.time = hf.flow().flow_time();
  f.set = true;
  return f;
}

void write_frame(const frame& f, const ex::hydraulic_fracture& hf, const fs::path& dir, const std::string& title,
                 double pmax_mpa, double tmax, bool quiet, const example_nf::nf_run& nf) {
  fs::create_directories(dir);
  {
    io::csv_writer w((dir / "particles.csv").string(), {"x_m", "y_m", "radius_m"});
    for (std::size_t i = 0; i < f.x.size(); ++i) w.row(f.x[i], f.y[i], f.r[i]);
  }
  {
    // on_joint 1: a smooth joint's filling bond (natural fracture or notch), not the matrix
    io::csv_writer w((dir / "cracks.csv").string(),
                     {"time_s", "x_m", "y_m", "mode", "x1_m", "y1_m", "x2_m", "y2_m", "on_joint"});
    const auto& ev = hf.sim().cracks.events;
    for (std::size_t k = 0; k < f.cracks && k < ev.size(); ++k) {
      const auto& e = ev[k];
      const double nx = e.normal[0], ny = e.normal[1], h = 0.5 * e.size, x = e.position[0], y = e.position[1];
      w.row(double(e.time), x, y, double(mode_of(e)), x - ny * h, y + nx * h, x + ny * h, y - nx * h,
            e.on_joint ? 1.0 : 0.0);
    }
  }
  {
    io::csv_writer w((dir / "domains.csv").string(), {"x_m", "y_m", "pressure_Pa"});
    for (std::size_t d = 0; d < f.dx.size(); ++d) w.row(f.dx[d], f.dy[d], f.dp[d]);
  }
  {
    io::csv_writer w((dir / "pressure.csv").string(), {"time_s", "wellbore_pressure_MPa"});
    w.row(0.0, 0.0);
    for (const auto& r : hf.records())
      if (r.time <= f.time * (1 + 1e-12)) w.row(r.time, r.pressure / 1e6);
  }
  {
    io::csv_writer w((dir / "joints.csv").string(), {"x1_m", "y1_m", "x2_m", "y2_m"});
    const auto& s = hf.sim();
    for (std::size_t c = 0; c < s.joints.size(); ++c) {
      if (nf.on() && s.joint_set_of[c] >= nf.first_set) continue;  // natural fractures: whole traces below
      const auto [i, j] = s.joints.pair[c];
      const auto k = s.pair_kinematics(i, j, 0);
      const auto& nj = s.joint_sets[s.joint_set_of[c]].joint_normal;
      const double tx = -nj[1], ty = nj[0], h = std::min(s.particles.radius[i], s.particles.radius[j]);
      w.row(k.point[0] - tx * h, k.point[1] - ty * h, k.point[0] + tx * h, k.point[1] + ty * h);
    }
    for (const auto& t : nf.traces) w.row(t.a.x(), t.a.y(), t.b.x(), t.b.y());
  }
  char pm[32], tm[32];
  std::snprintf(pm, sizeof pm, "%.4g", pmax_mpa);
  std::snprintf(tm, sizeof tm, "%.6g", tmax);
  io::make_picture({"specimen", "--particles", (dir / "particles.csv").string(), "--cracks",
                    (dir / "cracks.csv").string(), "--joints", (dir / "joints.csv").string(), "--domains",
                    (dir / "domains.csv").string(), "--pressure", (dir / "pressure.csv").string(), "--title", title,
                    "--pmax-MPa", pm, "--tmax-s", tm, "--out", (dir / "specimen.png").string()},
                   {.quiet = quiet});
}

/// A captured frame <-> checkpoint sections `name.*`.
void put_frame(io::archive_writer& w, const std::string& name, const frame& f) {
  w.put(name + ".values", std::vector<double>{f.set ? 1.0 : 0.0, f.time, f.pressure, double(f.cracks)});
  const std::vector<const std::vector<double>*> cols = {&f.x, &f.y, &f.r, &f.dx, &f.dy, &f.dp};
  for (std::size_t k = 0; k < cols.size(); ++k) w.put(name + ".col" + std::to_string(k), *cols[k]);
}
frame get_frame(const io::archive_reader& r, const std::string& name) {
  frame f;
  const auto v = r.get<double>(name + ".values");
  if (v.size() != 4) throw io::checkpoint_error("hfdem: checkpoint '" + r.path() + "' refused: bad '" + name + "'");
  f.set = v[0] != 0;
  f.time = v[1];
  f.pressure = v[2];
  f.cracks = std::size_t(v[3]);
  const std::vector<std::vector<double>*> cols = {&f.x, &f.y, &f.r, &f.dx, &f.dy, &f.dp};
  for (std::size_t k = 0; k < cols.size(); ++k) *cols[k] = r.get<double>(name + ".col" + std::to_string(k));
  return f;
}



}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"SPEC R3 hydraulic fracture of one sample (initiation, breakdown, fracture path)"};
  std::string sample = "mortar", out, aperture_file, params_file, every, restart, scenario_file;
  std::string fitted_dir = example_params::default_fitted_dir();
  std::vector<std::string> pair_flags;
  double kf = ex::spec_fluid_bulk_modulus, tensile = -1, rmin = 0, rate = ex::spec_injection_rate;
  double c_inj = 0;
  std::uint64_t mech = 20, vtk_every = 25, stop_after = 0;
  double pstep = hfdem::experiment::hf_params{}.scheme.pressure_step, ufr = 1e-2;
  bool quiet = false, dry = false, no_twin = false, overwrite = false, check_only = false;
  double specimen_t = -1;
  example_hf::hf_options shared;  // options shared with hf_isotropic (common/hf_options.hpp)
  app.add_option("--sample", sample, "sandstone1.1, sandstone1.2, sandstone2.5, sandstone2.7, mortar");
  app.add_option("--out", out, "output directory")->required();
  app.add_option("--scenario", scenario_file,
                 "scenario TOML (examples/scenarios; docs/natural_fractures.md): specimen, stresses, natural "
                 "fractures; a flag given overrides the scenario's value");
  app.add_option("--fracture-pair", pair_flags,
                 "b,l,alpha,filling,K_md: a SPEC R5 fracture pair [m, m, deg, name, md] (repeatable; replaces the "
                 "scenario's [[fracture_pair]] tables)");
  app.add_option("--rmin", rmin, "smallest radius [m] (overrides --resolution)");
  app.add_option("--aperture", aperture_file, "aperture.toml from calibrate_permeability (default: calibrate in place)");
  example_hf::add_micro_options(app, params_file, fitted_dir);
  app.add_option("--fluid-bulk-modulus", kf, "K_f [Pa] (SPEC: 1e9)");
  app.add_option("--injection-compliance", c_inj,
                 "injection-system compliance per metre of thickness [m^3/Pa/m], added to the wellbore's storage (default 0)");
  app.add_option("--rate", rate, "injection rate [m^3/s] (SPEC: 1.6667e-9 = 0.1 cc/min)");
  app.add_option("--tensile-strength", tensile, "T for the classical criteria [Pa] (default: the material's)");
  app.add_option("--mech-steps", mech, "minimum mechanical steps per flow step")->transform(example_cli::whole(1, 1000000));
  app.add_option("--ufr", ufr, "network force ratio that ends the mechanical sub-steps");
  app.add_option("--pressure-step", pstep, "target wellbore pressure change per flow step [Pa]");
  app.add_option("--vtk-every", vtk_every, "VTK snapshot every N flow steps (0: none)")->transform(example_cli::whole());
  app.add_flag("--no-specimen-tension", no_twin, "skip the direct-tension twin (no *_specimen criteria keys)");
  app.add_option("--specimen-tensile-strength", specimen_t,
                 "the specimen's own tensile strength [Pa] instead of running the direct-tension twin");
  app.add_flag("--dry-pores", dry, "dry domains are P = 0 sinks until filled (default: saturated at P = 0)");
  example_hf::add_hf_options(app, shared);
  app.add_flag("--quiet,-q", quiet, "no progress output");
  app.add_option("--checkpoint-every", every, "write DIR/checkpoint.hfdem every N flow steps, or every T flow seconds (Ts)");
  app.add_option("--restart", restart, "continue from this checkpoint (same options otherwise)");
  app.add_option("--stop-after-steps", stop_after, "stop after flow step N as if killed (exit status 5; for restart tests)")
      ->transform(example_cli::whole());
  app.add_flag("--overwrite", overwrite, "clear a non-empty --out of an earlier run first (docs/failure.md)");
  app.add_flag("--check", check_only,
               "check every option and the scenario as a run would, then exit (0: valid, 2: not); writes nothing "
               "(sweep validate runs this for every row)");
  example_classifier::classifier_flags classifier_flags;  // --classifier-* (common/classifier_options.hpp)
  classifier_flags.add(app);
  if (const int rc = example_exit::parse(app, argc, argv); rc != example_exit::go_on) return rc;
  try {
    const auto t0 = std::chrono::steady_clock::now();
    // the scenario (common/scenario_file.hpp): flags given on the command line win
    std::optional<hfdem::examples::scenario> scen;
    if (!scenario_file.empty()) {
      scen = hfdem::examples::read_scenario(scenario_file);
      const auto& so = scen->specimen;
      if (so.sample && !app.count("--sample")) sample = *so.sample;
      if (so.resolution && !app.count("--resolution")) shared.resolution = *so.resolution;
      if (so.seed && !app.count("--seed")) shared.seed = *so.seed;
    }
    if (!pair_flags.empty()) {  // read as [[fracture_pair]] tables: the scenario reader's checks and messages
      std::string text;
      for (const auto& f : pair_flags) {
        std::vector<std::string> v;
        for (std::size_t a = 0;;) {
          const std::size_t b = f.find(',', a);
          v.push_back(f.substr(a, b == std::string::npos ? std::string::npos : b - a));
          if (b == std::string::npos) break;
          a = b + 1;
        }
        if (v.size() != 5 || v[3].empty() || v[3].find_first_not_of("abcdefghijklmnopqrstuvwxyz_") != std::string::npos)
          throw hfdem::invalid_parameter("hfdem: parameter '--fracture-pair' = '" + f +
                                         "' is not b,l,alpha,filling,K_md (numbers and a filling name)");
        text += "[[fracture_pair]]\ndistance_m = " + v[0] + "\nlength_m = " + v[1] + "\nalpha_deg = " + v[2] +
                "\nfilling = \"" + v[3] + "\"\npermeability_md = " + v[4] + "\n";
      }
      const auto pairs = hfdem::examples::parse_scenario(text, "--fracture-pair").fracture_pairs;
      if (!scen) scen.emplace();
      scen->fracture_pairs = pairs;
    }
    // the classifier's thresholds: the scenario's [classifier] table, then the flags given
    const auto classifier = classifier_flags.apply_to(scen ? hfdem::examples::classifier_params(*scen) : an::interaction_params{});
    ex::hf_params p{.sample = example_cli::with_flag("--sample", [&]() -> const ex::hf_sample& { return ex::hf_sample_by_name(sample); })};
    if (scen) hfdem::examples::apply_scenario_specimen(*scen, p);
    example_hf::apply_hf_options(shared, p);
    if (app.count("--rmin")) p.r_min = rmin;
    p.fluid_bulk_modulus = kf;
    p.injection_compliance = c_inj;
    p.injection_rate = rate;
    p.scheme.mech_steps = mech;
    p.scheme.max_mech_steps = std::max<std::uint64_t>(p.scheme.max_mech_steps, 100 * mech);
    p.scheme.ufr_tolerance = ufr;
    p.scheme.pressure_step = pstep;
    p.scheme.dry_pores = dry;
    if (!aperture_file.empty()) p.aperture = example_params::read_aperture(aperture_file);
    // calibrate, then predict (common/fitted_params.hpp): the material's fitted file by default
    const example_params::micro_choice micro_src =
        example_params::choose_micro(p.sample.material, params_file, fitted_dir, shared.study());
    p.micro = micro_src.micro;
    example_hf::apply_model_preset(shared, p);  // --model study refuses contradicting settings
    // natural fractures of the scenario (hfdem_scenarios/hf_natural_fractures.hpp): fillings by name,
    // geometry checked here, before anything is built or written
    const ex::hf_fracture_plan plan = scen ? hfdem::examples::fracture_plan(*scen) : ex::hf_fracture_plan{};
    if (!plan.empty()) {
      const auto& mat = p.micro ? *p.micro : specimen::material_by_name(p.sample.material);
      try {
        (void)ex::hf_fracture_traces(plan, {0, 0, 0.5 * p.sample.wellbore_diameter, p.sample.side, p.resolved_r_min(), 0, p.sample.height});
      } catch (const hfdem::invalid_parameter& e) {  // fractures[k]: the scenario's fractures, then the pairs' (+b, -b)
        throw hfdem::invalid_parameter(std::string(e.what()) + " (scenario file '" + scenario_file + "')");
      }
      p.install_joints = ex::joint_installer(plan, mat);
    }
    const ck::every ck_every = every.empty() ? ck::every{} : ck::parse_every(every);
    // every value checked, naming its flag, before anything is built or written
    if (app.count("--tensile-strength")) require_closed("--tensile-strength", tensile, 0.0, 1e9);
    example_hf::validate_hf_params(p, app.count("--rmin") > 0, app.count("--tensile-strength") ? tensile : std::nan(""));
    ex::hydraulic_fracture hf(p);
    if (specimen_t >= 0) require_closed("--specimen-tensile-strength", specimen_t, 0.0, 1e9);
    if (check_only) {  // everything above is what a run checks before it writes anything
      if (!quiet) std::printf("hydraulic_fracture --check: options and scenario valid\n");
      return 0;
    }
    // output cursors (checkpoint sections run.*); options that change the outputs must match
    const std::string run_options =
        "vtk_every=" + std::to_string(vtk_every) + (scen ? "; scenario:\n" + hfdem::examples::scenario_toml(*scen) : "");
    // the folder's run key: a restart continues only a folder of a run with these options
    const std::string run_key = example_output::output_folder::run_key(hf.params_text() + " " + run_options);
    const example_output::output_folder folder(
        out, "hydraulic_fracture", {.overwrite = overwrite, .restart = !restart.empty(), .run_key = run_key});
    // the specimen's own tensile strength (hf_tension_twin.hpp): the direct-tension twin on the
    // same micro-parameters, resolution and seed, before the injection (deterministic: a
    // restarted run computes the same value)
    std::optional<ex::hf_tension_twin> twin;
    if (specimen_t >= 0) {
      twin.emplace();
      twin->tensile_strength = specimen_t;
    } else if (!no_twin) {
      if (!quiet) std::fprintf(stderr, "%s: direct-tension twin (specimen's own tensile strength) ...\n", sample.c_str());
      twin = ex::run_hf_tension_twin(p);
      if (!quiet)
        std::fprintf(stderr, "%s: specimen tensile strength %.3f MPa (%.1f s)\n", sample.c_str(),
                     twin->tensile_strength / 1e6, twin->wall_time);
    }
    const std::string ckpt_path = out + "/checkpoint.hfdem";
    std::uint64_t csv_at = 0, vtk_count = 0;
    frame f_init, f_peak;
    double pmax = 0;
    example_nf::nf_run nf;
    if (restart.empty()) {
      hf.build();
      nf = example_nf::nf_of(hf, plan, p.sample.side, p.resolved_r_min(), p.sample.height);
      if (nf.on()) nf.baseline = ex::joint_slip_baseline(hf.sim(), nf.first_set);  // slip from the injection start
    } else {
      hf.restore(restart, [&](const io::archive_reader& r) {
        ck::check_run(r, "hydraulic_fracture", run_options);
        csv_at = r.get_scalar<std::uint64_t>("run.csv_bytes");
        vtk_count = r.get_scalar<std::uint64_t>("run.vtk_snapshots");
        pmax = r.get_scalar<double>("run.pmax");
        f_init = get_frame(r, "run.frame_initiation");
        f_peak = get_frame(r, "run.frame_breakdown");
        if (r.has("run.nf_slip_baseline")) nf.baseline = ex::unflatten_slip_baseline(r.get<double>("run.nf_slip_baseline"));
        if (r.has("run.nf_pressure_history"))
          nf.history = an::fracture_pressure_history::unflatten(r.get<double>("run.nf_pressure_history"));
      });
      const auto kept = nf.baseline;
      const auto kept_history = nf.history;
      nf = example_nf::nf_of(hf, plan, p.sample.side, p.resolved_r_min(), p.sample.height);
      nf.baseline = kept;
      if (!kept_history.time.empty()) nf.history = kept_history;
      folder.require_run_key(run_key);  // after the checkpoint's own checks (damage, options)
      if (!quiet)
        std::fprintf(stderr, "%s: restarted from %s at flow step %llu, t = %.9g s\n", sample.c_str(), restart.c_str(),
                     (unsigned long long)hf.flow_steps(), hf.flow().flow_time());
    }
    const double t_build = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (!quiet && restart.empty())
      std::fprintf(stderr, "%s: %zu discs, %zu domains, wellbore V = %.4g m^3 (%zu discs on its wall, %zu carved), "
                   "w0 = %.4g m, F0 = %.4g N, built in %.1f s\n", sample.c_str(),
                   hf.sim().particles.size(), hf.flow().network().num_domains(),
                   hf.flow().network().volume(hf.flow().wellbore()),
                   hf.flow().network().domain_cycle(hf.flow().wellbore()).size(),
                   hf.wellbore_report().removed_inside + hf.wellbore_report().removed_loose,
                   hf.aperture_law().base.matrix.residual_aperture, hf.aperture_law().base.matrix.half_closure_force, t_build);

    // ---- injection with the per-step record, frames and VTK series
    const bool resumed = !restart.empty();
    fs::create_directories(fs::path(out) / "vtk");
    io::vtk_series vtk = resumed ? io::vtk_series(fs::path(out) / "vtk", {.snapshots = vtk_count, .time_s = hf.flow().flow_time()})
                                 : io::vtk_series(fs::path(out) / "vtk");
    // the natural-fracture joints' state with every snapshot (vtk/natural_fractures.pvd)
    std::optional<io::pvd_writer> nf_pvd;
    if (nf.on() && vtk_every > 0) {
      const std::string path = (fs::path(out) / "vtk" / "natural_fractures.pvd").string();
      if (resumed)
        nf_pvd.emplace(path, io::pvd_options{.resume = true, .keep_until_s = hf.flow().flow_time()});
      else
        nf_pvd.emplace(path);
    }
    // one VTK snapshot: the simulation's series and, with natural fractures, the joints' state
    // under the same number (natural_fractures_NNNNNN.vtp beside particles_NNNNNN.vtp)
    auto snapshot = [&](const ex::hydraulic_fracture& h, double time) {
      vtk.write(h.sim(), time);
      if (!nf_pvd) return;
      char name[48];
      std::snprintf(name, sizeof name, "natural_fractures_%06zu.vtp", vtk.snapshots() - 1);
      const std::string file = (fs::path(out) / "vtk" / name).string();
      example_nf::write_joints_vtp(h, example_nf::joint_states(h, nf), file, time);
      nf_pvd->add(time, file);
    };
    const auto csv = ck::series_csv(out + "/pressure_time.csv",
                       {"time_s", "wellbore_pressure_MPa", "dt_s", "cracks", "cracks_tensile", "cracks_shear",
                        "wellbore_cracks", "mech_steps", "force_ratio", "sigma_x_MPa", "sigma_y_MPa", "injected_m3",
                        "wellbore_storage_m3", "wellbore_outflow_m3", "boundary_outflow_m3", "tip0_m", "tip1_m",
                        "front0_m", "front1_m", "max_dV_over_V", "wellbore_void_m3", "cracks_shear_tensile_side"},
                       resumed, csv_at);
    std::size_t n = hf.records().size();
    if (!resumed) snapshot(hf, 0.0);
    ck::checkpoint_schedule schedule(ck_every);
    schedule.resume(hf.flow().flow_time());
    auto pause = [&](const ex::hydraulic_fracture&) {
      if (ck_every.on() && schedule.due(hf.flow_steps(), hf.flow().flow_time()))
        hf.save_checkpoint(ckpt_path, [&](io::archive_writer& w) {
          ck::put_run(w, "hydraulic_fracture", run_options);
          w.put_scalar("run.csv_bytes", ck::csv_bytes(*csv));
          w.put_scalar("run.vtk_snapshots", std::uint64_t(vtk.snapshots()));
          w.put_scalar("run.pmax", pmax);
          put_frame(w, "run.frame_initiation", f_init);
          put_frame(w, "run.frame_breakdown", f_peak);
          if (nf.on()) w.put("run.nf_slip_baseline", ex::flatten(nf.baseline));
          if (nf.on()) w.put("run.nf_pressure_history", nf.history.flatten());
        });
      return stop_after > 0 && hf.flow_steps() >= stop_after;
    };
    const bool ended = hf.inject([&](const ex::hydraulic_fracture& h, const ex::hf_record& r) {
      csv->row(std::vector<double>{r.time, r.pressure / 1e6, r.dt, double(r.cracks), double(r.tensile),
                                  double(r.shear), double(r.wellbore_cracks), double(r.mech_steps), r.ufr,
                                  r.sigma_x / 1e6, r.sigma_y / 1e6, r.injected, r.wellbore_storage,
                                  r.wellbore_outflow, r.boundary_outflow, r.tip[0], r.tip[1], r.front[0], r.front[1],
                                  r.max_volume_change, r.wellbore_void, double(r.shear_tensile_side)});
      if (!f_init.set && r.wellbore_cracks > 0) f_init = capture(h);
      if (nf.on()) nf.history.add(r.time, example_nf::fracture_pipe_pressures(h, nf));  // per-fracture outputs
      if (r.pressure > pmax) {
        pmax = r.pressure;
        f_peak = capture(h);
      }
      ++n;
      if (vtk_every > 0 && n % vtk_every == 0) snapshot(h, r.time);
      if (!quiet && n % 50 == 0)
        std::fprintf(stderr, "  step %zu  t = %.4g s  P = %.4g MPa  cracks %zu  mech %llu  ufr %.2g\n", n, r.time,
                     r.pressure / 1e6, r.cracks, (unsigned long long)r.mech_steps, r.ufr);
    }, pause);
    if (!ended) {
      csv->close();
      std::fprintf(stderr, "%s: stopped after flow step %llu (--stop-after-steps); continue with --restart %s\n",
                   sample.c_str(), (unsigned long long)hf.flow_steps(), ckpt_path.c_str());
      return example_exit::stopped;
    }
    snapshot(hf, hf.flow().flow_time());
    csv->close();
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const double t_inject = wall - t_build;

    // ---- measurements (from the recorded series only)
    const auto& rec = hf.records();
    const auto [t, P] = hf.pressure_series();
    // Initiation and breakdown from the record up to the fracture reaching a side: after that an
    // unconfined specimen can split and one pore's volume jump in a step, a spike that is not a
    // breakdown (sandstone2.5, docs/validation.md). The stabilised pressure from the last
    // plateau_fraction of the record after that time. These are the settings of the library's
    // stop rule on the same series (docs/hydraulic_fracture.md, "Stop rule"), so a run that stopped on
    // the plateau rule reports its plateau here.
    const an::pressure_event_params ev_settings = hf.pressure_event_settings();
    const auto ev = an::find_pressure_events(t, P, ev_settings);
    double t_first = std::nan(""), p_first = std::nan("");
    for (const auto& e : hf.sim().cracks.events)
      if (hf.on_wellbore(e.particle_a, e.particle_b)) {
        t_first = double(e.time);
        p_first = an::pressure_at_time(t, P, t_first);
        break;
      }
    const auto pts = hf.crack_points();
    const auto geo = an::fracture_wings(pts, hf.centre());
    std::vector<double> ct;
    for (const auto& e : hf.sim().cracks.events) ct.push_back(double(e.time));
    const auto length = an::fracture_length_history(pts, ct, hf.centre(), geo.axis, hf.wellbore_radius(), t);
    // fluid lag: at the last record before the fracture reached the boundary (or the end)
    const ex::hf_record* lag_rec = &rec.back();
    for (const auto& r : rec)
      if (hf.reached_time() < 0 || r.time <= hf.reached_time()) lag_rec = &r;
    std::array<double, 2> lag{};
    for (std::size_t k = 0; k < 2; ++k) lag[k] = lag_rec->tip[k] > 0 ? lag_rec->tip[k] - lag_rec->front[k] : 0.0;
    // classical criteria (MODEL.md §10.2): T from the material (or given), eta with alpha = 1
    const auto& mat = hf.material();
    std::string t_source = "material target (SPEC §2)";
    double T = mat.targets.tensile_strength.value;
    if (tensile >= 0) {
      T = tensile;
      t_source = "--tensile-strength";
    } else if (!std::isfinite(T)) {
      T = mat.targets.ucs.value / 12.0;
      t_source = "assumed UCS/12 (SPEC §2 gives no tensile strength)";
    }
    const an::breakdown_params bp{.sigma_H = p.sample.sigma_H, .sigma_h = p.sample.sigma_h, .tensile_strength = T};
    const double eta = an::poroelastic_eta(1.0, mat.targets.poisson_ratio.value);
    const double hw = an::hubbert_willis(bp), hfair = an::haimson_fairhurst(bp, eta);

    json j = json::object();
    j["sample"] = sample;
    j["material"] = std::string(mat.name);
    j["resolution"] = rmin > 0 ? std::string("custom") : shared.resolution;
    j["r_min_m"] = p.r_min;
    j["seed"] = double(p.seed);
    j["initiation_pressure_MPa"] = ev.initiation_pressure / 1e6;
    j["initiation_time_s"] = ev.initiation_time;
    j["initiation_before_breakdown"] = ev.initiation_before_breakdown;
    j["first_wellbore_break_pressure_MPa"] = p_first / 1e6;
    j["first_wellbore_break_time_s"] = t_first;
    j["breakdown_pressure_MPa"] = ev.breakdown_pressure / 1e6;
    j["breakdown_time_s"] = ev.breakdown_time;
    j["stabilised_pressure_MPa"] = ev.stabilised ? json(ev.stabilised_pressure / 1e6) : json();
    j["stabilised_window_start_s"] = std::isfinite(ev.plateau_window_start) ? json(ev.plateau_window_start) : json();
    j["stabilised_drift_MPa"] = std::isfinite(ev.plateau_drift) ? json(ev.plateau_drift / 1e6) : json();
    j["stabilised_allowed_drift_MPa"] = p.plateau_drift_tolerance * (ev.breakdown_pressure - P[0]) / 1e6;
    // why the run ended (docs/hydraulic_fracture.md, "Stop rule"), as the experiment's stop rule decided
    const double t_end = t.back(), t_r = hf.reached_time();
    j["stop_reason"] = hf.stop_reason();
    j["post_reach_time_s"] = t_r >= 0 ? json(t_end - t_r) : json();
    j["post_reach_fraction"] = p.post_reach_fraction;
    j["max_post_reach_fraction"] = p.max_post_reach_fraction;
    j["plateau_fraction"] = p.plateau_fraction;
    j["plateau_drift_tolerance"] = p.plateau_drift_tolerance;
    j["initial_slope_MPa_per_s"] = ev.initial_slope / 1e6;
    {  // wellbore pressure rebounds after the breakdown (analysis/fracture_pressurisation.hpp, step 4)
      const double h = rebound_hysteresis * ev.breakdown_pressure;
      json rb = json::array();
      if (h > 0 && std::isfinite(ev.breakdown_time))
        for (const auto& x : an::pressure_rebounds(t, P, ev.breakdown_time, h))
          rb.push_back({{"start_s", x.start_time}, {"start_MPa", x.start_pressure / 1e6}, {"peak_s", x.peak_time},
                        {"peak_MPa", x.peak_pressure / 1e6}, {"rise_MPa", x.rise() / 1e6}});
      j["pressure_rebounds"] = rb;
      j["pressure_rebound_hysteresis_MPa"] = h / 1e6;
    }
    // cracks by reported mode (crack_log.hpp crack_mode, MODEL.md §3.5): tensile, shear under
    // compression, shear on the tensile side of the envelope
    const auto modes = hf.sim().cracks.count_modes();
    j["cracks_tensile"] = double(modes.tensile);
    j["cracks_shear"] = double(modes.shear);
    j["cracks_shear_tensile_side"] = double(modes.shear_tensile_side);
    json az = json::object();
    az["overall"] = an::angle_to_reference(geo.axis) * rad2deg;
    az["wing0"] = geo.wing[0].cracks ? json(an::angle_to_reference(geo.wing[0].azimuth) * rad2deg) : json();
    az["wing1"] = geo.wing[1].cracks ? json(an::angle_to_reference(geo.wing[1].azimuth) * rad2deg) : json();
    az["wing0_direction"] = geo.wing[0].cracks ? json(geo.wing[0].azimuth * rad2deg) : json();
    az["wing1_direction"] = geo.wing[1].cracks ? json(geo.wing[1].azimuth * rad2deg) : json();
    az["wing0_cracks"] = double(geo.wing[0].cracks);
    az["wing1_cracks"] = double(geo.wing[1].cracks);
    j["fracture_azimuth_deg"] = az;
    j["fluid_lag_mm"] = 0.5 * (lag[0] + lag[1]) * 1e3;
    j["fluid_lag_wing_mm"] = json::array({lag[0] * 1e3, lag[1] * 1e3});
    j["fluid_lag_time_s"] = lag_rec->time;
    j["fracture_length_final_mm"] = length.empty() ? 0.0 : length.back() * 1e3;
    j["reached_boundary"] = hf.reached_time() >= 0;
    j["reached_boundary_time_s"] = hf.reached_time();
    j["hubbert_willis_MPa"] = hw / 1e6;
    j["haimson_fairhurst_MPa"] = hfair / 1e6;
    {  // the DEM breakdown against both bounds, with T of SPEC and with the specimen's own T
      const double pb = ev.breakdown_pressure;
      const auto c = ex::classical_criteria(p.sample.sigma_H, p.sample.sigma_h, T, eta, pb);
      j["breakdown_over_hubbert_willis"] = c.over_hubbert_willis;
      j["breakdown_over_haimson_fairhurst"] = c.over_haimson_fairhurst;
      j["breakdown_between_bounds"] = c.between_bounds;
      if (twin) {
        const auto s = ex::classical_criteria(p.sample.sigma_H, p.sample.sigma_h, twin->tensile_strength, eta, pb);
        j["specimen_tensile_strength_MPa"] = twin->tensile_strength / 1e6;
        j["specimen_tensile_strength_source"] =
            specimen_t >= 0 ? std::string("--specimen-tensile-strength")
                            : std::string("direct-tension twin (same micro-parameters, r_min, seed)");
        j["hubbert_willis_specimen_MPa"] = s.hubbert_willis / 1e6;
        j["haimson_fairhurst_specimen_MPa"] = s.haimson_fairhurst / 1e6;
        j["breakdown_over_hubbert_willis_specimen"] = s.over_hubbert_willis;
        j["breakdown_over_haimson_fairhurst_specimen"] = s.over_haimson_fairhurst;
        j["breakdown_between_bounds_specimen"] = s.between_bounds;
        if (specimen_t < 0) j["wall_time_specimen_tension_s"] = twin->wall_time;
      }
    }
    j["tensile_strength_MPa"] = T / 1e6;
    j["tensile_strength_source"] = t_source;
    j["haimson_fairhurst_eta"] = eta;
    j["sigma_H_MPa"] = p.sample.sigma_H / 1e6;
    j["sigma_h_MPa"] = p.sample.sigma_h / 1e6;
    j["notch"] = std::string(ex::notch_name(p.sample.notch));
    j["notch_angle_deg"] = std::isfinite(hf.notch_angle_deg()) ? json(hf.notch_angle_deg()) : json();
    j["notch_length_mm"] = hf.notch_length() * 1e3;
    j["notch_contacts"] = double(hf.notch_report().contacts);
    j["particles"] = double(hf.sim().particles.size());
    j["wellbore_centre_m"] = json::array({hf.centre().x, hf.centre().y});
    j["domains"] = double(hf.flow().network().num_domains());
    j["pipes"] = double(hf.flow().network().num_pipes());
    j["residual_aperture_m"] = hf.aperture_law().base.matrix.residual_aperture;
    j["half_closure_force_N"] = hf.aperture_law().base.matrix.half_closure_force;
    j["tension_multiplier"] = hf.aperture_law().base.matrix.tension_multiplier;
    j["aperture_source"] = aperture_file.empty() ? std::string("calibrated in place") : aperture_file;
    example_params::put_micro_summary(j, micro_src);
    if (hf.calibration()) j["calibrated_permeability_md"] = hf.calibration()->permeability / lab::millidarcy;
    j["target_permeability_md"] = p.sample.permeability_md;
    j["fluid_bulk_modulus_Pa"] = p.fluid_bulk_modulus;
    j["injection_compliance_m3_per_Pa_m"] = p.injection_compliance;
    j["viscosity_Pa_s"] = p.viscosity;
    j["injection_rate_m3_per_s"] = p.injection_rate;
    j["injection_rate_per_thickness_m2_per_s"] = p.injection_rate / p.sample.open_length;
    j["wellbore_volume_m3"] = hf.flow().network().volume(hf.flow().wellbore());
    j["schedule"] = std::string("quasi-static: density scaling, >= mech_steps damped steps per implicit flow step until force ratio < ufr");
    j["mech_steps"] = double(p.scheme.mech_steps);
    j["model"] = shared.model;
    j["pressure_force_form"] = std::string(flow::pressure_force_form_name(p.scheme.pressure_force));
    j["force_relaxation"] = p.scheme.force_relaxation;
    j["cavitation_void"] = p.scheme.cavitation_void;
    j["volume_change_cap"] = p.scheme.volume_change_cap;
    j["dry_pores"] = p.scheme.dry_pores;
    j["wet_domains_end"] = double(p.scheme.dry_pores ? hf.wet_domains() : hf.pressurised_points().size());
    j["cycles_genesis"] = double(hf.specimen_report().genesis.cycles);
    j["cycles_confinement"] = double(hf.specimen_report().confinement.cycles);
    j["confinement_converged"] = hf.specimen_report().confinement.converged;
    j["ufr_tolerance"] = p.scheme.ufr_tolerance;
    j["divergence_margins"] = example_hf::divergence_margins_json(example_hf::hf_divergence_margins(hf), p.divergence);
    j["pressure_step_MPa"] = p.scheme.pressure_step / 1e6;
    j["flow_steps"] = double(rec.size());
    std::uint64_t msum = 0;
    for (const auto& r : rec) msum += r.mech_steps;
    j["mechanical_steps"] = double(msum);
    const auto& L = hf.flow().state().ledger;
    j["mass_balance_relative_error"] = std::abs(L.imbalance()) / L.scale();
    // injected + cavitation void = storage + outflow (docs/hydraulic_fracture.md, wellbore ledger)
    j["wellbore_balance_relative_error"] = std::abs(rec.back().injected + rec.back().wellbore_void -
                                                    rec.back().wellbore_storage - rec.back().wellbore_outflow) /
                                           rec.back().injected;
    j["wellbore_void_m3"] = rec.back().wellbore_void;
    // natural fractures (nf_output.hpp): the classifier's wings, the joints' state
    const auto nf_joints = nf.on() ? example_nf::joint_states(hf, nf) : std::vector<ex::nf_joint_state>{};
    if (nf.on()) {
      const auto cin = example_nf::classifier_input(hf, nf, nf_joints);  // saved: nf_lab --classify-only
      write_json_atomic(out + "/classifier_input.json", example_classifier::input_json(cin));
      const auto wings = an::classify_interactions(cin, classifier);
      j["classifier"] = example_classifier::to_json(classifier);
      j["wings"] = example_nf::wings_json(wings);
      j["pressure_rebound_MPa"] = example_nf::rebound_json(wings);
      j["natural_fractures"] = double(nf.traces.size());
      j["natural_fracture_joints"] = double(nf_joints.size());
      json fa = json::array();
      for (std::size_t k = 0; k < nf.traces.size(); ++k) {
        const std::size_t set = nf.first_set + k;
        const auto& law = hf.aperture_law();
        fa.push_back(set < law.fracture_aperture.size() && law.fracture_aperture[set] > 0 ? json(law.fracture_aperture[set]) : json());
      }
      j["natural_fracture_pipe_aperture_m"] = fa;
      const auto outcomes = example_nf::fracture_outcomes(hf, nf);
      j["fractures"] = example_nf::fractures_json(nf, outcomes);
      example_nf::write_fractures_csv(nf, outcomes, fs::path(out) / "fractures.csv");
      example_nf::write_fracture_pressure_csv(nf, fs::path(out) / "fracture_pressure.csv");
      example_nf::write_joints_vtp(hf, nf_joints, fs::path(out) / "vtk" / "natural_fractures.vtp");
    } else {
      j["wings"] = json::array();
      j["pressure_rebound_MPa"] = json();
      j["fractures"] = json::array();
    }
    j["scenario"] = scenario_file.empty() ? json() : json(scenario_file);
    if (!pair_flags.empty()) j["fracture_pair_flags"] = pair_flags;
    j["wall_time_build_s"] = t_build;
    j["wall_time_injection_s"] = t_inject;
    j["wall_time_s"] = wall;
    write_json_atomic(folder.draft_summary(), j);  // summary.json at the end (commit_summary)

    // ---- pressure.csv for the insets, pictures
    {
      io::csv_writer w(out + "/pressure.csv", {"time_s", "wellbore_pressure_MPa", "fracture_length_m"});
      for (std::size_t k = 0; k < t.size(); ++k) w.row(t[k], P[k] / 1e6, length[k]);
    }
    io::make_picture({"pressure-time", out + "/pressure_time.csv", "--summary", folder.draft_summary(), "--out",
                      out + "/pressure_time.png"},
                     {.quiet = quiet});
    const double pm = 1.1 * ev.breakdown_pressure / 1e6, tm = t.back();
    frame f_end = capture(hf);
    if (f_init.set) write_frame(f_init, hf, fs::path(out) / "frames" / "initiation", sample + " at initiation", pm, tm, quiet, nf);
    if (f_peak.set) write_frame(f_peak, hf, fs::path(out) / "frames" / "breakdown", sample + " at breakdown", pm, tm, quiet, nf);
    write_frame(f_end, hf, fs::path(out) / "frames" / "end", sample + " at the end", pm, tm, quiet, nf);
    if (nf.on()) {  // the fracture network (SPEC §6 R5b): pressurised fractures, tip starts, rebounds
      const fs::path e = fs::path(out) / "frames" / "end";
      io::make_picture({"network", "--particles", (e / "particles.csv").string(), "--cracks", (e / "cracks.csv").string(),
                        "--fractures", out + "/fractures.csv", "--pressure", out + "/pressure_time.csv", "--summary",
                        folder.draft_summary(), "--title", sample + ": natural fractures at the end", "--out",
                        out + "/network.png"},
                       {.quiet = quiet});
    }
    folder.commit_summary();

    std::printf("%s (%s, %zu discs): initiation %.3f MPa (first wellbore break %.3f MPa), breakdown %.3f MPa at %.4g s, "
                "stabilised %.3f MPa, azimuth %.1f deg, cracks %zu T / %zu S / %zu S-t, H-W %.2f MPa, H-F %.2f MPa, %.1f s\n",
                sample.c_str(), shared.resolution.c_str(), hf.sim().particles.size(), ev.initiation_pressure / 1e6,
                p_first / 1e6, ev.breakdown_pressure / 1e6, ev.breakdown_time,
                ev.stabilised ? ev.stabilised_pressure / 1e6 : std::nan(""), an::angle_to_reference(geo.axis) * rad2deg,
                modes.tensile, modes.shear, modes.shear_tensile_side, hw / 1e6,
                hfair / 1e6, wall);
  } catch (...) {
    return example_exit::status_of_current_exception("hydraulic_fracture");
  }
  return 0;
}
