// SPDX-License-Identifier: MIT
/// \file Natural fractures in the hydraulic-fracture experiment (SPEC.md §5 R4, §6 R5;
/// docs/natural_fractures.md "Natural fractures in hydraulic_fracture"):
///  * hf_fracture_plan: the fractures (centres relative to the wellbore centre) and sets, each
///    with its filling (lab::filling, fitted by lap shear) and permeability;
///  * joint_installer(plan, material, ratio): the hf_params::install_joints hook. It clips the
///    fractures to the specimen (side x extent_y from the site, centred on the wellbore), installs
///    every trace as a smooth joint set with the filling's strengths in the matrix's stiffness
///    (lab::filling::joint_in, MODEL.md §4.4) on the contacts that cross it now and, for pairs
///    that come within reach later, as formed joints (specimen::install_natural_fractures), and
///    returns each set's pipe aperture w_f from the permeability (flow/fracture_permeability.hpp
///    rule: w_h = sqrt(12 k_f), w_f = w_h (sum L_p / L_f)^(1/3)); 0 = no permeability given;
///  * nf_joint_samples: the state of every natural-fracture joint contact as the interaction
///    classifier reads it (analysis/interaction_classifier.hpp): slip measured from the start
///    of the injection (slip_baseline; a joint formed later starts from zero at its formation),
///    at the slip limit, opening along n_j (u_n - u_d, the opening the pipe law reads), bond
///    broken, and the pressure of the pipe on the contact (the mean of its two domains; a
///    reservoir side counts 0).
/// The natural-fracture joint sets are the last ones installed: trace k is joint set
/// first_set + k, first_set = number of joint sets - number of traces (so a restored run finds
/// them without a record of its own).
#pragma once
#include <hfdem/analysis/interaction_classifier.hpp>
#include <hfdem/core/error.hpp>
#include <hfdem_scenarios/hf_specimen.hpp>
#include <hfdem/lab/permeameter.hpp>
#include <hfdem/flow/fracture_permeability.hpp>
#include <hfdem/lab/filling.hpp>
#include <hfdem/specimen/natural_fractures.hpp>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <map>
#include <span>
#include <string>
#include <utility>
#include <vector>

namespace hfdem::experiment {

/// A fracture or set of the plan: its filling and permeability [m^2] (0: the matrix law).
struct hf_fracture_material {
  lab::filling filling{};
  double permeability = 0;
};

/// What hydraulic_fracture installs: single fractures (x, y relative to the wellbore centre) and
/// sets (offsets relative to the specimen's middle, natural_fractures.hpp), each with its material.
struct hf_fracture_plan {
  std::vector<specimen::natural_fracture> fractures;
  std::vector<hf_fracture_material> fracture_materials;  ///< one per fracture
  std::vector<specimen::fracture_set> sets;
  std::vector<hf_fracture_material> set_materials;  ///< one per set
  bool empty() const { return fractures.empty() && sets.empty(); }
  void validate() const {
    if (fracture_materials.size() != fractures.size())
      throw_invalid("fracture_materials (count)", double(fracture_materials.size()), "[number of fractures]");
    if (set_materials.size() != sets.size()) throw_invalid("set_materials (count)", double(set_materials.size()), "[number of sets]");
    for (const auto* v : {&fracture_materials, &set_materials})
      for (const auto& m : *v) {
        m.filling.validate();
        require_non_negative("permeability", m.permeability);
      }
  }
};

/// The specimen (side along x, extent_y along y) centred on the wellbore of the site.
inline specimen::specimen_outline hf_outline(const hf_site& s) {
  const double hx = 0.5 * s.side, hy = 0.5 * s.extent_y();
  return specimen::rectangle_outline(s.x - hx, s.y - hy, s.x + hx, s.y + hy, specimen::point2d(s.x, s.y), s.wellbore_radius);
}

/// The plan's traces in the specimen of the site (natural_fractures.hpp fracture_traces; the
/// single fractures shifted by the wellbore centre), and the material of each trace.
inline std::vector<specimen::fracture_trace> hf_fracture_traces(const hf_fracture_plan& plan, const hf_site& s) {
  plan.validate();
  std::vector<specimen::natural_fracture> shifted = plan.fractures;
  for (auto& f : shifted) {
    f.x += s.x;
    f.y += s.y;
  }
  // two parallel traces closer than a disc diameter would share contacts: named overlap
  const specimen::fracture_options opt{.wellbore_clearance = 0, .min_separation = 2 * s.r_min};
  return specimen::fracture_traces(hf_outline(s), shifted, plan.sets, opt);
}
inline const hf_fracture_material& trace_material(const hf_fracture_plan& plan, const specimen::fracture_trace& t) {
  return t.set < 0 ? plan.fracture_materials[t.source] : plan.set_materials[std::size_t(t.set)];
}

/// \brief The hf_params::install_joints hook of `plan` in a matrix of material `m` packed with
/// radii [r_min, ratio r_min] (file comment).
inline std::function<std::vector<double>(hf_simulation&, const hf_site&)> joint_installer(hf_fracture_plan plan,
                                                                                         specimen::material m,
                                                                                         double ratio = 1.66) {
  plan.validate();
  return [plan = std::move(plan), m, ratio](hf_simulation& sim, const hf_site& s) {
    const auto traces = hf_fracture_traces(plan, s);
    std::vector<double> w(sim.joint_sets.size(), 0.0);  // earlier sets (notch): the matrix law
    for (const auto& t : traces) {
      const auto& mat = trace_material(plan, t);
      const auto rep = specimen::install_natural_fractures(sim, std::span<const specimen::fracture_trace>(&t, 1),
                                                           mat.filling.joint_in(m, s.r_min, ratio));
      w.resize(sim.joint_sets.size(), 0.0);
      const double chain = flow::joint_chain_length(sim, rep.front().set);
      if (mat.permeability > 0 && chain > 0)
        w[rep.front().set] = flow::fracture_pipe_aperture(mat.permeability, chain, t.length());
    }
    return w;
  };
}

/// Slip of each natural-fracture joint contact at the start of the injection, by disc pair.
using slip_baseline = std::map<std::pair<std::uint32_t, std::uint32_t>, double>;

template <class Sim>
slip_baseline joint_slip_baseline(const Sim& sim, std::size_t first_set) {
  slip_baseline b;
  for (std::size_t c = 0; c < sim.joints.size(); ++c)
    if (sim.joint_set_of[c] >= first_set) {
      const auto [i, j] = sim.joints.pair[c];
      b[{std::uint32_t(i), std::uint32_t(j)}] = double(sim.joints.state[c].slip_total);
    }
  return b;
}
/// Flattened baseline (i, j, slip) <-> checkpoint.
inline std::vector<double> flatten(const slip_baseline& b) {
  std::vector<double> v;
  for (const auto& [k, s] : b) v.insert(v.end(), {double(k.first), double(k.second), s});
  return v;
}
inline slip_baseline unflatten_slip_baseline(const std::vector<double>& v) {
  if (v.size() % 3 != 0) throw_invalid("slip baseline (size)", double(v.size()), "a multiple of 3");
  slip_baseline b;
  for (std::size_t k = 0; k < v.size(); k += 3) b[{std::uint32_t(v[k]), std::uint32_t(v[k + 1])}] = v[k + 2];
  return b;
}

/// One natural-fracture joint contact as the classifier and the VTK output see it.
struct nf_joint_state {
  analysis::joint_sample sample{};
  std::size_t i = 0, j = 0;  ///< discs
  bool bonded = false;       ///< bond intact now
  double normal_force = 0;   ///< along n_j, compression + [N]
};

/// The state of every joint contact of sets >= first_set (trace k = set first_set + k; file
/// comment). `pressure` per domain and the network give each contact's pipe pressure.
template <class Sim, class Net>
std::vector<nf_joint_state> nf_joint_samples(const Sim& sim, std::size_t first_set, const slip_baseline& base,
                                             const Net& net, std::span<const double> pressure) {
  std::map<std::pair<std::size_t, std::size_t>, double> pipe_p;
  for (const auto& q : net.pipes()) {
    const double pa = pressure[q.a], pb = q.to_reservoir ? 0.0 : pressure[q.b];
    pipe_p[{std::min(q.i, q.j), std::max(q.i, q.j)}] = 0.5 * (pa + pb);
  }
  std::vector<nf_joint_state> out;
  for (std::size_t c = 0; c < sim.joints.size(); ++c) {
    if (sim.joint_set_of[c] < first_set) continue;
    const auto [i, j] = sim.joints.pair[c];
    const auto& st = sim.joints.state[c];
    const auto k = sim.pair_kinematics(i, j, 0);
    nf_joint_state s;
    s.i = i;
    s.j = j;
    s.sample.fracture = sim.joint_set_of[c] - first_set;
    s.sample.position = {double(k.point[0]), double(k.point[1])};
    const auto b = base.find({std::uint32_t(i), std::uint32_t(j)});
    s.sample.slip = std::max(0.0, double(st.slip_total) - (b == base.end() ? 0.0 : b->second));
    s.sample.at_slip_limit = st.slip;
    s.sample.opening = double(st.un - st.ud);
    s.sample.bond_broken = st.broke != failure_mode::none;
    const auto p = pipe_p.find({std::min<std::size_t>(i, j), std::max<std::size_t>(i, j)});
    s.sample.pressure = p == pipe_p.end() ? 0.0 : p->second;
    s.bonded = st.bonded;
    s.normal_force = double(st.fn);
    out.push_back(s);
  }
  return out;
}

}  // namespace hfdem::experiment
