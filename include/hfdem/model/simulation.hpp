// SPDX-License-Identifier: MIT
/// \file simulation<M>: owns the particle store, the contact arrays (disc–disc, joint,
/// disc–wall), the walls and servos and the crack log, and runs the DEM cycle of MODEL.md
/// §1.1: contact update -> force–displacement -> force sums (+ applied forces) -> damping ->
/// integration -> servo. The model M is a struct of policy slots (model/policies.hpp), checked
/// once with readable messages.
///
/// Determinism: contact forces are computed in parallel into per-contact arrays, then each
/// particle sums its own contacts in a fixed order (a CSR adjacency built at every rebuild), so
/// results are bit-identical on any number of OpenMP threads.
///
/// The class and its per-step cycle are here; members of other roles are declared here and
/// defined in headers included at the end: the contact list, bonds, joints and particle
/// removal (model/simulation_topology.hpp), the timestep estimate (model/simulation_timestep.hpp)
/// and the measurements (model/simulation_measurements.hpp).
#pragma once
#include <hfdem/boundary/servo.hpp>
#include <hfdem/boundary/wall.hpp>
#include <hfdem/core/crack_log.hpp>
#include <hfdem/core/error.hpp>
#include <hfdem/core/particle_store.hpp>
#include <hfdem/core/random.hpp>
#include <hfdem/model/contact_array.hpp>
#include <hfdem/model/policies.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <span>
#include <sstream>
#include <string>
#include <vector>

namespace hfdem {

template <class M>
class simulation {
  static constexpr bool model_ok_ = detail::check_model<M>();

 public:
  using model = M;
  using dimension = typename M::dimension;
  using scalar = typename M::scalar;
  using D = dimension;
  using S = scalar;
  using contact_law = typename M::contact_law;
  using joint_law = typename M::joint_law;
  using wall_law = typename M::wall_law;
  using search_type = typename M::search;
  using integrator_type = typename M::integrator;
  using damping_type = typename M::damping;
  using timestep_type = typename M::timestep;
  using vec_t = vec<D, S>;
  using rot_t = rot<D, S>;
  using kinematics = contact_kinematics<D, S>;
  using tensor = Eigen::Matrix<S, D::value, D::value>;

  /// Every parameter of a run, grouped by policy (aggregates; designated initialisers welcome).
  struct settings_type {
    typename contact_law::params contact{};   ///< disc–disc law
    typename wall_law::params wall{};         ///< disc–wall law
    typename damping_type::params damping{};
    typename integrator_type::params integrator{};
    typename timestep_type::params timestep{};
    typename search_type::params search{};
    S contact_margin = 0;  ///< candidate pairs have surface gap <= margin (+ search skin) [m]
  };

  settings_type settings{};
  particle_store<D, S> particles;
  std::vector<boundary::wall<D, S>> walls;
  std::vector<boundary::servo<D, S>> servos;
  std::vector<typename joint_law::params> joint_sets;  ///< one params per joint (normal, strengths)
  crack_log<D, S> cracks;

  contact_array<contact_law, D, S> contacts;    ///< disc–disc contacts, sorted by pair
  contact_array<joint_law, D, S> joints;        ///< smooth-joint contacts, sorted by pair
  std::vector<std::uint32_t> joint_set_of;      ///< joint set of each joint contact
  /// A joint plane that exists whether or not discs touch across it (2D): pairs that come
  /// within reach across the segment a-b later become joint contacts of `set`.
  struct joint_segment {
    vec_t a = vec_t::Zero(), b = vec_t::Zero();  ///< ends [m]
    std::uint32_t set = 0;                       ///< joint set
  };
  std::vector<joint_segment> joint_segments;    ///< registered by register_joint_segment
  contact_array<wall_law, D, S> wall_contacts;  ///< (wall, particle) contacts

  S time = 0;                 ///< mechanical clock [s]
  S dt = 0;                   ///< current step [s]
  std::uint64_t step_count = 0;
  std::uint64_t rebuild_count = 0;  ///< contact-list rebuilds so far (contact indices change at each)
  const S* event_clock = nullptr;  ///< if set, crack times are read from it (fluid clock)

  /// The model's stable name (model_tag, model/policies.hpp): checkpoints store and check it.
  static constexpr std::string model_tag() { return hfdem::model_tag<M>(); }

  simulation() : search_(typename search_type::params{}) { (void)model_ok_; }
  explicit simulation(const settings_type& s) : settings(s), search_(s.search) {
    (void)model_ok_;
    validate();
    validated_ = true;
  }

  /// Validate every parameter group (throws invalid_parameter naming the bad one).
  void validate() {
    settings.contact.validate();
    // Walls default to the discs' linear stiffness, frictionless (thesis walls, MODEL.md §5).
    using cp = typename contact_law::params;
    using wp = typename wall_law::params;
    auto default_wall = [&](const wp& from) {
      if constexpr (requires(wp w) { w.emod; w.rule; w.fric; }) {
        if (settings.wall.emod == 0 && settings.wall.rule != contact::stiffness_rule::direct &&
            settings.wall.kn == 0) {
          settings.wall = from;
          settings.wall.fric = 0;
          if constexpr (requires(wp w) { w.rr_fric; }) settings.wall.rr_fric = 0;
        }
      }
    };
    if constexpr (requires(cp c) { { c.contact } -> std::convertible_to<wp>; }) default_wall(settings.contact.contact);
    else if constexpr (std::is_same_v<cp, wp>) default_wall(settings.contact);
    if (!walls.empty()) settings.wall.validate();
    settings.damping.validate();
    settings.integrator.validate();
    settings.timestep.validate();
    settings.search.validate();
    require_non_negative("contact_margin", settings.contact_margin);
    for (const auto& j : joint_sets) j.validate();
    for (const auto& s : servos) s.p.validate();
  }

  /// Apply new settings (re-creates the search structure).
  void configure(const settings_type& s) {
    settings = s;
    validate();
    search_ = search_type(settings.search);
    topology_dirty_ = true;
    dt = 0;
  }

  std::size_t add_wall(const boundary::wall<D, S>& w) {
    walls.push_back(w);
    topology_dirty_ = true;
    return walls.size() - 1;
  }

  /// Keep the disc–disc contact of particles i < j alive whatever the gap (a flow pipe sits on
  /// it); returns false when the pair has no contact now.
  bool pin_contact(std::uint32_t i, std::uint32_t j) {
    const std::size_t c = contacts.find({i, j});
    if (c == contacts.size()) return false;
    contacts.flags[c] |= contact_pinned;
    return true;
  }

  /// True when the next step re-estimates the timestep regardless of the interval.
  bool timestep_pending() const { return dt_dirty_; }

  /// Called by io::load_checkpoint after the state was restored: the next step rebuilds the
  /// contact list and re-estimates the timestep only if the saved run would have.
  void restored(bool timestep_pending) {
    dt_dirty_ = timestep_pending;
    topology_dirty_ = true;
    validated_ = true;
  }

  /// Force a contact-list rebuild at the next step (after moving particles by hand etc.).
  void invalidate() { topology_dirty_ = true; dt_dirty_ = true; }

  // ----------------------------------------------------------------------------- stepping

  /// One mechanical cycle (MODEL.md §1.1).
  void step() {
    if (!validated_) {
      validate();
      search_ = search_type(settings.search);
      validated_ = true;
    }
    update_contacts();
    if (dt_dirty_ || dt <= 0 || step_count % settings.timestep.interval == 0) update_timestep();
    compute_forces();
    if constexpr (requires { requires timestep_type::scales_mass; }) {
      // Density scaling: a particle that kept its true mass (nothing was loaded at the last
      // estimate) must not be integrated with it at the scaled step once it is loaded.
      if (unscaled_left_ && unscaled_particle_loaded()) update_timestep();
    }
    record_failures();
    sum_forces();
    const std::size_t bad =
        integrator_type::template advance<damping_type>(settings.integrator, settings.damping, particles, dt);
    if (bad < particles.size()) fail_non_finite(bad);
    move_walls();
    time += dt;
    ++step_count;
  }

  void run(std::uint64_t n) {
    for (std::uint64_t k = 0; k < n; ++k) step();
  }

  /// Cycle until pred() is true or max_steps were run; returns the steps run.
  template <class Pred>
  std::uint64_t run_until(Pred&& pred, std::uint64_t max_steps) {
    std::uint64_t k = 0;
    while (k < max_steps && !pred()) {
      step();
      ++k;
    }
    return k;
  }

  // ----------------------------------------------------------------------------- topology

  /// Rebuild the candidate pairs and merge them into the contact arrays when the search says
  /// so (or after a topology change).
  void update_contacts(bool force = false);

  /// Bond every disc–disc contact whose surface gap is <= max_gap [m] (MODEL.md §3.2); returns
  /// the number of bonds installed. Strengths are drawn from g.
  std::size_t install_bonds(rng& g, S max_gap = 0);

  std::size_t bond_count() const {
    std::size_t n = 0;
    if constexpr (contact::BondLaw<contact_law, D, S>)
      for (std::size_t c = 0; c < contacts.size(); ++c) n += contact_law::intact(contacts.state[c]);
    return n;
  }

  /// Add a joint set (normal, stiffness, strengths); returns its index.
  std::size_t add_joint_set(const typename joint_law::params& p) {
    p.validate();
    joint_sets.push_back(p);
    return joint_sets.size() - 1;
  }

  /// MODEL.md §4.3: every disc–disc contact with surface gap <= gap_tol whose centre segment
  /// properly crosses the segment a–b becomes a smooth joint of set `set` (its bond and linear
  /// part are dropped). Returns the number of joint contacts created. 2D only.
  std::size_t install_joint(std::size_t set, const vec_t& a, const vec_t& b, S gap_tol = 0);

  /// \brief Register the segment a-b as a joint plane of set `set` (MODEL.md §4.3, 2D): the
  /// plane exists whether or not two discs touch across it. Every disc–disc pair of the contact
  /// list now, and every pair that enters it at a later rebuild (surface gap <= contact_margin +
  /// skin), whose centre segment properly crosses a-b and which is no joint yet becomes a joint
  /// contact of `set` installed by joint_law::install_formed (dormant until its discs touch,
  /// then unbonded and stress-free at first touch) and flagged contact_formed. Call
  /// install_joint first for the pairs that touch now (they keep the joint's own installation:
  /// carried force, bond). Returns the joint contacts created now. The segments are part of
  /// the checkpoint. Without registered segments a rebuild is exactly what it was.
  std::size_t register_joint_segment(std::size_t set, const vec_t& a, const vec_t& b);

  /// Remove the particles for which keep[i] is false (wellbore carving, floaters); contacts,
  /// joints and wall contacts of removed particles go with them.
  void remove_particles(const std::vector<bool>& keep);

  // ----------------------------------------------------------------------------- measurements

  /// sum_c F^c (x) l^c over disc–disc and joint contacts (MODEL.md §6 step 2); divide by the
  /// area (2D: times thickness) of the region to get the mean stress, compression positive.
  tensor contact_stress_sum() const;

  /// Mean |unbalanced force| of free particles over mean |contact force| of loaded contacts.
  S unbalanced_force_ratio() const;

  S kinetic_energy() const;

  /// Number of active (force-carrying) contacts of particle i, walls included.
  std::vector<int> coordination() const;

  /// Contact kinematics of particles i < j for a step of length step_dt (velocities as now).
  [[gnu::always_inline]] inline kinematics pair_kinematics(std::uint32_t i, std::uint32_t j, S step_dt) const {
    kinematics k;
    pair_geometry(i, j, k);
    pair_motion(i, j, step_dt, k);
    return k;
  }

  /// The geometric part of pair_kinematics: normal, overlap and contact point.
  [[gnu::always_inline]] inline void pair_geometry(std::uint32_t i, std::uint32_t j, kinematics& k) const {
    const vec_t& xa = particles.position[i];
    const vec_t& xb = particles.position[j];
    const S ra = particles.radius[i], rb = particles.radius[j];
    const vec_t d = xb - xa;
    const S dist = d.norm();
    k.normal = dist > 0 ? vec_t(d / dist) : vec_t(vec_t::UnitX());
    k.overlap = ra + rb - dist;
    k.point = xa + (ra - S(0.5) * k.overlap) * k.normal;
  }

  /// The rest of pair_kinematics (relative motion over step_dt, radii, mass), after pair_geometry.
  /// need_mass = false leaves k.mass 0 (for a law whose uses_mass says it does not read it).
  [[gnu::always_inline]] inline void pair_motion(std::uint32_t i, std::uint32_t j, S step_dt, kinematics& k,
                                                 bool need_mass = true) const {
    const vec_t& xa = particles.position[i];
    const vec_t& xb = particles.position[j];
    const S ra = particles.radius[i], rb = particles.radius[j];
    const vec_t va = particles.velocity[i] + cross(particles.spin[i], vec_t(k.point - xa));
    const vec_t vb = particles.velocity[j] + cross(particles.spin[j], vec_t(k.point - xb));
    const vec_t vc = vb - va;
    const S vn = vc.dot(k.normal);
    k.dnormal = vn * step_dt;
    k.dshear = (vc - vn * k.normal) * step_dt;
    k.dcentre = (particles.velocity[j] - particles.velocity[i]) * step_dt;
    k.dtheta = (particles.spin[j] - particles.spin[i]) * step_dt;
    k.radius_a = ra;
    k.radius_b = rb;
    const S ma = particles.inertial_mass[i], mb = particles.inertial_mass[j];
    k.mass = need_mass ? ma * mb / (ma + mb) : S(0);
    k.dt = step_dt;
    k.thickness = particles.thickness;
    k.wall = false;
  }

  /// Kinematics of wall w against particle p (A = wall, B = particle).
  kinematics wall_kinematics(std::uint32_t w, std::uint32_t p, S step_dt) const {
    const auto& wl = walls[w];
    const vec_t& xb = particles.position[p];
    const S rb = particles.radius[p];
    const vec_t c = wl.closest_point(xb);
    const vec_t d = xb - c;
    const S dist = d.norm();
    kinematics k;
    if (dist > 0) k.normal = d / dist;
    else if constexpr (std::is_same_v<D, dim2>) k.normal = vec_t(-wl.direction().y(), wl.direction().x());
    else k.normal = wl.normal;
    k.overlap = rb - dist;
    k.point = c - S(0.5) * k.overlap * k.normal;
    const vec_t vb = particles.velocity[p] + cross(particles.spin[p], vec_t(k.point - xb));
    const vec_t vc = vb - wl.velocity;
    const S vn = vc.dot(k.normal);
    k.dnormal = vn * step_dt;
    k.dshear = (vc - vn * k.normal) * step_dt;
    k.dcentre = (particles.velocity[p] - wl.velocity) * step_dt;
    k.dtheta = particles.spin[p] * step_dt;
    k.radius_a = 0;
    k.radius_b = rb;
    k.mass = particles.inertial_mass[p];
    k.dt = step_dt;
    k.thickness = particles.thickness;
    k.wall = true;
    return k;
  }

  search::particle_view<D, S> particle_view() const {
    return {std::span<const vec_t>(particles.position), std::span<const S>(particles.radius)};
  }
  const search_type& search() const { return search_; }

  /// Per-particle translational and rotational stiffness sums of the last estimate.
  std::span<const S> translational_stiffness() const { return ktr_; }
  std::span<const S> rotational_stiffness() const { return krot_; }

  /// Re-estimate the step (and, for density scaling, the inertial masses) now.
  void update_timestep();

 private:
  /// True when the segments p-q and xa-xb properly cross (orientation tests on both; MODEL.md §4.3).
  static bool segments_cross(const vec_t& p, const vec_t& q, const vec_t& xa, const vec_t& xb);

  /// Contacts `cand` (indices into `contacts`) that are no joint and whose centre segment
  /// crosses a registered joint segment become formed joints of the first such segment's set.
  void form_joints(const std::vector<std::size_t>& cand);

  void rebuild_wall_candidates();

  /// CSR: for each particle the codes (index << 1 | is_b) of its disc–disc contacts, then of
  /// its joints (index offset by contacts.size()), in increasing order.
  void build_adjacency();

  void sort_joints();

  /// Force–displacement at every contact (MODEL.md §1.1 step 2), in parallel, results per contact.
  void compute_forces() {
    any_failure_ = false;
    const std::ptrdiff_t nc = static_cast<std::ptrdiff_t>(contacts.size());
    bool fail = false;
    // The effective mass costs a division per contact; only dashpots read it.
    bool need_mass = true;
    if constexpr (contact::SaysIfItUsesMass<contact_law>) need_mass = contact_law::uses_mass(settings.contact);
#pragma omp parallel for schedule(static) reduction(|| : fail) if (nc > 2048)
    for (std::ptrdiff_t c = 0; c < nc; ++c) {
      if (contacts.flags[c] & contact_replaced) continue;
      const auto [i, j] = contacts.pair[c];
      kinematics k;
      pair_geometry(i, j, k);
      if constexpr (requires(typename contact_law::state& st) { { contact_law::idle(st, S(0)) } -> std::same_as<bool>; }) {
        // A candidate pair that is apart and carries nothing (unbonded, no overlap): the law
        // updates its state as compute() would and the force is exactly zero, so the relative
        // motion is not needed (about 1 in 6 pairs of a calibration specimen; same results).
        if (contact_law::idle(contacts.state[c], k.overlap)) {
          store(contacts, c, k, contact_force<D, S>{}, particles.position[i], particles.position[j]);
          continue;
        }
      }
      pair_motion(i, j, dt, k, need_mass);
      const auto f = compute_quiet<contact_law>(settings.contact, contacts.state[c], k);
      store(contacts, c, k, f, particles.position[i], particles.position[j]);
      fail = fail || f.failure != failure_mode::none;
    }
    const std::ptrdiff_t nj = static_cast<std::ptrdiff_t>(joints.size());
#pragma omp parallel for schedule(static) reduction(|| : fail) if (nj > 2048)
    for (std::ptrdiff_t c = 0; c < nj; ++c) {
      const auto [i, j] = joints.pair[c];
      const auto k = pair_kinematics(i, j, dt);
      const auto f = joint_law::compute(joint_sets[joint_set_of[c]], joints.state[c], k);
      store(joints, c, k, f, particles.position[i], particles.position[j]);
      fail = fail || f.failure != failure_mode::none;
    }
    for (auto& w : walls) {
      w.force.setZero();
      w.normal_force = 0;
      w.contacts = 0;
    }
    for (std::size_t c = 0; c < wall_contacts.size(); ++c) {
      const auto [w, p] = wall_contacts.pair[c];
      const auto k = wall_kinematics(w, p, dt);
      const auto f = compute_quiet<wall_law>(settings.wall, wall_contacts.state[c], k);
      wall_contacts.force[c] = f.force;
      wall_contacts.fn[c] = f.fn;
      wall_contacts.moment_b[c] = f.torque_free ? f.couple : rot_t(moment_of(vec_t(k.point - particles.position[p]), f.force) + f.couple);
      walls[w].force -= f.force;
      walls[w].normal_force += f.fn;
      walls[w].contacts += f.fn > 0;
    }
    any_failure_ = fail;
  }

  /// Law::compute without the reporting-only values (contact_force::fs) when the law offers
  /// `compute<false>`; the cycle reads only force, couple, fn, failure and torque_free.
  template <class Law>
  [[gnu::always_inline]] static inline contact_force<D, S> compute_quiet(const typename Law::params& p,
                                                                         typename Law::state& s, const kinematics& k) {
    if constexpr (requires { Law::template compute<false>(p, s, k); }) return Law::template compute<false>(p, s, k);
    else return Law::compute(p, s, k);
  }

  template <class Arr>
  static void store(Arr& arr, std::ptrdiff_t c, const kinematics& k, const contact_force<D, S>& f,
                    const vec_t& xa, const vec_t& xb) {
    arr.force[c] = f.force;
    arr.fn[c] = f.fn;
    arr.failed[c] = f.failure;
    if (f.torque_free) {
      arr.moment_a[c] = -f.couple;
      arr.moment_b[c] = f.couple;
    } else {
      // MODEL.md §0: M_B += (x_c - x_B) x F_B + M_bar; M_A += (x_c - x_A) x (-F_B) - M_bar.
      arr.moment_b[c] = moment_of(vec_t(k.point - xb), f.force) + f.couple;
      arr.moment_a[c] = moment_of(vec_t(k.point - xa), vec_t(-f.force)) - f.couple;
    }
  }

  /// Serial pass, only in steps where something broke: append crack events in contact order.
  void record_failures() {
    if (!any_failure_) return;
    const S t = event_clock ? *event_clock : time;
    auto scan = [&](auto& arr, const auto& law_params_of, auto law_tag, bool on_joint) {
      using Law = typename decltype(law_tag)::type;
      for (std::size_t c = 0; c < arr.size(); ++c) {
        if (arr.failed[c] == failure_mode::none) continue;
        const auto [i, j] = arr.pair[c];
        const auto k = pair_kinematics(i, j, S(0));
        crack_event<D, S> e;
        e.time = t;
        e.step = step_count;
        e.position = k.point;
        e.normal = k.normal;
        e.particle_a = particles.id[i];
        e.particle_b = particles.id[j];
        e.mode = arr.failed[c];
        e.on_joint = on_joint;
        if constexpr (contact::ReportsFailure<Law, D, S>) {
          const auto r = Law::report(law_params_of(c), arr.state[c], k);
          e.fn = r.fn;
          e.fs = r.fs;
          e.moment = r.moment;
          e.sigma = r.sigma;
          e.tau = r.tau;
          e.size = r.size;
        }
        if constexpr (requires { Law::clear_broken(arr.state[c]); }) Law::clear_broken(arr.state[c]);
        e.tensile_side = e.mode == failure_mode::shear && e.sigma < 0;
        cracks.events.push_back(e);
      }
    };
    scan(contacts, [&](std::size_t) -> const auto& { return settings.contact; },
         std::type_identity<contact_law>{}, false);
    scan(joints, [&](std::size_t c) -> const auto& { return joint_sets[joint_set_of[c]]; },
         std::type_identity<joint_law>{}, true);
    dt_dirty_ = true;  // a broken bond changes the stiffness
  }

  /// MODEL.md §1.1 step 3: each particle sums its own contacts (fixed order, no races).
  void sum_forces() {
    const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(particles.size());
    const std::uint32_t nc = static_cast<std::uint32_t>(contacts.size());
#pragma omp parallel for schedule(static) if (n > 4096)
    for (std::ptrdiff_t i = 0; i < n; ++i) {
      vec_t f = vec_t::Zero();
      rot_t m = rot_zero<D, S>();
      for (std::uint32_t e = adj_offset_[i]; e < adj_offset_[i + 1]; ++e) {
        const std::uint32_t code = adj_[e];
        const std::uint32_t c = code >> 1;
        const bool is_b = code & 1u;
        if (c < nc) {
          // Branch-free on the side: f - F == f + (-1 F) exactly in IEEE arithmetic, and the
          // moment is picked by address (the side alternates unpredictably along the list).
          const S sign = is_b ? S(1) : S(-1);
          f += sign * contacts.force[c];
          m += (is_b ? contacts.moment_b.data() : contacts.moment_a.data())[c];
        } else {
          const std::uint32_t q = c - nc;
          if (is_b) { f += joints.force[q]; m += joints.moment_b[q]; }
          else { f -= joints.force[q]; m += joints.moment_a[q]; }
        }
      }
      particles.force[i] = f;
      particles.moment[i] = m;
    }
    for (std::size_t c = 0; c < wall_contacts.size(); ++c) {
      const auto p = wall_contacts.pair[c].j;
      particles.force[p] += wall_contacts.force[c];
      particles.moment[p] += wall_contacts.moment_b[c];
    }
  }

  /// MODEL.md §1.1 step 6: servo velocities, then move walls.
  void move_walls() {
    for (auto& s : servos) {
      if (s.wall_index >= walls.size()) continue;
      // The wall stiffness is refreshed by stiffness-based time steps; a fixed step never
      // computes it, so take it from the wall's contacts the first time the wall touches.
      if (!(s.kn_wall > 0) && walls[s.wall_index].contacts > 0) s.kn_wall = wall_stiffness(s.wall_index);
      walls[s.wall_index].velocity = s.velocity(walls, particles.thickness, dt);
    }
    for (auto& w : walls) w.translate(vec_t(w.velocity * dt));
  }

  /// True when a loaded contact (non-zero force) touches a particle that had no loaded contact
  /// at the last estimate and still has its true inertial mass.
  bool unscaled_particle_loaded() const;

  /// Largest normal stiffness of the disc contacts of wall w [N/m] (0 without contacts).
  S wall_stiffness(std::size_t w) const;

  [[noreturn]] void fail_non_finite(std::size_t i) const {
    std::ostringstream os;
    os.precision(9);
    os << "hfdem: step " << step_count << ": particle " << i << " (id " << particles.id[i]
       << ") has a non-finite state after integration: position (" << particles.position[i].transpose()
       << "), velocity (" << particles.velocity[i].transpose() << "), force ("
       << (particles.force[i] + particles.applied_force[i]).transpose() << "), dt " << dt;
    throw simulation_error(os.str());
  }

  search_type search_;
  contact_array<contact_law, D, S> scratch_contacts_;
  contact_array<wall_law, D, S> scratch_walls_;
  std::vector<search::pair_ij> wall_pairs_;
  std::vector<std::size_t> new_contacts_;  ///< slots of new contacts at a rebuild (joint segments registered)
  std::vector<vec_t> wall_ref_;
  std::vector<std::uint32_t> adj_offset_, adj_, fill_;
  std::vector<S> ktr_, krot_, kwall_;
  std::vector<vec_t> kdir_;
  S extra_margin_ = 0;
  bool topology_dirty_ = true;
  bool dt_dirty_ = true;
  bool any_failure_ = false;
  bool unscaled_left_ = true;  ///< some particle kept its true mass at the last estimate (density scaling)
  bool validated_ = false;
};

}  // namespace hfdem

// Members defined by role (file comment).
#include <hfdem/model/simulation_measurements.hpp>
#include <hfdem/model/simulation_timestep.hpp>
#include <hfdem/model/simulation_topology.hpp>
