// SPDX-License-Identifier: MIT
// Determinism: a bonded random packing of ~2 100 discs under compression, run 200 steps on one
// and on two OpenMP threads, gives bit-identical positions (the parallel contact-force loop and
// the parallel neighbour search are active: > 2 048 contacts and particles).
#include <doctest/doctest.h>

#include "support/mech_rigs.hpp"

#include <cstring>
#include <vector>

#ifdef _OPENMP
#include <omp.h>
#endif

using namespace hfdem;
using test::mech::vec2;

namespace {

std::vector<vec2> run_packing(int threads) {
#ifdef _OPENMP
  omp_set_num_threads(threads);
#else
  (void)threads;
#endif
  simulation<test::rock_2d> sim;
  sim.settings.contact = {.contact = {.emod = 1e9, .kratio = 2.0, .fric = 0.5},
                          .bond = {.pb_emod = 1e9, .pb_kratio = 2.0, .pb_ten = 2e6, .pb_ten_sd = 5e5,
                                   .pb_coh = 4e6, .pb_coh_sd = 1e6, .pb_fa = 30}};
  sim.settings.search.skin = 1e-4;
  rng g(99);
  const double R = 1e-3;
  const int n = 46;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i)
      sim.particles.add({(2 * i + (j % 2)) * R + uniform(g, -2e-6, 2e-6), j * std::sqrt(3.0) * R},
                        R * uniform(g, 1.0, 1.01), uniform(g, 2500, 2700));
  REQUIRE(sim.install_bonds(g, 1e-9) > 5 * sim.particles.size() / 2);
  // Uniform compression velocity field (strain rate 50 /s) about the centre.
  const vec2 c(n * R, n * std::sqrt(3.0) * R / 2);
  for (std::size_t i = 0; i < sim.particles.size(); ++i) sim.particles.velocity[i] = -50.0 * (sim.particles.position[i] - c);
  const auto x0 = sim.particles.position;
  sim.run(200);
  CHECK(sim.contacts.size() > 2048);
  // The run did something: the packing was compressed (and not by rounding only).
  double moved = 0;
  for (std::size_t i = 0; i < x0.size(); ++i) moved = std::max(moved, (sim.particles.position[i] - x0[i]).norm());
  CHECK(moved > 1e-6);
  return sim.particles.position;
}

}  // namespace

TEST_CASE("determinism: 1 thread and 2 threads give bit-identical positions (memcmp)") {
  const auto one = run_packing(1);
#ifdef _OPENMP
  const int before = omp_get_max_threads();
  const auto two = run_packing(2);
  omp_set_num_threads(before);
#else
  const auto two = run_packing(1);
#endif
  REQUIRE(one.size() == two.size());
  REQUIRE(one.size() > 2048);
  CHECK(std::memcmp(one.data(), two.data(), one.size() * sizeof(vec2)) == 0);
}
