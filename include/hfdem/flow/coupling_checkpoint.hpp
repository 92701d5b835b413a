// SPDX-License-Identifier: MIT
/// \file The "flow.*" checkpoint sections of a coupled_flow (coupled_flow::save / load, docs/outputs.md):
/// every value under its own name, so a reader checks what it reads by name, not by position.
///  * "flow.kind": the coupling's scalar, aperture law and solver by name (`name()` of the
///    law and solver; the simulation's model is checked by the "sim.*" sections);
///  * "flow.param.<field>": one section per field of coupling_params (coupling_param_fields;
///    a missing or unknown field refuses the file), "flow.law_params" (trivially copyable law
///    parameters), "flow.schedule" (name) and "flow.schedule.n_mech";
///  * the inputs the network was built from ("flow.net.*": edges, edge sources, side
///    reservoirs, disc centres and radii at construction, thickness) and the face splits to
///    replay ("flow.net.split.*", one section per field of face_split), then named counts and
///    the minimum volume to check the rebuilt network;
///  * the flow_state ("flow.state.*", the ledger "flow.state.ledger.<term>"), the fluid clock,
///    K_eff, the fluid forces written last, the aperture inputs, the edge -> contact map, the
///    counters ("flow.counter.<name>") and the re-identification and |dV|/V-limit state;
///  * for a solver that preconditions with an earlier step's factor (implicit_solver's
///    pcg_ldlt), the matrix values of that factor ("flow.solver.factor_values"), so the
///    restart factorises the same matrix.
/// A restart is bit-identical. A file of another version, or written by another law, solver or
/// scalar, is refused with a checkpoint_error naming the file and the reason.
#pragma once
#include <hfdem/core/error.hpp>
#include <hfdem/core/scalar.hpp>
#include <hfdem/flow/concepts.hpp>
#include <hfdem/flow/coupling_params.hpp>
#include <hfdem/flow/domain_network.hpp>
#include <hfdem/flow/flow_state.hpp>
#include <hfdem/flow/reidentify.hpp>
#include <hfdem/io/binary_archive.hpp>

#include <array>
#include <cstdint>
#include <cstring>
#include <set>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

namespace hfdem::flow {

/// Version of the "flow.*" checkpoint sections; bump it when their names or meaning change.
/// 2: every value a named section, "flow.kind" by policy names.
inline constexpr std::uint32_t coupling_checkpoint_version = 2;

/// Save and load of coupled_flow `Flow` (a friend of it; file comment).
template <class Flow>
struct coupling_checkpoint {
  using S = typename Flow::S;
  using vec2 = typename Flow::vec2;
  using params = typename Flow::params;
  using law_params = typename Flow::law_params;

  /// "coupled_flow<scalar, law, solver>" by names, independent of the compiler.
  static std::string kind() {
    return "coupled_flow<" + std::string(std::is_same_v<S, float> ? "float" : "double") + ", " +
           detail::policy_name<typename Flow::law_type>() + ", " + detail::policy_name<typename Flow::solver_type>() +
           ", " + detail::policy_name<typename Flow::conductance_type>() + ">";
  }

  static void save(const Flow& f, io::archive_writer& w) {
    w.put_scalar("flow.version", coupling_checkpoint_version);
    w.put_string("flow.kind", kind());
    for (const auto& fd : coupling_param_fields<S>) w.put_scalar("flow.param." + std::string(fd.name), fd.get(f.p_));
    if constexpr (std::is_trivially_copyable_v<law_params>) w.put_scalar("flow.law_params", f.lp_);
    const auto* sc = std::get_if<sub_cycled>(&f.schedule_);
    w.put_string("flow.schedule", schedule_name(f.schedule_));
    w.put_scalar("flow.schedule.n_mech", std::uint64_t(sc ? sc->n_mech : 1));
    // network inputs (the construction edges; split edges are replayed from flow.net.split.*)
    const auto& net = f.net_;
    const std::size_t ne0 = net.num_built_edges();
    std::vector<std::uint64_t> ei, ej;
    for (const edge& e : net.edges().first(ne0)) {
      ei.push_back(e.i);
      ej.push_back(e.j);
    }
    w.put("flow.net.edge_i", ei);
    w.put("flow.net.edge_j", ej);
    std::vector<std::uint8_t> src(ne0);
    for (std::size_t e = 0; e < src.size(); ++e) src[e] = std::uint8_t(f.source_[e]);
    w.put("flow.net.source", src);
    w.put("flow.net.side_reservoir", std::vector<std::int32_t>(std::begin(f.side_res_), std::end(f.side_res_)));
    w.put("flow.net.reservoir_pressure", f.reservoir_pressure_);
    w.put("flow.net.built_positions", f.built_x_);
    w.put("flow.net.built_radii", f.built_r_);
    w.put_scalar("flow.net.thickness", net.thickness());
    for (const auto& [name, n] : counts(net)) w.put_scalar("flow.net.count." + std::string(name), n);
    w.put_scalar("flow.net.min_volume", net.min_volume());
    w.put("flow.net.volumes", net.volumes());
    std::vector<std::uint64_t> si, sj, sf, sai, saj, swm, snf, smf, snfl, smfl;
    for (const face_split& s : net.splits()) {
      si.push_back(s.i);
      sj.push_back(s.j);
      sf.push_back(s.face);
      sai.push_back(s.at_i);
      saj.push_back(s.at_j);
      swm.push_back(s.wellbore_moves ? 1 : 0);
      snf.push_back(s.moved_faces.size());
      smf.insert(smf.end(), s.moved_faces.begin(), s.moved_faces.end());
      snfl.push_back(s.moved_floaters.size());
      smfl.insert(smfl.end(), s.moved_floaters.begin(), s.moved_floaters.end());
    }
    w.put("flow.net.split.i", si);
    w.put("flow.net.split.j", sj);
    w.put("flow.net.split.face", sf);
    w.put("flow.net.split.at_i", sai);
    w.put("flow.net.split.at_j", saj);
    w.put("flow.net.split.wellbore_moves", swm);
    w.put("flow.net.split.moved_faces_count", snf);
    w.put("flow.net.split.moved_faces", smf);
    w.put("flow.net.split.moved_floaters_count", snfl);
    w.put("flow.net.split.moved_floaters", smfl);
    // re-identification and |dV|/V limit
    std::vector<std::uint64_t> ri, rj;
    for (const auto& k : f.reid_.rejected()) {
      ri.push_back(k.i);
      rj.push_back(k.j);
    }
    w.put("flow.reid.rejected_i", ri);
    w.put("flow.reid.rejected_j", rj);
    w.put_scalar("flow.reid.splits", f.reid_.stats().splits);
    w.put_scalar("flow.reid.skipped", f.reid_.stats().skipped);
    w.put_scalar("flow.volume_limit.clamped", f.vlim_.clamped);
    w.put_scalar("flow.volume_limit.last_clamped", f.vlim_.last_clamped);
    w.put_scalar("flow.volume_limit.last_max_ratio", f.vlim_.last_max_ratio);
    w.put_scalar("flow.volume_limit.pending", f.vlim_.pending);
    // flow state
    const auto& st = f.state_;
    put_fluid(w, "flow.state.fluid", st.fluid);
    w.put("flow.state.pressure", st.pressure);
    w.put("flow.state.source", st.source);
    w.put("flow.state.fixed", st.fixed);
    w.put("flow.state.reservoir_pressure", st.reservoir_pressure);
    w.put("flow.state.aperture", st.aperture);
    w.put("flow.state.conductance", st.conductance);
    w.put("flow.state.flow_rate", st.flow_rate);
    w.put("flow.state.reservoir_flow_rate", st.reservoir_flow_rate);
    w.put("flow.state.last_volume", st.last_volume);
    const auto& L = st.ledger;
    w.put_scalar("flow.state.ledger.injected", L.injected);
    w.put_scalar("flow.state.ledger.fixed_supply", L.fixed_supply);
    w.put_scalar("flow.state.ledger.boundary_outflow", L.boundary_outflow);
    w.put_scalar("flow.state.ledger.floor_added", L.floor_added);
    w.put_scalar("flow.state.ledger.compressed", L.compressed);
    w.put_scalar("flow.state.ledger.volume_change", L.volume_change);
    w.put("flow.state.ledger.reservoir_outflow", L.reservoir_outflow);
    w.put_scalar("flow.state.time", st.time);
    // coupling
    put_fluid(w, "flow.fluid_eff", f.fluid_eff_);
    w.put("flow.fluid_force", std::vector<vec2>(f.forces_.last().begin(), f.forces_.last().end()));
    w.put("flow.aperture_inputs", f.per_edge_);
    w.put("flow.edge_contact", std::vector<std::uint64_t>(f.edge_contact_.begin(), f.edge_contact_.end()));
    w.put_scalar("flow.counter.seen_rebuild", f.seen_rebuild_);
    w.put_scalar("flow.counter.flow_steps", f.flow_steps_);
    w.put_scalar("flow.counter.prepared_at", f.prepared_at_);
    w.put_scalar("flow.counter.geometry_valid", std::uint8_t(f.geometry_valid_ ? 1 : 0));
    w.put_scalar("flow.time", f.flow_time_);
    // the factor implicit_solver's pcg_ldlt preconditions with: its solution depends on it
    if constexpr (requires { f.solver_.factor_values(); }) {
      if (!f.solver_.factor_values().empty()) {
        w.put("flow.solver.factor_values", f.solver_.factor_values());
      }
    }
  }

  static void load(Flow& f, const io::archive_reader& r) {
    if (!r.has("flow.version")) refuse(r, "it has no 'flow.version' section (not a coupled run)");
    const auto ver = r.get_scalar<std::uint32_t>("flow.version");
    if (ver != coupling_checkpoint_version)
      refuse(r, "flow sections have version " + std::to_string(ver) + ", this build reads version " +
                    std::to_string(coupling_checkpoint_version) +
                    (ver < coupling_checkpoint_version ? " (written by an older build: rerun from the start)" : ""));
    if (const std::string k = r.get_string("flow.kind"); k != kind())
      refuse(r, "it was written by " + k + ", this run is " + kind());
    f.p_ = read_params(r);
    if constexpr (std::is_trivially_copyable_v<law_params>) f.lp_ = r.get_scalar<law_params>("flow.law_params");
    const std::string sch = r.get_string("flow.schedule");
    if (sch == "lock_step") f.schedule_ = lock_step{};
    else if (sch == "sub_cycled") f.schedule_ = sub_cycled{r.get_scalar<std::uint64_t>("flow.schedule.n_mech")};
    else if (sch == "flow_only") f.schedule_ = flow_only{};
    else refuse(r, "bad 'flow.schedule' '" + sch + "'");
    try {
      f.p_.validate();
      f.lp_.validate();
      if (const auto* s = std::get_if<sub_cycled>(&f.schedule_)) s->validate();
    } catch (const invalid_parameter& e) {
      refuse(r, std::string("stored parameters are invalid: ") + e.what());
    }
    // network from its construction inputs
    const auto ei = r.get<std::uint64_t>("flow.net.edge_i");
    const auto ej = r.get<std::uint64_t>("flow.net.edge_j");
    const auto src = r.get<std::uint8_t>("flow.net.source");
    const auto sides = r.get<std::int32_t>("flow.net.side_reservoir");
    f.built_x_ = r.get<vec2>("flow.net.built_positions");
    f.built_r_ = r.get<S>("flow.net.built_radii");
    if (ei.size() != ej.size() || src.size() != ei.size() || sides.size() != 4 || f.built_r_.size() != f.built_x_.size())
      refuse(r, "network sections have inconsistent lengths");
    if (f.built_x_.size() != f.sim_.particles.size())
      refuse(r, "its pore network was built for " + std::to_string(f.built_x_.size()) + " particles, the simulation has " +
                    std::to_string(f.sim_.particles.size()));
    std::vector<edge> edges(ei.size());
    f.source_.resize(edges.size());
    for (std::size_t e = 0; e < edges.size(); ++e) {
      if (ei[e] >= f.built_x_.size() || ej[e] >= f.built_x_.size() || src[e] > 1) refuse(r, "bad edge list");
      edges[e] = edge{std::size_t(ei[e]), std::size_t(ej[e])};
      f.source_[e] = edge_source(src[e]);
    }
    for (int s = 0; s < 4; ++s) f.side_res_[s] = sides[s];
    f.reservoir_pressure_ = r.get<S>("flow.net.reservoir_pressure");
    const by_side cls{f.side_res_[0], f.side_res_[1], f.side_res_[2], f.side_res_[3]};
    const network_params<S> np{.thickness = r.get_scalar<S>("flow.net.thickness"),
                               .min_volume_fraction = f.p_.min_volume_fraction, .wellbore_point = f.p_.wellbore_point};
    try {
      f.net_ = domain_network<S>(std::span<const vec2>(f.built_x_), std::span<const S>(f.built_r_),
                                 std::span<const edge>(edges), np, cls);
    } catch (const invalid_parameter& e) {
      refuse(r, std::string("its pore network cannot be rebuilt: ") + e.what());
    }
    replay_splits(f, r);
    for (const auto& [name, n] : counts(f.net_))
      if (r.get_scalar<std::uint64_t>("flow.net.count." + std::string(name)) != n)
        refuse(r, "the rebuilt pore network differs from the saved one ('" + std::string(name) + "')");
    if (!same_bits(f.net_.min_volume(), r.get_scalar<S>("flow.net.min_volume")))
      refuse(r, "the rebuilt pore network differs from the saved one ('min_volume')");
    // flow state
    auto& st = f.state_;
    st = flow_state<S>{};
    st.fluid = get_fluid(r, "flow.state.fluid");
    st.pressure = r.get<S>("flow.state.pressure");
    st.source = r.get<S>("flow.state.source");
    st.fixed = r.get<std::uint8_t>("flow.state.fixed");
    st.reservoir_pressure = r.get<S>("flow.state.reservoir_pressure");
    st.aperture = r.get<S>("flow.state.aperture");
    st.conductance = r.get<S>("flow.state.conductance");
    st.flow_rate = r.get<S>("flow.state.flow_rate");
    st.reservoir_flow_rate = r.get<S>("flow.state.reservoir_flow_rate");
    st.last_volume = r.get<S>("flow.state.last_volume");
    auto& L = st.ledger;
    L.injected = r.get_scalar<S>("flow.state.ledger.injected");
    L.fixed_supply = r.get_scalar<S>("flow.state.ledger.fixed_supply");
    L.boundary_outflow = r.get_scalar<S>("flow.state.ledger.boundary_outflow");
    L.floor_added = r.get_scalar<S>("flow.state.ledger.floor_added");
    L.compressed = r.get_scalar<S>("flow.state.ledger.compressed");
    L.volume_change = r.get_scalar<S>("flow.state.ledger.volume_change");
    L.reservoir_outflow = r.get<S>("flow.state.ledger.reservoir_outflow");
    st.time = r.get_scalar<S>("flow.state.time");
    try {
      st.check(f.net_);
    } catch (const invalid_parameter& e) {
      refuse(r, std::string("flow state does not fit the network: ") + e.what());
    }
    // coupling
    f.fluid_eff_ = get_fluid(r, "flow.fluid_eff");
    auto fluid_force = r.get<vec2>("flow.fluid_force");
    f.per_edge_ = r.get<aperture_input<S>>("flow.aperture_inputs");
    const auto map = r.get<std::uint64_t>("flow.edge_contact");
    f.edge_contact_.assign(map.begin(), map.end());
    if (fluid_force.size() != f.net_.num_discs() || f.per_edge_.size() != f.net_.num_edges() ||
        f.edge_contact_.size() != f.net_.num_edges())
      refuse(r, "coupling sections have inconsistent lengths");
    f.forces_.restore(std::move(fluid_force));
    f.seen_rebuild_ = r.get_scalar<std::uint64_t>("flow.counter.seen_rebuild");
    f.flow_steps_ = r.get_scalar<std::uint64_t>("flow.counter.flow_steps");
    f.prepared_at_ = r.get_scalar<std::uint64_t>("flow.counter.prepared_at");
    f.geometry_valid_ = r.get_scalar<std::uint8_t>("flow.counter.geometry_valid") != 0;
    f.flow_time_ = r.get_scalar<S>("flow.time");
    // volumes: the saved ones are those of the last update, at the positions of that time
    const auto saved = r.get<S>("flow.net.volumes");
    f.net_.update_volumes(f.positions(), f.radii());
    const auto now = f.net_.volumes();
    if (saved.size() != now.size()) refuse(r, "bad 'flow.net.volumes'");
    for (std::size_t d = 0; d < now.size(); ++d)
      if (!same_bits(saved[d], now[d])) f.geometry_valid_ = false;
    const auto ri = r.get<std::uint64_t>("flow.reid.rejected_i");
    const auto rj = r.get<std::uint64_t>("flow.reid.rejected_j");
    if (ri.size() != rj.size()) refuse(r, "bad 'flow.reid.rejected_*' sections");
    std::vector<search::pair_ij> rejected;
    for (std::size_t k = 0; k < ri.size(); ++k) rejected.push_back(search::pair_ij{std::uint32_t(ri[k]), std::uint32_t(rj[k])});
    f.reid_.restore(std::move(rejected), reidentify_stats{r.get_scalar<std::uint64_t>("flow.reid.splits"),
                                                          r.get_scalar<std::uint64_t>("flow.reid.skipped")});
    f.vlim_ = {};
    f.vlim_.clamped = r.get_scalar<std::uint64_t>("flow.volume_limit.clamped");
    f.vlim_.last_clamped = r.get_scalar<std::uint64_t>("flow.volume_limit.last_clamped");
    f.vlim_.last_max_ratio = r.get_scalar<S>("flow.volume_limit.last_max_ratio");
    f.vlim_.pending = r.get_scalar<S>("flow.volume_limit.pending");
    if (f.p_.reidentify) f.mark_contacts();
    if constexpr (requires { f.solver_.reset(); }) f.solver_.reset();
    if constexpr (requires { f.solver_.restore_factor(std::vector<S>{}); }) {
      if (r.has("flow.solver.factor_values")) f.solver_.restore_factor(r.get<S>("flow.solver.factor_values"));
    }
    f.sim_.event_clock = &f.flow_time_;
  }

 private:
  [[noreturn]] static void refuse(const io::archive_reader& r, const std::string& why) {
    throw io::checkpoint_error("hfdem: checkpoint '" + r.path() + "' refused: coupled_flow: " + why);
  }
  static bool same_bits(S a, S b) { return std::memcmp(&a, &b, sizeof(S)) == 0; }
  static std::array<std::pair<std::string_view, std::uint64_t>, 6> counts(const domain_network<S>& net) {
    return {{{"discs", net.num_discs()},
             {"edges", net.num_edges()},
             {"domains", net.num_domains()},
             {"pipes", net.num_pipes()},
             {"reservoirs", net.num_reservoirs()},
             {"wellbore", std::uint64_t(net.wellbore())}}};
  }
  static void put_fluid(io::archive_writer& w, const std::string& prefix, const fluid_params<S>& fl) {
    w.put_scalar(prefix + ".bulk_modulus", fl.bulk_modulus);
    w.put_scalar(prefix + ".viscosity", fl.viscosity);
    w.put_scalar(prefix + ".pressure_floor", std::uint8_t(fl.pressure_floor ? 1 : 0));
  }
  static fluid_params<S> get_fluid(const io::archive_reader& r, const std::string& prefix) {
    return {r.get_scalar<S>(prefix + ".bulk_modulus"), r.get_scalar<S>(prefix + ".viscosity"),
            r.get_scalar<std::uint8_t>(prefix + ".pressure_floor") != 0};
  }

 public:
  /// coupling_params field by field ("flow.param.<field>"): every field of
  /// coupling_param_fields must be there, and nothing else (checkpoint_error naming the field).
  static params read_params(const io::archive_reader& r) {
    const std::string prefix = "flow.param.";
    std::set<std::string> known;
    params p;
    for (const auto& fd : coupling_param_fields<S>) {
      const std::string name = prefix + std::string(fd.name);
      if (!r.has(name)) refuse(r, "the coupling parameter '" + std::string(fd.name) + "' is missing");
      fd.set(p, r.get_scalar<double>(name));
      known.insert(name);
    }
    for (const auto& n : r.names())
      if (n.rfind(prefix, 0) == 0 && !known.count(n))
        refuse(r, "unknown coupling parameter '" + n.substr(prefix.size()) + "'");
    return p;
  }
 private:
  // Re-applies the recorded face splits (topology only) to the rebuilt network.
  static void replay_splits(Flow& f, const io::archive_reader& r) {
    const auto si = r.get<std::uint64_t>("flow.net.split.i");
    const auto sj = r.get<std::uint64_t>("flow.net.split.j");
    const auto sf = r.get<std::uint64_t>("flow.net.split.face");
    const auto sai = r.get<std::uint64_t>("flow.net.split.at_i");
    const auto saj = r.get<std::uint64_t>("flow.net.split.at_j");
    const auto swm = r.get<std::uint64_t>("flow.net.split.wellbore_moves");
    const auto snf = r.get<std::uint64_t>("flow.net.split.moved_faces_count");
    const auto smf = r.get<std::uint64_t>("flow.net.split.moved_faces");
    const auto snfl = r.get<std::uint64_t>("flow.net.split.moved_floaters_count");
    const auto smfl = r.get<std::uint64_t>("flow.net.split.moved_floaters");
    const std::size_t n = si.size();
    if (sj.size() != n || sf.size() != n || sai.size() != n || saj.size() != n || swm.size() != n || snf.size() != n ||
        snfl.size() != n)
      refuse(r, "'flow.net.split.*' sections have inconsistent lengths");
    std::size_t kf = 0, kfl = 0;
    for (std::size_t k = 0; k < n; ++k) {
      face_split s;
      s.i = si[k];
      s.j = sj[k];
      s.face = sf[k];
      s.at_i = sai[k];
      s.at_j = saj[k];
      s.wellbore_moves = swm[k] != 0;
      if (snf[k] > smf.size() - kf || snfl[k] > smfl.size() - kfl) refuse(r, "truncated 'flow.net.split.moved_*'");
      s.moved_faces.assign(smf.begin() + std::ptrdiff_t(kf), smf.begin() + std::ptrdiff_t(kf + snf[k]));
      s.moved_floaters.assign(smfl.begin() + std::ptrdiff_t(kfl), smfl.begin() + std::ptrdiff_t(kfl + snfl[k]));
      kf += snf[k];
      kfl += snfl[k];
      try {
        f.net_.split_face(s);
      } catch (const invalid_parameter& e) {
        refuse(r, std::string("a recorded face split does not fit the rebuilt network: ") + e.what());
      }
      f.source_.push_back(edge_source::contact);
    }
    if (kf != smf.size() || kfl != smfl.size()) refuse(r, "'flow.net.split.moved_*' sections have extra entries");
  }
};

}  // namespace hfdem::flow
