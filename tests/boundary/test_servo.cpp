// SPDX-License-Identifier: MIT
// Walls and servo control (MODEL.md §5, §11 item 6): a random packing of ~300 discs in a box of
// four servo-controlled walls reaches the target stresses (isotropic 1 MPa, anisotropic
// 2 MPa / 1 MPa) within 1 %, measured independently from the wall contacts' normal forces over
// the loaded length; single-wall contact force and servo law checks.
#include <doctest/doctest.h>

#include "support/mech_rigs.hpp"

#include <array>

using namespace hfdem;
using test::mech::vec2;

namespace {

using sim_t = simulation<test::mech::scaled_2d>;

/// Wall stresses from the wall contacts: sum of fn over the wall / (loaded length x t).
std::array<double, 4> measured_stress(const sim_t& sim) {
  std::array<double, 4> f{};
  for (std::size_t c = 0; c < sim.wall_contacts.size(); ++c) f[sim.wall_contacts.pair[c].i] += sim.wall_contacts.fn[c];
  const double w = sim.walls[1].p0.x() - sim.walls[0].p0.x();  // right - left
  const double h = sim.walls[3].p0.y() - sim.walls[2].p0.y();  // top - bottom
  const double t = sim.particles.thickness;
  return {f[0] / (h * t), f[1] / (h * t), f[2] / (w * t), f[3] / (w * t)};
}

void servo_packing(double sx, double sy) {
  sim_t sim;
  sim.settings.contact.contact = {.emod = 1e9, .kratio = 2.0, .fric = 0.5};
  sim.settings.timestep = {.dt = 1.0, .safety = 0.8, .interval = 10};
  sim.settings.search.skin = 0.2e-3;
  rng g(2024);
  // 17 x 18 sites of a hexagonal lattice of spacing 2R, radii uniform in [0.8 R, R]: a loose,
  // irregular contact network the servos compact (a fully random loose packing creeps for many
  // thousand steps under 2:1 stresses).
  const int nx = 17, ny = 18;
  const double R = 1e-3;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i)
      sim.particles.add({R + (2 * i + (j % 2)) * R, R + j * std::sqrt(3.0) * R}, uniform(g, 0.8 * R, R), 2650);
  REQUIRE(sim.particles.size() == 306);
  test::mech::servo_box(sim, 0.0, 0.0, (2 * nx + 1) * R, 2 * R + (ny - 1) * std::sqrt(3.0) * R, sx, sy, 2e-3, 4e-6);
  sim.run(3500);
  const auto s = measured_stress(sim);
  const double target[4] = {sx, sx, sy, sy};
  for (int w = 0; w < 4; ++w) {
    CAPTURE(w);
    CHECK(std::abs(s[w] - target[w]) <= 0.01 * target[w]);
    CHECK(sim.servos[w].stress == doctest::Approx(s[w]).epsilon(1e-3));
    CHECK(sim.walls[w].contacts > 3);
  }
  // Steady: stays within 1 % over the next 200 steps (no oscillation about the target).
  double worst = 0;
  for (int k = 0; k < 200; ++k) {
    sim.step();
    const auto q = measured_stress(sim);
    for (int w = 0; w < 4; ++w) worst = std::max(worst, std::abs(q[w] - target[w]) / target[w]);
  }
  CHECK(worst <= 0.01);
  // The packing carries the wall stress: mean contact stress of the discs, sum F (x) l / area,
  // balances the wall stresses (compression positive) to within a few percent.
  const double area = (sim.walls[1].p0.x() - sim.walls[0].p0.x()) * (sim.walls[3].p0.y() - sim.walls[2].p0.y());
  typename sim_t::tensor sigma = sim.contact_stress_sum();
  // Wall contacts: the branch vector from the disc centre to the wall contact point.
  for (std::size_t c = 0; c < sim.wall_contacts.size(); ++c) {
    const auto k = sim.wall_kinematics(sim.wall_contacts.pair[c].i, sim.wall_contacts.pair[c].j, 0.0);
    const vec2 l = sim.particles.position[sim.wall_contacts.pair[c].j] - k.point;
    sigma += sim.wall_contacts.force[c] * l.transpose();
  }
  sigma /= area * sim.particles.thickness;
  CHECK(sigma(0, 0) == doctest::Approx(sx).epsilon(0.03));
  CHECK(sigma(1, 1) == doctest::Approx(sy).epsilon(0.03));
}

}  // namespace

TEST_CASE("servo: 306 discs of random radii in a box of four servo walls reach 1 MPa on every wall (1 %)") {
  servo_packing(1e6, 1e6);
}

TEST_CASE("servo: anisotropic 2 MPa (x) / 1 MPa (y)") { servo_packing(2e6, 1e6); }

TEST_CASE("wall contact: a disc pressed on a frictionless wall feels kn U along the wall normal") {
  simulation<test::elastic_2d> sim;
  sim.settings.contact.contact = {.emod = 1e9, .kratio = 1.0, .fric = 0.5};
  sim.settings.timestep.dt = 1e-7;
  sim.add_wall(boundary::segment<double>({-1e-2, 0.0}, {1e-2, 0.0}, "floor"));
  const double R = 1e-3, U = 2e-6;
  sim.particles.add({1e-3, R - U}, R, 2650);
  sim.particles.fixity[0] = fix_all;
  sim.particles.velocity[0] = {0.3, 0.0};  // sliding along a frictionless wall
  sim.run(3);
  REQUIRE(sim.wall_contacts.size() == 1);
  CHECK(sim.wall_contacts.fn[0] == doctest::Approx(1e9 * U).epsilon(1e-9));  // walls default to the disc law
  CHECK((sim.wall_contacts.force[0] - vec2(0, 1e9 * U)).norm() <= 1e-9 * 1e9 * U);  // no friction
  CHECK((sim.walls[0].force - vec2(0, -1e9 * U)).norm() <= 1e-9 * 1e9 * U);
  CHECK(sim.walls[0].normal_force == doctest::Approx(1e9 * U));
  CHECK(sim.walls[0].contacts == 1);
}

TEST_CASE("servo law: v = alpha L t / (kn N dt) (target - stress) along inward, capped") {
  std::vector<boundary::wall<dim2, double>> walls;
  walls.push_back(boundary::segment<double>({0, 0}, {0, 2}));    // the servo wall (x = 0)
  walls.push_back(boundary::segment<double>({-1, 0.5}, {3, 0.5}));  // bound a: y = 0.5
  walls.push_back(boundary::segment<double>({-1, 1.7}, {3, 1.7}));  // bound b: y = 1.7
  walls[0].normal_force = 6e5;
  walls[0].contacts = 4;
  boundary::servo<dim2, double> s;
  s.p = {.target_stress = 1e6, .alpha = 0.5, .max_velocity = 100.0};
  s.wall_index = 0;
  s.bound_a = 1;
  s.bound_b = 2;
  s.inward = vec2::UnitX();
  s.kn_wall = 1e9;
  CHECK(s.loaded_length(walls) == doctest::Approx(1.2));
  const double dt = 1e-6;
  const vec2 v = s.velocity(walls, 1.0, dt);
  CHECK(s.stress == doctest::Approx(6e5 / 1.2));
  const double expected = 0.5 * 1.2 / (1e9 * 4 * dt) * (1e6 - 6e5 / 1.2);
  CHECK(v.x() == doctest::Approx(expected));
  CHECK(v.y() == 0.0);
  s.p.max_velocity = 0.01;
  CHECK(s.velocity(walls, 1.0, dt).x() == doctest::Approx(0.01));  // cap
  walls[0].normal_force = 3e6;  // over the target: moves outward
  CHECK(s.velocity(walls, 1.0, dt).x() == doctest::Approx(-0.01));
  s.active = false;
  CHECK(s.velocity(walls, 1.0, dt).norm() == 0.0);
  CHECK(s.stress == doctest::Approx(3e6 / 1.2));  // still measured
}

TEST_CASE("a wall moving onto resting discs makes contact (verlet list, skin 0 and skin > 0)") {
  for (double skin : {0.0, 0.5e-3}) {
    CAPTURE(skin);
    simulation<default_policies<dim2, double>> sim;  // verlet list search
    sim.settings.contact.contact = {.emod = 1e9, .kratio = 1.0, .fric = 0.5};
    sim.settings.search.skin = skin;
    sim.particles.add({0.0, 0.0}, 1e-3, 2650);
    sim.particles.fixity[0] = fix_all;  // the disc never moves; only the wall does
    sim.add_wall(boundary::segment<double>({-1e-2, -2e-3}, {1e-2, -2e-3}));
    sim.walls[0].velocity = {0.0, 1.0};
    sim.run(1);
    const double dt = sim.dt;
    REQUIRE(dt > 0);
    // Travel 1e-3 + 1e-6 m: the wall overlaps the disc by about 1e-6 m.
    const int steps = int(std::ceil((1e-3 + 1e-6) / (1.0 * dt)));
    sim.run(steps);
    const double overlap = 1e-3 - (0.0 - sim.walls[0].p0.y());
    REQUIRE(overlap > 0);
    CHECK(sim.walls[0].contacts == 1);
    CHECK(sim.walls[0].normal_force > 0);
  }
}

TEST_CASE("a servo moves its wall with a fixed time step too (wall stiffness known without a stiffness-based step)") {
  simulation<test::elastic_2d> sim;
  sim.settings.contact.contact = {.emod = 1e9, .kratio = 1.0, .fric = 0.5};
  sim.settings.timestep.dt = 1e-7;
  sim.particles.add({0.0, 0.0}, 1e-3, 2650);
  sim.particles.fixity[0] = fix_all;
  sim.add_wall(boundary::segment<double>({-1e-2, -1e-3 + 1e-6}, {1e-2, -1e-3 + 1e-6}));  // overlap 1e-6
  boundary::servo<dim2, double> s;
  s.p = {.target_stress = 1e6, .alpha = 0.5, .max_velocity = 1.0};
  s.wall_index = 0;
  s.inward = vec2::UnitY();
  sim.servos.push_back(s);
  const double y0 = sim.walls[0].p0.y();
  sim.run(5);
  CHECK(sim.servos[0].kn_wall == doctest::Approx(1e9));
  CHECK(sim.walls[0].p0.y() > y0);  // stress 1e3 N / 0.02 m = 5e4 Pa < 1e6 Pa: pushes in
}
