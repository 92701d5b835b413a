// SPDX-License-Identifier: MIT
/// \file The members of coupled_flow (flow/coupling.hpp, which includes this header) that read
/// the simulation's contacts: the graph edges the pore network is built from (MODEL.md §8.1:
/// bonded or touching disc–disc contacts, smooth joints), one aperture_input per pipe edge
/// (MODEL.md §8.3) and the re-identification of domains split by new contacts
/// (flow/reidentify.hpp, docs/flow.md). Declared in the class, defined here.
#pragma once
#include <hfdem/flow/coupling.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <span>
#include <utility>
#include <vector>

namespace hfdem::flow {

template <class Sim, class Law, class Solver, class Cond>
  requires ApertureLaw<Law, typename Sim::scalar> && PoreFlowSolver<Solver, typename Sim::scalar> &&
           ConductanceLaw<Cond, typename Sim::scalar>
inline auto coupled_flow<Sim, Law, Solver, Cond>::build_network(Sim& sim, const params& p) -> domain_network<S> {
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

template <class Sim, class Law, class Solver, class Cond>
  requires ApertureLaw<Law, typename Sim::scalar> && PoreFlowSolver<Solver, typename Sim::scalar> &&
           ConductanceLaw<Cond, typename Sim::scalar>
inline void coupled_flow<Sim, Law, Solver, Cond>::fill_aperture_inputs(std::span<const vec2> x, std::span<const S> r) {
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
        in.joint_set = sim_.joint_set_of[c];
        if constexpr (contact::BondLaw<joint_law, D, S>) in.bond_intact = joint_law::intact(js);
        else in.bond_intact = false;
        if constexpr (requires { js.un; js.ud; }) in.gap = js.un - js.ud;  // opening along n_j since install
        else in.gap = geo_gap;
      }
    }
  }
}

template <class Sim, class Law, class Solver, class Cond>
  requires ApertureLaw<Law, typename Sim::scalar> && PoreFlowSolver<Solver, typename Sim::scalar> &&
           ConductanceLaw<Cond, typename Sim::scalar>
inline void coupled_flow<Sim, Law, Solver, Cond>::mark_contacts() {
  reid_.mark(sim_.contacts, std::span<const edge_source>(source_), std::span<const std::size_t>(edge_contact_));
}

template <class Sim, class Law, class Solver, class Cond>
  requires ApertureLaw<Law, typename Sim::scalar> && PoreFlowSolver<Solver, typename Sim::scalar> &&
           ConductanceLaw<Cond, typename Sim::scalar>
inline void coupled_flow<Sim, Law, Solver, Cond>::reidentify(std::span<const vec2> x, std::span<const S> r) {
  reid_.scan(sim_.contacts, net_, std::span<const edge_source>(source_), std::span<const std::size_t>(edge_contact_),
             x, r, p_.gap_tolerance, [&](std::size_t c, const face_split& rec) {
               const std::size_t d = net_.face_domain(rec.face), wb = net_.wellbore(), np0 = net_.num_pipes();
               const std::size_t d2 = apply_split(rec);
               edge_contact_.back() = c;
               for (std::size_t k = np0; k < net_.num_pipes(); ++k) {  // pipes persist (MODEL.md §8.1)
                 const network_pipe& q = net_.pipes()[k];
                 if (source_[q.edge] == edge_source::contact)
                   sim_.pin_contact(std::uint32_t(std::min(q.i, q.j)), std::uint32_t(std::max(q.i, q.j)));
               }
               share_split(net_, state_, d, d2, wb, x, r);
             });
}

template <class Sim, class Law, class Solver, class Cond>
  requires ApertureLaw<Law, typename Sim::scalar> && PoreFlowSolver<Solver, typename Sim::scalar> &&
           ConductanceLaw<Cond, typename Sim::scalar>
inline std::size_t coupled_flow<Sim, Law, Solver, Cond>::apply_split(const face_split& rec) {
  const std::size_t d = net_.face_domain(rec.face);
  const std::size_t d2 = net_.split_face(rec);
  source_.push_back(edge_source::contact);
  edge_contact_.push_back(absent);
  per_edge_.push_back(aperture_input<S>{});
  grow_state_for_split(net_, state_, d);
  if constexpr (requires { solver_.reset(); }) solver_.reset();   // new sparsity pattern
  return d2;
}

}  // namespace hfdem::flow
