// SPDX-License-Identifier: MIT
// Checkpoint / restart of a coupled run (issue 3 item 5; coupled_flow::save / load,
// io/coupled_checkpoint.hpp): a bonded patch pressurised from a wellbore domain until bonds
// break, stopped in the middle, checkpointed and continued in fresh objects, reproduces the
// uninterrupted run bit for bit; damaged files, a wrong flow-section version and a checkpoint
// of another coupling type are refused with io::checkpoint_error; the previous checkpoint is
// kept as .prev.
#include <doctest/doctest.h>

#include <hfdem/flow/aperture/residual_closure.hpp>
#include <hfdem/flow/coupling.hpp>
#include <hfdem/flow/explicit_solver.hpp>
#include <hfdem/flow/implicit_solver.hpp>
#include <hfdem/io/coupled_checkpoint.hpp>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <vector>

#include "support/coupling_rigs.hpp"

using namespace hfdem;
using namespace hfdem::flow;
using test::coupling::vec2;

namespace {

using sim_t = simulation<test::coupling::damped_2d>;
using flow_t = coupled_flow<sim_t, residual_closure, implicit_solver<double>>;

constexpr int n = 8;
constexpr double R = 0.01;
const residual_closure::params law{.residual_aperture = 2e-6, .half_closure_force = 1e4, .tension_multiplier = 0.2};
constexpr double dt_flow = 1e-4;  // [s] per coupled cycle

/// 8 x 8 bonded discs in a box, weak bonds (pb_ten = pb_coh = 2e4 Pa): with the injection below
/// the first bonds break near cycle 100, more after cycle 150.
void build(sim_t& sim) {
  test::coupling::rock_params(sim, 2e-6, 2e4, 2e4);
  sim.settings.contact_margin = 1e-6 * R;
  sim.settings.search.skin = 0.02 * R;
  test::coupling::square_lattice(sim, n, n, R);
  test::coupling::box_walls(sim, 2 * R * n, 2 * R * n);
  rng g(11);
  sim.install_bonds(g, 1e-9 * R);
}

/// Injection into the domain at the centre of the patch, left side drained at 0 Pa.
coupling_params<double> coupling() {
  return {.fluid = {.bulk_modulus = 1e8, .viscosity = 1e-3, .pressure_floor = true},
          .initial_pressure = 0,
          .sides = {.left = side_condition<double>::fixed(0.0),
                    .right = side_condition<double>::closed(),
                    .bottom = side_condition<double>::closed(),
                    .top = side_condition<double>::closed()},
          .wellbore_point = vec2(2 * R * n / 2, 2 * R * n / 2),
          .wellbore_rate = 1e-5};
}

template <class T>
bool same_bytes(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}
bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

/// Every compared quantity of the run, bit for bit.
void check_identical(const sim_t& s, const flow_t& f, const sim_t& rs, const flow_t& rf) {
  CHECK(s.step_count == rs.step_count);
  CHECK(same_bits(s.time, rs.time));
  CHECK(same_bytes(s.particles.position, rs.particles.position));
  CHECK(same_bytes(s.particles.velocity, rs.particles.velocity));
  CHECK(same_bytes(s.particles.applied_force, rs.particles.applied_force));
  CHECK(s.cracks.size() == rs.cracks.size());
  CHECK(s.bond_count() == rs.bond_count());
  CHECK(same_bits(f.flow_time(), rf.flow_time()));
  CHECK(f.flow_steps() == rf.flow_steps());
  CHECK(same_bytes(f.state().pressure, rf.state().pressure));
  CHECK(same_bytes(f.state().conductance, rf.state().conductance));
  CHECK(same_bytes(f.state().flow_rate, rf.state().flow_rate));
  const auto& a = f.state().ledger;
  const auto& b = rf.state().ledger;
  CHECK(same_bits(a.injected, b.injected));
  CHECK(same_bits(a.boundary_outflow, b.boundary_outflow));
  CHECK(same_bits(a.compressed, b.compressed));
  CHECK(same_bits(a.volume_change, b.volume_change));
  CHECK(same_bits(a.floor_added, b.floor_added));
  CHECK(same_bytes(a.reservoir_outflow, b.reservoir_outflow));
  // crack events carry the fluid clock of the restored run
  for (std::size_t k = 0; k < std::min(s.cracks.size(), rs.cracks.size()); ++k)
    CHECK(same_bits(s.cracks.events[k].time, rs.cracks.events[k].time));
}

struct temp_dir {
  std::filesystem::path p;
  explicit temp_dir(const char* name) : p(std::filesystem::temp_directory_path() / name) {
    std::filesystem::remove_all(p);
    std::filesystem::create_directories(p);
  }
  ~temp_dir() { std::filesystem::remove_all(p); }
  std::string file(const char* f) const { return (p / f).string(); }
};

}  // namespace

TEST_CASE("coupled run: a checkpoint in the middle and a restart reproduce the uninterrupted run bit for bit") {
  const temp_dir dir("hfdem_coupled_ckpt");
  const std::string path = dir.file("checkpoint.hfdem");
  constexpr int half = 150;

  sim_t ref;
  build(ref);
  flow_t rf(ref, coupling(), law, sub_cycled{.n_mech = 10});
  const std::size_t bonds0 = ref.bond_count();
  REQUIRE(rf.wellbore() != no_index);
  for (int c = 0; c < 2 * half; ++c) rf.advance(dt_flow);
  // the comparison covers broken bonds after the checkpoint, not only before it
  REQUIRE(ref.cracks.size() > 0);

  std::size_t cracks_at_half = 0;
  {
    sim_t first;
    build(first);
    flow_t ff(first, coupling(), law, sub_cycled{.n_mech = 10});
    for (int c = 0; c < half; ++c) ff.advance(dt_flow);
    cracks_at_half = first.cracks.size();
    io::save_run_checkpoint(path, first, ff, [&](io::archive_writer& w) { w.put_scalar("run.cycle", std::uint64_t(half)); });
  }  // the first process ends here
  CHECK(ref.cracks.size() > cracks_at_half);  // bonds break after the restart too
  CHECK(ref.bond_count() < bonds0);

  SUBCASE("set-up rebuilt, coupling constructed, then both loaded") {
    sim_t second;
    build(second);
    flow_t sf(second, coupling(), law, sub_cycled{.n_mech = 10});
    std::uint64_t cycle = 0;
    io::load_run_checkpoint(path, second, sf, [&](const io::archive_reader& r) { cycle = r.get_scalar<std::uint64_t>("run.cycle"); });
    CHECK(cycle == std::uint64_t(half));
    CHECK(second.cracks.size() == cracks_at_half);
    for (int c = half; c < 2 * half; ++c) sf.advance(dt_flow);
    check_identical(second, sf, ref, rf);
  }
  SUBCASE("empty simulation, coupling built in restore mode") {
    sim_t second;
    std::uint64_t cycle = 0;
    auto sf = io::restore_run<flow_t>(path, second, [&](const io::archive_reader& r) { cycle = r.get_scalar<std::uint64_t>("run.cycle"); });
    REQUIRE(sf);
    CHECK(cycle == std::uint64_t(half));
    REQUIRE(second.event_clock != nullptr);   // crack times read the restored fluid clock
    CHECK(*second.event_clock == sf->flow_time());
    CHECK(std::holds_alternative<sub_cycled>(sf->schedule()));
    CHECK(sf->network().num_pipes() == rf.network().num_pipes());
    for (int c = half; c < 2 * half; ++c) sf->advance(dt_flow);
    check_identical(second, *sf, ref, rf);
  }
}

TEST_CASE("coupled run with pcg_ldlt: the checkpoint keeps the factor in use, the restart reproduces the run bit for bit") {
  // implicit_method::pcg_ldlt's pressures depend on which earlier matrix was factorised
  // (implicit_solver.hpp): the restart must factorise the same one ("flow.solver.factor_values")
  const temp_dir dir("hfdem_coupled_ckpt_ldlt");
  const std::string path = dir.file("checkpoint.hfdem");
  constexpr int half = 150;
  const implicit_params<double> ldlt{.method = implicit_method::pcg_ldlt};
  sim_t ref;
  build(ref);
  flow_t rf(ref, coupling(), law, sub_cycled{.n_mech = 10}, ldlt);
  for (int c = 0; c < 2 * half; ++c) rf.advance(dt_flow);
  // the factor is reused across steps (else the restart would not need it)
  REQUIRE(rf.solver().stats().factorisations < rf.solver().stats().steps / 2);
  {
    sim_t first;
    build(first);
    flow_t ff(first, coupling(), law, sub_cycled{.n_mech = 10}, ldlt);
    for (int c = 0; c < half; ++c) ff.advance(dt_flow);
    REQUIRE_FALSE(ff.solver().factor_values().empty());
    io::save_run_checkpoint(path, first, ff, [&](io::archive_writer& w) { w.put_scalar("run.cycle", std::uint64_t(half)); });
  }
  sim_t second;
  build(second);
  flow_t sf(second, coupling(), law, sub_cycled{.n_mech = 10}, ldlt);
  io::load_run_checkpoint(path, second, sf, [&](const io::archive_reader&) {});
  for (int c = half; c < 2 * half; ++c) sf.advance(dt_flow);
  check_identical(second, sf, ref, rf);
}

TEST_CASE("coupled checkpoints: damaged, wrong-version or foreign files are refused; .prev is kept") {
  const temp_dir dir("hfdem_coupled_ckpt_bad");
  const std::string path = dir.file("checkpoint.hfdem");
  sim_t sim;
  build(sim);
  flow_t f(sim, coupling(), law, sub_cycled{.n_mech = 10});
  for (int c = 0; c < 5; ++c) f.advance(dt_flow);
  io::save_run_checkpoint(path, sim, f);
  const double t_first = f.flow_time();
  for (int c = 0; c < 5; ++c) f.advance(dt_flow);
  io::save_run_checkpoint(path, sim, f);
  {  // the previous generation is kept, complete, as .prev
    REQUIRE(std::filesystem::exists(path + ".prev"));
    const io::archive_reader prev(path + ".prev", io::checkpoint_version);
    CHECK(prev.get_scalar<double>("flow.time") == t_first);
    const io::archive_reader cur(path, io::checkpoint_version);
    CHECK(cur.get_scalar<double>("flow.time") == f.flow_time());
  }
  const auto size = std::filesystem::file_size(path);
  auto none = [](const io::archive_reader&) {};
  {  // truncated
    std::filesystem::copy_file(path, path + ".cut");
    std::filesystem::resize_file(path + ".cut", size - 100);
    sim_t other;
    CHECK_THROWS_WITH_AS(io::restore_run<flow_t>(path + ".cut", other, none), doctest::Contains("truncated"),
                         io::checkpoint_error);
  }
  {  // one flipped byte in the payload
    std::filesystem::copy_file(path, path + ".flip");
    std::fstream fs(path + ".flip", std::ios::in | std::ios::out | std::ios::binary);
    fs.seekg(std::streamoff(size / 2));
    char c;
    fs.read(&c, 1);
    c ^= 0x10;
    fs.seekp(std::streamoff(size / 2));
    fs.write(&c, 1);
    fs.close();
    sim_t other;
    build(other);
    flow_t of(other, coupling(), law, sub_cycled{.n_mech = 10});
    CHECK_THROWS_WITH_AS(io::load_run_checkpoint(path + ".flip", other, of), doctest::Contains("checksum"),
                         io::checkpoint_error);
  }
  {  // flow sections of another version
    io::save_checkpoint(dir.file("v99.hfdem"), sim, [](io::archive_writer& w) {
      w.put_scalar("flow.version", std::uint32_t(99));
    });
    sim_t other;
    CHECK_THROWS_WITH_AS(io::restore_run<flow_t>(dir.file("v99.hfdem"), other, none), doctest::Contains("version 99"),
                         io::checkpoint_error);
  }
  {  // a mechanical checkpoint without flow sections
    io::save_checkpoint(dir.file("mech.hfdem"), sim);
    sim_t other;
    CHECK_THROWS_WITH_AS(io::restore_run<flow_t>(dir.file("mech.hfdem"), other, none), doctest::Contains("flow.version"),
                         io::checkpoint_error);
  }
  {  // written by a coupling with another solver
    using explicit_flow = coupled_flow<sim_t, residual_closure, explicit_solver<double>>;
    sim_t other;
    CHECK_THROWS_WITH_AS(io::restore_run<explicit_flow>(path, other, none), doctest::Contains("solver"),
                         io::checkpoint_error);
  }
  {  // a simulation with fewer particles than the saved network
    io::save_checkpoint(dir.file("fewer.hfdem"), sim, [&](io::archive_writer& w) { f.save(w); });
    sim_t tiny;
    tiny.particles.add(vec2(0, 0), R, 2650);
    const io::archive_reader r(dir.file("fewer.hfdem"), io::checkpoint_version);
    CHECK_THROWS_WITH_AS(flow_t(tiny, r), doctest::Contains("particles"), io::checkpoint_error);
  }
}

TEST_CASE("coupled checkpoints: coupling_params are stored field by field; a missing, unknown or old-version field set is refused") {
  const temp_dir dir("hfdem_coupled_ckpt_fields");
  sim_t sim;
  build(sim);
  auto p = coupling();  // every field off its default, so a swapped pair of fields would show
  p.gap_tolerance = 1e-9;
  p.storage_porosity = 0.2;
  p.length_rule = pipe_length_rule::centre_distance;
  p.reservoir_pipe_length_scale = 0.5;
  p.wellbore_pipe_length_scale = 0.25;
  p.min_volume_fraction = 0.02;
  p.force_form = pressure_force_form::thesis;
  p.sides.top = side_condition<double>::fixed(3e5);
  p.wellbore_pressure = 2e5;
  p.max_flow_dt = 0.5;
  p.reidentify = true;
  p.max_volume_change = 0.03;
  using ckpt = coupling_checkpoint<flow_t>;
  const auto write = [&](const char* file, auto&& also) {
    io::save_checkpoint(dir.file(file), sim, [&](io::archive_writer& w) {
      for (const auto& fd : coupling_param_fields<double>)
        if (fd.name != "gap_tolerance" || !also(w)) w.put_scalar("flow.param." + std::string(fd.name), fd.get(p));
    });
    return io::archive_reader(dir.file(file), io::checkpoint_version);
  };
  {  // round trip: every field reads back to the same value
    const auto r = write("all.hfdem", [](io::archive_writer&) { return false; });
    const auto q = ckpt::read_params(r);
    for (const auto& fd : coupling_param_fields<double>) {
      CAPTURE(fd.name);
      CHECK(same_bits(fd.get(q), fd.get(p)));
    }
    REQUIRE(q.wellbore_point.has_value());
    CHECK(*q.wellbore_point == *p.wellbore_point);
    REQUIRE(q.wellbore_pressure.has_value());
    CHECK(*q.wellbore_pressure == 2e5);
    CHECK(q.sides.top.open);
    CHECK(q.sides.top.pressure == 3e5);
    CHECK_FALSE(q.sides.right.open);
  }
  {  // one field missing
    const auto r = write("missing.hfdem", [](io::archive_writer&) { return true; });
    CHECK_THROWS_WITH_AS(ckpt::read_params(r), doctest::Contains("'gap_tolerance' is missing"), io::checkpoint_error);
  }
  {  // one field no build knows
    const auto r = write("unknown.hfdem", [](io::archive_writer& w) {
      w.put_scalar("flow.param.gap_tolerance", 1e-9);
      w.put_scalar("flow.param.gap_tolerence", 1e-9);
      return true;
    });
    CHECK_THROWS_WITH_AS(ckpt::read_params(r), doctest::Contains("unknown coupling parameter 'gap_tolerence'"),
                         io::checkpoint_error);
  }
  {  // a checkpoint of the positional format (version 1) is refused, saying so
    io::save_checkpoint(dir.file("v1.hfdem"), sim, [](io::archive_writer& w) {
      w.put_scalar("flow.version", std::uint32_t(1));
    });
    sim_t other;
    auto none = [](const io::archive_reader&) {};
    CHECK_THROWS_WITH_AS(io::restore_run<flow_t>(dir.file("v1.hfdem"), other, none), doctest::Contains("older build"),
                         io::checkpoint_error);
  }
  {  // the kind names the policies, not a compiler's mangled type
    CHECK(ckpt::kind() == "coupled_flow<double, residual_closure, implicit_solver, cubic_law>");
  }
}
