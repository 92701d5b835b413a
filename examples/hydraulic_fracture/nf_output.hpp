// SPDX-License-Identifier: MIT
// The natural-fracture outputs of hydraulic_fracture (docs/natural_fractures.md "Natural
// fractures in hydraulic_fracture"): the interaction classifier on the run's crack log, joint
// state and pressure series (analysis/interaction_classifier.hpp), summary.json's `wings`
// entries, the joints' state as VTK (vtk/natural_fractures.vtp) and the traces for the pictures.
//
// Wings: the classifier's wing 0 points along +x (sigma_H), wing 1 along -x; summary.json calls
// them "plus_x" and "minus_x" (the hydraulic fracture follows sigma_H, the notch pairs help it
// start there, SPEC §5). Lengths in the `wings` entries in mm, pressures in MPa, times in s;
// null where the classifier has no value.
#pragma once
#include <hfdem/analysis/interaction_classifier.hpp>
#include <hfdem/experiment/hf_natural_fractures.hpp>
#include <hfdem/experiment/hydraulic_fracture.hpp>
#include <hfdem/io/csv.hpp>
#include <hfdem/io/vtk.hpp>

#include "json_output.hpp"

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace example_nf {

namespace ex = hfdem::experiment;
namespace an = hfdem::analysis;
using example_json::json;

/// The natural-fracture part of a run: its traces and the first joint set of them.
struct nf_run {
  std::vector<hfdem::specimen::fracture_trace> traces;
  std::size_t first_set = 0;
  ex::slip_baseline baseline;
  bool on() const { return !traces.empty(); }
};

/// The traces of `plan` in the built or restored experiment (same geometry as at installation).
inline nf_run nf_of(const ex::hydraulic_fracture& hf, const ex::hf_fracture_plan& plan, double side, double r_min) {
  nf_run r;
  if (plan.empty()) return r;
  const ex::hf_site site{hf.centre().x, hf.centre().y, hf.wellbore_radius(), side, r_min, 0};
  r.traces = ex::hf_fracture_traces(plan, site);
  r.first_set = hf.sim().joint_sets.size() - r.traces.size();
  return r;
}

inline std::vector<ex::nf_joint_state> joint_states(const ex::hydraulic_fracture& hf, const nf_run& nf) {
  const auto& p = hf.flow().state().pressure;
  return ex::nf_joint_samples(hf.sim(), nf.first_set, nf.baseline, hf.flow().network(),
                              std::span<const double>(p.data(), p.size()));
}

/// The classifier's input from the run (crack log without joint bond breaks, traces, joints,
/// wellbore pressure series) and its result for both wings.
inline std::array<an::wing_interaction, 2> classify(const ex::hydraulic_fracture& hf, const nf_run& nf,
                                                    const std::vector<ex::nf_joint_state>& joints) {
  an::interaction_input in;
  in.wellbore = hf.centre();
  // the notch is part of the hole (as the experiment's own first-wellbore-crack rule): a wing
  // starts at the notch tip
  in.wellbore_radius = hf.wellbore_radius() + (std::isfinite(hf.notch_length()) ? hf.notch_length() : 0.0);
  in.mean_diameter = 2 * ex::mean_radius(hf.sim());
  in.wing_azimuth = {0.0, 3.14159265358979323846};
  in.cracks = an::cracks_from_log(hf.sim().cracks);
  for (const auto& t : nf.traces) in.fractures.push_back({{t.a.x(), t.a.y()}, {t.b.x(), t.b.y()}, t.a_is_tip, t.b_is_tip});
  for (const auto& j : joints) in.joints.push_back(j.sample);
  const auto s = hf.pressure_series();
  in.time.assign(s.time.begin(), s.time.end());
  in.pressure.assign(s.pressure.begin(), s.pressure.end());
  return an::classify_interactions(in);
}

inline json num_or_null(double v, double scale = 1) { return std::isfinite(v) ? json(v * scale) : json(); }

/// summary.json's `wings` array (file comment).
inline json wings_json(const std::array<an::wing_interaction, 2>& w) {
  json a = json::array();
  for (const auto& r : w) {
    json e = json::object();
    e["wing"] = r.wing == 0 ? "plus_x" : "minus_x";
    e["class"] = an::to_string(r.primary);
    json also = json::array();
    for (auto c : r.also) also.push_back(an::to_string(c));
    e["also"] = also;
    e["fracture"] = r.fracture >= 0 ? json(r.fracture) : json();
    e["offset_mm"] = num_or_null(r.offset, 1e3);
    e["tip"] = r.tip == an::fracture_tip::none ? json() : json(an::to_string(r.tip));
    e["intersection_time_s"] = num_or_null(r.intersection_time);
    e["intersection_pressure_MPa"] = num_or_null(r.intersection_pressure, 1e-6);
    e["reinitiation_time_s"] = num_or_null(r.reinitiation_time);
    e["reinitiation_pressure_MPa"] = num_or_null(r.reinitiation_pressure, 1e-6);
    e["pressure_rebound_MPa"] = num_or_null(r.pressure_rebound, 1e-6);
    e["approach_angle_deg"] = num_or_null(r.approach_angle);
    e["parallel_length_mm"] = r.parallel_length * 1e3;
    e["slipped_length_mm"] = r.slipped_length * 1e3;
    e["opened_length_mm"] = r.opened_length * 1e3;
    e["debonded_length_mm"] = r.debonded_length * 1e3;
    e["pressurised_length_mm"] = r.pressurised_length * 1e3;
    a.push_back(e);
  }
  return a;
}

/// The run's pressure rebound: the larger of the wings' rebounds (null when neither has one).
inline json rebound_json(const std::array<an::wing_interaction, 2>& w) {
  double r = std::nan("");
  for (const auto& x : w)
    if (std::isfinite(x.pressure_rebound)) r = std::isfinite(r) ? std::max(r, x.pressure_rebound) : x.pressure_rebound;
  return num_or_null(r, 1e-6);
}

/// vtk/natural_fractures.vtp: one line (disc centre to disc centre) per natural-fracture joint
/// contact; cell arrays fracture, bonded (1 intact), bond_broken, slip_m (since the injection
/// started), at_slip_limit, opening_m (along n_j), normal_force_N, pressure_Pa. With a `time`
/// [s] the file carries it (TimeValue), as the snapshots of vtk/natural_fractures.pvd do.
inline void write_joints_vtp(const ex::hydraulic_fracture& hf, const std::vector<ex::nf_joint_state>& joints,
                             const std::filesystem::path& path, double time = std::nan("")) {
  const auto& ps = hf.sim().particles;
  std::vector<double> pts;
  for (std::size_t i = 0; i < ps.size(); ++i) pts.insert(pts.end(), {double(ps.position[i].x()), double(ps.position[i].y()), 0.0});
  std::vector<std::int64_t> off, conn;
  std::vector<std::int32_t> fr, bonded, broken, limit;
  std::vector<double> slip, open, fn, pr;
  for (const auto& j : joints) {
    conn.push_back(std::int64_t(j.i));
    conn.push_back(std::int64_t(j.j));
    off.push_back(std::int64_t(conn.size()));
    fr.push_back(std::int32_t(j.sample.fracture));
    bonded.push_back(j.bonded ? 1 : 0);
    broken.push_back(j.sample.bond_broken ? 1 : 0);
    limit.push_back(j.sample.at_slip_limit ? 1 : 0);
    slip.push_back(j.sample.slip);
    open.push_back(j.sample.opening);
    fn.push_back(j.normal_force);
    pr.push_back(j.sample.pressure);
  }
  hfdem::io::vtk_polydata vp;
  if (std::isfinite(time)) vp.set_time(time);
  vp.set_points(std::span<const double>(pts), 3);
  vp.set_lines(std::span<const std::int64_t>(off), std::span<const std::int64_t>(conn));
  vp.add_cell_array("fracture", fr);
  vp.add_cell_array("bonded", bonded);
  vp.add_cell_array("bond_broken", broken);
  vp.add_cell_array("slip_m", slip);
  vp.add_cell_array("at_slip_limit", limit);
  vp.add_cell_array("opening_m", open);
  vp.add_cell_array("normal_force_N", fn);
  vp.add_cell_array("pressure_Pa", pr);
  vp.write(path.string());
}

/// joints.csv rows for the pictures: each natural-fracture trace whole (drawn dashed).
inline void write_traces_csv(const nf_run& nf, const std::filesystem::path& path) {
  hfdem::io::csv_writer w(path.string(), {"x1_m", "y1_m", "x2_m", "y2_m"});
  for (const auto& t : nf.traces) w.row(t.a.x(), t.a.y(), t.b.x(), t.b.y());
}

}  // namespace example_nf
