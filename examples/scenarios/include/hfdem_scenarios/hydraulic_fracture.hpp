// SPDX-License-Identifier: MIT
/// \file The hydraulic-fracturing experiment of SPEC.md §4 (R3) and §5 (R4): a square bonded
/// specimen (hf_specimen.hpp) confined by servo walls (sigma_H on x, sigma_h on y), aperture
/// parameters from the permeability calibration (lab/permeameter.hpp) or given, a central
/// wellbore with optional notches and natural fractures (hf_natural_fractures.hpp), constant
/// injection per unit thickness under the staggered hydro-mechanical scheme of
/// flow/staggered_scheme.hpp; divergence guards stop a run that leaves the physics
/// (analysis/divergence_guard.hpp); stop rule, tip tracking, wellbore ledger and checkpoint.
/// Settings: hf_params (hf_params.hpp). Every rule, why it is there and what it was measured to
/// do: docs/hydraulic_fracture.md.
/// Over 600 lines because the build, the injection loop, its stop rule, the tip tracking and the
/// checkpoint of the "hf.*" sections all read and write the loop's state.
#pragma once
#include <hfdem/analysis/divergence_guard.hpp>
#include <hfdem/analysis/fracture_metrics.hpp>
#include <hfdem/analysis/pressure_events.hpp>
#include <hfdem/core/error.hpp>
#include <hfdem_scenarios/hf_params.hpp>
#include <hfdem_scenarios/hf_specimen.hpp>
#include <hfdem/lab/permeameter.hpp>
#include <hfdem/flow/aperture/per_class.hpp>
#include <hfdem/flow/aperture/per_joint_set.hpp>
#include <hfdem/flow/aperture/residual_closure.hpp>
#include <hfdem/flow/coupling.hpp>
#include <hfdem/flow/implicit_solver.hpp>
#include <hfdem/flow/staggered_scheme.hpp>
#include <hfdem/io/checkpoint.hpp>
#include <hfdem/io/option_diff.hpp>
#include <hfdem/specimen/joints.hpp>
#include <hfdem/specimen/wellbore.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>
#include <unordered_set>
#include <utility>
#include <vector>

namespace hfdem::experiment {

/// Why inject() ended (docs/hydraulic_fracture.md "Stop rule").
enum class hf_stop : std::uint8_t {
  running = 0,         ///< not finished (or paused)
  stabilised = 1,      ///< reached a side, then the wellbore pressure stabilised
  post_reach_cap = 2,  ///< reached a side, not stabilised by (1 + max_post_reach_fraction) t_r
  time_cap = 3,        ///< max_time before the fracture reached a side
  flow_step_cap = 4    ///< max_flow_steps (before or after reaching)
};

/// One recorded flow step.
struct hf_record {
  double time = 0;             ///< flow time at the end of the step [s]
  double pressure = 0;         ///< wellbore pressure [Pa]
  double dt = 0;               ///< flow step [s]
  /// Cumulative counts, by reported mode (crack_log.hpp crack_mode, MODEL.md §3.5): tensile,
  /// shear under compression, shear on the tensile side; cracks = their sum.
  std::size_t cracks = 0, tensile = 0, shear = 0, shear_tensile_side = 0;
  std::size_t wellbore_cracks = 0;  ///< cracks with a parent disc on the wellbore polygon
  std::uint64_t mech_steps = 0;     ///< mechanical steps of this cycle
  double ufr = 0;                   ///< network force ratio after them
  double sigma_x = 0, sigma_y = 0;  ///< mean wall stresses (left/right, bottom/top) [Pa]
  double injected = 0;              ///< cumulative Q_src dt [m^3]
  double wellbore_storage = 0;      ///< cumulative (V_w / K_f + C) dP + dV_w [m^3] (C: injection_compliance)
  double wellbore_outflow = 0;      ///< cumulative flow from the wellbore into the specimen [m^3]
  /// Cumulative fluid volume the P >= 0 floor added to the wellbore [m^3] (its cavitation void,
  /// docs/hydraulic_fracture.md): injected + wellbore_void = wellbore_storage + wellbore_outflow.
  double wellbore_void = 0;
  double boundary_outflow = 0;      ///< cumulative outflow into the drained sides [m^3]
  double max_volume_change = 0;     ///< largest |dV|/V of the step [-]
  std::array<double, 2> tip{0, 0};    ///< crack-tip distance of each wing from the centre [m]
  std::array<double, 2> front{0, 0};  ///< fluid-front distance of each wing [m]
};

/// The policies of the experiment, one slot each; an example swaps one by deriving from this
/// struct and naming only that slot (examples/compose_experiment/main.cpp).
struct hf_policies {
  using model = hf_model;  ///< mechanics: simulation<model> (model/policies.hpp slots)
  /// Pipe aperture law of the matrix and the notch; its params must be residual_closure's (the
  /// permeability calibration and hf_params::aperture set them).
  using matrix_law = flow::residual_closure;
  using solver = flow::implicit_solver<double>;  ///< pore-pressure solver (floor_added, set_extra_compliance)
  /// The hydro-mechanical step on the coupling (flow/staggered_scheme.hpp).
  template <class Sim, class Coupling>
  using scheme = flow::staggered_scheme<Sim, Coupling>;
};

/// The experiment: build(), then inject(observer). The simulation and the coupling stay
/// inside (the coupling must not move: it points the crack clock at its fluid clock).
template <class Policies = hf_policies>
class basic_hydraulic_fracture {
 public:
  using policies = Policies;
  using simulation_type = simulation<typename Policies::model>;
  /// Matrix and notch pipes: matrix_law; natural-fracture pipes: their w_f (install_joints).
  using law = flow::per_joint_set<flow::per_class<typename Policies::matrix_law, typename Policies::matrix_law>>;
  using coupling = flow::coupled_flow<simulation_type, law, typename Policies::solver>;
  using scheme_type = typename Policies::template scheme<simulation_type, coupling>;
  static_assert(std::is_same_v<typename Policies::matrix_law::params, flow::residual_closure::params>,
                "hydraulic_fracture: Policies::matrix_law must take residual_closure's params");

  explicit basic_hydraulic_fracture(const hf_params& p) : p_(p) {
    p_.validate();
    if (!std::is_same_v<typename Policies::model, hf_model> && p_.install_joints)
      throw_invalid("install_joints (natural fractures)", 1, "unset: the installer is written for hf_model");
  }
  basic_hydraulic_fracture(const basic_hydraulic_fracture&) = delete;
  basic_hydraulic_fracture& operator=(const basic_hydraulic_fracture&) = delete;

  /// \brief Genesis, confinement, aperture calibration, wellbore, notch, equilibrium, pore
  /// network. progress(sim) is called at the genesis' equilibrium checks.
  template <class Progress>
  void build(Progress&& progress) {
    const auto& mat = p_.micro ? *p_.micro : specimen::material_by_name(p_.sample.material);
    mat_ = &mat;
    const double rmin = p_.resolved_r_min();
    g_ = hf_genesis_params(p_.sample.side, rmin, p_.seed, p_.sample.height);
    vessel_ = build_hf_specimen(sim_, mat, g_, p_.sample.sigma_H, p_.sample.sigma_h, spec_rep_, progress);
    auto box = specimen::box_of(sim_, vessel_);
    centre_ = {0.5 * (box.x0 + box.x1), 0.5 * (box.y0 + box.y1)};
    // aperture parameters: given, or calibrated to the sample's permeability (MODEL.md §8.9)
    if (p_.aperture) {
      law_.base.matrix = *p_.aperture;
    } else {
      lab::aperture_calibration_params cp{.target_permeability = p_.sample.permeability_md * lab::millidarcy,
                                     .tension_multiplier = p_.tension_multiplier};
      calibration_ = lab::calibrate_aperture(sim_, box.x0, box.x1, box.y0, box.y1, cp);
      law_.base.matrix = calibration_->law;
    }
    law_.base.fracture = law_.base.matrix;
    law_.tension_multiplier = law_.base.matrix.tension_multiplier;
    // wellbore and notch (SPEC.md §4)
    r_w_ = 0.5 * p_.sample.wellbore_diameter;
    well_rep_ = specimen::carve_wellbore(sim_, {.x = centre_.x, .y = centre_.y, .radius = r_w_});
    const double rbar = lab::mean_radius(sim_);
    r_max_ = 0;
    for (std::size_t i = 0; i < sim_.particles.size(); ++i) r_max_ = std::max(r_max_, double(sim_.particles.radius[i]));
    if (p_.sample.notch != notch_direction::none || p_.notch_angle_deg) {
      notch_angle_ = p_.notch_angle_deg ? *p_.notch_angle_deg : (p_.sample.notch == notch_direction::along_sigma_H ? 0.0 : 90.0);
      notch_length_ = p_.resolved_notch_length(rbar);  // in mm, or in measured mean diameters
      const auto jp = specimen::notch_joint_params(mat);
      const auto install = [&](double angle) {
        return specimen::install_notch(sim_, {.x = centre_.x, .y = centre_.y, .wellbore_radius = r_w_,
                                              .length = notch_length_, .angle = angle},
                                       jp);
      };
      notch_rep_ = install(notch_angle_);
      for (double a : p_.extra_notch_angles_deg)   // further notch lines (SPEC R3b notch pairs)
        notch_rep_.contacts += install(a).contacts;
    }
    if constexpr (std::is_same_v<typename Policies::model, hf_model>) {
      if (p_.install_joints) {  // natural fractures (hf_params::install_joints)
        law_.fracture_aperture = p_.install_joints(sim_, hf_site{centre_.x, centre_.y, r_w_, p_.sample.side, rmin, rbar, p_.sample.height});
        law_.validate();
      }
    }
    settle_ = specimen::equilibrate(sim_, vessel_, g_, p_.settle_cycles, g_.stress_tolerance, [](const auto&) {});
    sim_.cracks.clear();  // cracks of the confinement / carving are not part of the injection record
    // pore network (MODEL.md §8.1, §8.5): drained sides at 0, wellbore with the injection rate
    flow::coupling_params<double> cp{
        .fluid = {.bulk_modulus = p_.fluid_bulk_modulus, .viscosity = p_.viscosity, .pressure_floor = true},
        .initial_pressure = 0,
        .gap_tolerance = 1e-9,
        .reservoir_pipe_length_scale = 0.5,
        .wellbore_pipe_length_scale = 0.5,
        .wellbore_point = vec<dim2, double>(centre_.x, centre_.y),
        .wellbore_rate = p_.injection_rate / p_.sample.open_length,  // SPEC.md §4: per unit thickness
    };
    cp.apply_forces = false;  // the scheme writes the relaxed pressures' forces (flow/staggered_scheme.hpp)
    cp.max_volume_change = p_.scheme.volume_change_cap;  // divergence guard (docs/hydraulic_fracture.md)
    flow_ = std::make_unique<coupling>(sim_, cp, law_, flow::sub_cycled{.n_mech = p_.scheme.mech_steps});
    const auto& net = flow_->network();
    if (net.wellbore() == flow::no_index)
      throw simulation_error("hfdem: hydraulic_fracture: the wellbore centre lies in no pore domain");
    wb_ids_.clear();
    for (std::size_t i : net.domain_cycle(net.wellbore())) wb_ids_.insert(sim_.particles.id[i]);
    for (std::size_t k = 0; k < net.num_pipes(); ++k) {
      const auto& q = net.pipes()[k];
      if (!q.to_reservoir && (q.a == net.wellbore() || q.b == net.wellbore())) wb_pipes_.push_back(k);
    }
    last_vw_ = net.volume(net.wellbore());
    scheme_ = std::make_unique<scheme_type>(sim_, *flow_, p_.scheme, p_.injection_compliance);
    built_ = true;
  }
  void build() {
    build([](const auto&) {});
  }

  /// \brief Injects until the fracture reached a side and the wellbore pressure stabilised after
  /// it (docs/hydraulic_fracture.md "Stop rule"; or a cap); observer(*this, record) is called after every flow step.
  template <class Observer>
  void inject(Observer&& observer) {
    inject(observer, [](const basic_hydraulic_fracture&) { return false; });
  }
  /// \brief The same, asking pause(*this) after every flow step that does not end the run
  /// (the state is then a clean loop boundary: save_checkpoint() there restarts exactly);
  /// returns false when pause said true (call inject again, or restore a checkpoint, to go
  /// on), true when the run ended.
  template <class Observer, class Pause>
  bool inject(Observer&& observer, Pause&& pause) {
    if (!built_) throw simulation_error("hfdem: hydraulic_fracture: call build() or restore() before inject()");
    auto& cf = *flow_;
    const auto& net = cf.network();
    const std::size_t wb = net.wellbore();
    const double q_src = p_.injection_rate / p_.sample.open_length;
    auto& cur = cursor_;
    if (cur.finished) return true;
    if (!cur.started) {
      // MODEL.md §8.5 rigid-hole ramp, with the injection system's compliance in series
      const double c_inj = p_.injection_compliance;
      const double ramp = c_inj > 0 ? q_src / (net.volume(wb) / p_.fluid_bulk_modulus + c_inj)
                                    : p_.fluid_bulk_modulus * q_src / net.volume(wb);
      dt_ramp_ = scheme_->ramp_dt(ramp);
      cur.t_cap = p_.max_time;
      if (!(cur.t_cap > 0)) {
        const double hw = std::max(3 * p_.sample.sigma_h - p_.sample.sigma_H + 5e6, 5e6);
        cur.t_cap = 20 * hw / ramp;
      }
      cur.dt = dt_ramp_;
      cur.vol_old.assign(net.volumes().begin(), net.volumes().end());
      cur.rec = hf_record{};
      reached_time_ = -1;
      first_wb_crack_ = npos;
      cur.box0 = specimen::box_of(sim_, vessel_);
      cur.n = 0;
      cur.started = true;
    }
    const double t_cap = cur.t_cap;
    double& dt = cur.dt;
    std::vector<double>& vol_old = cur.vol_old;
    hf_record& rec = cur.rec;
    const auto& box0 = cur.box0;
    for (; cur.n < p_.max_flow_steps;) {
      // one cycle of the staggered scheme (flow/staggered_scheme.hpp, MODEL.md §8.8)
      const std::size_t cracks_before = rec.cracks;
      const flow::staggered_step step =
          scheme_->cycle(dt, [&] { return specimen::network_force_ratio(sim_, g_.floater_contacts); });
      const double p_new = step.wellbore_pressure;
      // ledger of the wellbore (injected + void = storage + flow into the specimen); the void
      // from the solver's floor (docs/hydraulic_fracture.md)
      const double vw = net.volume(wb);
      rec.injected += q_src * dt;
      rec.wellbore_storage += step.wellbore_storage;
      if (p_.scheme.cavitation_void) rec.wellbore_void = step.wellbore_void;
      else rec.wellbore_void += step.wellbore_floor_added;   // the plain floor creates it
      last_vw_ = vw;
      double qout = 0;
      for (std::size_t k : wb_pipes_) qout += (net.pipes()[k].a == wb ? 1.0 : -1.0) * cf.state().flow_rate[k];
      rec.wellbore_outflow += qout * dt;
      rec.boundary_outflow = cf.state().ledger.boundary_outflow;
      double dvmax = 0;
      const auto V = net.volumes();
      for (std::size_t d = 0; d < V.size(); ++d) {
        dvmax = std::max(dvmax, std::abs(V[d] - vol_old[d]) / V[d]);
        vol_old[d] = V[d];
      }
      rec.time = cf.flow_time();
      rec.pressure = p_new;
      rec.dt = dt;
      rec.mech_steps = step.mech_steps;
      rec.ufr = step.ufr;
      rec.max_volume_change = dvmax;
      count_cracks(rec);
      const auto st = specimen::wall_stresses(sim_, vessel_);
      rec.sigma_x = 0.5 * (st[1] + st[3]);
      rec.sigma_y = 0.5 * (st[0] + st[2]);
      track_tips(rec);
      records_.push_back(rec);
      observer(*this, rec);
      check_divergence_guards(rec, cracks_before, cur.n + 1);  // after the observer: the record is kept
      // reached a side?
      // only cracks after the first wellbore break count: a lone bond breaking at a loaded
      // side before initiation is not the fracture reaching it (seen in the 15 cm R3b runs)
      // (a crack at the wellbore wall, or at the tip of a notch, which is part of the hole)
      if (first_wb_crack_ == npos) {
        const auto& ev = sim_.cracks.events;
        const double reach = r_w_ + (std::isfinite(notch_length_) ? notch_length_ : 0.0) + 2 * r_max_;
        for (std::size_t k = 0; k < ev.size() && first_wb_crack_ == npos; ++k) {
          const double dx = double(ev[k].position[0]) - centre_.x, dy = double(ev[k].position[1]) - centre_.y;
          if (std::hypot(dx, dy) <= reach) first_wb_crack_ = k;
        }
      }
      if (reached_time_ < 0 && first_wb_crack_ != npos && crack_near_boundary(box0, reach_scan_from()))
        reached_time_ = rec.time;
      if (reached_time_ >= 0 && rec.time >= reached_time_ * (1 + p_.post_reach_fraction)) {
        const bool stabilised = pressure_stabilised();  // docs/hydraulic_fracture.md, stop rule
        if (stabilised || rec.time >= reached_time_ * (1 + p_.max_post_reach_fraction)) {
          cur.stop = stabilised ? hf_stop::stabilised : hf_stop::post_reach_cap;
          break;
        }
      }
      if (reached_time_ < 0 && rec.time >= t_cap) {  // after reaching, the post-reach cap governs
        cur.stop = hf_stop::time_cap;
        break;
      }
      // next flow step (docs/hydraulic_fracture.md)
      dt = scheme_->next_dt(step, rec.cracks > cracks_before, dvmax, dt_ramp_);
      ++cur.n;
      if (cur.n < p_.max_flow_steps && pause(std::as_const(*this))) return false;
    }
    if (cur.stop == hf_stop::running) cur.stop = hf_stop::flow_step_cap;
    cur.finished = true;
    return true;
  }

  // ---- checkpoint / restart (docs/hydraulic_fracture.md) ------------------------------------------------

  /// Version of the "hf.*" sections; bump it when their layout or meaning changes.
  /// 2: hf_record::wellbore_void, "hf.void"; 3: "hf.vref"; 4: hf_record::shear_tensile_side;
  /// 5: the coupling scheme's state in its own "scheme.*" sections, the parameter text from hf_fields;
  /// 6: "hf.geometry", "hf.cursor", "hf.report.installed" and "hf.calibration" are named fields
  static constexpr std::uint32_t checkpoint_version = 6;

  /// \brief Writes the whole run (sim, flow, "hf.*") and the caller's sections
  /// (`extra(io::archive_writer&)`, names not starting with "sim.", "flow." or "hf.") to `path`
  /// atomically, keeping the previous file as `path.prev`. Call between flow steps (from the
  /// pause callback of inject, or after build()).
  template <class Extra>
  void save_checkpoint(const std::string& path, Extra&& extra) {
    if (!built_) throw simulation_error("hfdem: hydraulic_fracture: nothing to checkpoint before build()");
    io::save_checkpoint(path, sim_, [&](io::archive_writer& w) {
      flow_->save(w);
      scheme_->save(w);
      save_state(w);
      extra(w);
    });
  }
  void save_checkpoint(const std::string& path) {
    save_checkpoint(path, [](io::archive_writer&) {});
  }

  /// \brief Instead of build(): restores the run saved by save_checkpoint() with the same
  /// parameters (io::checkpoint_error naming the file and the reason for a truncated,
  /// corrupt, wrong-version file, or one written with other parameters);
  /// `extra(const io::archive_reader&)` reads the caller's sections.
  template <class Extra>
  void restore(const std::string& path, Extra&& extra) {
    if (built_) throw simulation_error("hfdem: hydraulic_fracture: restore() replaces build(); the run is already built");
    mat_ = p_.micro ? &*p_.micro : &specimen::material_by_name(p_.sample.material);
    g_ = hf_genesis_params(p_.sample.side, p_.resolved_r_min(), p_.seed, p_.sample.height);
    io::load_checkpoint(path, sim_, [&](const io::archive_reader& r) {
      const auto ver = r.get_scalar<std::uint32_t>("hf.version");
      if (ver != checkpoint_version)
        refuse(r, "hf sections have version " + std::to_string(ver) + ", this build reads version " +
                      std::to_string(checkpoint_version) +
                      (ver < checkpoint_version ? " (written by an older build: rerun from the start)" : ""));
      const std::string was = r.get_string("hf.params");
      if (was != params_text())
        refuse(r, "written with other experiment parameters (" + io::describe_option_differences(was, params_text()) +
                      "); restart with the same options");
      flow_ = std::make_unique<coupling>(sim_, r);
      scheme_ = std::make_unique<scheme_type>(sim_, *flow_, p_.scheme, p_.injection_compliance, r);
      load_state(r);
      flow_->set_law_params(law_);  // per-set fracture apertures: not in the coupling's sections
      extra(r);
    });
    built_ = true;
  }
  void restore(const std::string& path) {
    restore(path, [](const io::archive_reader&) {});
  }

  /// Flow steps done by inject() so far.
  std::uint64_t flow_steps() const { return cursor_.n; }
  /// Has inject() reached its end (fracture at the boundary and then a stable pressure, or a cap)?
  bool finished() const { return cursor_.finished; }
  /// Every parameter that changes the results, as text (stored in checkpoints and compared).
  std::string params_text() const { return p_.text(); }

  // ---- access ---------------------------------------------------------------------------
  const hf_params& params() const { return p_; }
  simulation_type& sim() { return sim_; }
  const simulation_type& sim() const { return sim_; }
  coupling& flow() { return *flow_; }
  const coupling& flow() const { return *flow_; }
  const std::vector<hf_record>& records() const { return records_; }
  const specimen::material& material() const { return *mat_; }
  const specimen::rectangle_vessel& vessel() const { return vessel_; }
  const hf_specimen_report& specimen_report() const { return spec_rep_; }
  const std::optional<lab::aperture_calibration>& calibration() const { return calibration_; }
  const law::params& aperture_law() const { return law_; }
  const specimen::wellbore_report& wellbore_report() const { return well_rep_; }
  const specimen::joint_report& notch_report() const { return notch_rep_; }
  const specimen::stage_report& settle_report() const { return settle_; }
  analysis::point2 centre() const { return centre_; }
  double wellbore_radius() const { return r_w_; }
  double notch_angle_deg() const { return notch_angle_; }
  double notch_length() const { return notch_length_; }
  double max_radius() const { return r_max_; }
  double ramp_dt() const { return dt_ramp_; }
  /// Flow time when a crack first came within the boundary margin of a side [s] (< 0: never).
  double reached_time() const { return reached_time_; }
  /// Why inject() ended (hf_stop::running before it has).
  hf_stop stop() const { return cursor_.stop; }
  /// stop() in words, for summary.json's stop_reason.
  std::string stop_reason() const {
    switch (cursor_.stop) {
      case hf_stop::running: return "running";
      case hf_stop::stabilised: return "stabilised after reaching a side";
      case hf_stop::post_reach_cap: return "post-reach cap (max_post_reach_fraction), not stabilised";
      case hf_stop::time_cap: return "time cap (max_time) before the fracture reached a side";
      case hf_stop::flow_step_cap:
        return reached_time_ >= 0 ? "flow-step cap (max_flow_steps) after reaching a side, not stabilised"
                                  : "flow-step cap (max_flow_steps) before the fracture reached a side";
    }
    return "unknown";
  }
  /// The wellbore-pressure series the stop rule reads and the examples analyse: (0, 0), then
  /// (time [s], pressure [Pa]) of every record.
  struct pressure_series_t {
    std::vector<double> time, pressure;
  };
  pressure_series_t pressure_series() const {
    pressure_series_t s;
    fill_pressure_series(s);
    return s;
  }
  /// pressure_series() written into `s`, reusing its capacity.
  void fill_pressure_series(pressure_series_t& s) const {
    s.time.assign(1, 0.0);
    s.pressure.assign(1, 0.0);
    s.time.reserve(records_.size() + 1);
    s.pressure.reserve(records_.size() + 1);
    for (const auto& r : records_) {
      s.time.push_back(r.time);
      s.pressure.push_back(r.pressure);
    }
  }
  /// Settings of analysis::find_pressure_events / stabilised_pressure for pressure_series(),
  /// as the stop rule reads it (docs/hydraulic_fracture.md, stop):
  /// plateau_fraction and plateau_drift_tolerance of the parameters and, once the fracture
  /// reached a side, breakdown_before_time = plateau_start_time = reached_time().
  analysis::pressure_event_params pressure_event_settings() const {
    analysis::pressure_event_params e{};
    e.plateau_fraction = p_.plateau_fraction;
    e.plateau_drift_tolerance = p_.plateau_drift_tolerance;
    if (reached_time_ >= 0) {
      e.breakdown_before_time = reached_time_;
      e.plateau_start_time = reached_time_;
    }
    return e;
  }
  /// Is the crack of persistent parent ids (a, b) on the wellbore wall?
  bool on_wellbore(std::uint32_t a, std::uint32_t b) const { return wb_ids_.count(a) || wb_ids_.count(b); }

  /// Crack positions [m] (all events so far).
  std::vector<analysis::point2> crack_points() const {
    std::vector<analysis::point2> pts;
    for (const auto& e : sim_.cracks.events) pts.push_back({double(e.position[0]), double(e.position[1])});
    return pts;
  }
  /// Domains filled with fluid so far (wellbore excluded).
  std::size_t wet_domains() const { return scheme_->wet_domains(); }
  /// Centroids of the wet pore domains (wellbore excluded; without dry_pores: P > 0) [m].
  std::vector<analysis::point2> pressurised_points() const {
    const auto& net = flow_->network();
    const auto x = std::span<const vec<dim2, double>>(sim_.particles.position);
    std::vector<analysis::point2> pts;
    for (std::size_t d = 0; d < net.num_domains(); ++d) {
      if (d == net.wellbore()) continue;
      if (p_.scheme.dry_pores ? flow_->state().fixed[d] != 0 : !(flow_->state().pressure[d] > 0)) continue;
      const auto c = net.centroid(d, x);
      pts.push_back({double(c.x()), double(c.y())});
    }
    return pts;
  }

 private:
  /// The injection loop between two flow steps (inject()).
  struct injection_cursor {
    std::uint64_t n = 0;              ///< flow steps done
    double dt = 0;                    ///< next dt_f [s]
    double t_cap = 0;                 ///< flow time cap [s]
    std::vector<double> vol_old;      ///< domain volumes after the last step [m^3]
    hf_record rec{};                  ///< the last record (cumulative ledger)
    specimen::vessel_box box0{};      ///< box at the start of the injection
    bool started = false, finished = false;
    hf_stop stop = hf_stop::running;  ///< set when the loop ends
  };

  [[noreturn]] static void refuse(const io::archive_reader& r, const std::string& why) {
    throw io::checkpoint_error("hfdem: checkpoint '" + r.path() + "' refused: hydraulic_fracture: " + why);
  }
  // The named-field groups of the "hf.*" sections ("<group>.<field>", one section per field):
  // load_state() refuses a file with a missing or an extra field, naming it.
  static constexpr std::string_view geometry_fields[] = {"centre_x",     "centre_y", "wellbore_radius",
                                                         "r_max",        "notch_angle", "notch_length",
                                                         "wellbore_volume", "dt_ramp", "reached_time"};
  static constexpr std::string_view cursor_fields[] = {"flow_steps", "started", "finished", "stop", "dt",
                                                       "t_cap",      "volumes", "record",   "box"};
  static constexpr std::string_view installed_fields[] = {"sigma_x", "sigma_y"};
  static constexpr std::string_view calibration_fields[] = {"permeability", "relative_error", "converged"};
  // geometry_fields in order, as pointers into *this (const or not)
  template <class Self>
  static auto geometry_values(Self& s) {
    return std::array{&s.centre_.x, &s.centre_.y, &s.r_w_, &s.r_max_, &s.notch_angle_, &s.notch_length_,
                      &s.last_vw_, &s.dt_ramp_, &s.reached_time_};
  }
  void save_state(io::archive_writer& w) const {
    w.put_scalar("hf.version", checkpoint_version);
    w.put_string("hf.params", params_text());
    w.put_scalar("hf.vessel", vessel_);
    w.put_scalar("hf.report.genesis", spec_rep_.genesis);
    w.put_scalar("hf.report.confinement", spec_rep_.confinement);
    w.put_scalar("hf.report.installed.sigma_x", spec_rep_.sigma_x);
    w.put_scalar("hf.report.installed.sigma_y", spec_rep_.sigma_y);
    w.put_scalar("hf.report.wellbore", well_rep_);
    w.put_scalar("hf.report.notch", notch_rep_);
    w.put_scalar("hf.report.settle", settle_);
    w.put_scalar("hf.calibrated", std::uint8_t(calibration_.has_value()));
    if (calibration_) {
      w.put_scalar("hf.calibration.permeability", calibration_->permeability);
      w.put_scalar("hf.calibration.relative_error", calibration_->relative_error);
      w.put_scalar("hf.calibration.converged", std::uint8_t(calibration_->converged ? 1 : 0));
    }
    w.put_scalar("hf.law", law_.base);
    w.put("hf.law.fracture_aperture", law_.fracture_aperture);
    w.put_scalar("hf.law.tension_multiplier", law_.tension_multiplier);
    std::vector<std::uint32_t> ids(wb_ids_.begin(), wb_ids_.end());
    std::sort(ids.begin(), ids.end());
    w.put("hf.wellbore_ids", ids);
    w.put("hf.wellbore_pipes", std::vector<std::uint64_t>(wb_pipes_.begin(), wb_pipes_.end()));
    w.put("hf.records", records_);
    const auto geo = geometry_values(*this);
    for (std::size_t k = 0; k < geo.size(); ++k)
      w.put_scalar("hf.geometry." + std::string(geometry_fields[k]), *geo[k]);
    w.put_scalar("hf.first_wellbore_crack", std::uint64_t(first_wb_crack_));
    const auto& c = cursor_;
    w.put_scalar("hf.cursor.flow_steps", c.n);
    w.put_scalar("hf.cursor.started", std::uint8_t(c.started ? 1 : 0));
    w.put_scalar("hf.cursor.finished", std::uint8_t(c.finished ? 1 : 0));
    w.put_scalar("hf.cursor.stop", std::uint8_t(c.stop));
    w.put_scalar("hf.cursor.dt", c.dt);
    w.put_scalar("hf.cursor.t_cap", c.t_cap);
    w.put("hf.cursor.volumes", c.vol_old);
    w.put_scalar("hf.cursor.record", c.rec);
    w.put_scalar("hf.cursor.box", c.box0);
  }
  void load_state(const io::archive_reader& r) {
    vessel_ = r.get_scalar<specimen::rectangle_vessel>("hf.vessel");
    spec_rep_.genesis = r.get_scalar<specimen::genesis_report>("hf.report.genesis");
    spec_rep_.confinement = r.get_scalar<specimen::stage_report>("hf.report.confinement");
    r.expect_fields("hf.report.installed", installed_fields, "hydraulic_fracture: ");
    spec_rep_.sigma_x = r.get_scalar<double>("hf.report.installed.sigma_x");
    spec_rep_.sigma_y = r.get_scalar<double>("hf.report.installed.sigma_y");
    well_rep_ = r.get_scalar<specimen::wellbore_report>("hf.report.wellbore");
    notch_rep_ = r.get_scalar<specimen::joint_report>("hf.report.notch");
    settle_ = r.get_scalar<specimen::stage_report>("hf.report.settle");
    calibration_.reset();
    if (r.get_scalar<std::uint8_t>("hf.calibrated") != 0) {
      r.expect_fields("hf.calibration", calibration_fields, "hydraulic_fracture: ");
      calibration_ = lab::aperture_calibration{};  // the calibration runs themselves are not kept
      calibration_->permeability = r.get_scalar<double>("hf.calibration.permeability");
      calibration_->relative_error = r.get_scalar<double>("hf.calibration.relative_error");
      calibration_->converged = r.get_scalar<std::uint8_t>("hf.calibration.converged") != 0;
    }
    law_.base = r.get_scalar<decltype(law_.base)>("hf.law");
    law_.fracture_aperture.clear();
    law_.tension_multiplier = law_.base.matrix.tension_multiplier;
    if (r.has("hf.law.fracture_aperture")) {
      law_.fracture_aperture = r.get<double>("hf.law.fracture_aperture");
      law_.tension_multiplier = r.get_scalar<double>("hf.law.tension_multiplier");
    }
    if (calibration_) calibration_->law = law_.base.matrix;
    wb_ids_.clear();
    for (auto i : r.get<std::uint32_t>("hf.wellbore_ids")) wb_ids_.insert(i);
    wb_pipes_.clear();
    for (auto k : r.get<std::uint64_t>("hf.wellbore_pipes")) wb_pipes_.push_back(std::size_t(k));
    records_ = r.get<hf_record>("hf.records");
    r.expect_fields("hf.geometry", geometry_fields, "hydraulic_fracture: ");
    const auto geo = geometry_values(*this);
    for (std::size_t k = 0; k < geo.size(); ++k)
      *geo[k] = r.get_scalar<double>("hf.geometry." + std::string(geometry_fields[k]));
    first_wb_crack_ = std::size_t(r.get_scalar<std::uint64_t>("hf.first_wellbore_crack"));
    r.expect_fields("hf.cursor", cursor_fields, "hydraulic_fracture: ");
    cursor_.n = r.get_scalar<std::uint64_t>("hf.cursor.flow_steps");
    cursor_.started = r.get_scalar<std::uint8_t>("hf.cursor.started") != 0;
    cursor_.finished = r.get_scalar<std::uint8_t>("hf.cursor.finished") != 0;
    const auto stop = r.get_scalar<std::uint8_t>("hf.cursor.stop");
    if (stop > std::uint8_t(hf_stop::flow_step_cap)) refuse(r, "bad 'hf.cursor.stop' " + std::to_string(stop));
    cursor_.stop = hf_stop(stop);
    cursor_.dt = r.get_scalar<double>("hf.cursor.dt");
    cursor_.t_cap = r.get_scalar<double>("hf.cursor.t_cap");
    cursor_.vol_old = r.get<double>("hf.cursor.volumes");
    cursor_.rec = r.get_scalar<hf_record>("hf.cursor.record");
    cursor_.box0 = r.get_scalar<specimen::vessel_box>("hf.cursor.box");
    const auto& net = flow_->network();
    if (cursor_.vol_old.size() != (cursor_.started ? net.num_domains() : 0))
      refuse(r, "'hf.cursor.volumes' holds " + std::to_string(cursor_.vol_old.size()) + " domain volumes, the network has " +
                    std::to_string(cursor_.started ? net.num_domains() : 0));
    for (auto k : wb_pipes_)
      if (k >= net.num_pipes()) refuse(r, "bad 'hf.wellbore_pipes'");
  }

  void count_cracks(hf_record& rec) const {
    rec.cracks = sim_.cracks.events.size();
    const auto m = sim_.cracks.count_modes();
    rec.tensile = m.tensile;
    rec.shear = m.shear;
    rec.shear_tensile_side = m.shear_tensile_side;
    std::size_t w = 0;
    for (const auto& e : sim_.cracks.events) w += on_wellbore(e.particle_a, e.particle_b);
    rec.wellbore_cracks = w;
  }
  // analysis/divergence_guard.hpp; cracks are broken bonds, so the intact bonds before the
  // step are the intact ones now plus the cracks of the step
  void check_divergence_guards(const hf_record& rec, std::size_t cracks_before, std::uint64_t step) const {
    if (!p_.divergence.enabled) return;
    const double t_target = mat_->targets.tensile_strength.value;
    const double t = std::isfinite(t_target) ? t_target : mat_->targets.ucs.value / 12;
    const analysis::divergence_reference ref{
        .sigma_x_target = p_.sample.sigma_H, .sigma_y_target = p_.sample.sigma_h,
        .reference_pressure = analysis::kirsch_reference_pressure(p_.sample.sigma_H, p_.sample.sigma_h, t)};
    const std::size_t broken = rec.cracks - cracks_before;
    const double p_before = records_.size() >= 2 ? records_[records_.size() - 2].pressure : 0.0;  // rec is last
    analysis::check_divergence(p_.divergence, ref,
                               {.step = step, .time = rec.time, .wellbore_pressure = rec.pressure,
                                .pressure_rise = rec.pressure - p_before,
                                .sigma_x = rec.sigma_x, .sigma_y = rec.sigma_y,
                                .intact_before = sim_.bond_count() + broken, .broken = broken,
                                .force_ratio = rec.ufr, .injected = rec.injected,
                                .ledger_error = rec.injected + rec.wellbore_void - rec.wellbore_storage -
                                                rec.wellbore_outflow});
  }
  void track_tips(hf_record& rec) const {
    const auto pts = crack_points();
    if (pts.empty()) return;
    const auto g = analysis::fracture_wings(pts, centre_);
    const auto wet = pressurised_points();
    for (std::size_t k = 0; k < 2; ++k) {
      rec.tip[k] = g.wing[k].tip_distance;
      rec.front[k] = g.wing[k].cracks ? analysis::fluid_front(wet, centre_, g.wing[k].azimuth, 2 * r_max_) : 0.0;
    }
  }
  // The plateau rule of the stop (docs/hydraulic_fracture.md), on the series the examples read; the series is
  // refilled in a kept buffer (called every flow step after reaching: no allocation once grown).
  bool pressure_stabilised() const {
    auto& s = stabilised_scratch_;
    fill_pressure_series(s);
    return analysis::stabilised_pressure(s.time, s.pressure, pressure_event_settings()).stabilised;
  }
  // First crack that may reach a side: after the first wellbore crack and, with
  // reach_pressure_drop, formed after the pressure peak once P fell that fraction below it
  // (npos before: nothing counts yet).
  std::size_t reach_scan_from() const {
    if (!(p_.reach_pressure_drop > 0)) return first_wb_crack_;
    std::size_t peak = 0;
    for (std::size_t k = 1; k < records_.size(); ++k)
      if (records_[k].pressure > records_[peak].pressure) peak = k;
    if (records_.empty() || !(records_.back().pressure <= (1 - p_.reach_pressure_drop) * records_[peak].pressure)) return npos;
    return std::max(first_wb_crack_, records_[peak].cracks);
  }
  bool crack_near_boundary(const specimen::vessel_box& b, std::size_t from) const {
    // only matrix cracks: a broken natural-fracture filling at a side is not the fracture reaching it
    return analysis::matrix_crack_near_boundary(sim_.cracks.events, b, p_.boundary_margin * r_max_, from);
  }

  hf_params p_;
  const specimen::material* mat_ = nullptr;
  specimen::genesis_params g_{};
  simulation_type sim_;
  specimen::rectangle_vessel vessel_{};
  hf_specimen_report spec_rep_{};
  std::optional<lab::aperture_calibration> calibration_{};
  law::params law_{};
  specimen::wellbore_report well_rep_{};
  specimen::joint_report notch_rep_{};
  specimen::stage_report settle_{};
  std::unique_ptr<coupling> flow_;
  std::unordered_set<std::uint32_t> wb_ids_;
  std::vector<std::size_t> wb_pipes_;
  std::vector<hf_record> records_;
  mutable pressure_series_t stabilised_scratch_;  ///< pressure_stabilised()'s buffer
  std::unique_ptr<scheme_type> scheme_;  ///< the coupling scheme on flow_ (after it: destroyed first)
  analysis::point2 centre_{};
  double r_w_ = 0, r_max_ = 0, notch_angle_ = std::numeric_limits<double>::quiet_NaN(), notch_length_ = 0;
  double last_vw_ = 0, dt_ramp_ = 0, reached_time_ = -1;
  static constexpr std::size_t npos = std::size_t(-1);
  std::size_t first_wb_crack_ = npos;  ///< crack index from which the boundary test looks
  injection_cursor cursor_{};
  bool built_ = false;
};

/// The experiment with the default policies (hf_policies).
using hydraulic_fracture = basic_hydraulic_fracture<>;

}  // namespace hfdem::experiment
