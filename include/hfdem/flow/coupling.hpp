// SPDX-License-Identifier: MIT
/// \file coupled_flow<Sim, ApertureLaw, Solver, ConductanceLaw>: the pore-domain fluid flow of
/// MODEL.md §8 coupled to a running 2D simulation<M>. It owns the domain_network built from the
/// contacts of the simulation, the flow_state, the solver and the fluid clock, and writes the
/// pressure forces into sim.particles.applied_force. Settings: coupling_params
/// (flow/coupling_params.hpp); checkpoint sections: flow/coupling_checkpoint.hpp;
/// re-identification: flow/reidentify.hpp; the members that read the contacts (graph edges of
/// the network, aperture inputs per pipe, re-identification): flow/coupling_network.hpp, which
/// this header includes at its end.
///
/// Construction (once; the topology is then frozen, MODEL.md §8.1 "pipes persist", unless
/// `reidentify` is on):
///  * graph edges = disc–disc contacts that are bonded (contact_law::intact) or touching within
///    `gap_tolerance`, and not flagged contact_replaced, plus every smooth-joint contact
///    (sim.joints, pipe class natural_fracture); ball–wall contacts are not edges;
///  * the domain_network with boundary reservoirs by side of the bounding box (each side a fixed
///    pressure or closed), the wellbore domain (the face containing a point), V_min clamp;
///  * every disc–disc contact carrying a pipe is pinned (contact_pinned) so that it survives
///    any gap: the pipe keeps reading that contact's normal force after the bond breaks;
///  * a pipe -> contact index map, refreshed (binary search) only when sim.rebuild_count
///    changes, never per step.
///
/// One flow step (MODEL.md §8.8 thesis order): domain volumes from the current positions
/// (§8.2), per pipe aperture from the contact (normal force, surface gap, bond flag, §8.3),
/// conductance by the ConductanceLaw (default cubic_law, §8.4) of the pipe's length (L_p times
/// reservoir_pipe_length_scale / wellbore_pipe_length_scale for pipes into a reservoir / the
/// wellbore), one solver step (§8.4, the Solver policy), pressure forces (§8.6) written into
/// applied_force through a pressure_force_writer (it replaces the fluid part it added last time,
/// so other applied forces are left alone).
///
/// Re-identification (option `reidentify`, off by default; flow/reidentify.hpp, docs/flow.md):
/// a new contact that closes a loop across a domain splits it, mass-conserving; the new pipe's
/// contact is pinned and the implicit solver re-analyses its pattern.
///
/// Volume-change limit (option `max_volume_change` = f > 0, MODEL.md §8.7; off by default):
/// per flow step the mechanical volume change booked in eq. (4-5) for a free domain is clamped
/// to |dV| <= f V; the rest is carried to the following steps (last_volume keeps it), so all of
/// it enters eventually and the ledger stays exact. volume_limit() reports how often.
///
/// Hooks of a coupling scheme (flow/staggered_scheme.hpp): book_volume_deficit,
/// ignore_volume_change, hold_dry, wet; each keeps the ledger exact.
///
/// Schedules (a runtime variant, chosen once, outside every per-contact loop; MODEL.md §8.8):
///  * lock_step: one mechanical step, then one flow step of the same (mechanical) dt;
///  * sub_cycled{n_mech}: n_mech mechanical steps, then one flow step of a physical dt_f;
///  * flow_only: rigid particles, no mechanical step.
/// Volumes and conductances are recomputed only when sim.step_count changed since the last
/// flow step (or after invalidate_geometry()), so flow_only computes them once.
///
/// Clocks: the fluid clock flow_time() [s] is separate from sim.time; sim.event_clock points
/// at it so crack events carry physical (fluid) time. The object must therefore stay where it
/// was constructed (not copyable, not movable).
///
/// Storage (documented choice, docs/flow.md): with `storage_porosity` phi > 0 the fluid bulk
/// modulus used by the solvers is K_eff = K_f (sum V_d) / (phi sum A_d t) over the non-wellbore
/// domains at construction (A_d = polygon area of domain d), so that the network stores
/// phi c_f per unit bulk volume, as the continuum model it is compared with. Default 0: the
/// network's own pore volumes with K_f.
///
/// Checkpoints (docs/outputs.md): save() adds "flow.*" sections to an io::save_checkpoint;
/// load(), or the restore constructor, continues bit-identically. The network is rebuilt from
/// its construction inputs (kept in built_x_ / built_r_), never from the contacts at restart
/// time, and the recorded face splits are replayed.
#pragma once
#include <hfdem/contact/concepts.hpp>
#include <hfdem/core/error.hpp>
#include <hfdem/core/scalar.hpp>
#include <hfdem/flow/aperture_input.hpp>
#include <hfdem/flow/concepts.hpp>
#include <hfdem/flow/coupling_checkpoint.hpp>
#include <hfdem/flow/coupling_params.hpp>
#include <hfdem/flow/cubic_law.hpp>
#include <hfdem/flow/domain_network.hpp>
#include <hfdem/flow/flow_state.hpp>
#include <hfdem/flow/pressure_forces.hpp>
#include <hfdem/flow/reidentify.hpp>
#include <hfdem/model/contact_array.hpp>
#include <hfdem/io/binary_archive.hpp>

#include <algorithm>
#include <cmath>
#include <concepts>
#include <cstdint>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

namespace hfdem::flow {

// ------------------------------------------------------------------------------ coupling

template <class Sim, class Law, class Solver, class Cond = cubic_law>
  requires ApertureLaw<Law, typename Sim::scalar> && PoreFlowSolver<Solver, typename Sim::scalar> &&
           ConductanceLaw<Cond, typename Sim::scalar>
class coupled_flow {
 public:
  using sim_type = Sim;
  using law_type = Law;
  using solver_type = Solver;
  using conductance_type = Cond;
  using S = typename Sim::scalar;
  using D = typename Sim::dimension;
  using vec2 = vec<dim2, S>;
  using params = coupling_params<S>;
  using law_params = typename Law::params;
  using contact_law = typename Sim::contact_law;
  using joint_law = typename Sim::joint_law;
  static_assert(std::is_same_v<D, dim2>, "coupled_flow: the pore-domain network is 2D");
  static constexpr std::size_t absent = std::numeric_limits<std::size_t>::max();

  /// \brief Builds edges, network, pins and the pipe map from the simulation as it is now;
  /// the solver is default-constructed.
  coupled_flow(Sim& sim, const params& p, const law_params& lp, coupling_schedule schedule = sub_cycled{})
      : sim_(sim), p_(p), lp_(lp), solver_(), schedule_(schedule), net_(build_network(sim, p)) {
    init();
  }
  /// The same with solver parameters (e.g. explicit_params{.safety_factor = 0.5}).
  template <class SP>
    requires std::constructible_from<Solver, const SP&>
  coupled_flow(Sim& sim, const params& p, const law_params& lp, coupling_schedule schedule, const SP& solver_params)
      : sim_(sim), p_(p), lp_(lp), solver_(solver_params), schedule_(schedule), net_(build_network(sim, p)) {
    init();
  }

  /// \brief Restore mode: the coupling saved by save() in the checkpoint `r`, on `sim`, which
  /// must already hold the restored simulation (io::load_checkpoint). Nothing is read from the
  /// current contacts, nothing is pinned (the pins are in the restored contact flags) and sim
  /// is not touched except event_clock; parameters, law parameters and schedule come from the
  /// checkpoint. The solver is default-constructed.
  coupled_flow(Sim& sim, const io::archive_reader& r) : sim_(sim), solver_(), net_(empty_network()) { load(r); }
  /// The same with solver parameters (they are not stored in the checkpoint).
  template <class SP>
    requires std::constructible_from<Solver, const SP&>
  coupled_flow(Sim& sim, const io::archive_reader& r, const SP& solver_params)
      : sim_(sim), solver_(solver_params), net_(empty_network()) {
    load(r);
  }

  coupled_flow(const coupled_flow&) = delete;
  coupled_flow& operator=(const coupled_flow&) = delete;
  ~coupled_flow() {
    if (sim_.event_clock == &flow_time_) sim_.event_clock = nullptr;
  }

 private:
  void init() {
    lp_.validate();
    built_x_.assign(sim_.particles.position.begin(), sim_.particles.position.end());  // checkpoint: rebuild inputs
    built_r_.assign(sim_.particles.radius.begin(), sim_.particles.radius.end());
    if (const auto* s = std::get_if<sub_cycled>(&schedule_)) s->validate();
    fluid_eff_ = p_.fluid;
    if (p_.storage_porosity > 0) {
      S vsum = 0, asum = 0;
      const auto x = positions();
      for (std::size_t d = 0; d < net_.num_domains(); ++d) {
        if (d == net_.wellbore()) continue;
        vsum += net_.volume(d);
        asum += net_.signed_area(net_.domain_face(d), x) * net_.thickness();
      }
      if (vsum > 0 && asum > 0) fluid_eff_.bulk_modulus = p_.fluid.bulk_modulus * vsum / (p_.storage_porosity * asum);
    }
    state_ = flow_state<S>(net_, fluid_eff_, p_.initial_pressure);
    for (std::size_t r = 0; r < net_.num_reservoirs(); ++r) state_.reservoir_pressure[r] = reservoir_pressure_[r];
    if (net_.wellbore() != no_index) {
      if (p_.wellbore_pressure) {
        state_.fixed[net_.wellbore()] = 1;
        state_.pressure[net_.wellbore()] = *p_.wellbore_pressure;
      } else {
        state_.source[net_.wellbore()] = p_.wellbore_rate;
      }
    }
    // pin the disc–disc contacts that carry pipes (MODEL.md §8.1: pipes persist)
    for (const network_pipe& q : net_.pipes())
      if (source_[q.edge] == edge_source::contact)
        sim_.pin_contact(std::uint32_t(std::min(q.i, q.j)), std::uint32_t(std::max(q.i, q.j)));
    refresh_map();
    per_edge_.assign(net_.num_edges(), aperture_input<S>{});
    forces_.resize(net_.num_discs());
    sim_.event_clock = &flow_time_;
  }

 public:
  // ---- access ---------------------------------------------------------------------------
  const domain_network<S>& network() const { return net_; }
  /// The flow state (read only: a scheme changes it through the hooks below, a run through
  /// fix_domains / set_wellbore_rate / set_wellbore_pressure).
  const flow_state<S>& state() const { return state_; }
  Solver& solver() { return solver_; }
  const params& parameters() const { return p_; }
  const coupling_schedule& schedule() const { return schedule_; }
  /// Fluid clock [s] (physical time of the flow), separate from sim.time.
  S flow_time() const { return flow_time_; }
  /// Flow steps taken.
  std::uint64_t flow_steps() const { return flow_steps_; }
  /// The bulk modulus the solvers use [Pa] (K_f, or K_eff with storage_porosity).
  S effective_bulk_modulus() const { return fluid_eff_.bulk_modulus; }
  /// The graph edges (disc pairs) and where each reads its contact.
  std::span<const edge> edges() const { return net_.edges(); }
  edge_source source(std::size_t e) const { return source_[e]; }
  /// Index of edge e's contact in sim.contacts (or sim.joints), or `absent`; valid since the
  /// last rebuild seen by refresh (called automatically at every flow step).
  std::size_t edge_contact(std::size_t e) const { return edge_contact_[e]; }
  /// The aperture inputs of the last flow step, one per edge.
  std::span<const aperture_input<S>> aperture_inputs() const { return per_edge_; }
  /// The fluid part of applied_force written at the last flow step [N].
  std::span<const vec2> fluid_forces() const { return forces_.last(); }
  /// Reservoir id of a side, or -1 when closed.
  int reservoir_of(int side /*0 left, 1 right, 2 bottom, 3 top*/) const { return side_res_[side]; }
  std::size_t wellbore() const { return net_.wellbore(); }
  /// Re-identification counters (zero when the option is off).
  const reidentify_stats& reidentification() const { return reid_.stats(); }
  /// |dV|/V limit counters (zero when the option is off).
  const volume_limit_stats<S>& volume_limit() const { return vlim_; }

  /// Holds every domain whose centroid satisfies pred(centroid) at `pressure` [Pa]; returns
  /// how many (MODEL.md §8.5, e.g. the radial test: centroid beyond R_e).
  template <class Pred>
  std::size_t fix_domains(Pred&& pred, S pressure) {
    require_finite("pressure", double(pressure));
    const auto x = positions();
    std::size_t n = 0;
    for (std::size_t d = 0; d < net_.num_domains(); ++d)
      if (pred(net_.centroid(d, x))) {
        state_.fixed[d] = 1;
        state_.pressure[d] = pressure;
        ++n;
      }
    return n;
  }

  /// Production (< 0) or injection (> 0) rate of the wellbore domain [m^3/s]; frees it if it was held.
  void set_wellbore_rate(S q) {
    require_finite("wellbore_rate", double(q));
    require_wellbore();
    state_.fixed[net_.wellbore()] = 0;
    state_.source[net_.wellbore()] = q;
  }
  /// Hold the wellbore domain at pressure p [Pa].
  void set_wellbore_pressure(S pw) {
    require_finite("wellbore_pressure", double(pw));
    require_wellbore();
    state_.fixed[net_.wellbore()] = 1;
    state_.source[net_.wellbore()] = 0;
    state_.pressure[net_.wellbore()] = pw;
  }

  // ---- hooks of a coupling scheme (flow/staggered_scheme.hpp) -------------------------------
  // The only ways a scheme changes the flow state between flow steps; each keeps the mass
  // ledger of flow_state.hpp exact, because the solver books V - last_volume as the mechanical
  // volume change of a free domain.

  /// The next flow step books `dv` [m^3] more pore-volume increase for free domain d than the
  /// discs made (e.g. a cavitation void refilled before the domain is pressurised again).
  void book_volume_deficit(std::size_t d, S dv) {
    require_finite("dv", double(dv));
    state_.last_volume[d] -= dv;
  }
  /// The next flow step books no mechanical volume change for domain d (its current volume
  /// becomes the reference; the zero-pressure rule).
  void ignore_volume_change(std::size_t d) { state_.last_volume[d] = net_.volume(d); }
  /// Holds domain d dry: a fixed domain at zero pressure (a sink) until wet(d).
  void hold_dry(std::size_t d) {
    state_.fixed[d] = 1;
    state_.pressure[d] = 0;
  }
  /// Frees domain d, filled with fluid at zero pressure: from now on a free domain of eq. (4-5)
  /// whose volume change counts from its current volume.
  void wet(std::size_t d) {
    state_.fixed[d] = 0;
    state_.pressure[d] = 0;
    state_.last_volume[d] = net_.volume(d);
  }

  /// Recompute volumes and conductances at the next flow step even if no mechanical step ran
  /// (after moving discs or changing contact forces by hand).
  void invalidate_geometry() { geometry_valid_ = false; }
  /// Recomputes only the domain volumes from the current disc positions (MODEL.md §8.2): no
  /// re-identification, no conductances, the flow state untouched (e.g. between mechanical
  /// sub-steps, hfdem_scenarios/hydraulic_fracture.hpp's undrained split); flow_step() still prepares
  /// everything itself.
  void update_volumes() {
    check_particles();
    net_.update_volumes(positions(), radii());
  }
  /// The same for the listed domains only (the others keep their last volumes).
  void update_volumes(std::span<const std::size_t> domains) {
    check_particles();
    net_.update_volumes(domains, positions(), radii());
  }

  // ---- stepping -------------------------------------------------------------------------

  /// The explicit-stable flow step for the current conductances [s], capped by max_flow_dt
  /// (MODEL.md §8.7; +inf capped for an unconditionally stable solver).
  S stable_dt() {
    prepare();
    return std::min(S(solver_.stable_dt(net_, state_)), p_.max_flow_dt);
  }

  /// \brief One coupled cycle of the schedule; returns the flow time advanced [s].
  /// \param dt_flow flow step [s] for sub_cycled / flow_only; <= 0 picks stable_dt(). Ignored
  /// by lock_step (the mechanical dt is used for both clocks).
  S advance(S dt_flow = 0) {
    if (std::holds_alternative<lock_step>(schedule_)) {
      sim_.step();
      return flow_step(sim_.dt);
    }
    if (const auto* s = std::get_if<sub_cycled>(&schedule_)) sim_.run(s->n_mech);
    return flow_step(dt_flow > 0 ? dt_flow : automatic_dt());
  }

  /// Cycles until flow_time() == t_end exactly (the last flow step is shortened and the clock
  /// set to t_end); each flow step is min(dt_flow, or stable_dt() when dt_flow <= 0, time
  /// left). lock_step stops at the first cycle reaching t_end. Returns the cycles run.
  std::uint64_t run_until(S t_end, S dt_flow = 0) {
    std::uint64_t n = 0;
    while (flow_time_ < t_end) {
      ++n;
      if (std::holds_alternative<lock_step>(schedule_)) {
        advance();
        continue;
      }
      if (const auto* s = std::get_if<sub_cycled>(&schedule_)) sim_.run(s->n_mech);
      const S h = dt_flow > 0 ? std::min(dt_flow, p_.max_flow_dt) : automatic_dt();
      const S rest = t_end - flow_time_;
      if (rest <= h) {
        flow_step(rest);
        flow_time_ = t_end;  // land exactly (no rounding drift of the clock)
      } else {
        flow_step(h);
      }
    }
    return n;
  }

  /// \brief One flow step of length dt [s] from the current positions and contact forces
  /// (no mechanical step): prepare, solve, advance the fluid clock, write pressure forces.
  S flow_step(S dt) {
    require_positive("dt", double(dt));
    prepare();
    const bool limit = p_.max_volume_change > 0;
    if (limit) clamp_volume_change();
    solver_.step(net_, state_, dt);
    if (limit) carry_volume_change();
    flow_time_ += dt;
    ++flow_steps_;
    if (p_.apply_forces) write_forces();
    return dt;
  }

  /// Recomputes the pressure forces from the current pressures and positions and writes them
  /// into applied_force (replacing the previous fluid part).
  void write_forces() {
    forces_.write(net_, positions(), radii(), std::span<const S>(state_.pressure),
                  std::span<vec2>(sim_.particles.applied_force), p_.force_form);  // MODEL.md §8.6
  }

  /// Volumes, contact map, aperture inputs and conductances for the current configuration.
  void prepare() {
    check_particles();
    if (sim_.rebuild_count != seen_rebuild_) refresh_map();
    if (geometry_valid_ && prepared_at_ == sim_.step_count) return;  // nothing moved since
    const auto x = positions();
    const auto r = radii();
    net_.update_volumes(x, r);                                        // MODEL.md §8.2
    if (p_.reidentify) reidentify(x, r);  // flow/reidentify.hpp
    fill_aperture_inputs(x, r);
    const std::size_t wb = net_.wellbore();
    const S res_scale = p_.reservoir_pipe_length_scale, wb_scale = p_.wellbore_pipe_length_scale;
    update_conductances<Law, Cond, S>(net_, state_, lp_, std::span<const aperture_input<S>>(per_edge_), x, r,
                                      p_.length_rule, [&](const network_pipe& q) {  // MODEL.md §8.3–§8.4
                                        if (q.to_reservoir) return res_scale;
                                        return wb != no_index && (q.a == wb || q.b == wb) ? wb_scale : S(1);
                                      });
    geometry_valid_ = true;
    prepared_at_ = sim_.step_count;
  }

  /// Recomputes edge -> contact indices (binary search); done automatically when
  /// sim.rebuild_count changed since the last call.
  void refresh_map() {
    const std::size_t ne = net_.num_edges();
    edge_contact_.assign(ne, absent);
    const auto ed = net_.edges();
    for (std::size_t e = 0; e < ne; ++e) {
      const search::pair_ij key{std::uint32_t(std::min(ed[e].i, ed[e].j)), std::uint32_t(std::max(ed[e].i, ed[e].j))};
      if (source_[e] == edge_source::contact) {
        const std::size_t c = sim_.contacts.find(key);
        if (c < sim_.contacts.size()) edge_contact_[e] = c;
      } else {
        const std::size_t c = sim_.joints.find(key);
        if (c < sim_.joints.size()) edge_contact_[e] = c;
      }
    }
    seen_rebuild_ = sim_.rebuild_count;
    if (p_.reidentify) mark_contacts();
  }

  // ---- checkpoint / restart (issue 3 item 5) ---------------------------------------------

  /// Law parameters that are not trivially copyable (e.g. per_joint_set's per-set apertures)
  /// are not in the coupling's sections: the owner restores them with set_law_params after
  /// restore mode (hydraulic_fracture does). Checked before they replace the current ones.
  void set_law_params(const law_params& lp) {
    lp.validate();
    lp_ = lp;
  }

  /// \brief Adds the coupling's sections ("flow.*", flow/coupling_checkpoint.hpp) to a
  /// checkpoint. Pair with io::save_checkpoint (as its `extra`).
  void save(io::archive_writer& w) const { coupling_checkpoint<coupled_flow>::save(*this, w); }

  /// \brief Restores what save() wrote (checkpoint_error naming the file and the reason for a
  /// wrong section version, another law / solver / scalar, a missing or unknown parameter, or a
  /// network that does not fit `sim`). The network is rebuilt from its construction inputs (not
  /// from the current contacts); the solver's cached pattern is reset. On an object built by the
  /// ordinary constructor, construct it BEFORE io::load_checkpoint restores the simulation (the
  /// restore overwrites the contact list and pins the constructor touched), or use the restore
  /// constructor after it. Volumes are recomputed from the current positions; if they differ
  /// from the saved ones (discs moved since the last flow step) the next flow step recomputes
  /// the geometry, as it would have anyway.
  void load(const io::archive_reader& r) { coupling_checkpoint<coupled_flow>::load(*this, r); }

 private:
  template <class>
  friend struct coupling_checkpoint;
  static domain_network<S> empty_network() {
    return domain_network<S>(std::span<const vec2>(), std::span<const S>(), std::span<const edge>());
  }

  S automatic_dt() {
    const S h = stable_dt();
    if (!std::isfinite(double(h)))
      throw simulation_error("hfdem: coupled_flow: no finite automatic flow step (implicit solver without "
                             "max_flow_dt, or no drained domain): pass dt_flow");
    return h;
  }

  std::span<const vec2> positions() const { return std::span<const vec2>(sim_.particles.position); }
  std::span<const S> radii() const { return std::span<const S>(sim_.particles.radius); }

  void require_wellbore() const {
    if (net_.wellbore() == no_index)
      throw invalid_parameter("hfdem: parameter 'wellbore_point' is unset or lies in no domain: no wellbore domain");
  }
  void check_particles() const {
    if (sim_.particles.size() != net_.num_discs())
      throw simulation_error("hfdem: coupled_flow: the simulation has " + std::to_string(sim_.particles.size()) +
                             " particles, the pore network was built for " + std::to_string(net_.num_discs()) +
                             " (particles added or removed after construction)");
  }

  // Graph edges from the contacts, then the network (MODEL.md §8.1).
  domain_network<S> build_network(Sim& sim, const params& p);

  // One aperture_input per pipe edge (MODEL.md §8.3): total normal force (compression +),
  // surface gap (joints: the opening along the joint normal), bond flag, pipe class.
  void fill_aperture_inputs(std::span<const vec2> x, std::span<const S> r);

  // ---- re-identification (flow/reidentify.hpp) ------------------------------------------
  void mark_contacts();
  void reidentify(std::span<const vec2> x, std::span<const S> r);
  // Topology of one split and the sizes of everything indexed by edge, pipe or domain.
  std::size_t apply_split(const face_split& rec);

  // ---- |dV|/V limit (MODEL.md §8.7, file comment) ------------------------------------------
  void clamp_volume_change() {
    const std::size_t nd = net_.num_domains();
    vl_flag_.assign(nd, 0);
    vl_last_.resize(nd);
    auto& st = state_;
    const auto V = net_.volumes();
    vlim_.last_clamped = 0;
    vlim_.last_max_ratio = 0;
    for (std::size_t d = 0; d < nd; ++d) {
      if (st.fixed[d]) continue;
      const S dv = V[d] - st.last_volume[d], cap = p_.max_volume_change * V[d];
      vlim_.last_max_ratio = std::max(vlim_.last_max_ratio, std::abs(dv) / V[d]);
      if (std::abs(dv) <= cap) continue;
      const S booked = dv > 0 ? cap : -cap;
      vl_flag_[d] = 1;
      vl_last_[d] = st.last_volume[d] + booked;   // where last_volume stands after this step
      st.last_volume[d] = V[d] - booked;          // the solver books V - last = booked
      ++vlim_.last_clamped;
    }
    vlim_.clamped += vlim_.last_clamped;
  }
  void carry_volume_change() {
    auto& st = state_;
    const auto V = net_.volumes();
    vlim_.pending = 0;
    for (std::size_t d = 0; d < vl_flag_.size(); ++d) {
      if (vl_flag_[d]) st.last_volume[d] = vl_last_[d];   // the unbooked rest waits for the next steps
      if (!st.fixed[d]) vlim_.pending += std::abs(V[d] - st.last_volume[d]);
    }
  }

  Sim& sim_;
  params p_;
  law_params lp_;
  Solver solver_;
  coupling_schedule schedule_;
  std::vector<edge_source> source_;
  int side_res_[4] = {closed_boundary, closed_boundary, closed_boundary, closed_boundary};
  std::vector<S> reservoir_pressure_;
  domain_network<S> net_;
  fluid_params<S> fluid_eff_{};
  flow_state<S> state_{};
  std::vector<std::size_t> edge_contact_;
  std::vector<aperture_input<S>> per_edge_;
  pressure_force_writer<S> forces_;  ///< the fluid part of applied_force (MODEL.md §8.6)
  std::uint64_t seen_rebuild_ = 0;
  std::uint64_t flow_steps_ = 0;
  std::uint64_t prepared_at_ = 0;
  S flow_time_ = 0;
  bool geometry_valid_ = false;
  domain_reidentifier<S> reid_;  ///< re-identification marks, skipped pairs, counters
  volume_limit_stats<S> vlim_{};
  std::vector<std::uint8_t> vl_flag_;
  std::vector<S> vl_last_;
  std::vector<vec2> built_x_;  ///< disc centres at construction [m] (checkpoint: network rebuild)
  std::vector<S> built_r_;     ///< disc radii at construction [m]
};

}  // namespace hfdem::flow

// The members that read the contacts (file comment).
#include <hfdem/flow/coupling_network.hpp>
