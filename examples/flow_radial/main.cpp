// SPDX-License-Identifier: MIT
// SPEC §3 (R2) radial transient flow to a producing well in a rigid square disc packing
// (MODEL.md §8, §10.4, §10.5): R_e = 13.8 m, R_w = 0.964 m, P_i = P_e = 7 MPa held in every
// domain whose centroid lies beyond R_e, production q = 2e-5 m^3/s from the wellbore domain;
// P against R at t = 120.03 ... 24086.70 s against the Bessel series P_D(R_D, t_D); the
// permeability from the steady wellbore pressure.
//
//   build/examples/flow_radial --out out/flow_radial [--scheme explicit|implicit] [--quiet]
//                              [--radius R] [--no-plug] [--cut C] [--checkpoint-every N|Ts]
//                              [--restart out/flow_radial/checkpoint.hfdem]
//
// --checkpoint-every writes DIR/checkpoint.hfdem (previous kept as .prev) every N flow steps or
// T fluid seconds (discs, coupling, output cursor: segment, snapshots, bytes of wellbore.csv);
// --restart (with the same --scheme/--radius/--no-plug/--cut) continues to the same end and
// summary; a checkpoint of other options is refused naming each that differs, and one
// restarted into another run's --out is refused by the folder's run key (docs/failure.md).
//
// The hole is filled by a rigid plug disc that touches no other disc (a floater, MODEL.md §8.1
// step 4) so that the wellbore domain stores almost no fluid, as the analytical solution
// assumes (no wellbore storage); --no-plug shows the effect of the open hole's storage.
// Writes DIR/summary.json, DIR/profile_<k>.csv (R_D, P_D simulated, P_D analytical, one row
// per free domain), DIR/pressures.csv, DIR/wellbore.csv, DIR/domains.vtp, DIR/profiles.png.
#include <hfdem/analysis/radial_flow.hpp>
#include <hfdem/flow/aperture/constant_aperture.hpp>
#include <hfdem/flow/coupling.hpp>
#include <hfdem/flow/explicit_solver.hpp>
#include <hfdem/flow/implicit_solver.hpp>
#include <hfdem/io/csv.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "exit_codes.hpp"
#include "flow_validation.hpp"
#include "output_folder.hpp"

using example_json::json;
using example_json::write_json_atomic;

namespace {

using namespace flow_validation;
namespace fl = hfdem::flow;
namespace an = hfdem::analysis;
namespace io = hfdem::io;

// SPEC §3 / MODEL.md §8.10
constexpr double Re = 13.8, Rw = 0.964, Pi = 7e6, q_prod = 2e-5;
constexpr double mu = 1.0, Kf = 1e9, phi = 0.2;
constexpr double darcy_md = 9.869233e-16;
constexpr double k_target_md = 2.44e3;  // thesis order of magnitude, sets the aperture only
const std::vector<double> times = {120.03, 420.03, 1420.03, 2753.36, 24086.70};

struct extra_options {
  double R = 0.15;
  bool plug = true;
  double cut = 1.0;  // keep disc centres with r >= R_w - cut R
};

template <class Solver>
int run(const options& o, const extra_options& xo) {
  const auto t0 = std::chrono::steady_clock::now();
  const double R = xo.R;
  sim_t sim;
  configure(sim, R);
  // square lattice centred on the well; keep centres with R_w - cut R <= r <= R_e + 6 R (docs/flow.md)
  const double r_out = Re + 6 * R;
  const int m = int(std::ceil(r_out / (2 * R))) + 1;
  double r_in = 1e300;
  for (int iy = -m; iy <= m; ++iy)
    for (int ix = -m; ix <= m; ++ix) {
      const v2 c(2 * R * ix, 2 * R * iy);
      const double rc = c.norm();
      if (rc < Rw - xo.cut * R || rc > r_out) continue;
      add_disc(sim, c, R);
      r_in = std::min(r_in, rc);
    }
  double plug_radius = 0;
  if (xo.plug) {
    plug_radius = r_in - R - 0.05 * R;  // clear of every disc (gap 0.05 R >> gap tolerance)
    add_disc(sim, v2::Zero(), plug_radius);
  }
  const double w = std::cbrt(24 * R * k_target_md * darcy_md);  // square network: k = w^3/(24 R)
  fl::coupling_params<double> cp{
      .fluid = {.bulk_modulus = Kf, .viscosity = mu, .pressure_floor = false},
      .initial_pressure = Pi,
      .gap_tolerance = 1e-6 * R,
      .storage_porosity = phi,
      .wellbore_pipe_length_scale = 0.5,
      .sides = {.left = fl::side_condition<double>::closed(),
                .right = fl::side_condition<double>::closed(),
                .bottom = fl::side_condition<double>::closed(),
                .top = fl::side_condition<double>::closed()},
      .wellbore_point = v2::Zero(),
      .wellbore_rate = -q_prod,
  };
  fl::coupled_flow<sim_t, fl::constant_aperture, Solver> cf(sim, cp, {.aperture = w}, fl::flow_only{});
  const auto& net = cf.network();
  if (net.wellbore() == fl::no_index) throw hfdem::simulation_error("flow_radial: no wellbore domain found");
  const std::size_t held = cf.fix_domains([&](const v2& c) { return c.norm() > Re; }, Pi);
  const std::size_t wb = net.wellbore();
  std::span<const v2> xs(sim.particles.position);

  std::vector<std::size_t> doms;
  std::vector<double> rd;
  const double RDe = Re / Rw;
  for (std::size_t d = 0; d < net.num_domains(); ++d) {
    if (cf.state().fixed[d]) continue;
    doms.push_back(d);
    rd.push_back(d == wb ? 1.0 : std::clamp(net.centroid(d, xs).norm() / Rw, 1.0, RDe));
  }
  // wellbore storage in the dimensionless form C_D = C / (2 pi phi c_t h R_w^2), C = V_w / K_eff
  const double C_D = (net.volume(wb) / cf.effective_bulk_modulus()) / (2 * hfdem::pi * phi * (1 / Kf) * Rw * Rw);

  // output cursor: segment 0..4 = the requested times, 5.. = steady-state rounds of 1000 s
  std::vector<std::vector<double>> snap;
  std::uint64_t segment = 0, csv_at = 0;
  double segment_start = 0, before = 0;
  std::size_t steps = 0;
  checkpoint_schedule ckpt(o.checkpoint);
  if (!o.restart.empty()) {
    io::load_run_checkpoint(o.restart, sim, cf, [&](const io::archive_reader& r) {
      check_run(r, "flow_radial", o);
      segment = r.get_scalar<std::uint64_t>("run.segment");
      segment_start = r.get_scalar<double>("run.segment_start");
      before = r.get_scalar<double>("run.before");
      steps = std::size_t(r.get_scalar<std::uint64_t>("run.steps"));
      csv_at = r.get_scalar<std::uint64_t>("run.csv_bytes");
      snap = get_snapshots(r, "run.snapshots");
    });
    ckpt.resume(cf.flow_time());
    if (!o.quiet) std::fprintf(stderr, "flow_radial: restarted at t = %.9g s (%zu steps)\n", cf.flow_time(), steps);
  }
  const auto wcsv = series_csv(o.out + "/wellbore.csv", {"t_s", "P_w_Pa"}, !o.restart.empty(), csv_at);
  auto save = [&] {
    csv_at = csv_bytes(*wcsv);
    io::save_run_checkpoint(checkpoint_path(o), sim, cf, [&](io::archive_writer& w) {
      put_run(w, "flow_radial", o);
      w.put_scalar("run.segment", segment);
      w.put_scalar("run.segment_start", segment_start);
      w.put_scalar("run.before", before);
      w.put_scalar("run.steps", std::uint64_t(steps));
      w.put_scalar("run.csv_bytes", csv_at);
      put_snapshots(w, "run.snapshots", snap);
    });
  };
  const bool implicit = std::is_same_v<Solver, fl::implicit_solver<double>>;
  auto step_to = [&](double t_end, double ratio, double dt_max) {
    while (cf.flow_time() < t_end) {
      double h = implicit ? implicit_step(cf.flow_time(), 0.1, ratio, dt_max) : cf.stable_dt();
      const double rest = t_end - cf.flow_time();
      if (rest <= h * (1 + 1e-9)) h = rest;
      cf.flow_step(h);
      ++steps;
      if (implicit || steps % 20 == 0) wcsv->row(cf.flow_time(), cf.state().pressure[wb]);
      if (ckpt.due(steps, cf.flow_time())) save();
    }
  };
  // the requested times, then steady state: continue until the wellbore pressure changes by
  // < 1e-9 Pa/s x 1000 s; each steady round runs 1000 s from its start
  double pw_ss = cf.state().pressure[wb];
  for (; segment < times.size() + 200; ++segment) {
    if (segment < times.size()) {
      step_to(times[segment], 0.01, 200.0);
      snap.push_back(cf.state().pressure);
      segment_start = cf.flow_time();
      before = cf.state().pressure[wb];
      continue;
    }
    step_to(segment_start + 1000.0, 0.05, 1000.0);
    pw_ss = cf.state().pressure[wb];
    if (std::abs(pw_ss - before) < 1e-6 * std::abs(Pi - pw_ss)) break;
    segment_start = cf.flow_time();
    before = pw_ss;
  }
  const double k = an::radial_permeability(q_prod, net.thickness(), Pi - pw_ss, mu, Re, Rw);  // MODEL.md §10.5
  const auto& led = cf.state().ledger;
  const double mass_error = std::abs(led.imbalance()) / led.scale();

  std::vector<std::string> cols = {"domain", "R_D"};
  for (std::size_t j = 0; j < times.size(); ++j) cols.push_back("P_Pa_t" + std::to_string(j));
  {
    io::csv_writer pc(o.out + "/pressures.csv", cols);
    for (std::size_t j = 0; j < doms.size(); ++j) {
      std::vector<double> row = {double(doms[j]), rd[j]};
      for (const auto& s : snap) row.push_back(s[doms[j]]);
      pc.row(std::span<const double>(row));
    }
  }
  const an::radial_flow_series series(RDe, 400);
  json profiles = json::array();
  double worst = 0;
  for (std::size_t j = 0; j < times.size(); ++j) {
    const double tD = an::radial_flow_td(k, times[j], phi, mu, 1 / Kf, Rw);  // MODEL.md §10.4
    std::vector<double> sp, ap;
    for (std::size_t d = 0; d < doms.size(); ++d) {
      sp.push_back((Pi - snap[j][doms[d]]) / (Pi - pw_ss));
      ap.push_back(series.pd(rd[d], tD));
    }
    const auto e = error_norms(sp, ap);
    worst = std::max(worst, e.rms);
    const std::string name = "profile_" + std::to_string(j) + ".csv";
    io::csv_writer pc(o.out + "/" + name, {"R_D", "P_D_simulated", "P_D_analytical"});
    for (std::size_t d = 0; d < doms.size(); ++d) pc.row(rd[d], sp[d], ap[d]);
    json pj = json::object();
    pj["t_s"] = times[j];
    pj["t_D"] = tD;
    pj["rms_error"] = e.rms;
    pj["max_error"] = e.max;
    pj["csv"] = name;
    profiles.push_back(pj);
  }
  write_domains_vtp(o.out + "/domains.vtp", sim, cf);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  json s = json::object();
  s["example"] = "flow_radial";
  s["scheme"] = o.scheme;
  s["schedule"] = "flow_only";
  s["permeability_md"] = k / darcy_md;
  s["permeability_m2"] = k;
  s["steady_flow_rate_m3s"] = q_prod;
  s["steady_wellbore_pressure_Pa"] = pw_ss;
  s["profiles"] = profiles;
  s["max_rms_error"] = worst;
  s["mass_balance_relative_error"] = mass_error;
  s["domains"] = double(net.num_domains());
  s["held_domains"] = double(held);
  s["flow_steps"] = double(steps);
  json g = json::object();
  g["disc_radius_m"] = R;
  g["discs"] = double(sim.particles.size());
  g["R_e_m"] = Re;
  g["R_w_m"] = Rw;
  g["R_De"] = RDe;
  g["innermost_centre_radius_m"] = r_in;
  g["plug_radius_m"] = plug_radius;
  g["wellbore_pore_area_m2"] = net.volume(wb) / net.thickness();
  g["wellbore_storage_C_D"] = C_D;
  g["aperture_m"] = w;
  g["viscosity_Pa_s"] = mu;
  g["fluid_bulk_modulus_Pa"] = Kf;
  g["effective_bulk_modulus_Pa"] = cf.effective_bulk_modulus();
  g["porosity"] = phi;
  g["P_i_Pa"] = Pi;
  s["setup"] = g;
  s["wall_time_s"] = wall;
  // summary.json is made from this draft by main() at the very end (common/output_folder.hpp)
  const std::string summary = example_output::output_folder::draft_summary_in(o.out);
  write_json_atomic(summary, s);
  profiles_picture(summary, o.out + "/profiles.png", "R_D", o.quiet);
  const bool ok = worst < 0.03 && mass_error < 1e-9;
  if (!o.quiet)
    std::fprintf(stderr, "flow_radial: %s: %zu domains (%zu held), %zu steps, C_D = %.3g, P_w,ss = %.6g MPa, "
                 "k = %.5g md, worst RMS %.4f, mass balance %.2e, %.2f s: acceptance %s\n",
                 o.scheme.c_str(), net.num_domains(), held, steps, C_D, pw_ss / 1e6, k / darcy_md, worst,
                 mass_error, wall, ok ? "met" : "NOT met");
  return ok ? example_exit::done : example_exit::simulation_failed;  // acceptance not met: 3
}

}  // namespace

int main(int argc, char** argv) {
  extra_options xo;
  options o = parse(argc, argv, "flow_radial", [&](CLI::App& app) {
    app.add_option("--radius", xo.R, "disc radius of the square lattice [m]");
    app.add_flag_callback("--no-plug", [&] { xo.plug = false; }, "leave the wellbore open (no rigid plug disc)");
    app.add_option("--cut", xo.cut, "keep disc centres with r >= R_w - cut R [-]");
  });
  return example_exit::run_main("flow_radial", [&] {
    hfdem::require_positive("--radius", xo.R);
    hfdem::require_finite("--cut", xo.cut);
    o.run_text = run_options_text(o, "radius=" + option_number(xo.R) + " plug=" + (xo.plug ? "1" : "0") +
                                         " cut=" + option_number(xo.cut));
    return run_in_output_folder(o, "flow_radial", [&] {
      return o.scheme == "explicit" ? run<fl::explicit_solver<double>>(o, xo) : run<fl::implicit_solver<double>>(o, xo);
    });
  });
}
