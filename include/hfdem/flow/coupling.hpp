// SPDX-License-Identifier: MIT
/// \file coupled_flow<Sim, ApertureLaw, Solver>: the pore-domain fluid flow of MODEL.md §8
/// coupled to a running 2D simulation<M>. It owns the domain_network built from the contacts
/// of the simulation, the flow_state, the solver and the fluid clock, and writes the pressure
/// forces into sim.particles.applied_force.
///
/// Construction (once; the topology is then frozen, MODEL.md §8.1 "pipes persist"):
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
/// conductance by the cubic law (§8.4), one solver step (§8.4, the Solver policy), pressure
/// forces (§8.6) written into applied_force: the coupling keeps the fluid part it added last
/// time and replaces it, so other applied forces are left alone.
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
#pragma once
#include <hfdem/contact/concepts.hpp>
#include <hfdem/core/error.hpp>
#include <hfdem/core/scalar.hpp>
#include <hfdem/flow/aperture_input.hpp>
#include <hfdem/flow/concepts.hpp>
#include <hfdem/flow/cubic_law.hpp>
#include <hfdem/flow/domains.hpp>
#include <hfdem/flow/network.hpp>
#include <hfdem/flow/pressure_forces.hpp>
#include <hfdem/model/contact_array.hpp>

#include <algorithm>
#include <cmath>
#include <concepts>
#include <cstdint>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <type_traits>
#include <variant>
#include <vector>

namespace hfdem::flow {

// ------------------------------------------------------------------------------ schedules

/// One mechanical step, then one flow step of the same dt (physical; short transients only).
struct lock_step {};
/// n_mech mechanical steps per flow step (quasi-static / fixed-ratio schedules, MODEL.md §8.8).
struct sub_cycled {
  std::uint64_t n_mech = 1;  ///< mechanical steps per flow step [-], >= 1
  void validate() const { require_at_least("n_mech", double(n_mech), 1.0); }
};
/// Rigid particles: flow steps only (pure flow validation, MODEL.md §11.10).
struct flow_only {};

using coupling_schedule = std::variant<lock_step, sub_cycled, flow_only>;

/// Name of a schedule for logs and summaries ("lock_step", "sub_cycled", "flow_only").
inline std::string schedule_name(const coupling_schedule& s) {
  if (std::holds_alternative<lock_step>(s)) return "lock_step";
  if (std::holds_alternative<sub_cycled>(s)) return "sub_cycled";
  return "flow_only";
}

// ------------------------------------------------------------------------------ parameters

/// A side of the specimen's bounding box: a reservoir at fixed pressure, or sealed.
template <Scalar S = double>
struct side_condition {
  bool open = true;  ///< pipes on this side drain into a reservoir (false: closed, no pipe)
  S pressure = 0;    ///< reservoir pressure [Pa] when open
  static side_condition closed() { return {false, S(0)}; }
  static side_condition fixed(S p) { return {true, p}; }
};

/// The four sides (MODEL.md §8.5). Default: all drained at 0 (thesis R3).
template <Scalar S = double>
struct boundary_sides {
  side_condition<S> left{};
  side_condition<S> right{};
  side_condition<S> bottom{};
  side_condition<S> top{};
};

template <Scalar S = double>
struct coupling_params {
  fluid_params<S> fluid{};   ///< K_f [Pa], mu_f [Pa s], pressure floor
  S initial_pressure = 0;    ///< P_i [Pa] of every domain at construction (MODEL.md §8.5)
  S gap_tolerance = 0;       ///< an unbonded disc–disc contact is an edge if its surface gap <= this [m], >= 0
  S storage_porosity = 0;    ///< phi [-] in [0, 1]: 0 = the network's pore volumes; > 0 rescales K_f (file comment)
  pipe_length_rule length_rule = pipe_length_rule::sum_of_radii;  ///< L_p (MODEL.md §8.3)
  /// Length of a reservoir pipe as a fraction of L_p [-], in (0, 1]: 1 = thesis (R_A + R_B);
  /// 0.5 = only the half from the domain to the throat, the reservoir sitting on the centre
  /// line of the boundary discs (docs/flow.md).
  S reservoir_pipe_length_scale = 1;
  /// The same for pipes into the wellbore domain (an open hole has no resistance beyond the throat).
  S wellbore_pipe_length_scale = 1;
  S min_volume_fraction = S(0.01);  ///< V_min / mean initial domain volume [-] in [0, 1] (MODEL.md §8.2)
  pressure_force_form force_form = pressure_force_form::edge;  ///< MODEL.md §8.6
  bool apply_forces = true;         ///< write pressure forces into applied_force
  boundary_sides<S> sides{};        ///< reservoirs by side (MODEL.md §8.5)
  std::optional<vec<dim2, S>> wellbore_point{};  ///< a point inside the hole [m]
  S wellbore_rate = 0;              ///< Q_src of the wellbore domain [m^3/s] per thickness t (production < 0)
  std::optional<S> wellbore_pressure{};  ///< hold the wellbore at this pressure [Pa] instead of a rate
  S max_flow_dt = std::numeric_limits<S>::infinity();  ///< upper bound of an automatic flow step [s], > 0

  void validate() const {
    fluid.validate();
    require_finite("initial_pressure", double(initial_pressure));
    require_non_negative("gap_tolerance", double(gap_tolerance));
    require_closed("storage_porosity", double(storage_porosity), 0.0, 1.0);
    if (!(reservoir_pipe_length_scale > 0 && reservoir_pipe_length_scale <= 1))
      throw_invalid("reservoir_pipe_length_scale", double(reservoir_pipe_length_scale), "(0, 1]");
    if (!(wellbore_pipe_length_scale > 0 && wellbore_pipe_length_scale <= 1))
      throw_invalid("wellbore_pipe_length_scale", double(wellbore_pipe_length_scale), "(0, 1]");
    require_closed("min_volume_fraction", double(min_volume_fraction), 0.0, 1.0);
    for (const auto* s : {&sides.left, &sides.right, &sides.bottom, &sides.top})
      require_finite("sides.pressure", double(s->pressure));
    require_finite("wellbore_rate", double(wellbore_rate));
    if (wellbore_pressure) require_finite("wellbore_pressure", double(*wellbore_pressure));
    if (!(max_flow_dt > 0)) throw_invalid("max_flow_dt", double(max_flow_dt), "(0, inf]");
  }
};

/// Where a graph edge reads its contact data.
enum class edge_source : std::uint8_t { contact, joint };

// ------------------------------------------------------------------------------ coupling

template <class Sim, class Law, class Solver>
  requires ApertureLaw<Law, typename Sim::scalar> && PoreFlowSolver<Solver, typename Sim::scalar>
class coupled_flow {
 public:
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

  coupled_flow(const coupled_flow&) = delete;
  coupled_flow& operator=(const coupled_flow&) = delete;
  ~coupled_flow() {
    if (sim_.event_clock == &flow_time_) sim_.event_clock = nullptr;
  }

 private:
  void init() {
    lp_.validate();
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
    fluid_force_.assign(net_.num_discs(), vec2::Zero());
    scratch_force_.assign(net_.num_discs(), vec2::Zero());
    sim_.event_clock = &flow_time_;
  }

 public:
  // ---- access ---------------------------------------------------------------------------
  const domain_network<S>& network() const { return net_; }
  flow_state<S>& state() { return state_; }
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
  std::span<const vec2> fluid_forces() const { return fluid_force_; }
  /// Reservoir id of a side, or -1 when closed.
  int reservoir_of(int side /*0 left, 1 right, 2 bottom, 3 top*/) const { return side_res_[side]; }
  std::size_t wellbore() const { return net_.wellbore(); }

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

  /// Recompute volumes and conductances at the next flow step even if no mechanical step ran
  /// (after moving discs or changing contact forces by hand).
  void invalidate_geometry() { geometry_valid_ = false; }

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
    solver_.step(net_, state_, dt);
    flow_time_ += dt;
    ++flow_steps_;
    if (p_.apply_forces) write_forces();
    return dt;
  }

  /// Recomputes the pressure forces from the current pressures and positions and writes them
  /// into applied_force (replacing the previous fluid part).
  void write_forces() {
    const auto x = positions();
    std::fill(scratch_force_.begin(), scratch_force_.end(), vec2::Zero());
    add_pressure_forces<S>(net_, x, radii(), std::span<const S>(state_.pressure), std::span<vec2>(scratch_force_),
                           p_.force_form);
    auto& af = sim_.particles.applied_force;
    for (std::size_t i = 0; i < scratch_force_.size(); ++i) af[i] += scratch_force_[i] - fluid_force_[i];  // §8.6
    std::swap(fluid_force_, scratch_force_);
  }

  /// Volumes, contact map, aperture inputs and conductances for the current configuration.
  void prepare() {
    check_particles();
    if (sim_.rebuild_count != seen_rebuild_) refresh_map();
    if (geometry_valid_ && prepared_at_ == sim_.step_count) return;  // nothing moved since
    const auto x = positions();
    const auto r = radii();
    net_.update_volumes(x, r);                                        // MODEL.md §8.2
    fill_aperture_inputs(x, r);
    update_conductances<Law, cubic_law, S>(net_, state_, lp_, std::span<const aperture_input<S>>(per_edge_), x, r,
                                           p_.length_rule);           // MODEL.md §8.3–§8.4
    const auto pipes = net_.pipes();
    const std::size_t wb = net_.wellbore();
    for (std::size_t k = 0; k < pipes.size(); ++k) {
      if (pipes[k].to_reservoir) state_.conductance[k] /= p_.reservoir_pipe_length_scale;
      else if (wb != no_index && (pipes[k].a == wb || pipes[k].b == wb)) state_.conductance[k] /= p_.wellbore_pipe_length_scale;
    }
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
  }

 private:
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
  domain_network<S> build_network(Sim& sim, const params& p) {
    p.validate();
    sim.update_contacts();
    std::vector<edge> edges;
    const auto& ct = sim.contacts;
    for (std::size_t c = 0; c < ct.size(); ++c) {
      if (ct.flags[c] & contact_replaced) continue;
      const auto [i, j] = ct.pair[c];
      bool bonded = false;
      if constexpr (contact::BondLaw<contact_law, D, S>) bonded = contact_law::intact(ct.state[c]);
      const S gap = (sim.particles.position[j] - sim.particles.position[i]).norm() - sim.particles.radius[i] -
                    sim.particles.radius[j];
      if (bonded || gap <= p.gap_tolerance) {
        edges.push_back(edge{i, j});
        source_.push_back(edge_source::contact);
      }
    }
    for (std::size_t c = 0; c < sim.joints.size(); ++c) {
      edges.push_back(edge{sim.joints.pair[c].i, sim.joints.pair[c].j});
      source_.push_back(edge_source::joint);
    }
    // reservoir ids: open sides numbered in the order left, right, bottom, top
    const side_condition<S>* sides[4] = {&p.sides.left, &p.sides.right, &p.sides.bottom, &p.sides.top};
    int next = 0;
    for (int s = 0; s < 4; ++s) {
      side_res_[s] = sides[s]->open ? next++ : closed_boundary;
      if (sides[s]->open) reservoir_pressure_.push_back(sides[s]->pressure);
    }
    const by_side cls{side_res_[0], side_res_[1], side_res_[2], side_res_[3]};
    network_params<S> np{.thickness = sim.particles.thickness, .min_volume_fraction = p.min_volume_fraction,
                         .wellbore_point = p.wellbore_point};
    return domain_network<S>(std::span<const vec2>(sim.particles.position), std::span<const S>(sim.particles.radius),
                             std::span<const edge>(edges), np, cls);
  }

  // One aperture_input per pipe edge (MODEL.md §8.3): total normal force (compression +),
  // surface gap (joints: the opening along the joint normal), bond flag, pipe class.
  void fill_aperture_inputs(std::span<const vec2> x, std::span<const S> r) {
    for (const network_pipe& q : net_.pipes()) {
      const std::size_t e = q.edge;
      aperture_input<S>& in = per_edge_[e];
      const std::size_t c = edge_contact_[e];
      const S geo_gap = (x[q.j] - x[q.i]).norm() - r[q.i] - r[q.j];
      if (source_[e] == edge_source::contact) {
        in.joint = false;
        in.cls = pipe_class::matrix;
        in.gap = geo_gap;
        if (c == absent) {
          in.normal_force = 0;
          in.bond_intact = false;
        } else {
          in.normal_force = sim_.contacts.fn[c];
          if constexpr (contact::BondLaw<contact_law, D, S>) in.bond_intact = contact_law::intact(sim_.contacts.state[c]);
          else in.bond_intact = false;
        }
      } else {
        in.joint = true;
        in.cls = pipe_class::natural_fracture;
        if (c == absent) {
          in.normal_force = 0;
          in.bond_intact = false;
          in.gap = geo_gap;
        } else {
          const auto& js = sim_.joints.state[c];
          in.normal_force = sim_.joints.fn[c];
          if constexpr (contact::BondLaw<joint_law, D, S>) in.bond_intact = joint_law::intact(js);
          else in.bond_intact = false;
          if constexpr (requires { js.un; js.ud; }) in.gap = js.un - js.ud;  // opening along n_j since install
          else in.gap = geo_gap;
        }
      }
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
  std::vector<vec2> fluid_force_, scratch_force_;
  std::uint64_t seen_rebuild_ = 0;
  std::uint64_t flow_steps_ = 0;
  std::uint64_t prepared_at_ = 0;
  S flow_time_ = 0;
  bool geometry_valid_ = false;
};

}  // namespace hfdem::flow
