// SPDX-License-Identifier: MIT
// The natural-fracture outputs of hydraulic_fracture (docs/natural_fractures.md "Natural
// fractures in hydraulic_fracture"): the interaction classifier on the run's crack log, joint
// state and pressure series (analysis/interaction_classifier.hpp), summary.json's `wings`
// entries, the joints' state as VTK (vtk/natural_fractures.vtp) and the traces for the pictures;
// per fracture (SPEC §6 R5b, analysis/fracture_pressurisation.hpp): the largest pipe pressure on
// its joint contacts at every flow step (fracture_pressure.csv), whether and when it was
// pressurised, its largest pressure and its tip starts (summary.json `fractures`, fractures.csv).
//
// Wings: the classifier's wing 0 points along +x (sigma_H), wing 1 along -x; summary.json calls
// them "plus_x" and "minus_x" (the hydraulic fracture follows sigma_H, the notch pairs help it
// start there, SPEC §5). Lengths in the `wings` entries in mm, pressures in MPa, times in s;
// null where the classifier has no value.
#pragma once
#include <hfdem/analysis/fracture_pressurisation.hpp>
#include <hfdem/analysis/interaction_classifier.hpp>
#include <hfdem_scenarios/hf_natural_fractures.hpp>
#include <hfdem_scenarios/hydraulic_fracture.hpp>
#include <hfdem/io/csv.hpp>
#include <hfdem/io/vtk.hpp>

#include "classifier_input_file.hpp"
#include "json_output.hpp"

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <vector>

namespace example_nf {

namespace ex = hfdem::experiment;
namespace lab = hfdem::lab;
namespace an = hfdem::analysis;
using example_json::json;

/// The natural-fracture part of a run: its traces and the first joint set of them.
struct nf_run {
  std::vector<hfdem::specimen::fracture_trace> traces;
  std::size_t first_set = 0;
  ex::slip_baseline baseline;
  an::fracture_pressure_history history;  ///< per trace, one sample per flow step (checkpointed)
  bool on() const { return !traces.empty(); }
};

inline json num_or_null(double v, double scale = 1) { return std::isfinite(v) ? json(v * scale) : json(); }

/// The traces of `plan` in the built or restored experiment (same geometry as at installation).
inline nf_run nf_of(const ex::hydraulic_fracture& hf, const ex::hf_fracture_plan& plan, double side, double r_min,
                    double height = 0) {
  nf_run r;
  if (plan.empty()) return r;
  const ex::hf_site site{hf.centre().x, hf.centre().y, hf.wellbore_radius(), side, r_min, 0, height};
  r.traces = ex::hf_fracture_traces(plan, site);
  r.first_set = hf.sim().joint_sets.size() - r.traces.size();
  r.history.resize(r.traces.size());
  return r;
}

/// The largest pressure of the pipes on each trace's joint contacts now [Pa] (a pipe's pressure:
/// the mean of its two domains, a reservoir side counting 0, as nf_joint_samples).
inline std::vector<double> fracture_pipe_pressures(const ex::hydraulic_fracture& hf, const nf_run& nf) {
  const auto& sim = hf.sim();
  std::unordered_map<std::uint64_t, std::size_t> trace_of;  // disc pair -> trace
  auto key = [](std::size_t i, std::size_t j) { return (std::uint64_t(std::min(i, j)) << 32) | std::uint64_t(std::max(i, j)); };
  for (std::size_t c = 0; c < sim.joints.size(); ++c)
    if (sim.joint_set_of[c] >= nf.first_set) {
      const auto [i, j] = sim.joints.pair[c];
      trace_of[key(i, j)] = sim.joint_set_of[c] - nf.first_set;
    }
  std::vector<double> pmax(nf.traces.size(), 0.0);
  const auto& net = hf.flow().network();
  const auto& pr = hf.flow().state().pressure;
  for (const auto& q : net.pipes()) {
    const auto it = trace_of.find(key(q.i, q.j));
    if (it == trace_of.end()) continue;
    const double p = 0.5 * (pr[q.a] + (q.to_reservoir ? 0.0 : pr[q.b]));
    pmax[it->second] = std::max(pmax[it->second], p);
  }
  return pmax;
}

/// Per-fracture outcomes of the run (analysis/fracture_pressurisation.hpp): the classifier's
/// crack set (matrix cracks) and traces, P_th from the peak of the wellbore pressure series.
inline std::vector<an::fracture_outcome> fracture_outcomes(const ex::hydraulic_fracture& hf, const nf_run& nf) {
  std::vector<an::fracture_line> lines;
  for (const auto& t : nf.traces) lines.push_back({{t.a.x(), t.a.y()}, {t.b.x(), t.b.y()}, t.a_is_tip, t.b_is_tip});
  const auto s = hf.pressure_series();
  double peak = 0;
  for (double p : s.pressure) peak = std::max(peak, double(p));
  if (!(peak > 0)) peak = 1;  // no pressure at all: nothing is pressurised above 0.1 Pa
  return an::fracture_outcomes(lines, hf.centre(), 2 * lab::mean_radius(hf.sim()), an::cracks_from_log(hf.sim().cracks),
                               nf.history, peak);
}

/// summary.json's `fractures` array: per trace id (= the classifier's fracture index), set (the
/// scenario's [[fracture_set]] index; null for a single fracture or a pair's), ends, tips,
/// pressurised, first_pressurised_s, max_pressure_MPa, tip_starts [{end (a/b), tip (near/far),
/// time_s, cracks}].
inline json fractures_json(const nf_run& nf, const std::vector<an::fracture_outcome>& o) {
  json a = json::array();
  for (std::size_t k = 0; k < o.size(); ++k) {
    const auto& t = nf.traces[k];
    json e = json::object();
    e["id"] = k;
    e["set"] = t.set >= 0 ? json(t.set) : json();
    e["a_m"] = json::array({t.a.x(), t.a.y()});
    e["b_m"] = json::array({t.b.x(), t.b.y()});
    e["a_is_tip"] = t.a_is_tip;
    e["b_is_tip"] = t.b_is_tip;
    e["length_mm"] = t.length() * 1e3;
    e["pressurised"] = o[k].pressurised;
    e["first_pressurised_s"] = num_or_null(o[k].first_pressurised_time);
    e["max_pressure_MPa"] = num_or_null(o[k].max_pressure, 1e-6);
    json ts = json::array();
    for (const auto& s : o[k].tip_starts)
      ts.push_back({{"end", s.end == 0 ? "a" : "b"}, {"tip", an::to_string(s.tip)}, {"time_s", num_or_null(s.time)},
                    {"cracks", s.cracks}});
    e["tip_starts"] = ts;
    a.push_back(e);
  }
  return a;
}

/// fractures.csv: one row per trace (the `fractures` entries; tip starts as "a:far;b:near").
inline void write_fractures_csv(const nf_run& nf, const std::vector<an::fracture_outcome>& o,
                                const std::filesystem::path& path) {
  std::ofstream out(path);
  out << "id,set,x1_m,y1_m,x2_m,y2_m,length_mm,pressurised,first_pressurised_s,max_pressure_MPa,tip_starts,"
         "first_tip_start_s\n";
  out.precision(9);
  for (std::size_t k = 0; k < o.size(); ++k) {
    const auto& t = nf.traces[k];
    std::string tips;
    double first = std::nan("");
    for (const auto& s : o[k].tip_starts) {
      if (!tips.empty()) tips.push_back(';');
      tips.append(s.end == 0 ? "a:" : "b:");
      tips.append(an::to_string(s.tip));
      first = std::isnan(first) ? s.time : std::min(first, s.time);
    }
    auto num = [](double v) { return std::isfinite(v) ? std::to_string(v) : std::string(); };
    out << k << "," << (t.set >= 0 ? std::to_string(t.set) : std::string()) << "," << t.a.x() << "," << t.a.y() << ","
        << t.b.x() << "," << t.b.y() << "," << t.length() * 1e3 << "," << (o[k].pressurised ? 1 : 0) << ","
        << num(o[k].first_pressurised_time) << "," << num(o[k].max_pressure / 1e6) << "," << tips << "," << num(first)
        << "\n";
  }
  if (!out) throw std::runtime_error("hfdem: cannot write '" + path.string() + "'");
}

/// fracture_pressure.csv: time_s and each trace's largest pipe pressure [MPa] per flow step.
inline void write_fracture_pressure_csv(const nf_run& nf, const std::filesystem::path& path) {
  std::vector<std::string> cols{"time_s"};
  for (std::size_t k = 0; k < nf.traces.size(); ++k) cols.push_back("fracture" + std::to_string(k) + "_MPa");
  hfdem::io::csv_writer w(path.string(), cols);
  std::vector<double> row(cols.size());
  for (std::size_t s = 0; s < nf.history.time.size(); ++s) {
    row[0] = nf.history.time[s];
    for (std::size_t k = 0; k < nf.traces.size(); ++k) row[k + 1] = nf.history.max_pressure[k][s] / 1e6;
    w.row(row);
  }
}

inline std::vector<ex::nf_joint_state> joint_states(const ex::hydraulic_fracture& hf, const nf_run& nf) {
  const auto& p = hf.flow().state().pressure;
  return ex::nf_joint_samples(hf.sim(), nf.first_set, nf.baseline, hf.flow().network(),
                              std::span<const double>(p.data(), p.size()));
}

/// The classifier's input from the run (crack log without joint bond breaks, traces, joints,
/// wellbore pressure series); DIR/classifier_input.json holds it (common/classifier_input_file.hpp).
inline an::interaction_input classifier_input(const ex::hydraulic_fracture& hf, const nf_run& nf,
                                              const std::vector<ex::nf_joint_state>& joints) {
  an::interaction_input in;
  in.wellbore = hf.centre();
  // the notch is part of the hole (as the experiment's own first-wellbore-crack rule): a wing
  // starts at the notch tip
  in.wellbore_radius = hf.wellbore_radius() + (std::isfinite(hf.notch_length()) ? hf.notch_length() : 0.0);
  in.mean_diameter = 2 * lab::mean_radius(hf.sim());
  in.wing_azimuth = {0.0, 3.14159265358979323846};
  in.cracks = an::cracks_from_log(hf.sim().cracks);
  for (const auto& t : nf.traces) in.fractures.push_back({{t.a.x(), t.a.y()}, {t.b.x(), t.b.y()}, t.a_is_tip, t.b_is_tip});
  for (const auto& j : joints) in.joints.push_back(j.sample);
  const auto s = hf.pressure_series();
  in.time.assign(s.time.begin(), s.time.end());
  in.pressure.assign(s.pressure.begin(), s.pressure.end());
  return in;
}

// summary.json's `wings` array and the run's pressure rebound (common/classifier_input_file.hpp,
// shared with nf_lab --classify-only)
using example_classifier::rebound_json;
using example_classifier::wings_json;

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
