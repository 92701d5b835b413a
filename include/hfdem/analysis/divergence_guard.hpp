// SPDX-License-Identifier: MIT
/// \file Divergence guards of a coupled injection run (issue 23 item 3): checks, after every
/// flow step, that the state is still one the physics allows, so a run whose finite numbers have
/// run away stops with a simulation_error (examples: exit status 3) naming the guard, the flow
/// step, the time, the quantity, its value and the limit, instead of ending "stabilised" with
/// nonsense. NaN is caught earlier (model/simulation.hpp); these guards catch finite divergence.
///
/// Every limit is a multiple of one reference pressure, the Kirsch bound of the wellbore wall
/// (MODEL.md §10.2, Hubbert-Willis): at the wall of a circular hole in a plate under far-field
/// stresses sigma_H >= sigma_h the hoop stress is 3 sigma_h - sigma_H - P_w at its least and
/// 3 sigma_H - sigma_h - P_w at its most, so a wellbore pressure
///
///     P_ref = 3 max(sigma_H, sigma_h) - min(sigma_H, sigma_h) + T
///
/// puts the whole wall in tension beyond the tensile strength T: the wall has broken, in any
/// direction, before the wellbore pressure reaches P_ref (a notch, a weak bond or a fluid-filled
/// fracture only lowers it; after breakdown the pressure falls towards sigma_h).
///
/// - `pressure`: P_w > pressure_factor P_ref (default 20). Unconfined, P_ref is T alone, and a
///   DEM specimen's breakdown lies well above its macroscopic T (the 3 cm unstressed mortar of
///   tests/scenarios/test_hf_breakdown_model.cpp breaks down at 20.1 MPa = 5.7 P_ref); 20 leaves a
///   factor 3.5 over that and catches pressures no rock holds.
/// - `pressure rise` (off by default, pressure_rise_fraction = 0): P_w rises by more than
///   pressure_rise_fraction P_ref in one flow step. The staggered coupling is quasi-static
///   (MODEL.md §8.8): the mechanics follow the pressure only if it changes little in a flow
///   step (issue 23: pressure_step = 1e8 Pa gave a "breakdown" of 148 MPa in two steps, a rise
///   of 3.9 P_ref on the first). No default separates that from normal runs: the unstressed
///   mortar above rises by 5.7 P_ref in one step at its breakdown, the five R3 samples by at
///   most 0.053 P_ref. The examples refuse such a pressure_step up front (P_b / 20 at most).
///   Falls are not limited: at breakdown the pressure may drop by P_ref in a step.
/// - `wall stress`: |sigma_wall - sigma_target| > wall_stress_factor P_ref for the mean stress of
///   either pair of servo walls (boundary/servo.hpp). Quasi-statically the fluid adds at most
///   its own pressure (<= P_w) to the stress a wall carries; default 3: three times the largest
///   pressure the wellbore can hold, far above any servo lag.
/// - `bond breakage`: more than bond_break_fraction of the bonds intact before a flow step break
///   in it (default 0.2). A hydraulic fracture is a line of broken bonds: across the whole
///   specimen it is of the order of sqrt(N) of the ~2N bonds of N discs (a few % at the coarse
///   resolution, over the whole run); a fifth of the specimen failing in one flow step is the
///   specimen being blown apart.
/// - `force ratio`: the network force ratio after the mechanical sub-steps above
///   force_ratio_limit (default 10; specimen::network_force_ratio: the mean unbalanced force over
///   the mean contact force). At 1 the unbalanced forces are as large as the forces in the
///   contacts; ten times that is no longer a quasi-static state.
/// - `mass ledger`: |injected + void - storage - outflow| > ledger_tolerance x injected for the
///   wellbore (hydraulic_fracture.hpp ledger; default 1e-3, the solver keeps it to round-off).
///
/// The defaults are met by every normal run (docs/failure.md lists what was measured);
/// `enabled = false` switches all guards off.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>

#include "hfdem/core/error.hpp"

namespace hfdem::analysis {

/// Limits of the divergence guards (file comment). Dimensionless multiples of P_ref or fractions.
struct divergence_limits {
  bool enabled = true;               ///< false: no guard checks
  double pressure_factor = 20;       ///< P_w <= this x P_ref [-], > 1
  double pressure_rise_fraction = 0;  ///< rise of P_w in one flow step <= this x P_ref [-], >= 0; 0 = no check
  double wall_stress_factor = 3;     ///< |sigma_wall - target| <= this x P_ref [-], > 0
  double bond_break_fraction = 0.2;  ///< bonds broken in one flow step / bonds intact before it [-], (0, 1]
  double force_ratio_limit = 10;     ///< network force ratio after the mechanical sub-steps [-], > 0
  double ledger_tolerance = 1e-3;    ///< wellbore mass-ledger error / injected volume [-], > 0

  void validate() const {
    require_finite("divergence.pressure_factor", pressure_factor);
    if (!(pressure_factor > 1)) throw_invalid("divergence.pressure_factor", pressure_factor, "(1, inf)");
    require_non_negative("divergence.pressure_rise_fraction", pressure_rise_fraction);
    require_finite("divergence.pressure_rise_fraction", pressure_rise_fraction);
    require_positive("divergence.wall_stress_factor", wall_stress_factor);
    require_finite("divergence.wall_stress_factor", wall_stress_factor);
    if (!(bond_break_fraction > 0 && bond_break_fraction <= 1))
      throw_invalid("divergence.bond_break_fraction", bond_break_fraction, "(0, 1]");
    require_positive("divergence.force_ratio_limit", force_ratio_limit);
    require_finite("divergence.force_ratio_limit", force_ratio_limit);
    require_positive("divergence.ledger_tolerance", ledger_tolerance);
    require_finite("divergence.ledger_tolerance", ledger_tolerance);
  }
};

/// P_ref = 3 max(sigma_H, sigma_h) - min(sigma_H, sigma_h) + T [Pa] (file comment; Kirsch,
/// MODEL.md §10.2), at least T. Compressive stresses positive.
inline double kirsch_reference_pressure(double sigma_H, double sigma_h, double tensile_strength) {
  const double hi = std::max(sigma_H, sigma_h), lo = std::min(sigma_H, sigma_h);
  return std::max(3 * hi - lo + tensile_strength, tensile_strength);
}

/// What the guards are measured against: the servo targets and P_ref.
struct divergence_reference {
  double sigma_x_target = 0;      ///< [Pa]
  double sigma_y_target = 0;      ///< [Pa]
  double reference_pressure = 0;  ///< P_ref [Pa], > 0
};

/// The state after one flow step.
struct flow_step_state {
  std::uint64_t step = 0;            ///< flow step (from 1)
  double time = 0;                   ///< flow time [s]
  double wellbore_pressure = 0;      ///< [Pa]
  double pressure_rise = 0;          ///< P_w after the step - P_w before it [Pa]
  double sigma_x = 0, sigma_y = 0;   ///< mean wall stresses [Pa]
  std::size_t intact_before = 0;     ///< bonds intact before the step
  std::size_t broken = 0;            ///< bonds broken in the step
  double force_ratio = 0;            ///< network force ratio after the mechanical sub-steps [-]
  double injected = 0;               ///< cumulative injected volume [m^3]
  double ledger_error = 0;           ///< injected + void - storage - outflow [m^3]
};

namespace detail {
[[noreturn]] inline void divergence_tripped(const char* guard, const flow_step_state& s, const std::string& what) {
  char head[160];
  std::snprintf(head, sizeof head, "hfdem: divergence guard '%s' stopped the run at flow step %llu, t = %.6g s: ",
                guard, static_cast<unsigned long long>(s.step), s.time);
  throw simulation_error(std::string(head) + what);
}
template <class... A>
std::string fmt(const char* f, A... a) {
  char buf[320];
  std::snprintf(buf, sizeof buf, f, a...);
  return buf;
}
}  // namespace detail

/// Throws simulation_error when a guard of `lim` is exceeded by `s` (file comment).
inline void check_divergence(const divergence_limits& lim, const divergence_reference& ref, const flow_step_state& s) {
  if (!lim.enabled) return;
  const double pref = ref.reference_pressure;
  if (std::abs(s.wellbore_pressure) > lim.pressure_factor * pref)
    detail::divergence_tripped(
        "pressure", s,
        detail::fmt("wellbore pressure %.6g Pa exceeds pressure_factor %g x P_ref %.6g Pa = %.6g Pa "
                    "(P_ref = 3 max(sigma_H, sigma_h) - min(sigma_H, sigma_h) + T)",
                    s.wellbore_pressure, lim.pressure_factor, pref, lim.pressure_factor * pref));
  if (lim.pressure_rise_fraction > 0 && s.pressure_rise > lim.pressure_rise_fraction * pref)
    detail::divergence_tripped(
        "pressure rise", s,
        detail::fmt("wellbore pressure rose by %.6g Pa in one flow step (to %.6g Pa), more than "
                    "pressure_rise_fraction %g x P_ref %.6g Pa = %.6g Pa: the flow step is far too long for the "
                    "quasi-static mechanics",
                    s.pressure_rise, s.wellbore_pressure, lim.pressure_rise_fraction, pref,
                    lim.pressure_rise_fraction * pref));
  const double wall = lim.wall_stress_factor * pref;
  const char* names[2] = {"sigma_x", "sigma_y"};
  const double got[2] = {s.sigma_x, s.sigma_y}, want[2] = {ref.sigma_x_target, ref.sigma_y_target};
  for (int k = 0; k < 2; ++k)
    if (std::abs(got[k] - want[k]) > wall)
      detail::divergence_tripped(
          "wall stress", s,
          std::string(names[k]) +
              detail::fmt(" = %.6g Pa is off its servo target %.6g Pa by more than wall_stress_factor %g x P_ref = %.6g Pa",
                          got[k], want[k], lim.wall_stress_factor, wall));
  if (s.broken > 0 && double(s.broken) > lim.bond_break_fraction * double(s.intact_before))
    detail::divergence_tripped(
        "bond breakage", s,
        detail::fmt("%.0f of the %.0f bonds intact before the step broke in it, more than bond_break_fraction %g "
                    "(%.0f bonds)",
                    double(s.broken), double(s.intact_before), lim.bond_break_fraction,
                    lim.bond_break_fraction * double(s.intact_before)));
  if (!(s.force_ratio <= lim.force_ratio_limit))
    detail::divergence_tripped("force ratio", s,
                               detail::fmt("network force ratio %.6g after the mechanical sub-steps exceeds "
                                           "force_ratio_limit %g",
                                           s.force_ratio, lim.force_ratio_limit));
  if (s.injected > 0 && !(std::abs(s.ledger_error) <= lim.ledger_tolerance * s.injected))
    detail::divergence_tripped(
        "mass ledger", s,
        detail::fmt("wellbore ledger error %.6g m^3 (injected + void - storage - outflow) exceeds ledger_tolerance "
                    "%g x injected %.6g m^3",
                    s.ledger_error, lim.ledger_tolerance, s.injected));
}

/// \brief The largest value each guard's quantity took over a run, in the guard's own measure
/// (the one check_divergence compares with its limit): how far a normal run stays from being
/// stopped (docs/failure.md lists them for the R3 samples, the isotropic series and what the
/// examples write to summary.json as `divergence_margins`).
struct divergence_margins {
  double pressure = 0;       ///< max P_w / P_ref [-] (limit pressure_factor)
  double pressure_rise = 0;  ///< max rise of P_w in one flow step / P_ref [-] (limit pressure_rise_fraction)
  double wall_stress = 0;    ///< max |sigma_wall - target| / P_ref [-] (limit wall_stress_factor)
  double bond_breakage = 0;  ///< max bonds broken in a step / bonds intact before it [-] (limit bond_break_fraction)
  std::size_t most_broken = 0;  ///< the most bonds broken in one flow step [-]
  double force_ratio = 0;    ///< max network force ratio after the mechanical sub-steps [-] (limit force_ratio_limit)
  double ledger = 0;         ///< max |ledger error| / injected [-] (limit ledger_tolerance)

  /// Takes the state after one flow step into the maxima.
  void observe(const divergence_reference& ref, const flow_step_state& s) {
    const double pref = ref.reference_pressure;
    pressure = std::max(pressure, std::abs(s.wellbore_pressure) / pref);
    pressure_rise = std::max(pressure_rise, s.pressure_rise / pref);
    wall_stress = std::max({wall_stress, std::abs(s.sigma_x - ref.sigma_x_target) / pref,
                            std::abs(s.sigma_y - ref.sigma_y_target) / pref});
    if (s.intact_before > 0) bond_breakage = std::max(bond_breakage, double(s.broken) / double(s.intact_before));
    most_broken = std::max(most_broken, s.broken);
    force_ratio = std::max(force_ratio, s.force_ratio);
    if (s.injected > 0) ledger = std::max(ledger, std::abs(s.ledger_error) / s.injected);
  }
};

}  // namespace hfdem::analysis
