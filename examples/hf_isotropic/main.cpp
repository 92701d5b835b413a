// SPDX-License-Identifier: MIT
// hf_isotropic (SPEC.md §4, R3b): breakdown pressure of a mortar specimen (15 cm, 1 cm wellbore)
// under isotropic stress, one run per (stress, notch set) with hfdem_scenarios/hydraulic_fracture.hpp,
// and the least-squares line P_b = a + b sigma; the intercept a is the hydraulic-fracturing
// tensile strength. Micro-parameters as hydraulic_fracture (calibrate, then predict;
// common/fitted_params.hpp): the mortar's fitted file by default, --params FILE overrides,
// --params spec and --model study take the SPEC §2 row; summary.json says which
// (micro_parameters_source, _choice, _fit).
//
//   build/examples/hf_isotropic --out DIR [--stresses 0,6.89e6,13.79e6] [--notches 0,45]
//       [--resolution coarse|spec] [--seed N] [--relaxation w] [--single-notch] [--quiet]
//       [--params FILE|spec] [--fitted-dir DIR]
//       [the other options of common/hf_options.hpp] [--overwrite]
// Exit status, validation, the lock of DIR and --overwrite: docs/failure.md.
//
// Notches: SPEC R3b asks for two pairs (0°/90° and ±45°). A notch set a runs with two notch
// lines through the wellbore (four wings): a and a + 90° (hf_params::extra_notch_angles_deg),
// i.e. 0° and 90°, and 45° and 135° (= -45°). --single-notch runs one line (two wings) at a
// only. Open wellbore length: 4 cm (as the R3 mortar;
// R3b gives none). Writes DIR/summary.json, DIR/run_<stress>MPa_<notch>deg.csv (pressure-time)
// and DIR/breakdown_vs_stress.png (tools/hf_isotropic_plot.py).
#include <CLI/CLI.hpp>

#include <hfdem/analysis/pressure_events.hpp>
#include <hfdem_scenarios/hydraulic_fracture.hpp>
#include <hfdem/io/csv.hpp>
#include <hfdem/io/pictures.hpp>

#include "exit_codes.hpp"
#include "fitted_params.hpp"
#include "hf_guard_margins.hpp"
#include "hf_options.hpp"
#include "output_folder.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "json_output.hpp"

using example_json::json;
using example_json::write_json_atomic;

using namespace hfdem;
namespace ex = hfdem::experiment;
namespace fs = std::filesystem;

namespace {

struct line_fit {
  double slope = 0, intercept = 0, r2 = 0;
};

// Ordinary least squares y = intercept + slope x; R^2 = 1 - SS_res / SS_tot.
line_fit least_squares(const std::vector<double>& x, const std::vector<double>& y) {
  const double n = double(x.size());
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    sx += x[i];
    sy += y[i];
    sxx += x[i] * x[i];
    sxy += x[i] * y[i];
  }
  line_fit f;
  const double den = n * sxx - sx * sx;
  if (x.size() < 2 || !(std::abs(den) > 0)) return {std::nan(""), std::nan(""), std::nan("")};
  f.slope = (n * sxy - sx * sy) / den;
  f.intercept = (sy - f.slope * sx) / n;
  double ss_res = 0, ss_tot = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double r = y[i] - (f.intercept + f.slope * x[i]), d = y[i] - sy / n;
    ss_res += r * r;
    ss_tot += d * d;
  }
  f.r2 = ss_tot > 0 ? 1 - ss_res / ss_tot : std::nan("");
  return f;
}

json fit_json(const line_fit& f) {
  json j = json::object();
  j["slope"] = f.slope;
  j["intercept_MPa"] = f.intercept;
  j["hf_tensile_strength_MPa"] = f.intercept;
  j["r_squared"] = f.r2;
  return j;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"SPEC R3b: mortar breakdown pressure against isotropic stress (hydraulic-fracturing tensile strength)"};
  std::string out;
  std::vector<double> stresses{0.0, 6.89e6, 13.79e6}, notches{0.0, 45.0};
  example_hf::hf_options shared;  // options shared with hydraulic_fracture (common/hf_options.hpp)
  std::string params_file, fitted_dir = example_params::default_fitted_dir();
  bool quiet = false, single = false, overwrite = false;
  app.add_option("--out", out, "output directory")->required();
  app.add_option("--stresses", stresses, "isotropic stresses [Pa]")->delimiter(',');
  app.add_option("--notches", notches, "notch directions [deg] (0: the 0/90 set, 45: the ±45 set)")->delimiter(',');
  example_hf::add_hf_options(app, shared);
  example_hf::add_micro_options(app, params_file, fitted_dir);
  app.add_flag("--single-notch", single, "one notch line per set (two wings) instead of the pair a, a + 90 deg");
  app.add_flag("--quiet,-q", quiet, "no progress output");
  app.add_flag("--overwrite", overwrite, "clear a non-empty --out of an earlier run first (docs/failure.md)");
  if (const int rc = example_exit::parse(app, argc, argv); rc != example_exit::go_on) return rc;
  try {
    const ex::hf_sample mortar = ex::hf_sample_by_name("mortar");
    // calibrate, then predict (common/fitted_params.hpp): the mortar's fitted file by default
    const example_params::micro_choice micro_src =
        example_params::choose_micro(mortar.material, params_file, fitted_dir, shared.study());
    auto params_of = [&](std::size_t k, double s) {
      ex::hf_params p{.sample = mortar};
      p.sample.name = "mortar_isotropic";
      p.sample.side = 0.15;               // SPEC.md §4 R3b
      p.sample.wellbore_diameter = 0.01;  // SPEC.md §4 R3b
      p.sample.notch_length = 0;          // R3b: notch_diameters mean diameters (--notch-length: mm)
      p.sample.sigma_H = p.sample.sigma_h = s;
      p.notch_angle_deg = notches[k];
      if (!single) p.extra_notch_angles_deg = {notches[k] + 90.0};   // the pair (SPEC R3b)
      example_hf::apply_hf_options(shared, p);   // after the geometry: R_min follows the side
      p.micro = micro_src.micro;
      example_hf::apply_model_preset(shared, p);  // --model study refuses a --params file
      return p;
    };
    // every run's parameters checked, naming the flags, before the first is built
    for (double s : stresses) require_non_negative("--stresses", s);
    for (double a : notches) require_finite("--notches", a);
    for (std::size_t k = 0; k < notches.size(); ++k)
      for (double s : stresses) example_hf::validate_hf_params(params_of(k, s), false);
    const example_output::output_folder folder(out, "hf_isotropic", {.overwrite = overwrite});
    if (!quiet)
      std::fprintf(stderr, "  micro-parameters: %s (%s)\n", micro_src.choice.c_str(), micro_src.source.c_str());
    json runs = json::array();
    std::vector<double> xs, ys;
    std::vector<std::vector<double>> xn(notches.size()), yn(notches.size());
    const auto t_all = std::chrono::steady_clock::now();
    for (std::size_t k = 0; k < notches.size(); ++k)
      for (double s : stresses) {
        const auto t0 = std::chrono::steady_clock::now();
        const ex::hf_params p = params_of(k, s);
        ex::hydraulic_fracture hf(p);
        hf.build();
        hf.inject([](const ex::hydraulic_fracture&, const ex::hf_record&) {});
        // breakdown = maximum wellbore pressure (MODEL.md §9) up to the fracture reaching a side,
        // stabilised pressure after it: the stop rule's settings (docs/hydraulic_fracture.md, "Stop rule")
        const auto& rec = hf.records();
        char name[64];
        std::snprintf(name, sizeof name, "run_%.2fMPa_%.0fdeg.csv", s / 1e6, notches[k]);
        io::csv_writer w((fs::path(out) / name).string(), {"time_s", "wellbore_pressure_MPa", "cracks"});
        for (const auto& r : rec) w.row(r.time, r.pressure / 1e6, double(r.cracks));
        const auto [t, P] = hf.pressure_series();
        const auto ev = hfdem::analysis::find_pressure_events(t, P, hf.pressure_event_settings());
        const double pb = ev.breakdown_pressure, tb = ev.breakdown_time;
        const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        json j = json::object();
        j["stress_MPa"] = s / 1e6;
        j["notch_deg"] = notches[k];
        j["pressure_force_form"] = std::string(hfdem::flow::pressure_force_form_name(p.scheme.pressure_force));
        j["breakdown_pressure_MPa"] = pb / 1e6;
        j["breakdown_time_s"] = tb;
        j["stabilised_pressure_MPa"] = ev.stabilised ? json(ev.stabilised_pressure / 1e6) : json();
        j["end_time_s"] = t.back();
        j["cracks"] = double(hf.sim().cracks.events.size());
        j["reached_boundary_time_s"] = hf.reached_time();
        j["particles"] = double(hf.sim().particles.size());
        j["csv"] = std::string(name);
        j["divergence_margins"] = example_hf::divergence_margins_json(example_hf::hf_divergence_margins(hf), p.divergence);
        j["wall_time_s"] = wall;
        runs.push_back(j);
        xs.push_back(s / 1e6);
        ys.push_back(pb / 1e6);
        xn[k].push_back(s / 1e6);
        yn[k].push_back(pb / 1e6);
        if (!quiet)
          std::fprintf(stderr, "  stress %.2f MPa, notch %.0f deg: breakdown %.3f MPa at %.4g s, %zu cracks, %.1f s\n",
                       s / 1e6, notches[k], pb / 1e6, tb, hf.sim().cracks.events.size(), wall);
      }
    json j = json::object();
    j["series"] = std::string("SPEC R3b: mortar, 15 cm, 1 cm wellbore, isotropic stress, open length 4 cm");
    j["resolution"] = shared.resolution;
    j["seed"] = double(shared.seed);
    example_params::put_micro_summary(j, micro_src);
    j["notch_note"] = single ? std::string("one notch line (two wings) per run: 0 deg stands for the 0/90 pair, 45 for +-45")
                             : std::string("two notch lines (four wings) per run: a and a + 90 deg (0/90, and 45/135 = +-45)");
    j["runs"] = runs;
    j["fit"] = fit_json(least_squares(xs, ys));  // all runs
    json per = json::object();
    for (std::size_t k = 0; k < notches.size(); ++k) {
      char key[32];
      std::snprintf(key, sizeof key, "notch_%.0f_deg", notches[k]);
      per[key] = fit_json(least_squares(xn[k], yn[k]));
    }
    j["fit_per_notch"] = per;
    j["wall_time_s"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_all).count();
    write_json_atomic(folder.draft_summary(), j);  // summary.json at the end (commit_summary)
    io::make_picture({folder.draft_summary(), "--out", (fs::path(out) / "breakdown_vs_stress.png").string()},
                     {.script = std::string(HFDEM_SOURCE_DIR) + "/tools/hf_isotropic_plot.py", .quiet = quiet});
    const auto f = least_squares(xs, ys);
    folder.commit_summary();
    std::printf("hf_isotropic: P_b = %.3f MPa + %.3f sigma (R^2 = %.3f), %zu runs\n", f.intercept, f.slope, f.r2, xs.size());
  } catch (...) {
    return example_exit::status_of_current_exception("hf_isotropic");
  }
  return 0;
}
