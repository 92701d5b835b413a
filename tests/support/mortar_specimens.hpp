// SPDX-License-Identifier: MIT
// Small SPEC mortar specimens shared by the rig tests (tests/lab) and the calibration-suite tests
// (tests/model): generated once per (seed, size) in each test executable and copied by every
// test that loads one, and a guard that runs a small specimen on one OpenMP thread.
#pragma once
#include <hfdem/model/simulation.hpp>
#include <hfdem/specimen/genesis.hpp>
#include <hfdem/specimen/materials.hpp>
#include <hfdem/specimen/vessel.hpp>

#include <cstdint>
#include <vector>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace hfdem::test {

/// One OpenMP thread while a small specimen runs (parallel regions cost more than they save
/// at 1 500 discs on a loaded machine); results do not depend on the thread count.
struct single_thread {
#ifdef _OPENMP
  int saved = omp_get_max_threads();
  single_thread() { omp_set_num_threads(1); }
  ~single_thread() { omp_set_num_threads(saved); }
#endif
};

/// SPEC mortar specimens scaled by `size` (width and height; R_min stays 0.3 mm): size 0.5 is
/// 19.05 mm x 47.6 mm, about 1 470 discs; 0.25 about 370 discs. One per seed and size,
/// generated once and copied by every test that loads one.
struct small_mortar {
  simulation<specimen::genesis_model> sim;
  specimen::rectangle_vessel vessel;
  specimen::genesis_params params;
  specimen::genesis_report report;
  double size = 0;
  small_mortar(std::uint64_t seed, double size_factor) : size(size_factor) {
    const single_thread one;
    const auto& m = specimen::material_by_name("mortar");
    params = {.width = size * m.width, .height = size * m.height, .r_min = m.r_min, .ratio = m.ratio, .seed = seed};
    vessel = specimen::generate(sim, m, params, report);
  }
};

inline const small_mortar& specimen_of(std::uint64_t seed, double size = 0.5) {
  static std::vector<small_mortar*> cache;
  for (auto* s : cache)
    if (s->params.seed == seed && s->size == size) return *s;
  cache.push_back(new small_mortar(seed, size));
  return *cache.back();
}

}  // namespace hfdem::test
