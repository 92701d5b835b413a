// SPDX-License-Identifier: MIT
// SPEC §3 (R2) linear transient flow through a rigid 14 m x 14 m square disc packing
// (MODEL.md §8, §10.3, §10.5): left reservoir at P1 = P_i, right at P2 = 0, top/bottom closed;
// domain pressures at t = 67 ... 15067 s against the series P_D(x_D, t_D); permeability from
// the steady flow rate (Darcy); the same run with P_i = 8 MPa must give the same permeability.
//
//   build/examples/flow_linear --out out/flow_linear [--scheme explicit|implicit] [--quiet]
//                              [--checkpoint-every N|Ts] [--restart out/flow_linear/checkpoint.hfdem]
//
// --checkpoint-every writes DIR/checkpoint.hfdem (previous kept as .prev) every N flow steps or
// T fluid seconds: rigid discs, the coupling, which of the two runs, the output cursor
// (segment, snapshots, bytes of boundary_flow.csv) and the first run's results; --restart
// continues from it to the same end and the same summary.json (but wall_time_s).
//
// Writes DIR/summary.json, DIR/profile_<k>.csv (x_D, P_D simulated, P_D analytical, one row per
// domain), DIR/pressures.csv (every domain at every requested time), DIR/boundary_flow.csv,
// DIR/domains.vtp (end state), DIR/profiles.png.
#include <hfdem/analysis/linear_flow.hpp>
#include <hfdem/flow/aperture/constant_aperture.hpp>
#include <hfdem/flow/coupling.hpp>
#include <hfdem/flow/explicit_solver.hpp>
#include <hfdem/flow/implicit_solver.hpp>
#include <hfdem/io/csv.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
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
constexpr double side = 14.0;         // specimen [m]
constexpr double R = 0.25;            // disc radius [m]: 28 x 28 discs, outer centre lines 13.5 m apart
constexpr int n = 28;
constexpr double L = side - 2 * R;    // between the pressure boundaries (left/right centre lines) [m]
constexpr double A = side - 2 * R;    // network cross-section (between top/bottom centre lines) x 1 m [m^2]
constexpr double mu = 1.0, Kf = 1e9, phi = 0.2;
constexpr double darcy_md = 9.869233e-16;       // 1 md [m^2]
constexpr double k_target_md = 2.67e3;          // thesis order of magnitude, sets the aperture only
const std::vector<double> times = {67, 267, 667, 1467, 3067, 15067};

struct run_result {
  double k = 0, q = 0, mass_error = 0, wall = 0;
  std::size_t domains = 0, steps = 0;
  std::vector<json> profiles;
  double worst_rms = 0;
};

void put_result(io::archive_writer& w, const run_result& r) {
  w.put("run.first.values", std::vector<double>{r.k, r.q, r.mass_error, double(r.domains), double(r.steps), r.worst_rms});
  json pr = json::array();
  for (const auto& p : r.profiles) pr.push_back(p);
  w.put_string("run.first.profiles", pr.dump());
}
run_result get_result(const io::archive_reader& r) {
  const auto v = r.get<double>("run.first.values");
  if (v.size() != 6) throw io::checkpoint_error("hfdem: checkpoint '" + r.path() + "': bad 'run.first.values'");
  run_result rr;
  rr.k = v[0];
  rr.q = v[1];
  rr.mass_error = v[2];
  rr.domains = std::size_t(v[3]);
  rr.steps = std::size_t(v[4]);
  rr.worst_rms = v[5];
  const json pr = json::parse(r.get_string("run.first.profiles"));
  for (std::size_t k = 0; k < pr.size(); ++k) rr.profiles.push_back(pr[k]);
  return rr;
}

/// One run; `index` 0 (P_i = 5 MPa, writes files) or 1; `first` = run 0's result (kept in
/// run 1's checkpoints); `restart`: continue from o.restart.
template <class Solver>
run_result run(const options& o, double Pi, bool write, std::uint64_t index, const run_result* first, bool restart) {
  const auto t0 = std::chrono::steady_clock::now();
  sim_t sim;
  configure(sim, R);
  for (int iy = 0; iy < n; ++iy)
    for (int ix = 0; ix < n; ++ix) add_disc(sim, v2(R + 2 * R * ix, R + 2 * R * iy), R);
  // square network: k = w^3 / (24 R) (cubic law, L_p = 2R, one pipe per 2R of height)
  const double w = std::cbrt(24 * R * k_target_md * darcy_md);
  fl::coupling_params<double> cp{
      .fluid = {.bulk_modulus = Kf, .viscosity = mu, .pressure_floor = false},
      .initial_pressure = Pi,
      .gap_tolerance = 1e-6 * R,
      .storage_porosity = phi,
      .reservoir_pipe_length_scale = 0.5,
      .sides = {.left = fl::side_condition<double>::fixed(Pi),
                .right = fl::side_condition<double>::fixed(0.0),
                .bottom = fl::side_condition<double>::closed(),
                .top = fl::side_condition<double>::closed()},
  };
  fl::coupled_flow<sim_t, fl::constant_aperture, Solver> cf(sim, cp, {.aperture = w}, fl::flow_only{});
  const auto& net = cf.network();
  const int res_left = cf.reservoir_of(0), res_right = cf.reservoir_of(1);
  const double x_left = R;  // centre line of the left column = the left pressure boundary

  std::vector<std::size_t> doms;
  std::vector<double> xd;
  for (std::size_t d = 0; d < net.num_domains(); ++d) {
    doms.push_back(d);
    xd.push_back(std::clamp((net.centroid(d, std::span<const v2>(sim.particles.position)).x() - x_left) / L, 0.0, 1.0));
  }
  std::vector<std::vector<double>> snap;  // pressures at the requested times
  // output cursor: segment 0..5 = the requested times, 6.. = steady-state rounds of 500 s
  std::uint64_t segment = 0, csv_at = 0;
  double segment_start = 0;
  std::size_t steps = 0;
  checkpoint_schedule ckpt(o.checkpoint);
  if (restart) {
    io::load_run_checkpoint(o.restart, sim, cf, [&](const io::archive_reader& r) {
      check_run(r, "flow_linear", o);
      segment = r.get_scalar<std::uint64_t>("run.segment");
      segment_start = r.get_scalar<double>("run.segment_start");
      steps = std::size_t(r.get_scalar<std::uint64_t>("run.steps"));
      csv_at = r.get_scalar<std::uint64_t>("run.csv_bytes");
      snap = get_snapshots(r, "run.snapshots");
    });
    ckpt.resume(cf.flow_time());
    if (!o.quiet) std::fprintf(stderr, "flow_linear: run %d restarted at t = %.9g s (%zu steps)\n", int(index), cf.flow_time(), steps);
  }
  std::unique_ptr<io::csv_writer> flow_csv;
  if (write) flow_csv = series_csv(o.out + "/boundary_flow.csv", {"t_s", "q_in_left_m3s", "q_out_right_m3s"}, restart, csv_at);
  auto save = [&] {
    if (flow_csv) csv_at = csv_bytes(*flow_csv);
    io::save_run_checkpoint(checkpoint_path(o), sim, cf, [&](io::archive_writer& w) {
      put_run(w, "flow_linear", o);
      w.put_scalar("run.index", index);
      w.put_scalar("run.segment", segment);
      w.put_scalar("run.segment_start", segment_start);
      w.put_scalar("run.steps", std::uint64_t(steps));
      w.put_scalar("run.csv_bytes", csv_at);
      put_snapshots(w, "run.snapshots", snap);
      if (first) put_result(w, *first);
    });
  };
  const bool implicit = std::is_same_v<Solver, fl::implicit_solver<double>>;
  auto step_to = [&](double t_end, double ratio) {
    while (cf.flow_time() < t_end) {
      double h = implicit ? implicit_step(cf.flow_time(), 0.25, ratio, 500.0) : cf.stable_dt();
      const double rest = t_end - cf.flow_time();
      if (rest <= h * (1 + 1e-9)) h = rest;
      cf.flow_step(h);
      ++steps;
      if (flow_csv)
        flow_csv->row(cf.flow_time(), -cf.state().reservoir_flow_rate[res_left], cf.state().reservoir_flow_rate[res_right]);
      if (ckpt.due(steps, cf.flow_time())) save();
    }
  };
  // the requested times, then steady state: continue until inflow and outflow agree to 1e-10
  // (or t_D ~ 6); each steady round runs 500 s from its start
  double q_in = 0, q_out = 0;
  for (; segment < times.size() + 400; ++segment) {
    if (segment < times.size()) {
      step_to(times[segment], 0.01);
      snap.push_back(cf.state().pressure);
      segment_start = cf.flow_time();
      continue;
    }
    step_to(segment_start + 500.0, 0.05);
    segment_start = cf.flow_time();
    q_in = -cf.state().reservoir_flow_rate[res_left];
    q_out = cf.state().reservoir_flow_rate[res_right];
    if (std::abs(q_in - q_out) <= 1e-10 * std::abs(q_out)) break;
  }
  run_result rr;
  rr.q = 0.5 * (q_in + q_out);
  rr.k = an::darcy_linear_permeability(rr.q, A * net.thickness(), Pi - 0.0, mu, L);   // MODEL.md §10.5
  const auto& led = cf.state().ledger;
  rr.mass_error = std::abs(led.imbalance()) / led.scale();
  rr.domains = net.num_domains();
  rr.steps = steps;

  io::csv_writer* pcsv = nullptr;
  std::unique_ptr<io::csv_writer> pressures;
  if (write) {
    std::vector<std::string> cols = {"domain", "x_D"};
    for (double t : times) cols.push_back("P_Pa_t" + std::to_string(int(t)));
    pressures = std::make_unique<io::csv_writer>(o.out + "/pressures.csv", cols);
    pcsv = pressures.get();
    for (std::size_t m = 0; m < doms.size(); ++m) {
      std::vector<double> row = {double(doms[m]), xd[m]};
      for (const auto& s : snap) row.push_back(s[doms[m]]);
      pcsv->row(std::span<const double>(row));
    }
  }
  for (std::size_t k = 0; k < times.size(); ++k) {
    const double tD = an::linear_flow_td(rr.k, times[k], phi, mu, 1 / Kf, L);   // MODEL.md §10.3
    std::vector<double> sim_pd, ana_pd;
    for (std::size_t m = 0; m < doms.size(); ++m) {
      sim_pd.push_back((Pi - snap[k][doms[m]]) / (Pi - 0.0));
      ana_pd.push_back(an::linear_flow_pd(xd[m], tD));
    }
    const auto e = error_norms(sim_pd, ana_pd);
    rr.worst_rms = std::max(rr.worst_rms, e.rms);
    const std::string name = "profile_" + std::to_string(k) + ".csv";
    if (write) {
      io::csv_writer pc(o.out + "/" + name, {"x_D", "P_D_simulated", "P_D_analytical"});
      for (std::size_t m = 0; m < doms.size(); ++m) pc.row(xd[m], sim_pd[m], ana_pd[m]);
    }
    json pj = json::object();
    pj["t_s"] = times[k];
    pj["t_D"] = tD;
    pj["rms_error"] = e.rms;
    pj["max_error"] = e.max;
    pj["csv"] = name;
    rr.profiles.push_back(pj);
  }
  if (write) write_domains_vtp(o.out + "/domains.vtp", sim, cf);
  rr.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!o.quiet)
    std::fprintf(stderr, "flow_linear: P_i = %.0f MPa, %s: %zu domains, %zu pipes, %zu steps, k = %.5g md, "
                 "q = %.6g m3/s, worst RMS %.4f, mass balance %.2e, %.2f s\n",
                 Pi / 1e6, o.scheme.c_str(), net.num_domains(), net.num_pipes(), steps, rr.k / darcy_md, rr.q,
                 rr.worst_rms, rr.mass_error, rr.wall);
  return rr;
}

template <class Solver>
int main_for(const options& o) {
  const auto t0 = std::chrono::steady_clock::now();
  std::uint64_t start = 0;  // the run a restart continues
  run_result a;
  if (!o.restart.empty()) {
    const io::archive_reader r(o.restart, io::checkpoint_version);
    check_run(r, "flow_linear", o);
    start = r.get_scalar<std::uint64_t>("run.index");
    if (start == 1) a = get_result(r);
  }
  if (start == 0) a = run<Solver>(o, 5e6, true, 0, nullptr, !o.restart.empty());
  const run_result b = run<Solver>(o, 8e6, false, 1, &a, start == 1);
  json s = json::object();
  s["example"] = "flow_linear";
  s["scheme"] = o.scheme;
  s["schedule"] = "flow_only";
  s["permeability_md"] = a.k / darcy_md;
  s["permeability_m2"] = a.k;
  s["steady_flow_rate_m3s"] = a.q;
  s["permeability_md_second_run"] = b.k / darcy_md;
  s["steady_flow_rate_m3s_second_run"] = b.q;
  s["permeability_relative_difference"] = std::abs(a.k - b.k) / a.k;
  json profiles = json::array();
  for (const auto& p : a.profiles) profiles.push_back(p);
  s["profiles"] = profiles;
  json profiles_b = json::array();
  for (const auto& p : b.profiles) profiles_b.push_back(p);
  s["profiles_second_run"] = profiles_b;
  s["max_rms_error"] = a.worst_rms;
  s["max_rms_error_second_run"] = b.worst_rms;
  s["mass_balance_relative_error"] = std::max(a.mass_error, b.mass_error);
  s["domains"] = double(a.domains);
  s["flow_steps"] = double(a.steps);
  json g = json::object();
  g["specimen_m"] = side;
  g["disc_radius_m"] = R;
  g["boundary_distance_m"] = L;
  g["cross_section_m2"] = A;
  g["viscosity_Pa_s"] = mu;
  g["fluid_bulk_modulus_Pa"] = Kf;
  g["porosity"] = phi;
  g["aperture_m"] = std::cbrt(24 * R * k_target_md * darcy_md);
  g["P1_Pa"] = 5e6;
  g["P2_Pa"] = 0.0;
  g["P1_second_run_Pa"] = 8e6;
  s["setup"] = g;
  s["wall_time_s"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  // summary.json is made from this draft by main() at the very end (common/output_folder.hpp)
  const std::string summary = example_output::output_folder::draft_summary_in(o.out);
  write_json_atomic(summary, s);
  profiles_picture(summary, o.out + "/profiles.png", "x_D", o.quiet);
  const bool ok = a.worst_rms < 0.02 && b.worst_rms < 0.02 && std::abs(a.k - b.k) / a.k < 0.01 &&
                  std::max(a.mass_error, b.mass_error) < 1e-9;
  if (!o.quiet) std::fprintf(stderr, "flow_linear: acceptance %s\n", ok ? "met" : "NOT met");
  return ok ? example_exit::done : example_exit::simulation_failed;  // acceptance not met: 3
}

}  // namespace

int main(int argc, char** argv) {
  options o = parse(argc, argv, "flow_linear");
  o.run_text = run_options_text(o);
  return example_exit::run_main("flow_linear", [&] {
    return run_in_output_folder(o, "flow_linear", [&] {
      return o.scheme == "explicit" ? main_for<fl::explicit_solver<double>>(o) : main_for<fl::implicit_solver<double>>(o);
    });
  });
}
