// SPDX-License-Identifier: MIT
// calibrate: the rock calibration suite of SPEC.md §2 (R1) for one material: direct tension,
// UCS, biaxial at 10/15/20/25 MPa and Brazilian twins on 5 packing seeds; writes
// DIR/summary.json (mean, sd, unit of E_GPa, nu, UCS_MPa, tensile_MPa, brazilian_MPa,
// cohesion_MPa, friction_deg), DIR/curves/*.csv (stress–strain records), DIR/mohr.json and
// PNG pictures (stress–strain curves per test, Mohr circles with the fitted envelope).
//   calibrate --material mortar --tests tension,ucs,biaxial,brazilian --seeds 5 --out DIR
//             [--params fitted.toml] [--size-factor f] [--rate r] [--biaxial-rate rb]
//             [--cycles-to-peak N] [--biaxial-cycles-to-peak Nb] [--max-rate-factor f]
//             [--increment de [--hold-ufr u]]
//             [--brazilian-platen-friction f] [--brazilian-loading-angle deg]
//             [--threads n] [--plane-strain] [--checkpoint-every N] [--restart DIR/checkpoint.hfdem]
//             [--stop-after-cycles N] [--crack-free-window]
//   calibrate --fit --material mortar --out DIR  [--target-file targets.toml] [--params start.toml]
//             [--max-evaluations 30] [--time-budget 3300] [--search-seeds 2] [--seeds 5]
//             [--search-size-factor 0.5] [--search-rate 3e-7] [--size-factor 1] [--rate r]
//             [--biaxial-rate rb] [--tests ucs,biaxial] [--no-crack-free-window] [--free-pb-ten]
//             [--objective-power p] [--brazilian-weight w]
//   either form: [--contact parallel_bond|flat_joint] [--fj-nr N]
//
// --fit (issue 5 item 5, hfdem_scenarios/calibration_fit.hpp): searches the micro-parameters (emod
// with pb_emod tied, kratio with pb_kratio tied, pb_coh, pb_fa, fric; pb_ten when a tensile
// target is given or with --free-pb-ten) on small evaluations (--search-seeds seeds, UCS + biaxial at 10 and 25 MPa)
// until E, nu, UCS, cohesion, friction angle (and tensile strength if targeted) are within
// tolerance, then confirms with the suite itself: --seeds seeds, UCS + biaxial at 10/15/20/25 MPa
// (+ the --tests given), --size-factor / --rate / --biaxial-rate (default: the SPEC specimen
// size and the suite's rates). Search defaults: --search-size-factor 0.5, --search-rate 3e-7
// for every test (0: the suite's rates, needed for a rate-sensitive rock such as sandstone 1,
// docs/calibration.md); E and nu below the first crack. Writes
// DIR/fit_iterations.csv (every evaluation, as it finishes), DIR/fitted.toml (accepted by
// --params), and the suite outputs of the confirmation (summary.json with fitted_parameters and
// fit, curves/, pictures).
// --cycles-to-peak N (off by default): after the first crack a UCS or biaxial test loads faster,
// by its expected peak strain (from the Mohr–Coulomb targets and the secant modulus at the first
// crack) / (N x rate), clamped to [1, --max-rate-factor] (loading_params::cycles_to_peak;
// docs/calibration.md "Rate scaled by the expected peak strain"). --biaxial-cycles-to-peak Nb
// (default 15000, cap 6): the same for the biaxial tests only (calibration_params::
// biaxial_cycles_to_peak; docs/calibration.md "Biaxial peak-strain scaling"); 0 falls back to N.
// --crack-free-window: E and nu from the UCS curve below its first crack (window 20-60 % of the
// peak cut at the crack-free fraction; analysis::elastic_fit_params::end_before_first_crack,
// applied in experiment::extract_properties). Default: on with --fit (the elastic constants of
// the pre-crack branch, MODEL.md §7; a window that reaches past the first crack measures crack
// dilatancy, docs/calibration.md), off without it (the suite's 20-60 % window);
// --no-crack-free-window switches it off for a fit.
//
// --checkpoint-every N: DIR/checkpoint.hfdem lists the generated specimens (each kept in
// checkpoint.hfdem.seed<k>) and the finished tests with their results; a running test saves
// its simulation and loading state to checkpoint.hfdem.job<j> every N loading cycles
// (hfdem_scenarios/calibration.hpp calibration_checkpointing). --restart FILE (same options; the
// thread count may differ) skips the finished tests, continues the running ones from their
// last checkpoint and runs the rest: summary.json (but wall_time_s) and every CSV equal those
// of an uninterrupted run. --stop-after-cycles N ends the process at once (exit status 5, as
// if killed) after loading cycle N of a test: the deterministic interruption of tests/restart.
// Exit status, validation, the lock of DIR and --overwrite: docs/failure.md.
// --divergence-force-ratio, --divergence-bond-breakage, --divergence-wall-stress: the limits
// of the laboratory tests' divergence guards (lab/guards.hpp; defaults 10, 0.2, 3, which no
// normal test reaches); a test that passes one stops the run, exit status 3, naming the guard.
// --contact flat_joint: the discs are bonded by flat joints (contact/flat_joint.hpp,
// specimen::flat_joint_model, docs/flat_joint.md) with --fj-nr elements each; the material's
// bond columns are read as the joint's (pb_emod -> fj_emod, pb_ten -> fj_ten, pb_coh -> fj_coh,
// pb_fa -> fj_fa, pb_rmul -> fj_rmul, fric -> fj_fric), so --fit searches the fj_* ones.
// --fit with a Brazilian target (the mortar's 3.5 MPa): fitted with weight --brazilian-weight
// (default 1; 0: reported only) and the SPEC spread as its tolerance (mortar: 1.4 / 3.5 = 40 %).
#include <CLI/CLI.hpp>

#include <hfdem_scenarios/calibration.hpp>
#include <hfdem_scenarios/calibration_fit.hpp>
#include <hfdem_scenarios/parameter_file.hpp>
#include <hfdem/io/csv.hpp>
#include <hfdem/io/option_diff.hpp>
#include <hfdem/io/pictures.hpp>

#include "checkpointing.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <limits>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "cli_checks.hpp"
#include "exit_codes.hpp"
#include "output_folder.hpp"
#include "json_output.hpp"
#include "parameter_toml.hpp"

using example_json::json;
using example_json::write_json_atomic;

using namespace hfdem;

namespace {

void write_curve(const std::string& path, const lab::test_history& h) {
  io::csv_writer w(path, {"step", "axial_strain", "lateral_strain", "axial_stress_MPa", "lateral_stress_MPa", "force_N",
                          "cracks_tension", "cracks_shear"});
  for (const auto& s : h.samples)
    w.row(double(s.step), s.axial_strain, s.lateral_strain, s.axial_stress / 1e6, s.lateral_stress / 1e6, s.force,
          double(s.cracks_tension), double(s.cracks_shear));
  w.close();
}

json stat_json(const experiment::property_stat& s, double scale, const char* unit) {
  json j = json::object();
  j["mean"] = s.mean / scale;
  j["sd"] = s.sd / scale;
  j["unit"] = std::string(unit);
  j["n"] = double(s.n);
  return j;
}

/// The contact model of --contact (docs/flat_joint.md).
enum class contact_model { parallel_bond, flat_joint };

contact_model contact_model_from(const std::string& name) {
  if (name == "parallel_bond") return contact_model::parallel_bond;
  if (name == "flat_joint") return contact_model::flat_joint;
  throw invalid_parameter("hfdem: parameter '--contact' = '" + name + "' is not a contact model; valid: parallel_bond, flat_joint");
}

/// The suite on the model of --contact.
template <class Progress>
experiment::calibration_result run_suite(contact_model c, const specimen::material& mat, const experiment::calibration_params& p,
                                         Progress&& progress, const experiment::calibration_checkpointing& ck) {
  if (c == contact_model::flat_joint) return experiment::run_calibration<specimen::flat_joint_model>(mat, p, progress, ck);
  return experiment::run_calibration(mat, p, progress, ck);
}

/// The fit on the model of --contact.
template <class Observer>
experiment::fit_result run_fit(contact_model c, const specimen::material& mat, const experiment::fit_params& fp,
                               Observer&& observer) {
  if (c == contact_model::flat_joint) return experiment::fit_by_simulation<specimen::flat_joint_model>(mat, fp, observer);
  return experiment::fit_by_simulation(mat, fp, observer);
}

/// Brazilian target of a fit: weight w, tolerance the SPEC spread / value of the base row when
/// the targets are that row's (mortar 1.4 / 3.5), else the fit's default.
void brazilian_target(experiment::fit_params& fp, double w, const experiment::calibration_targets& t) {
  require_non_negative("--brazilian-weight", w);
  if (!std::isfinite(t.brazilian)) return;
  fp.weights.brazilian = w;
  const auto& row = specimen::material_by_name(t.material);
  const auto& q = row.targets.tensile_strength;
  if (row.name == "mortar" && q.value == t.brazilian && std::isfinite(q.spread)) fp.tolerance.brazilian = q.spread / q.value;
}

json target_json(const specimen::quoted_value& q, double scale) {
  json j = json::object();
  j["value"] = q.value / scale;
  j["spread"] = q.spread / scale;
  return j;
}

// ---- the library's checks, each field named by the flag that sets it (docs/failure.md)
using field_flags = std::initializer_list<std::pair<std::string_view, std::string_view>>;

/// f(), with an invalid_parameter naming one of `names`' fields renamed to its flag.
template <class F>
void with_flags(field_flags names, F&& f) {
  try {
    f();
  } catch (const invalid_parameter& e) {
    const std::string m = e.what();
    for (const auto& [field, flag] : names)
      if (m.find("parameter '" + std::string(field) + "'") != std::string::npos)
        throw invalid_parameter(example_cli::name_flag(m, flag));
    throw;
  }
}

/// calibration_params::validate with the suite's flags: the loading of UCS / tension /
/// Brazilian (--rate, ...), the biaxial loading (--biaxial-rate and --biaxial-cycles-to-peak,
/// or --rate and --cycles-to-peak when those are not given), then the rest.
void validate_suite(const experiment::calibration_params& p) {
  with_flags({{"strain_rate", "--rate"}, {"cycles_to_peak", "--cycles-to-peak"}, {"increment", "--increment"},
              {"hold_ufr", "--hold-ufr"}, {"max_rate_factor", "--max-rate-factor"}},
             [&] { p.loading.validate(); });
  with_flags({{"strain_rate", p.biaxial_rate > 0 ? "--biaxial-rate" : "--rate"},
              {"cycles_to_peak", p.biaxial_cycles_to_peak > 0 ? "--biaxial-cycles-to-peak" : "--cycles-to-peak"}},
             [&] { p.biaxial_loading().validate(); });
  with_flags({{"tests (number selected)", "--tests"}, {"seeds (count)", "--seeds"}, {"size_factor", "--size-factor"},
              {"r_min", "--rmin"}, {"biaxial_rate", "--biaxial-rate"}, {"biaxial_cycles_to_peak", "--biaxial-cycles-to-peak"},
              {"brazilian_loading_angle", "--brazilian-loading-angle"},
              {"brazilian_platen_friction", "--brazilian-platen-friction"}, {"threads", "--threads"},
              {"divergence.force_ratio_limit", "--divergence-force-ratio"},
              {"divergence.bond_break_fraction", "--divergence-bond-breakage"},
              {"divergence.wall_stress_factor", "--divergence-wall-stress"}},
             [&] { p.validate(); });
}

/// The search settings of --fit (search_settings_from) with their flags.
experiment::calibration_params search_settings(const experiment::calibration_params& p, double size_factor,
                                               double rate, unsigned seeds) {
  experiment::calibration_params s;
  with_flags({{"search seeds", "--search-seeds"}, {"search rate", "--search-rate"}, {"size_factor", "--search-size-factor"},
              {"strain_rate", "--search-rate"}},
             [&] { s = experiment::search_settings_from(p, size_factor, rate, seeds); });
  return s;
}

/// fit_params::validate with the flags of --fit (the suite and search settings were checked
/// with theirs before).
void validate_fit(const experiment::fit_params& fp) {
  with_flags({{"max_evaluations", "--max-evaluations"}, {"time_budget", "--time-budget"},
              {"objective_power", "--objective-power"}},
             [&] { fp.validate(); });
}

/// A restart's checkpoint against this run's options, before the suite starts: refused
/// (io::checkpoint_error, exit 2) naming each option that differs with both values
/// (io/option_diff.hpp); the library checks the rest (version, damage, seeds and tests).
void check_restart_options(const std::string& path, const std::string& options) {
  const io::archive_reader r(path, io::checkpoint_version);
  const std::string o = r.get_string("cal.options");
  if (o != options)
    throw io::checkpoint_error("hfdem: checkpoint '" + path + "' refused: written with other options (" +
                               io::describe_option_differences(o, options) + "); restart with the same options");
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Rock calibration suite (SPEC.md §2 R1): tension, UCS, biaxial, Brazilian over packing seeds"};
  std::string material = "mortar", tests = "tension,ucs,biaxial,brazilian", out = "calibrate_out", params_file;
  std::string target_file, contact_name = "parallel_bond";
  int fj_nr = 2;
  double brazilian_weight = 1;
  unsigned seeds = 5, threads = 2;
  double size_factor = 1.0, rate = 0, biaxial_rate = 0, rmin = 0, increment = 0, hold_ufr = 0;
  double search_size_factor = 0.5, search_rate = 3e-7, cycles_to_peak = 0;
  double biaxial_cycles_to_peak = experiment::calibration_params{}.biaxial_cycles_to_peak;
  double max_rate_factor = experiment::calibration_params{}.loading.max_rate_factor;
  bool plane_strain = false, quiet = false, fit = false, crack_free = false, no_crack_free = false, overwrite = false;
  std::size_t max_evaluations = 30;
  unsigned search_seeds = 2;
  double time_budget = 3300;
  std::string every, restart;
  const lab::guard_limits guard_defaults{};
  double guard_force_ratio = guard_defaults.force_ratio_limit, guard_bond_breakage = guard_defaults.bond_break_fraction;
  double guard_wall_stress = guard_defaults.wall_stress_factor;
  std::uint64_t stop_after = 0;
  app.add_option("--material", material, "lean_shale, rich_shale, sandstone1, sandstone2 or mortar");
  app.add_option("--tests", tests, "comma-separated subset of tension,ucs,biaxial,brazilian");
  app.add_option("--seeds", seeds, "number of packing seeds (1..N)")->transform(example_cli::whole(1, 1000));
  app.add_option("--out", out, "output directory")->required();
  app.add_option("--params", params_file, "material.toml with micro-parameters (e.g. a fitted.toml)");
  app.add_option("--target-file", target_file, "targets.toml (checked; used by --fit)");
  app.add_option("--size-factor", size_factor, "specimen width and height x this (1 = SPEC size)");
  app.add_option("--rmin", rmin, "smallest radius [m] (default: the material's 0.3 mm)");
  app.add_option("--rate", rate, "axial strain per cycle of every test (default: the suite's, 1e-7; biaxial see --biaxial-rate)");
  app.add_option("--biaxial-rate", biaxial_rate,
                 "axial strain per cycle of the biaxial tests (default: --rate if given, else the suite's)");
  app.add_option("--cycles-to-peak", cycles_to_peak,
                 "UCS/biaxial: after the first crack raise the rate so the expected peak strain takes at least N cycles "
                 "(0: off, the default; 40000 leaves the mortar's rates as they are)");
  app.add_option("--biaxial-cycles-to-peak", biaxial_cycles_to_peak,
                 "biaxial tests: as --cycles-to-peak (default 15000; 0: the value of --cycles-to-peak, "
                 "so 0 with no --cycles-to-peak loads at the plain biaxial rate)");
  app.add_option("--max-rate-factor", max_rate_factor,
                 "cap of the peak-strain rate factor of --cycles-to-peak / --biaxial-cycles-to-peak (default 6)");
  app.add_option("--increment", increment,
                 "UCS/biaxial: strain-controlled, platens close by this strain then hold to equilibrium (0: continuous)");
  app.add_option("--hold-ufr", hold_ufr, "with --increment: a hold ends below this network force ratio (default 1e-2)");
  double loading_angle = lab::brazilian_params{}.loading_angle;
  app.add_option("--brazilian-loading-angle", loading_angle,
                 "Brazilian disc with two flats, loading angle 2a in degrees, 0..60 (0: the round disc)");
  double platen_friction = lab::brazilian_params{}.platen_friction;
  app.add_option("--brazilian-platen-friction", platen_friction, "Brazilian platens' friction coefficient (default 0.5)");
  app.add_option("--threads", threads, "worker threads (seeds and tests in parallel)")->transform(example_cli::whole(1, 1024));
  app.add_flag("--plane-strain", plane_strain, "report E and nu under plane strain (default: plane stress)");
  auto* fit_flag = app.add_flag("--fit", fit, "automatic calibration of the micro-parameters (hfdem_scenarios/calibration_fit.hpp)");
  app.add_option("--max-evaluations", max_evaluations, "--fit: search evaluations before the confirmation (default 30)")
      ->transform(example_cli::whole(1, 1000000));
  app.add_option("--time-budget", time_budget, "--fit: wall seconds for the whole fit (default 3300)");
  app.add_option("--search-seeds", search_seeds, "--fit: seeds of one search evaluation (default 2)")
      ->transform(example_cli::whole(1, 1000));
  app.add_option("--search-size-factor", search_size_factor, "--fit: specimen size factor of the search (default 0.5)");
  app.add_option("--search-rate", search_rate, "--fit: strain per cycle of the search, every test (default 3e-7; 0: the suite's rates)");
  double objective_power = 2;
  app.add_option("--objective-power", objective_power, "--fit: p of the objective (sum |error/tolerance|^p)^(2/p), 2..64 (default 2: least squares; 8 centres conflicting properties in their tolerances)");
  bool free_pb_ten = false;
  app.add_flag("--free-pb-ten", free_pb_ten, "--fit: search pb_ten even without a tensile target (a finite pb_ten lowers phi and straightens the envelope)");
  bool free_rr_fric = false;
  app.add_flag("--free-rr-fric", free_rr_fric, "--fit: search the rolling resistance rr_fric too, 0..1 (docs/rolling_resistance.md)");
  app.add_option("--contact", contact_name, "disc-disc contact model: parallel_bond (default, PFC linearpbond) or flat_joint (PFC flatjoint, docs/flat_joint.md)");
  app.add_option("--fj-nr", fj_nr, "--contact flat_joint: elements per joint fj_nr, 1..8 (default 2)");
  app.add_option("--brazilian-weight", brazilian_weight, "--fit: weight of a Brazilian target (default 1; 0: reported only)");
  app.add_flag("--crack-free-window", crack_free,
               "E and nu from the UCS curve below its first crack (default with --fit)");
  app.add_flag("--no-crack-free-window", no_crack_free,
               "E and nu from the 20-60 % window even if it reaches past the first crack (default without --fit)");
  app.add_flag("--quiet,-q", quiet, "no progress output");
  app.add_option("--checkpoint-every", every, "checkpoint a running test every N loading cycles (DIR/checkpoint.hfdem*)");
  app.add_option("--restart", restart, "continue the suite saved in this checkpoint (same options)");
  app.add_option("--stop-after-cycles", stop_after,
                 "exit at once (status 5, as if killed) after loading cycle N of a test (restart tests)")
      ->transform(example_cli::whole());
  app.add_option("--divergence-force-ratio", guard_force_ratio,
                 "divergence guard of every test: network force ratio at a sample, at most (default 10; docs/failure.md)");
  app.add_option("--divergence-bond-breakage", guard_bond_breakage,
                 "divergence guard: bonds broken between two samples / intact, at most, (0, 1] (default 0.2)");
  app.add_option("--divergence-wall-stress", guard_wall_stress,
                 "divergence guard of the biaxial tests: |lateral wall stress - sigma_3| / sigma_3, at most (default 3)");
  app.add_flag("--overwrite", overwrite, "clear a non-empty --out of an earlier run first (docs/failure.md)");
  if (const int rc = example_exit::parse(app, argc, argv); rc != example_exit::go_on) return rc;
  (void)fit_flag;
  const bool rate_given = app.count("--rate") > 0, biaxial_rate_given = app.count("--biaxial-rate") > 0,
             tests_given = app.count("--tests") > 0, material_given = app.count("--material") > 0;

  try {
    specimen::material mat = params_file.empty() ? specimen::material_by_name(material)
                                                 : example_params::material_from(example_params::read_parameter_file(params_file, "--params"));
    const contact_model cmodel = contact_model_from(contact_name);
    require_non_negative("--brazilian-weight", brazilian_weight);
    if (cmodel == contact_model::flat_joint) {
      require_closed("--fj-nr", fj_nr, 1, contact::flat_joint<dim2, double>::max_elements);
      mat.fj_nr = fj_nr;
      (void)specimen::flat_joint_params(mat);  // validates the joint's parameters
    }
    experiment::calibration_targets targets = experiment::targets_of(mat);
    if (!target_file.empty()) {
      targets = example_params::targets_from(example_params::read_parameter_file(target_file, "--target-file"));
      // the target file names the base rock: it is the start unless --params or --material say otherwise
      if (fit && params_file.empty() && !material_given) mat = specimen::material_by_name(targets.material);
    }
    if (fit && (!every.empty() || !restart.empty() || stop_after > 0))
      throw invalid_parameter("hfdem: parameter '--fit' cannot be combined with --checkpoint-every, --restart or "
                              "--stop-after-cycles (a fit is a sequence of short suites)");
    if (fit && !tests_given) tests = "ucs,biaxial";  // the confirmation; the fitted properties add what they need
    if (crack_free && no_crack_free)
      throw invalid_parameter("hfdem: parameter '--crack-free-window' cannot be combined with --no-crack-free-window");
    if (fit && !no_crack_free) crack_free = true;  // fit default: E and nu of the pre-crack branch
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
    if (rate_given) {
      require_positive("--rate", rate);
      p.loading.strain_rate = rate;
      p.biaxial_rate = 0;  // every test at --rate unless --biaxial-rate says otherwise
    }
    if (biaxial_rate_given) {
      require_positive("--biaxial-rate", biaxial_rate);
      p.biaxial_rate = biaxial_rate;
    }
    require_non_negative("--cycles-to-peak", cycles_to_peak);
    p.loading.cycles_to_peak = cycles_to_peak;
    require_non_negative("--biaxial-cycles-to-peak", biaxial_cycles_to_peak);
    p.biaxial_cycles_to_peak = biaxial_cycles_to_peak;
    require_at_least("--max-rate-factor", max_rate_factor, 1.0);
    p.loading.max_rate_factor = max_rate_factor;
    p.loading.increment = increment;
    if (hold_ufr > 0) p.loading.hold_ufr = hold_ufr;
    p.threads = threads;
    require_closed("--brazilian-loading-angle", loading_angle, 0, 60);
    p.brazilian_loading_angle = loading_angle;
    require_non_negative("--brazilian-platen-friction", platen_friction);
    p.brazilian_platen_friction = platen_friction;
    for (auto* st : {&p.ucs_stop, &p.biaxial_stop, &p.tension_stop, &p.brazilian_stop}) {
      st->divergence.force_ratio_limit = guard_force_ratio;
      st->divergence.bond_break_fraction = guard_bond_breakage;
      st->divergence.wall_stress_factor = guard_wall_stress;
    }
    if (plane_strain) p.fit.convention = analysis::plane_convention::plane_strain;
    p.fit.end_before_first_crack = crack_free;

    // checkpoints: every option that changes the results must match on restart (not --threads)
    experiment::calibration_checkpointing ck;
    if (!every.empty()) {
      const auto e = example_checkpoint::parse_every(every);
      if (e.seconds > 0)
        throw invalid_parameter("hfdem: parameter '--checkpoint-every' = '" + every +
                                "': calibrate checkpoints every N loading cycles (no simulated seconds)");
      ck.every = e.steps;
    }
    auto num = [](double x) {
      char b[32];
      std::snprintf(b, sizeof b, "%.17g", x);
      return std::string(b);
    };
    // every option that changes the results (the checkpoints' options and the folder's run key,
    // also without checkpoints: every run's folder has one); the --params file by its content's
    // hash, so the options text stays one word per option
    ck.options = "calibrate material=" + material + " params=" +
                 (params_file.empty() ? std::string("-")
                                      : example_output::output_folder::run_key(io::read_file(params_file))) +
                 " tests=" + tests +
                 " seeds=" + std::to_string(seeds) + " size_factor=" + num(size_factor) + " rmin=" + num(rmin) +
                 " rate=" + num(p.loading.strain_rate) + " biaxial_rate=" + num(p.biaxial_loading().strain_rate) +
                 " increment=" + num(increment) + " hold_ufr=" + num(hold_ufr) +
                 " cycles_to_peak=" + num(p.loading.cycles_to_peak) +
                 " biaxial_cycles_to_peak=" + num(p.biaxial_loading().cycles_to_peak) +
                 " max_rate_factor=" + num(p.loading.max_rate_factor) +
                 " brazilian_loading_angle=" + num(p.brazilian_loading_angle) +
                 " brazilian_platen_friction=" + num(p.brazilian_platen_friction) +
                 (cmodel == contact_model::flat_joint ? " contact=flat_joint fj_nr=" + std::to_string(fj_nr) : std::string());
    if (!every.empty() || !restart.empty() || stop_after > 0) {
      ck.path = restart.empty() ? out + "/checkpoint.hfdem" : restart;
      ck.resume = !restart.empty();
      if (stop_after > 0)
        ck.after_sample = [&](const std::string& what, std::uint64_t cycles) {
          if (cycles < stop_after) return;
          std::fprintf(stderr, "calibrate: stopped in %s after loading cycle %llu (--stop-after-cycles); continue with "
                       "--restart %s\n", what.c_str(), (unsigned long long)cycles, ck.path.c_str());
          std::fflush(nullptr);
          std::_Exit(example_exit::stopped);
        };
    }
    validate_suite(p);  // before anything is written
    experiment::fit_params fp;
    if (fit) {  // the fit's settings too, before anything is written
      // Confirmation: the suite options (seeds, size, rates, tests) with the four SPEC confinements;
      // search: --search-seeds seeds, UCS + biaxial at 10 and 25 MPa, --search-size-factor and
      // --search-rate (every test).
      fp.targets = targets;
      fp.max_evaluations = max_evaluations;
      fp.free.pb_ten_always = free_pb_ten;
      fp.free.rr_fric = free_rr_fric;
      fp.objective_power = objective_power;
      fp.time_budget = time_budget;
      fp.confirm = p;
      require_non_negative("--search-rate", search_rate);
      fp.search = search_settings(p, search_size_factor, search_rate, search_seeds);
      fp.confirm.ucs = fp.confirm.biaxial = true;
      brazilian_target(fp, brazilian_weight, targets);
      validate_fit(fp);
    }
    // the folder's run key: a restart continues only the folder of a run with these options
    const std::string run_key = example_output::output_folder::run_key(ck.options);
    const example_output::output_folder folder(out, "calibrate",
                                               {.overwrite = overwrite, .restart = !restart.empty(), .run_key = run_key});
    if (!restart.empty()) {  // the checkpoint's options, then the folder's key
      check_restart_options(restart, ck.options);
      folder.require_run_key(run_key);
    }
    std::filesystem::create_directories(out + "/curves");

    experiment::calibration_result res;
    std::optional<experiment::fit_result> fitted;
    if (!fit) {
      res = run_suite(cmodel, mat, p, [&](std::size_t done, std::size_t total, const std::string& w) {
        if (!quiet) std::fprintf(stderr, "calibrate %s: [%zu/%zu] %s\n", std::string(mat.name).c_str(), done, total, w.c_str());
      }, ck);
    } else {
      experiment::fit_log log(out + "/fit_iterations.csv");
      fitted = run_fit(cmodel, mat, fp, [&](const experiment::fit_iteration& it) {
        log.write(it);
        if (quiet) return;
        const auto& m = it.micro;
        const auto& f = it.figures;
        std::fprintf(stderr,
                     "calibrate --fit %s: #%zu %-11s emod %.4g kratio %.4g pb_coh %.4g pb_fa %.2f fric %.3f pb_ten %.4g rr_fric %.3f"
                     " -> E %.2f GPa nu %.3f UCS %.1f T %.2f c %.2f MPa phi %.1f; objective %.3g%s (%.0f s, %.0f s total)\n",
                     std::string(m.name).c_str(), it.index, std::string(experiment::phase_name(it.phase)).c_str(), m.emod,
                     m.kratio, m.pb_coh, m.pb_fa, m.fric, m.pb_ten, m.rr_fric, f[0] / 1e9, f[1], f[2] / 1e6, f[3] / 1e6, f[5] / 1e6,
                     f[6], it.objective, it.within ? " within" : "", it.wall_time, it.elapsed);
      });
      log.close();
      res = fitted->confirmation;
      mat = fitted->fitted;
      p = fitted->confirm_settings;  // as fit_material ran it (tests, rate factors below)
      std::ostringstream note;
      note << "fitted by calibrate --fit (hfdem_scenarios/calibration_fit.hpp) to the targets of " << targets.material
           << "; confirmed on " << p.seeds.size() << " seeds, size factor " << p.size_factor << ", rate "
           << p.loading.strain_rate << " (biaxial " << p.biaxial_loading().strain_rate << ") per cycle: " << (fitted->accepted ? "accepted" : "NOT accepted") << "\n"
           << "confirmed E " << res.young.mean / 1e9 << " GPa, nu " << res.poisson.mean << ", UCS " << res.ucs.mean / 1e6
           << " MPa, c " << res.cohesion.mean / 1e6 << " MPa, phi " << res.friction_angle.mean << " deg";
      if (std::isfinite(res.brazilian.mean)) note << ", Brazilian " << res.brazilian.mean / 1e6 << " MPa";
      if (cmodel == contact_model::flat_joint)
        note << "\ncontact model flat_joint (run with --contact flat_joint --fj-nr " << fj_nr
             << "): the pb_* values are the flat joints' fj_* (docs/flat_joint.md), fric is fj_fric";
      std::ofstream(out + "/fitted.toml") << example_params::material_toml(mat, note.str());
    }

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
    json mohr = json::object();
    json mt = json::array();
    auto mean_peak = [&](auto get) {
      std::vector<double> xs;
      for (const auto& r : res.seeds) xs.push_back(get(r));
      return experiment::stat_of(xs).mean;
    };
    if (p.ucs) {
      json t = json::object();
      t["sigma3_MPa"] = 0.0;
      t["sigma1_MPa"] = mean_peak([](const experiment::seed_run& r) { return r.ucs_stress; }) / 1e6;
      mt.push_back(t);
    }
    for (std::size_t c = 0; p.biaxial && c < p.confinements.size(); ++c) {
      json t = json::object();
      t["sigma3_MPa"] = p.confinements[c] / 1e6;
      t["sigma1_MPa"] = mean_peak([&](const experiment::seed_run& r) { return r.biaxial[c].peak_stress; }) / 1e6;
      mt.push_back(t);
    }
    mohr["tests"] = mt;
    if (std::isfinite(res.cohesion.mean)) {
      mohr["cohesion_MPa"] = res.cohesion.mean / 1e6;
      mohr["friction_angle_deg"] = res.friction_angle.mean;
    }
    write_json_atomic(out + "/mohr.json", mohr);

    // summary.json
    json j = json::object();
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
    json tg = json::object();
    tg["E_GPa"] = target_json(mat.targets.young_modulus, 1e9);
    tg["nu"] = target_json(mat.targets.poisson_ratio, 1);
    tg["UCS_MPa"] = target_json(mat.targets.ucs, 1e6);
    tg["tensile_MPa"] = target_json(mat.targets.tensile_strength, 1e6);
    tg["cohesion_MPa"] = target_json(mat.targets.cohesion, 1e6);
    tg["friction_deg"] = target_json(mat.targets.friction_angle, 1);
    j["targets"] = tg;
    json seeds_j = json::array();
    for (const auto& r : res.seeds) {
      json s = json::object();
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
      json bp = json::array();
      for (const auto& b : r.biaxial) bp.push_back(b.peak_stress / 1e6);
      s["biaxial_peak_MPa"] = bp;
      // platen rate x this after the first crack (loading_params::cycles_to_peak)
      if (r.ucs) s["ucs_rate_factor"] = lab::rate_factor_of(r.ucs->history, p.ucs_test(mat));
      json bf = json::array();
      for (std::size_t k = 0; k < r.biaxial.size(); ++k)
        bf.push_back(lab::rate_factor_of(r.biaxial[k].history, p.biaxial_test(mat, k)));
      s["biaxial_rate_factor"] = bf;
      s["wall_time_s"] = r.wall_time;
      seeds_j.push_back(s);
    }
    j["seeds"] = seeds_j;
    json set = json::object();
    set["strain_rate_per_cycle"] = p.loading.strain_rate;
    set["biaxial_strain_rate_per_cycle"] = p.biaxial_loading().strain_rate;
    set["elastic_speedup"] = p.loading.elastic_speedup;
    set["cycles_to_peak"] = p.loading.cycles_to_peak;
    set["biaxial_cycles_to_peak"] = p.biaxial_loading().cycles_to_peak;
    set["max_rate_factor"] = p.loading.max_rate_factor;
    set["increment"] = p.loading.increment;
    set["hold_ufr"] = p.loading.hold_ufr;
    set["size_factor"] = p.size_factor;
    set["brazilian_loading_angle_deg"] = p.brazilian_loading_angle;
    set["brazilian_platen_friction"] = p.brazilian_platen_friction;
    set["brazilian_stop_fraction"] = p.brazilian_stop.post_peak_fraction;
    set["brazilian_min_breaks_in_drop"] = double(p.brazilian_stop.min_breaks_in_drop);
    set["threads"] = double(p.threads);
    set["fit_window"] = json::array({p.fit.lower_fraction, p.fit.upper_fraction});
    set["crack_free_window"] = p.fit.end_before_first_crack;  // window ended below the first crack
    set["contact_model"] = contact_name;
    if (cmodel == contact_model::flat_joint) set["fj_nr"] = double(fj_nr);
    j["settings"] = set;
    j["wall_time_s"] = res.wall_time;
    if (fitted) {
      const auto& f = *fitted;
      json fpj = json::object();
      for (const auto& fd : experiment::micro_fields) fpj[std::string(fd.name)] = mat.*(fd.member);
      j["fitted_parameters"] = fpj;
      // the targets the fit used (a --target-file replaces the SPEC row)
      const experiment::fit_vector tv = experiment::target_vector(targets), tol = fp.tolerance.vector();
      static constexpr const char* keys[] = {"E_GPa", "nu", "UCS_MPa", "tensile_MPa", "brazilian_MPa", "cohesion_MPa",
                                             "friction_deg"};
      static constexpr double scales[] = {1e9, 1, 1e6, 1e6, 1e6, 1e6, 1};
      json tgf = json::object(), props = json::object();
      for (std::size_t k = 0; k < experiment::fit_property_count; ++k) {
        json t = json::object();
        t["value"] = tv[k] / scales[k];
        t["spread"] = std::numeric_limits<double>::quiet_NaN();
        tgf[keys[k]] = t;
        json q = json::object();
        q["target"] = tv[k] / scales[k];
        q["confirmed"] = f.figures[k] / scales[k];
        q["error"] = f.errors[k];
        q["tolerance"] = tol[k];
        q["error_kind"] = std::string(k == 1 ? "absolute" : "relative");
        q["fitted"] = f.fitted_property[k];
        q["accepted"] = f.accepted_property[k];
        props[keys[k]] = q;
      }
      j["targets"] = tgf;
      json fj = json::object();
      fj["accepted"] = f.accepted;
      fj["properties"] = props;
      fj["stop_reason"] = f.stop_reason;
      fj["search_evaluations"] = double(f.search_evaluations);
      fj["confirmations"] = double(f.confirmations);
      fj["wall_time_s"] = f.wall_time;
      // The settings as fit_material ran them (fit_result::search_settings / confirm_settings).
      auto settings_json = [](const experiment::calibration_params& q) {
        json o = json::object();
        o["seeds"] = double(q.seeds.size());
        o["size_factor"] = q.size_factor;
        o["strain_rate_per_cycle"] = q.loading.strain_rate;
        o["biaxial_strain_rate_per_cycle"] = q.biaxial_loading().strain_rate;
        o["confinements_MPa"] = json::array();
        for (double c : q.confinements) o["confinements_MPa"].push_back(c / 1e6);
        std::string t;
        for (auto [on, name] : {std::pair{q.tension, "tension"}, std::pair{q.ucs, "ucs"}, std::pair{q.biaxial, "biaxial"},
                                std::pair{q.brazilian, "brazilian"}})
          if (on) t += (t.empty() ? "" : ",") + std::string(name);
        o["tests"] = t;
        return o;
      };
      fj["search_settings"] = settings_json(f.search_settings);
      fj["confirm_settings"] = settings_json(f.confirm_settings);
      fj["crack_free_window"] = crack_free;
      fj["objective_power"] = fp.objective_power;
      j["fit"] = fj;
      // the fit record hydraulic_fracture reads beside a fitted file (common/fitted_params.hpp):
      // copy DIR/fitted.toml and DIR/fit.json to examples/calibrate/fitted/<material>.{toml,fit.json}
      write_json_atomic(folder.path() + "/fit.json", fj);
    }
    write_json_atomic(folder.draft_summary(), j);  // summary.json at the end (commit_summary)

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
    if (fitted)
      std::printf("%s fit: %s after %zu search evaluations and %zu confirmation(s) (%s); %.0f s; fitted.toml in %s\n",
                  std::string(mat.name).c_str(), fitted->accepted ? "ACCEPTED" : "NOT accepted",
                  fitted->search_evaluations, fitted->confirmations, fitted->stop_reason.c_str(), fitted->wall_time,
                  out.c_str());
    folder.commit_summary();
  } catch (...) {
    return example_exit::status_of_current_exception("calibrate");
  }
  return 0;
}
