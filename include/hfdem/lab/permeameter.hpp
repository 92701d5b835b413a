// SPDX-License-Identifier: MIT
/// \file A simulated steady-state permeameter and the aperture calibration built on it
/// (issue 4 item 7; MODEL.md §8.9, §10.5). The permeameter takes a ready 2D specimen (discs and
/// contacts as they are, e.g. bonded and confined by servo walls), builds the pore network on
/// a copy of the simulation (the caller's simulation is not touched: no pins, no forces), holds
/// the left boundary at `pressure` and the right one at 0 with the top and bottom sealed, and
/// solves the rigid network (flow_only, implicit solver) to steady state. Darcy (MODEL.md
/// §10.5) turns the steady flow rate into k = q mu L / (A dP), with L the distance between the
/// centre lines of the outer discs (the reservoirs sit there: reservoir_pipe_length_scale 0.5,
/// docs/flow.md) and A the specimen height times the thickness.
///
/// Calibration (MODEL.md §8.9): the closure law w = w0 F0 / (F + F0) with fixed contact forces
/// scales every aperture by w0, so k is proportional to w0^3 on a rigid network; contacts with no
/// compression take w0 + m_w g and break the exact scaling a little. The search is a secant on
/// (log w0, log k), started from w0 = (12 k s)^{1/3} with s = 2 R_mean, its first slope 3 (the
/// cubic law); it stops when |k / k_target - 1| <= tolerance. F0 defaults to the mean normal
/// force of the compressive disc–disc contacts (MODEL.md §8.9 "of the order of the mean contact
/// normal force at the in-situ stress").
#pragma once
#include <hfdem/core/error.hpp>
#include <hfdem/flow/aperture/per_joint_set.hpp>
#include <hfdem/flow/aperture/residual_closure.hpp>
#include <hfdem/flow/coupling.hpp>
#include <hfdem/flow/implicit_solver.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

namespace hfdem::lab {

/// 1 millidarcy [m^2] (SPEC.md units).
inline constexpr double millidarcy = 9.869233e-16;

/// Settings of the simulated permeameter.
struct permeameter_params {
  double pressure = 1e6;       ///< upstream (left) reservoir pressure [Pa], > 0; downstream 0
  double viscosity = 1e-3;     ///< mu [Pa s], > 0 (k does not depend on it)
  double bulk_modulus = 1e9;   ///< K_f [Pa], > 0 (steady state does not depend on it)
  double gap_tolerance = 1e-9; ///< unbonded contacts within this surface gap are pipes [m], >= 0
  double steady_dt = 1e12;     ///< backward-Euler step [s], > 0: so long that one step is steady
  int max_steps = 20;          ///< steady-state steps at most [-], >= 1
  double steady_tolerance = 1e-9;  ///< |q_in - q_out| / q_out that counts as steady [-], > 0
  void validate() const {
    require_positive("pressure", pressure);
    require_positive("viscosity", viscosity);
    require_positive("bulk_modulus", bulk_modulus);
    require_non_negative("gap_tolerance", gap_tolerance);
    require_positive("steady_dt", steady_dt);
    if (max_steps < 1) throw_invalid("max_steps", max_steps, "[1, inf)");
    require_positive("steady_tolerance", steady_tolerance);
  }
};

/// What the permeameter measured.
struct permeameter_result {
  double permeability = 0;  ///< k [m^2]
  double permeability_md = 0;  ///< k [md]
  double flow_rate = 0;     ///< steady q [m^3/s] (mean of inflow and outflow)
  double length = 0;        ///< L [m] between the reservoir lines
  double area = 0;          ///< A [m^2]
  double mean_aperture = 0; ///< mean pipe aperture [m]
  std::size_t domains = 0, pipes = 0;
};

/// Mean radius of the discs [m].
template <class Sim>
double mean_radius(const Sim& sim) {
  double s = 0;
  for (std::size_t i = 0; i < sim.particles.size(); ++i) s += double(sim.particles.radius[i]);
  return sim.particles.size() ? s / double(sim.particles.size()) : 0.0;
}

/// Mean normal force of the compressive disc–disc contacts [N] (0 when none).
template <class Sim>
double mean_compressive_force(const Sim& sim) {
  double s = 0;
  std::size_t n = 0;
  for (std::size_t c = 0; c < sim.contacts.size(); ++c)
    if (sim.contacts.fn[c] > 0) {
      s += double(sim.contacts.fn[c]);
      ++n;
    }
  return n ? s / double(n) : 0.0;
}

/// \brief Steady-state permeameter on a copy of `sim` (see the file comment). Box [x0, x1] x
/// [y0, y1] [m] = the specimen (vessel walls); Law = the aperture law with params lp.
template <class Law, class Sim>
permeameter_result measure_permeability(const Sim& sim, double x0, double x1, double y0, double y1,
                                        const typename Law::params& lp, const permeameter_params& p = {}) {
  p.validate();
  lp.validate();
  if (!(x1 > x0 && y1 > y0)) throw_invalid("permeameter box width", x1 - x0, "(0, inf) and height > 0");
  Sim copy = sim;
  copy.event_clock = nullptr;
  flow::coupling_params<double> cp{
      .fluid = {.bulk_modulus = p.bulk_modulus, .viscosity = p.viscosity, .pressure_floor = false},
      .initial_pressure = 0,
      .gap_tolerance = p.gap_tolerance,
      .reservoir_pipe_length_scale = 0.5,
      .apply_forces = false,
      .sides = {.left = flow::side_condition<double>::fixed(p.pressure),
                .right = flow::side_condition<double>::fixed(0.0),
                .bottom = flow::side_condition<double>::closed(),
                .top = flow::side_condition<double>::closed()},
  };
  // steady-state steps (steady_dt far above the explicit step): the direct solve, which pcg
  // would fall back to anyway (flow/implicit_solver.hpp)
  flow::coupled_flow<Sim, Law, flow::implicit_solver<double>> cf(copy, cp, lp, flow::flow_only{},
                                                                 flow::implicit_params<double>{.method = flow::implicit_method::direct});
  const int left = cf.reservoir_of(0), right = cf.reservoir_of(1);
  if (left < 0 || right < 0) throw simulation_error("hfdem: permeameter: no pipe reaches the left or right side");
  double q_in = 0, q_out = 0;
  for (int s = 0; s < p.max_steps; ++s) {
    cf.flow_step(p.steady_dt);
    q_in = -cf.state().reservoir_flow_rate[std::size_t(left)];
    q_out = cf.state().reservoir_flow_rate[std::size_t(right)];
    if (std::abs(q_in - q_out) <= p.steady_tolerance * std::abs(q_out)) break;
  }
  permeameter_result r;
  const double rbar = mean_radius(sim);
  r.flow_rate = 0.5 * (q_in + q_out);
  r.length = (x1 - x0) - 2 * rbar;                // between the outer discs' centre lines
  r.area = (y1 - y0) * double(sim.particles.thickness);
  r.permeability = r.flow_rate * p.viscosity * r.length / (r.area * p.pressure);  // Darcy, MODEL.md §10.5
  r.permeability_md = r.permeability / millidarcy;
  const auto& w = cf.state().aperture;
  double ws = 0;
  for (double a : w) ws += a;
  r.mean_aperture = w.empty() ? 0.0 : ws / double(w.size());
  r.domains = cf.network().num_domains();
  r.pipes = cf.network().num_pipes();
  return r;
}

/// What the fracture permeameter measured.
struct fracture_permeameter_result {
  double permeability = 0;         ///< k_f [m^2], Darcy over the fracture's cross-section w_h t
  double permeability_md = 0;      ///< k_f [md]
  double hydraulic_aperture = 0;   ///< w_h [m] the cross-section is taken with
  permeameter_result with_fracture{};     ///< the specimen with the fracture's pipes at w_f
  permeameter_result without_fracture{};  ///< the same specimen, the fracture's pipes on the base law
};

/// \brief Permeability of one natural fracture (joint set `set`) lying along the flow: the
/// permeameter runs twice on the same specimen, with the set's pipes at their fracture aperture
/// (lp) and with them on the base law (the matrix alone), and the fracture's share of the flow is
/// its Darcy permeability over its own cross-section: k_f = (k_with - k_without) H / w_h, H the
/// specimen height (flow/fracture_permeability.hpp; docs/flow.md "Natural-fracture permeability").
template <class BaseLaw, class Sim>
fracture_permeameter_result measure_fracture_permeability(const Sim& sim, double x0, double x1, double y0, double y1,
                                                          const typename flow::per_joint_set<BaseLaw>::params& lp,
                                                          std::size_t set, double hydraulic_aperture,
                                                          const permeameter_params& p = {}) {
  require_positive("hydraulic_aperture", hydraulic_aperture);
  if (set >= lp.fracture_aperture.size() || !(lp.fracture_aperture[set] > 0))
    throw_invalid("fracture_aperture of the measured set", set < lp.fracture_aperture.size() ? lp.fracture_aperture[set] : 0.0,
                  "(0, 1) m: the measured joint set needs a fracture aperture");
  using law = flow::per_joint_set<BaseLaw>;
  fracture_permeameter_result r;
  r.hydraulic_aperture = hydraulic_aperture;
  r.with_fracture = measure_permeability<law>(sim, x0, x1, y0, y1, lp, p);
  typename law::params matrix_only = lp;
  matrix_only.fracture_aperture[set] = 0;
  r.without_fracture = measure_permeability<law>(sim, x0, x1, y0, y1, matrix_only, p);
  r.permeability = (r.with_fracture.permeability - r.without_fracture.permeability) * (y1 - y0) / hydraulic_aperture;
  r.permeability_md = r.permeability / millidarcy;
  return r;
}

/// Settings of the aperture calibration.
struct aperture_calibration_params {
  double target_permeability = 0.02 * millidarcy;  ///< k_target [m^2], > 0
  double half_closure_force = 0;   ///< F0 [N]; 0 = the mean compressive contact force, >= 0
  double tension_multiplier = 1.0; ///< m_w [-] in [0, 1] (broken bonds open as w0 + m_w g)
  double initial_aperture = 0;     ///< first w0 [m]; 0 = (12 k s)^{1/3}, s = 2 R_mean (MODEL.md §8.9), >= 0
  double tolerance = 0.01;         ///< |k / k_target - 1| that ends the search [-], > 0
  int max_runs = 8;                ///< permeameter runs at most [-], >= 1
  permeameter_params permeameter{};
  void validate() const {
    require_positive("target_permeability", target_permeability);
    require_non_negative("half_closure_force", half_closure_force);
    require_closed("tension_multiplier", tension_multiplier, 0.0, 1.0);
    require_non_negative("initial_aperture", initial_aperture);
    require_positive("tolerance", tolerance);
    if (max_runs < 1) throw_invalid("max_runs", max_runs, "[1, inf)");
    permeameter.validate();
  }
};

/// One permeameter run of the search.
struct calibration_run {
  double residual_aperture = 0;  ///< w0 tried [m]
  double permeability = 0;       ///< k measured [m^2]
};

/// Outcome of the calibration: the aperture law parameters and the search history.
struct aperture_calibration {
  flow::residual_closure::params law{};
  double permeability = 0;      ///< k of the returned law [m^2]
  double relative_error = 0;    ///< k / k_target - 1 [-]
  bool converged = false;
  std::vector<calibration_run> runs;
  permeameter_result last{};
};

/// \brief Finds w0 so that measure_permeability(residual_closure) gives the target (file comment).
template <class Sim>
aperture_calibration calibrate_aperture(const Sim& sim, double x0, double x1, double y0, double y1,
                                        const aperture_calibration_params& p) {
  p.validate();
  const double kt = p.target_permeability;
  double f0 = p.half_closure_force > 0 ? p.half_closure_force : mean_compressive_force(sim);
  if (!(f0 > 0)) f0 = 1.0;  // no compressive contact: F0 plays no role, any positive value
  const double s = 2 * mean_radius(sim);
  double w = p.initial_aperture > 0 ? p.initial_aperture : std::cbrt(12 * kt * s);  // MODEL.md §8.9
  aperture_calibration out;
  double slope = 3;  // d log k / d log w0 of the cubic law
  for (int run = 0; run < p.max_runs; ++run) {
    const flow::residual_closure::params lp{.residual_aperture = w, .half_closure_force = f0,
                                            .tension_multiplier = p.tension_multiplier};
    out.last = measure_permeability<flow::residual_closure>(sim, x0, x1, y0, y1, lp, p.permeameter);
    const double k = out.last.permeability;
    if (!(k > 0)) throw simulation_error("hfdem: calibrate_aperture: the permeameter measured no flow");
    out.runs.push_back({w, k});
    out.law = lp;
    out.permeability = k;
    out.relative_error = k / kt - 1;
    if (std::abs(out.relative_error) <= p.tolerance) {
      out.converged = true;
      break;
    }
    const std::size_t n = out.runs.size();
    if (n >= 2) {  // secant slope on (log w0, log k)
      const auto& a = out.runs[n - 2];
      const auto& b = out.runs[n - 1];
      const double dl = std::log(b.residual_aperture / a.residual_aperture);
      if (std::abs(dl) > 1e-12) slope = std::clamp(std::log(b.permeability / a.permeability) / dl, 0.5, 6.0);
    }
    w *= std::exp(std::log(kt / k) / slope);
  }
  return out;
}

}  // namespace hfdem::lab
