// SPDX-License-Identifier: MIT
/// \file explicit_solver, a PoreFlowSolver: the thesis' explicit (Jacobi) pressure update of
/// every free domain from the old pressures (MODEL.md §8.4, thesis eq. 4-5):
///
///   dP_d = K_f / V_d ( dt sum_j q_jd + Q_src,d dt - dV_d ),   q_ij = C_ij (P_i - P_j)
///
/// with the stable step (MODEL.md §8.7, Gershgorin bound, exact for a regular network's
/// checkerboard mode):  dt_f = S.F. min_{d free} V_d / (K_f sum_j C_dj).
///
/// Step-size policy (documented choice): a requested dt above stable_dt() is split into
/// n = ceil(dt / stable_dt) equal sub-steps with fixed conductances and the mechanical volume
/// change dV spread evenly (`sub_cycle = true`, default), or refused with simulation_error
/// (`sub_cycle = false`). Fixed-pressure domains are not updated (their pressure is "reset").
/// The optional floor P >= 0 (fluid_params::pressure_floor) is applied after each sub-step and
/// the fluid volume it creates is booked in mass_ledger::floor_added; floor_added() gives the
/// same volume per domain for the last step() (e.g. the cavitation void of one domain).
#pragma once
#include <hfdem/core/error.hpp>
#include <hfdem/core/scalar.hpp>
#include <hfdem/flow/domain_network.hpp>
#include <hfdem/flow/flow_state.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <span>
#include <string>
#include <vector>

namespace hfdem::flow {

template <Scalar S = double>
struct explicit_params {
  S safety_factor = S(0.5);  ///< S.F. [-] > 0 applied to the critical step (use 0.5–0.8, MODEL.md §8.7)
  bool sub_cycle = true;     ///< split a too-long step (true) or throw simulation_error (false)
  void validate() const { require_positive("safety_factor", double(safety_factor)); }
};

template <Scalar S = double>
class explicit_solver {
 public:
  /// The solver's name in checkpoints (flow/coupling_checkpoint.hpp).
  static std::string name() { return "explicit_solver"; }
  using params = explicit_params<S>;
  using scalar = S;

  explicit explicit_solver(const params& p = params{}) : p_(p) { p_.validate(); }
  const params& parameters() const { return p_; }

  /// min over free domains with pipes of V_d / (K_f sum C) [s]; +inf when no domain drains.
  S critical_dt(const domain_network<S>& net, const flow_state<S>& st) const {
    S best = std::numeric_limits<S>::infinity();
    const auto V = net.volumes();
    for (std::size_t d = 0; d < net.num_domains(); ++d) {
      if (st.fixed[d]) continue;
      S csum = 0;
      for (std::size_t k : net.domain_pipes(d)) csum += st.conductance[k];
      if (csum > S(0)) best = std::min(best, V[d] / (st.fluid.bulk_modulus * csum));  // MODEL.md §8.7
    }
    return best;
  }

  /// S.F. x critical_dt [s].
  S stable_dt(const domain_network<S>& net, const flow_state<S>& st) const {
    return p_.safety_factor * critical_dt(net, st);
  }

  /// \brief Advances the pressures by dt [s]; returns the number of sub-steps taken.
  /// dV_d = net.volume(d) - st.last_volume[d] is consumed by this call.
  std::size_t step(const domain_network<S>& net, flow_state<S>& st, S dt) {
    st.check(net);
    require_positive("dt", double(dt));
    const S dts = stable_dt(net, st);
    std::size_t n = 1;
    if (dt > dts) {
      if (!p_.sub_cycle)
        throw simulation_error("hfdem: explicit flow step dt = " + std::to_string(double(dt)) +
                               " s exceeds the stable step " + std::to_string(double(dts)) + " s");
      n = std::size_t(std::ceil(dt / dts));
    }
    const S h = dt / S(n);
    const std::size_t np = net.num_pipes(), nd = net.num_domains();
    q_.resize(np);
    qv_.assign(np, S(0));
    const auto V = net.volumes();
    const S kf = st.fluid.bulk_modulus;
    auto& L = st.ledger;
    floor_.assign(nd, S(0));
    for (std::size_t s = 0; s < n; ++s) {
      // all pipe flows from the old pressures (Jacobi)
      detail::account_pipe_flows<S>(net, st, st.pressure, h, q_, qv_);
      // the ledger sums in locals (the same additions in the same order: the same bits), so
      // the compiler need not store them at every domain past the pressure writes
      S injected = L.injected, volume_change = L.volume_change, floor_added = L.floor_added, compressed = L.compressed;
      for (std::size_t d = 0; d < nd; ++d) {
        if (st.fixed[d]) continue;
        const auto pk = net.domain_pipes(d);
        const auto sg = net.domain_pipe_signs(d);
        S inflow = 0;
        for (std::size_t m = 0; m < pk.size(); ++m) inflow -= S(sg[m]) * q_[pk[m]];
        const S dv = (V[d] - st.last_volume[d]) / S(n);
        const S x = h * (inflow + st.source[d]) - dv;          // MODEL.md §8.4 eq. (4-5)
        const S p_old = st.pressure[d];
        S p_new = p_old + kf * x / V[d];
        injected += st.source[d] * h;
        volume_change += dv;
        if (st.fluid.pressure_floor && p_new < S(0)) {         // MODEL.md §8.4 floor P >= 0
          floor_added += -p_new * V[d] / kf;
          floor_[d] += -p_new * V[d] / kf;
          p_new = S(0);
        }
        compressed += V[d] * (p_new - p_old) / kf;
        st.pressure[d] = p_new;
      }
      L.injected = injected;
      L.volume_change = volume_change;
      L.floor_added = floor_added;
      L.compressed = compressed;
    }
    for (std::size_t d = 0; d < nd; ++d) st.last_volume[d] = V[d];
    detail::finish_rates<S>(net, st, qv_, dt);
    st.time += dt;
    return n;
  }

  /// Fluid volume the P >= 0 floor added to each domain in the last step() [m^3] (its share of
  /// mass_ledger::floor_added; empty before the first step).
  std::span<const S> floor_added() const { return floor_; }

 private:
  params p_;
  std::vector<S> q_, qv_, floor_;
};

}  // namespace hfdem::flow
