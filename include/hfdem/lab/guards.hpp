// SPDX-License-Identifier: MIT
/// \file Divergence guards of the dry laboratory-test twins (issue 23 item 3; the coupled run's
/// are analysis/divergence_guard.hpp): checked at every recorded sample of the loading loop of
/// the UCS / biaxial, direct tension and Brazilian tests (uniaxial_test.hpp, rig.hpp
/// run_loading), so a test whose finite numbers have run away stops with a simulation_error
/// (examples: exit status 3) naming the guard, the test, the loading cycle, the quantity, its
/// value and the limit, instead of ending on a "peak" of nonsense. A non-finite particle state
/// is caught at the step that makes it (model/simulation.hpp); these guards catch the rest.
///
/// - `record`: a recorded stress, strain or force that is not finite (a wall or grip force
///   summed from a state that went non-finite between the simulation's checks).
/// - `force ratio`: the network force ratio (specimen::network_force_ratio: mean unbalanced force
///   over mean contact force) at a sample above force_ratio_limit (default 10, as the coupled
///   run's). A quasi-static test keeps it well below 1 (the strain-controlled loading holds
///   until 1e-2); at 10 the specimen is no longer being loaded but shattered.
/// - `bond breakage`: more than bond_break_fraction (default 0.2) of the bonds intact at one
///   sample broken by the next (record_interval cycles). A test's failure is a crack or a shear
///   band, of the order of sqrt(N) of the ~2N bonds of N discs over the whole post-peak record;
///   a fifth of the specimen failing within one recording interval is a specimen blown apart.
/// - `wall stress`: for the servo-held lateral walls of a biaxial test, their mean stress off
///   the servo target sigma_3 by more than wall_stress_factor x sigma_3 (default 3). The
///   lateral walls only follow the specimen's widening at a capped speed
///   (uniaxial_params::lateral_travel), so they lag by a fraction of sigma_3; four times
///   sigma_3 on a servo wall means the servo no longer holds it. The platens are displacement-
///   driven (no target: their stress is what the test measures), so they have no such guard.
///
/// The defaults are met by every normal test with margins (docs/failure.md lists the measured
/// maxima, tests/lab/test_guards.cpp asserts them); `enabled = false` switches all off.
#pragma once
#include <hfdem/core/error.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>

namespace hfdem::lab {

/// Limits of the guards of a laboratory test (file comment); part of stop_params.
struct guard_limits {
  bool enabled = true;               ///< false: no guard checks
  double force_ratio_limit = 10;     ///< network force ratio at a sample [-], > 0
  double bond_break_fraction = 0.2;  ///< bonds broken between two samples / intact at the first [-], (0, 1]
  double wall_stress_factor = 3;     ///< |sigma_lateral - sigma_3| / sigma_3 of servo walls [-], > 0

  void validate() const {
    require_positive("divergence.force_ratio_limit", force_ratio_limit);
    require_finite("divergence.force_ratio_limit", force_ratio_limit);
    if (!(bond_break_fraction > 0 && bond_break_fraction <= 1))
      throw_invalid("divergence.bond_break_fraction", bond_break_fraction, "(0, 1]");
    require_positive("divergence.wall_stress_factor", wall_stress_factor);
    require_finite("divergence.wall_stress_factor", wall_stress_factor);
  }
};

/// The state of a test at one recorded sample, as the guards see it.
struct guard_state {
  const char* test = "";           ///< "UCS", "biaxial", "direct tension", "Brazilian"
  std::uint64_t cycle = 0;         ///< loading cycles
  double axial_stress = 0;         ///< the sample's sigma_1 [Pa]
  double axial_strain = 0;         ///< the sample's epsilon_1 [-]
  double lateral_stress = 0;       ///< mean stress of the servo walls [Pa] (when servo_target > 0)
  double force = 0;                ///< the sample's loading force [N]
  double force_ratio = 0;          ///< network force ratio [-]
  std::size_t intact_before = 0;   ///< bonds intact at the previous sample
  std::size_t broken = 0;          ///< bonds broken since the previous sample
  double servo_target = 0;         ///< sigma_3 of servo-held lateral walls [Pa]; 0: none
};

/// The largest value each guard's quantity took in a test, in the guard's own measure.
struct guard_margins {
  double force_ratio = 0;       ///< max network force ratio at a sample [-] (limit force_ratio_limit)
  double bond_breakage = 0;     ///< max bonds broken between samples / intact before [-] (limit bond_break_fraction)
  std::size_t most_broken = 0;  ///< the most bonds broken between two samples [-]
  double wall_stress = 0;       ///< max |sigma_lateral - sigma_3| / sigma_3 [-] (limit wall_stress_factor)

  void observe(const guard_state& s) {
    force_ratio = std::max(force_ratio, s.force_ratio);
    if (s.intact_before > 0) bond_breakage = std::max(bond_breakage, double(s.broken) / double(s.intact_before));
    most_broken = std::max(most_broken, s.broken);
    if (s.servo_target > 0)
      wall_stress = std::max(wall_stress, std::abs(s.lateral_stress - s.servo_target) / s.servo_target);
  }
};

namespace detail {
[[noreturn]] inline void lab_guard_tripped(const char* guard, const guard_state& s, const std::string& what) {
  char head[200];
  std::snprintf(head, sizeof head, "hfdem: divergence guard '%s' stopped the %s test at loading cycle %llu: ", guard,
                s.test, static_cast<unsigned long long>(s.cycle));
  throw simulation_error(std::string(head) + what);
}
}  // namespace detail

/// Throws simulation_error when a guard of `lim` is exceeded by `s` (file comment).
inline void check_guards(const guard_limits& lim, const guard_state& s) {
  if (!lim.enabled) return;
  char buf[320];
  if (!std::isfinite(s.axial_stress) || !std::isfinite(s.axial_strain) || !std::isfinite(s.force) ||
      !std::isfinite(s.lateral_stress)) {
    std::snprintf(buf, sizeof buf, "the record is not finite (axial stress %g Pa, axial strain %g, force %g N, lateral stress %g Pa)",
                  s.axial_stress, s.axial_strain, s.force, s.lateral_stress);
    detail::lab_guard_tripped("record", s, buf);
  }
  if (!(s.force_ratio <= lim.force_ratio_limit)) {
    std::snprintf(buf, sizeof buf, "network force ratio %.6g exceeds divergence.force_ratio_limit %g", s.force_ratio,
                  lim.force_ratio_limit);
    detail::lab_guard_tripped("force ratio", s, buf);
  }
  if (s.broken > 0 && double(s.broken) > lim.bond_break_fraction * double(s.intact_before)) {
    std::snprintf(buf, sizeof buf,
                  "%.0f of the %.0f bonds intact at the previous sample broke since, more than "
                  "divergence.bond_break_fraction %g (%.0f bonds)",
                  double(s.broken), double(s.intact_before), lim.bond_break_fraction,
                  lim.bond_break_fraction * double(s.intact_before));
    detail::lab_guard_tripped("bond breakage", s, buf);
  }
  if (s.servo_target > 0 && std::abs(s.lateral_stress - s.servo_target) > lim.wall_stress_factor * s.servo_target) {
    std::snprintf(buf, sizeof buf,
                  "lateral wall stress %.6g Pa is off its servo target sigma_3 = %.6g Pa by more than "
                  "divergence.wall_stress_factor %g x sigma_3 = %.6g Pa",
                  s.lateral_stress, s.servo_target, lim.wall_stress_factor, lim.wall_stress_factor * s.servo_target);
    detail::lab_guard_tripped("wall stress", s, buf);
  }
}

/// \brief Follows a test's bonds from sample to sample, checks the guards at each and keeps
/// their maxima (`margins`). start() at the start (or the resume) of the loading loop.
class guard_watch {
 public:
  template <class Sim>
  void start(const Sim& sim) {
    intact_ = sim.bond_count();
    cracks_ = sim.cracks.size();
  }
  /// Checks the state after the sample `rec` (a test_sample) at loading cycle `cycle`;
  /// `servo_target`: sigma_3 of servo-held lateral walls (0: none); `n_f`: the floater
  /// threshold of network_force_ratio (genesis_params::floater_contacts).
  template <class Sim, class Sample, class ForceRatio>
  void at_sample(const Sim& sim, const guard_limits& lim, const char* test, std::uint64_t cycle, const Sample& rec,
                 double servo_target, ForceRatio&& force_ratio) {
    if (!lim.enabled) return;
    const std::size_t cracks = sim.cracks.size();
    guard_state s{.test = test, .cycle = cycle, .axial_stress = rec.axial_stress, .axial_strain = rec.axial_strain,
                  .lateral_stress = rec.lateral_stress, .force = rec.force, .force_ratio = force_ratio(),
                  .intact_before = intact_, .broken = cracks - cracks_, .servo_target = servo_target};
    margins.observe(s);
    check_guards(lim, s);
    intact_ = sim.bond_count();
    cracks_ = cracks;
  }
  guard_margins margins{};

 private:
  std::size_t intact_ = 0, cracks_ = 0;
};

}  // namespace hfdem::lab
