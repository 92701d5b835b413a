// SPDX-License-Identifier: MIT
// Checkpoint / restart of a simulation (issue 3 item 5): a run stopped in the middle and
// restarted from its checkpoint is bit-identical to the uninterrupted run; damaged files and
// checkpoints of another model are refused.
#include <doctest/doctest.h>
#include <hfdem/io/checkpoint.hpp>
#include <hfdem/model/simulation.hpp>
#include <hfdem/search/brute_force.hpp>

#include <cstring>
#include <filesystem>
#include <fstream>

using namespace hfdem;

namespace {
using model = default_policies<dim2, double>;

/// A bonded 12 x 12 lattice squeezed by two platens until bonds break.
void build(simulation<model>& sim) {
  sim.settings.contact.contact = {.emod = 10e9, .kratio = 1.5, .fric = 0.5};
  sim.settings.contact.bond = {.pb_emod = 10e9, .pb_kratio = 1.5, .pb_ten = 5e6, .pb_ten_sd = 1e6,
                               .pb_coh = 10e6, .pb_coh_sd = 2e6, .pb_fa = 30};
  sim.settings.search.skin = 5e-5;
  rng g(7);
  const double r = 5e-4;
  for (int j = 0; j < 12; ++j)
    for (int i = 0; i < 12; ++i)
      sim.particles.add({(i + 0.5 * (j % 2)) * 2 * r, j * r * std::sqrt(3.0)}, r * uniform(g, 0.95, 1.0), 2650);
  const double top = 11 * r * std::sqrt(3.0) + r, w = 26 * r;
  sim.add_wall(boundary::segment<double>({-2 * r, -r}, {w, -r}, "bottom"));
  sim.add_wall(boundary::segment<double>({w, top}, {-2 * r, top}, "top"));
  sim.install_bonds(g, 1e-5);
  sim.walls[0].velocity = {0.0, 0.5};
  sim.walls[1].velocity = {0.0, -0.5};
}

template <class T>
bool same_bytes(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}
}  // namespace

// The model tag names the policies, whatever the compiler: it is a compile-time constant.
static_assert(model_tag<model>() ==
              "model<dim2, double; contact_law=linear_parallel_bond, joint_law=smooth_joint, wall_law=linear, "
              "search=verlet_list, integrator=leapfrog, damping=local_damping, timestep=critical_timestep>");
namespace {
struct same_policies : default_policies<dim2, double> {};  // another struct, the same composition
struct linear_contacts : default_policies<dim2, double> { using contact_law = contact::linear<dim2, double>; };
struct brute_search : default_policies<dim2, double> { using search = hfdem::search::brute_force<dim2, double>; };
}  // namespace
static_assert(model_tag<same_policies>() == model_tag<model>());
static_assert(model_tag<linear_contacts>() != model_tag<model>());  // swapping one slot changes the tag
static_assert(model_tag<brute_search>() != model_tag<model>());
static_assert(model_tag<default_policies<dim3, double>>().starts_with("model<dim3, double;"));

TEST_CASE("checkpoint: a model of the same policies reads the file (the tag names policies, not the struct)") {
  const auto dir = std::filesystem::temp_directory_path() / "hfdem_ckpt_same";
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "state.ckp").string();
  simulation<model> a;
  build(a);
  a.run(10);
  io::save_checkpoint(path, a);
  simulation<same_policies> b;
  io::load_checkpoint(path, b);
  CHECK(b.step_count == a.step_count);
  CHECK(same_bytes(b.particles.position, a.particles.position));
  CHECK(io::archive_reader(path, io::checkpoint_version).get_string("sim.model") == model_tag<model>());
  std::filesystem::remove_all(dir);
}

TEST_CASE("checkpoint in the middle of a run: the restart is bit-identical") {
  const auto dir = std::filesystem::temp_directory_path() / "hfdem_ckpt_test";
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "state.ckp").string();

  simulation<model> ref;
  build(ref);
  ref.run(3000);
  REQUIRE(ref.cracks.size() > 0);  // the comparison covers broken bonds too

  simulation<model> first;
  build(first);
  first.run(1500);
  io::save_checkpoint(path, first, [](io::archive_writer& w) { w.put_scalar("user.counter", std::uint64_t(42)); });
  std::uint64_t counter = 0;
  simulation<model> second;  // a fresh process would start here
  io::load_checkpoint(path, second, [&](const io::archive_reader& r) { counter = r.get_scalar<std::uint64_t>("user.counter"); });
  CHECK(counter == 42);
  second.run(1500);

  CHECK(second.step_count == ref.step_count);
  CHECK(second.time == ref.time);
  CHECK(same_bytes(second.particles.position, ref.particles.position));
  CHECK(same_bytes(second.particles.velocity, ref.particles.velocity));
  CHECK(same_bytes(second.particles.spin, ref.particles.spin));
  CHECK(second.cracks.size() == ref.cracks.size());
  CHECK(second.bond_count() == ref.bond_count());
  CHECK(second.walls[1].p0 == ref.walls[1].p0);
  std::filesystem::remove_all(dir);
}

TEST_CASE("damaged or foreign checkpoints are refused with a clear error") {
  const auto dir = std::filesystem::temp_directory_path() / "hfdem_ckpt_bad";
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "state.ckp").string();
  simulation<model> sim;
  build(sim);
  sim.run(10);
  io::save_checkpoint(path, sim);
  const auto size = std::filesystem::file_size(path);
  {  // truncated
    std::filesystem::copy_file(path, path + ".cut");
    std::filesystem::resize_file(path + ".cut", size / 2);
    simulation<model> other;
    CHECK_THROWS_AS(io::load_checkpoint(path + ".cut", other), io::checkpoint_error);
  }
  {  // one flipped byte in the payload
    std::filesystem::copy_file(path, path + ".flip");
    std::fstream f(path + ".flip", std::ios::in | std::ios::out | std::ios::binary);
    f.seekg(std::streamoff(size / 2));
    char c;
    f.read(&c, 1);
    c ^= 0x10;
    f.seekp(std::streamoff(size / 2));
    f.write(&c, 1);
    f.close();
    simulation<model> other;
    CHECK_THROWS_AS(io::load_checkpoint(path + ".flip", other), io::checkpoint_error);
  }
  {  // a model of another composition: refused, naming both tags
    struct other_model : default_policies<dim2, double> { using contact_law = contact::linear<dim2, double>; };
    simulation<other_model> other;
    const std::string was = model_tag<model>(), is = model_tag<other_model>();
    CHECK_THROWS_WITH_AS(io::load_checkpoint(path, other), doctest::Contains(("different model, " + was + "; this run is " + is).c_str()),
                         io::checkpoint_error);
  }
  {  // an older content version: refused, saying so
    io::archive_writer w(io::checkpoint_version - 1);
    w.put_string("sim.model", model_tag<model>());
    w.write(path + ".old");
    simulation<model> other;
    CHECK_THROWS_WITH_AS(io::load_checkpoint(path + ".old", other),
                         doctest::Contains(("content version " + std::to_string(io::checkpoint_version - 1) +
                                           ", this build reads version " + std::to_string(io::checkpoint_version) +
                                           " (written by an older build")
                                              .c_str()),
                         io::checkpoint_error);
  }
  std::filesystem::remove_all(dir);
}
