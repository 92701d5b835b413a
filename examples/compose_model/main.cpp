// SPDX-License-Identifier: MIT
// compose_model: the page to copy. A model composed from the library's policies (viscous
// mass-proportional damping instead of the default local damping, and a fixed step) runs a small
// coupled injection: fluid pumped at a constant rate Q into the central pore of a bonded square
// lattice of discs whose sides are sealed (flow/coupling.hpp, MODEL.md §8). Storage alone
// (MODEL.md §8.4 eq. 4-5, no outflow) gives the volume-weighted mean pore pressure
//   dP/dt = K_f Q / V          (V = pore volume, K_f = fluid bulk modulus),
// and the fluid mass balance Q t = sum_d V_d P_d / K_f + (V(t) - V(0)) (pore dilation). Writes
// DIR/summary.json (both checks; tests/examples/check_compose_model.py reads them).
//   compose_model --out DIR [--rate m^2/s] [--time s] [--overwrite]
// Exit status, validation, the lock of DIR and --overwrite: docs/failure.md.
#include <CLI/CLI.hpp>

#include <hfdem/flow/aperture/residual_closure.hpp>
#include <hfdem/flow/coupling.hpp>
#include <hfdem/flow/implicit_solver.hpp>
#include <hfdem/model/simulation.hpp>

#include "exit_codes.hpp"
#include "json_output.hpp"
#include "output_folder.hpp"

#include <cmath>
#include <cstdio>
#include <numeric>
#include <string>

using namespace hfdem;

// ---- the model: one struct of policy slots; every slot not named keeps its default --------
struct viscous_rock : default_policies<dim2, double> {
  // Global viscous damping F_d = -c m v (Cundall & Strack 1979) instead of local damping 0.7.
  using damping = integrate::viscous_damping;
  using timestep = integrate::fixed_timestep;  // dt set below, under the critical step
};

// ---- the specimen: n x n bonded discs of radius R, centres (R + 2R i, R + 2R j) -------------
void build_lattice(simulation<viscous_rock>& sim, int n, double R) {
  const double emod = 30e9, rho = 2650;  // a stiff rock [Pa], [kg/m^3]
  sim.settings.contact.contact = {.emod = emod, .kratio = 1.0, .fric = 0.5};
  sim.settings.contact.bond = {.pb_emod = emod, .pb_kratio = 1.0, .pb_ten = 1e12, .pb_coh = 1e12, .pb_fa = 30};
  // critical step 2 sqrt(m / k) with k ~ 2 emod t (contact + bond): take a tenth of it
  const double m = rho * 3.14159265358979 * R * R, omega = std::sqrt(2 * emod / m);
  sim.settings.timestep.dt = 0.2 / omega;
  sim.settings.damping.coefficient = 0.2 * omega;  // c [1/s]: a fifth of the contact frequency
  sim.settings.contact_margin = 1e-6 * R;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) sim.particles.add(vec<dim2, double>(R + 2 * R * i, R + 2 * R * j), R, rho);
  rng g(1);
  sim.install_bonds(g, 1e-6 * R);  // bond every touching pair
}

using viscous_sim = simulation<viscous_rock>;
using injection = flow::coupled_flow<viscous_sim, flow::residual_closure, flow::implicit_solver<double>>;

int main(int argc, char** argv) {
  CLI::App app{"Compose a model from policies and inject fluid into a bonded disc lattice"};
  std::string out;
  double rate = 1.4e-4, duration = 1.0;
  bool overwrite = false;
  app.add_option("--out", out, "output directory")->required();
  app.add_option("--rate", rate, "injection rate Q per metre of thickness [m^2/s], > 0");
  app.add_option("--time", duration, "injection time [s], in (0, 100]");
  app.add_flag("--overwrite", overwrite, "clear a non-empty --out of an earlier run first (docs/failure.md)");
  if (const int rc = example_exit::parse(app, argc, argv); rc != example_exit::go_on) return rc;
  return example_exit::run_main("compose_model", [&] {
    require_positive("--rate", rate);
    if (!(duration > 0 && duration <= 100)) throw_invalid("--time", duration, "(0, 100]");
    const example_output::output_folder folder(out, "compose_model", {.overwrite = overwrite});

    const int n = 10;
    const double R = 0.01, Kf = 2e7;  // 20 cm patch; a fluid far more compressible than the pores
    viscous_sim sim;
    build_lattice(sim, n, R);
    flow::coupling_params<double> cp{.fluid = {.bulk_modulus = Kf, .viscosity = 1e-3},
                                     .gap_tolerance = 1e-6 * R,
                                     .sides = {.left = flow::side_condition<double>::closed(),
                                               .right = flow::side_condition<double>::closed(),
                                               .bottom = flow::side_condition<double>::closed(),
                                               .top = flow::side_condition<double>::closed()},
                                     .wellbore_point = vec<dim2, double>(n * R, n * R),  // the central pore
                                     .wellbore_rate = rate};
    injection cf(sim, cp, {.residual_aperture = 2e-5, .half_closure_force = 1e4}, flow::sub_cycled{.n_mech = 20});

    const auto& st = cf.state();
    auto pore_volume = [&] { return std::accumulate(st.last_volume.begin(), st.last_volume.end(), 0.0); };
    auto stored = [&] {  // sum_d V_d P_d: the fluid compressed into the pores, times K_f
      double s = 0;
      for (std::size_t d = 0; d < st.pressure.size(); ++d) s += st.last_volume[d] * st.pressure[d];
      return s;
    };
    const double V0 = pore_volume();  // the undeformed lattice (flow_state starts from the network's volumes)
    const int steps = int(std::ceil(duration / 0.01));
    const double dtf = duration / steps;
    bool monotone = true;
    double mean_prev = stored() / V0, well_prev = st.pressure[cf.wellbore()];
    for (int k = 0; k < steps; ++k) {
      cf.advance(dtf);
      const double mean = stored() / pore_volume(), well = st.pressure[cf.wellbore()];
      monotone = monotone && mean > mean_prev && well > well_prev;
      mean_prev = mean, well_prev = well;
    }
    const double t = cf.flow_time(), V = pore_volume();
    const double analytic_rate = Kf * rate / V0, measured_rate = stored() / V / t;
    const double balance = stored() / Kf + (V - V0);  // should equal Q t

    example_json::json j = example_json::json::object();
    j["model"] = "default_policies<dim2> with damping = viscous_damping, timestep = fixed_timestep";
    j["discs"] = double(sim.particles.size());
    j["bonds"] = double(sim.bond_count());
    j["domains"] = double(cf.network().num_domains());
    j["bonds_broken"] = double(sim.cracks.events.size());
    j["rate_m2_s"] = rate;
    j["time_s"] = t;
    j["fluid_bulk_modulus_Pa"] = Kf;
    j["pore_volume_initial_m3"] = V0;
    j["pore_dilation_fraction"] = (V - V0) / V0;
    j["wellbore_pressure_MPa"] = st.pressure[cf.wellbore()] / 1e6;
    j["mean_pressure_MPa"] = stored() / V / 1e6;
    j["pressure_rise_monotone"] = monotone;
    j["mean_pressure_rate_Pa_s"] = measured_rate;
    j["storage_only_rate_Pa_s"] = analytic_rate;  // K_f Q / V
    j["rate_ratio"] = measured_rate / analytic_rate;
    j["injected_m3"] = st.ledger.injected;
    j["mass_balance_relative_error"] = (balance - rate * t) / (rate * t);
    j["ledger_imbalance_relative"] = st.ledger.imbalance() / st.ledger.scale();
    example_json::write_json_atomic(folder.draft_summary(), j);
    folder.commit_summary();
    std::printf("compose_model: %zu discs, %zu domains, P_well %.3f MPa, mean %.3f MPa after %.2f s; "
                "dP/dt %.4g Pa/s (storage only K_f Q / V: %.4g), mass balance error %.2e\n",
                sim.particles.size(), cf.network().num_domains(), st.pressure[cf.wellbore()] / 1e6,
                stored() / V / 1e6, t, measured_rate, analytic_rate, (balance - rate * t) / (rate * t));
    return int(example_exit::done);
  });
}
