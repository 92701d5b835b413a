// SPDX-License-Identifier: MIT
/// \file The quasi-static staggered hydro-mechanical scheme (MODEL.md §8.8) on a coupled_flow:
/// per cycle, mechanical sub-steps under the relaxed (and, with the undrained split, undrained)
/// pressure forces until the network force ratio is below a tolerance, then one flow step of the
/// coupled_flow, then the new relaxed pressure forces; the flow step's length follows the
/// pressure-step control. Rules that keep the scheme stable, each a parameter of
/// `staggered_params` (docs/hydraulic_fracture.md, "Coupling scheme", says why each is there
/// and what it was measured to do):
///  * force relaxation: the discs feel P_r += omega (P - P_r), not the fresh P;
///  * undrained split (Kim, Tchelepi & Juanes, CMAME 200 (2011) 2094-2116): between flow steps
///    a wet domain pushes with P_r + K_f (V_ref - V) / V_ref (undrained_pressure);
///  * zero-pressure rule: a free domain at P <= 0 books no mechanical volume change;
///  * cavitation void: a domain whose pressure the P >= 0 floor clipped keeps the clipped volume
///    as a void that inflow and closure refill first, and pushes with P_r = 0 meanwhile;
///  * dry pores: every domain but the wellbore starts dry (held at 0) and is wet once its
///    inflow filled its pore volume;
///  * the |dV|/V cap of coupled_flow (coupling_params::max_volume_change = volume_change_cap).
/// The scheme changes the coupling's state only through its hooks (book_volume_deficit,
/// ignore_volume_change, hold_dry, wet) and writes its forces through its own
/// pressure_force_writer; the coupling itself writes none (apply_forces = false).
/// Every experiment that injects into a coupled specimen uses it (hfdem_scenarios/hydraulic_fracture.hpp).
#pragma once
#include <hfdem/core/error.hpp>
#include <hfdem/core/param_fields.hpp>
#include <hfdem/core/scalar.hpp>
#include <hfdem/flow/pressure_forces.hpp>
#include <hfdem/io/binary_archive.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace hfdem::flow {

/// Every setting of the staggered scheme (file comment; docs/hydraulic_fracture.md). The
/// defaults are the ones every example runs with.
struct staggered_params {
  // quasi-static mechanics (MODEL.md §8.8)
  std::uint64_t mech_steps = 20;        ///< minimum mechanical steps per flow step [-], >= 1
  std::uint64_t max_mech_steps = 2000;  ///< cap of mechanical steps per flow step [-], >= mech_steps
  double ufr_tolerance = 1e-2;          ///< network force ratio that ends the mechanical sub-steps [-], > 0
  /// omega of the relaxed pressure forces [-] in (0, 1]; 0.5 diverged on sandstone1.2 at the
  /// coarse default (docs/validation.md), 0.25 runs the five R3 samples.
  double force_relaxation = 0.25;
  /// Undrained split: during the mechanical sub-steps a wet domain pushes with
  /// P_r + K_f (V_ref - V) / V_ref (V_ref: its volume at the last flow step); false = the drained
  /// split (pressure forces frozen between flow steps).
  bool undrained_split = true;
  std::uint64_t undrained_interval = 1;  ///< mechanical steps between undrained force updates [-], >= 1
  /// Form of the pressure forces (MODEL.md §8.6), for the relaxed and the undrained forces: edge
  /// ("exact", the resultant of the uniform pressure on each domain polygon) or thesis (P r theta t
  /// along the bisector, the study's eq. 4-6).
  pressure_force_form pressure_force = pressure_force_form::edge;
  bool zero_pressure_rule = true;  ///< a free domain at P <= 0 ignores its mechanical volume change
  /// A domain the P >= 0 floor clipped keeps the clipped volume as a void refilled first, pushing
  /// with P_r = 0 meanwhile; false = the plain P >= 0 floor.
  bool cavitation_void = true;
  /// Dry specimen (SPEC.md §4): a domain at zero pressure has not been reached by the fluid, so its
  /// mechanical volume change does not pressurise it (the zero-pressure rule is then moot).
  bool dry_pores = false;
  // flow step
  /// Target |dP_w| per flow step [Pa], > 0. 0.025 MPa: halving it moves the coarse breakdown by
  /// 0.9-1.3 % (four samples) and -3.3 / +1.8 % (sandstone2.7, seeds 1 / 2) (docs/validation.md).
  double pressure_step = 0.025e6;
  double max_volume_change = 0.05;   ///< |dV|/V per flow step above which dt_f is halved [-], > 0
  bool limit_volume_change = false;  ///< apply the |dV|/V rule (off: docs/hydraulic_fracture.md, schedule)
  /// |dV|/V booked per flow step and domain, the rest carried to later steps
  /// (coupling_params::max_volume_change) [-], >= 0; 0 = none.
  double volume_change_cap = 0.02;
  double max_dt_growth = 4.0;       ///< dt_f never exceeds this times the ramp step [-], >= 1
  double min_flow_fraction = 1e-3;  ///< smallest dt_f / ramp step [-], > 0

  void validate() const;
};

namespace detail {
inline void append_force_form(const staggered_params& p, std::string_view n, std::string& out) {
  if (p.pressure_force == pressure_force_form::edge) return;  // the default form adds no key
  out.append(n).append("=").append(pressure_force_form_name(p.pressure_force)).append(" ");
}
inline void check_force_form(const staggered_params& p, std::string_view n) {
  if (p.pressure_force != pressure_force_form::edge && p.pressure_force != pressure_force_form::thesis)
    throw_invalid(n, double(static_cast<int>(p.pressure_force)), "{0 = edge (exact), 1 = thesis}");
}
inline void append_max_mech(const staggered_params& p, std::string_view n, std::string& out) {
  append_number(out, n, double(p.max_mech_steps));
}
inline void check_max_mech(const staggered_params& p, std::string_view n) {
  require_at_least(n, double(p.max_mech_steps), double(p.mech_steps));
}
}  // namespace detail

/// The fields of staggered_params: names, checks and parameter text (core/param_fields.hpp).
inline constexpr std::array<param_field<staggered_params>, 16> staggered_fields = {{
    number_field<staggered_params, &staggered_params::mech_steps, {param_range::at_least, 1}>("mech_steps"),
    {"max_mech_steps", detail::append_max_mech, detail::check_max_mech},
    number_field<staggered_params, &staggered_params::ufr_tolerance, {param_range::positive}>("ufr_tolerance"),
    number_field<staggered_params, &staggered_params::force_relaxation, {param_range::left_open, 0, 1}>(
        "force_relaxation"),
    number_field<staggered_params, &staggered_params::undrained_split>("undrained_split"),
    number_field<staggered_params, &staggered_params::undrained_interval, {param_range::at_least, 1}>(
        "undrained_interval"),
    {"pressure_force", detail::append_force_form, detail::check_force_form},
    number_field<staggered_params, &staggered_params::zero_pressure_rule>("zero_pressure_rule"),
    number_field<staggered_params, &staggered_params::cavitation_void>("cavitation_void"),
    number_field<staggered_params, &staggered_params::dry_pores>("dry_pores"),
    number_field<staggered_params, &staggered_params::pressure_step, {param_range::positive}>("pressure_step"),
    number_field<staggered_params, &staggered_params::max_volume_change, {param_range::positive}>("max_volume_change"),
    number_field<staggered_params, &staggered_params::limit_volume_change>("limit_volume_change"),
    number_field<staggered_params, &staggered_params::volume_change_cap, {param_range::non_negative}>(
        "volume_change_cap"),
    number_field<staggered_params, &staggered_params::max_dt_growth, {param_range::at_least, 1}>("max_dt_growth"),
    number_field<staggered_params, &staggered_params::min_flow_fraction, {param_range::positive}>("min_flow_fraction"),
}};

inline void staggered_params::validate() const {
  validate_fields<staggered_params>(*this, staggered_fields);
}

/// \brief The pressure a wet domain's fluid exerts between flow steps under the undrained split
/// [Pa]: the relaxed pressure p_r plus the undrained response of the fluid to the pore's volume
/// change since the last flow step, K_f (V_ref - V) / V_ref (MODEL.md §8.4 eq. (4-5) without
/// flow), floored at 0 (the fluid cavitates).
inline double undrained_pressure(double p_r, double v_ref, double v, double k_f) {
  return std::max(0.0, p_r + k_f * (v_ref - v) / v_ref);
}

/// What one cycle of the scheme did.
struct staggered_step {
  std::uint64_t mech_steps = 0;      ///< mechanical steps before the flow step
  double ufr = 0;                    ///< network force ratio after them [-]
  double dt = 0;                     ///< flow step [s]
  double wellbore_pressure_before = 0;  ///< P_w before the flow step [Pa]
  double wellbore_pressure = 0;      ///< P_w after it [Pa]
  /// Fluid the wellbore stored in the step [m^3]: (V_w / K + C) dP_w + dV_w as the solver booked
  /// it (a |dV|/V cap may carry part of it; the cavitation void refilled first is not storage).
  double wellbore_storage = 0;
  double wellbore_void = 0;          ///< cavitation void of the wellbore after the step [m^3] (0 without the option)
  double wellbore_floor_added = 0;   ///< volume the P >= 0 floor added to the wellbore in the step [m^3]
};

/// \brief The scheme on coupling `Coupling` (a coupled_flow whose solver reports floor_added()
/// and takes set_extra_compliance(), as implicit_solver) of simulation `Sim`. The coupling must
/// be built with apply_forces = false and max_volume_change = volume_change_cap; both objects
/// must outlive the scheme.
template <class Sim, class Coupling>
class staggered_scheme {
 public:
  using vec2 = vec<dim2, double>;

  /// Starts the scheme on a fresh coupling: relaxed pressures 0, and with dry_pores every domain
  /// but the wellbore held dry. `wellbore_compliance` C [m^3/Pa per thickness] of the injection
  /// system is added to the wellbore's storage.
  staggered_scheme(Sim& sim, Coupling& cf, const staggered_params& p, double wellbore_compliance)
      : sim_(sim), cf_(cf), p_(p), c_w_(wellbore_compliance) {
    p_.validate();
    require_non_negative("wellbore_compliance", wellbore_compliance);
    apply_compliance();
    const auto& net = cf_.network();
    relaxed_.assign(net.num_domains(), 0.0);
    filled_.assign(net.num_domains(), 0.0);
    void_.assign(net.num_domains(), 0.0);
    if (p_.dry_pores)
      for (std::size_t d = 0; d < net.num_domains(); ++d)
        if (d != net.wellbore()) cf_.hold_dry(d);  // a P = 0 sink until filled
    writer_.resize(net.num_discs());
    v_ref_.assign(net.volumes().begin(), net.volumes().end());
    applied_.assign(net.num_domains(), 0.0);
  }
  /// Restores the scheme's state saved by save() (the coupling restored from the same file).
  staggered_scheme(Sim& sim, Coupling& cf, const staggered_params& p, double wellbore_compliance,
                   const io::archive_reader& r)
      : sim_(sim), cf_(cf), p_(p), c_w_(wellbore_compliance) {
    p_.validate();
    apply_compliance();
    load(r);
  }
  staggered_scheme(const staggered_scheme&) = delete;
  staggered_scheme& operator=(const staggered_scheme&) = delete;

  const staggered_params& params() const { return p_; }
  /// Domains filled with fluid so far under dry_pores (wellbore excluded).
  std::size_t wet_domains() const { return wet_; }
  /// The relaxed pressures P_r the discs feel [Pa] (one per domain).
  std::span<const double> relaxed_pressures() const { return relaxed_; }
  /// Cavitation void per domain [m^3].
  std::span<const double> voids() const { return void_; }
  /// The pressure forces the scheme wrote last [N].
  std::span<const vec2> forces() const { return writer_.last(); }

  /// The first flow step [s] for a wellbore pressure ramp of `ramp` [Pa/s]: one pressure step.
  double ramp_dt(double ramp) const { return p_.pressure_step / ramp; }

  /// \brief One cycle: mechanical sub-steps until force_ratio() <= ufr_tolerance (at least
  /// mech_steps, at most max_mech_steps), then one flow step of dt [s] and the new relaxed forces.
  template <class ForceRatio>
  staggered_step cycle(double dt, ForceRatio&& force_ratio) {
    staggered_step s;
    do {  // quasi-static mechanics under the relaxed / undrained pressure forces (MODEL.md §8.8)
      run_mechanics(p_.mech_steps);
      s.mech_steps += p_.mech_steps;
      s.ufr = force_ratio();
    } while (s.ufr > p_.ufr_tolerance && s.mech_steps + p_.mech_steps <= p_.max_mech_steps);
    flow_step(dt, s);
    return s;
  }

  /// \brief The next flow step [s] by the pressure-step control: dt scaled by pressure_step /
  /// |dP_w| within [0.5, 2], not longer after a step that broke bonds, halved on a volume change
  /// above max_volume_change (with limit_volume_change), within [min_flow_fraction,
  /// max_dt_growth] x the ramp step.
  double next_dt(const staggered_step& s, bool cracked, double max_volume_ratio, double dt_ramp) const {
    const double dt = s.dt;
    const double dp = std::abs(s.wellbore_pressure - s.wellbore_pressure_before);
    double next = dp > 0 ? dt * std::clamp(p_.pressure_step / dp, 0.5, 2.0) : 2 * dt;
    if (cracked) next = std::min(next, dt);
    if (p_.limit_volume_change && max_volume_ratio > p_.max_volume_change) next = std::min(next, 0.5 * dt);
    return std::clamp(next, p_.min_flow_fraction * dt_ramp, p_.max_dt_growth * dt_ramp);
  }

  /// Adds the scheme's sections ("scheme.*") to a checkpoint.
  void save(io::archive_writer& w) const {
    w.put("scheme.relaxed", relaxed_);
    w.put("scheme.filled", filled_);
    w.put("scheme.void", void_);
    w.put("scheme.vref", v_ref_);
    w.put_scalar("scheme.wet", std::uint64_t(wet_));
    w.put("scheme.force", std::vector<vec2>(writer_.last().begin(), writer_.last().end()));
  }

 private:
  void load(const io::archive_reader& r) {
    relaxed_ = r.get<double>("scheme.relaxed");
    filled_ = r.get<double>("scheme.filled");
    void_ = r.get<double>("scheme.void");
    v_ref_ = r.get<double>("scheme.vref");
    wet_ = std::size_t(r.get_scalar<std::uint64_t>("scheme.wet"));
    auto force = r.get<vec2>("scheme.force");
    const auto& net = cf_.network();
    const std::size_t nd = net.num_domains();
    if (relaxed_.size() != nd || filled_.size() != nd || void_.size() != nd || v_ref_.size() != nd ||
        force.size() != net.num_discs())
      throw io::checkpoint_error("hfdem: checkpoint '" + r.path() +
                                 "' refused: staggered_scheme: scheme sections have inconsistent lengths");
    writer_.restore(std::move(force));
    applied_.assign(nd, 0.0);
  }
  // The injection system's compliance as the solver's extra storage of the wellbore.
  void apply_compliance() {
    if (!(c_w_ > 0)) return;
    std::vector<double> c(cf_.network().num_domains(), 0.0);
    c[cf_.network().wellbore()] = c_w_;
    cf_.solver().set_extra_compliance(c);
  }
  // The flow step of a cycle: the zero-pressure rule and the void booking, the coupling's step,
  // the new voids, the dry domains reached, the relaxed forces and the undrained reference.
  void flow_step(double dt, staggered_step& s) {
    auto& cf = cf_;
    const auto& net = cf.network();
    const std::size_t wb = net.wellbore();
    s.dt = dt;
    s.wellbore_pressure_before = cf.state().pressure[wb];
    const bool rule = p_.zero_pressure_rule && !p_.dry_pores;
    if (rule || p_.cavitation_void) {
      cf.prepare();  // this configuration's volumes (flow_step reuses them)
      const auto& st = cf.state();
      for (std::size_t d = 0; d < net.num_domains(); ++d) {
        if (st.fixed[d]) continue;
        if (void_[d] > 0) cf.book_volume_deficit(d, void_[d]);  // the void is refilled first
        else if (rule && d != wb && !(st.pressure[d] > 0)) cf.ignore_volume_change(d);  // zero-pressure rule
      }
    }
    const double lv_old = cf.state().last_volume[wb], void_old = void_[wb];
    cf.flow_step(dt);
    const auto fl = cf.solver().floor_added();
    if (p_.cavitation_void) {
      const auto& st = cf.state();
      for (std::size_t d = 0; d < void_.size(); ++d) void_[d] = st.fixed[d] ? 0.0 : fl[d];
    }
    if (p_.dry_pores) fill_dry_domains(dt);
    write_relaxed_forces();
    v_ref_.assign(net.volumes().begin(), net.volumes().end());  // undrained split reference
    const double p_new = cf.state().pressure[wb];
    const double p_old = s.wellbore_pressure_before;
    s.wellbore_pressure = p_new;
    s.wellbore_storage = net.volume(wb) * (p_new - p_old) / cf.effective_bulk_modulus() + c_w_ * (p_new - p_old) +
                         (cf.state().last_volume[wb] - lv_old - void_old);
    s.wellbore_void = p_.cavitation_void ? void_[wb] : 0.0;
    s.wellbore_floor_added = fl[wb];
  }
  // Dry domains (held at 0) collect their inflow; a domain whose inflow reached its pore volume
  // is filled: from then on a free (wet) domain of eq. (4-5).
  void fill_dry_domains(double dt) {
    const auto& st = cf_.state();
    const auto& net = cf_.network();
    const auto pipes = net.pipes();
    for (std::size_t k = 0; k < pipes.size(); ++k) {
      const auto& q = pipes[k];
      if (q.to_reservoir) continue;
      const double v = st.flow_rate[k] * dt;  // a -> b
      if (st.fixed[q.b] && !st.fixed[q.a] && v > 0) filled_[q.b] += v;
      if (st.fixed[q.a] && !st.fixed[q.b] && v < 0) filled_[q.a] -= v;
    }
    for (std::size_t d = 0; d < net.num_domains(); ++d)
      if (st.fixed[d] && d != net.wellbore() && filled_[d] >= net.volume(d)) {
        cf_.wet(d);
        ++wet_;
      }
  }
  // P_r += omega (P - P_r), then the MODEL.md §8.6 forces of P_r replace the last ones.
  void write_relaxed_forces() {
    const auto& st = cf_.state();
    for (std::size_t d = 0; d < relaxed_.size(); ++d) {
      relaxed_[d] += p_.force_relaxation * (st.pressure[d] - relaxed_[d]);
      if (void_[d] > 0) relaxed_[d] = 0;  // a cavitated domain has no pressure to lag
    }
    write_forces(relaxed_);
  }
  void write_forces(const std::vector<double>& pd) {
    writer_.write(cf_.network(), std::span<const vec2>(sim_.particles.position),
                  std::span<const double>(sim_.particles.radius), std::span<const double>(pd),
                  std::span<vec2>(sim_.particles.applied_force), p_.pressure_force);
  }
  // n mechanical steps; with the undrained split the pressure forces follow the pore volumes
  // every undrained_interval steps.
  void run_mechanics(std::uint64_t n) {
    if (!p_.undrained_split) {
      sim_.run(n);
      return;
    }
    auto& cf = cf_;
    const auto& net = cf.network();
    const auto& st = cf.state();
    const double kf = cf.effective_bulk_modulus();
    // A wet domain's fluid is undrained until the next flow step; dry, cavitated or
    // zero-pressure domains hold gas or void, have no fluid stiffness and push with P_r. The
    // wet set is fixed during the sub-steps, so only wet volumes are recomputed (the others
    // are not read before the next flow step recomputes all of them): same numbers, less work.
    wet_domains_.clear();
    for (std::size_t d = 0; d < applied_.size(); ++d) {
      applied_[d] = relaxed_[d];
      if (!st.fixed[d] && st.pressure[d] > 0 && !(void_[d] > 0)) wet_domains_.push_back(d);
    }
    for (std::uint64_t done = 0; done < n;) {
      const std::uint64_t k = std::min(p_.undrained_interval, n - done);
      sim_.run(k);
      done += k;
      cf.update_volumes(std::span<const std::size_t>(wet_domains_));
      const auto V = net.volumes();
      for (std::size_t d : wet_domains_) {
        // the wellbore's storage includes the injection system's compliance C: V_ref / K + C
        const double kd = d == net.wellbore() && c_w_ > 0 ? 1 / (1 / kf + c_w_ / v_ref_[d]) : kf;
        applied_[d] = undrained_pressure(relaxed_[d], v_ref_[d], V[d], kd);
      }
      write_forces(applied_);
    }
  }

  Sim& sim_;
  Coupling& cf_;
  staggered_params p_;
  double c_w_ = 0;
  std::vector<double> relaxed_, filled_;
  std::vector<double> void_;              ///< cavitation void per domain [m^3]
  std::vector<double> v_ref_;             ///< domain volumes at the last flow step [m^3] (undrained split)
  std::vector<double> applied_;           ///< scratch: pressures the undrained split applies [Pa]
  std::vector<std::size_t> wet_domains_;  ///< scratch: domains the undrained split stiffens
  std::size_t wet_ = 0;
  pressure_force_writer<double> writer_;
};

}  // namespace hfdem::flow
