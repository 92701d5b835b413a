// SPDX-License-Identifier: MIT
/// \file PFC-style central-difference integrator (MODEL.md §1.1 step 5): velocities half a
/// step out of phase with positions, v^{n+1/2} = v^{n-1/2} + (F + F_d)/m dt, x^{n+1} = x^n +
/// v^{n+1/2} dt, the same for rotation. Satisfies integrate::Integrator. Fixed degrees of
/// freedom keep their prescribed velocity.
#pragma once
#include <hfdem/core/particle_store.hpp>
#include <hfdem/integrate/concepts.hpp>

#include <cmath>
#include <cstddef>
#include <string_view>

namespace hfdem::integrate {

struct leapfrog {
  static constexpr std::string_view name() noexcept { return "leapfrog"; }  ///< recorded in checkpoints (model_tag)
  struct params {
    bool rotation = true;  ///< integrate rotational degrees of freedom
    void validate() const {}
  };
  static constexpr bool rotational = true;

  template <class Damp, Dimension D, Scalar S>
  static std::size_t advance(const params& p, const typename Damp::params& dp, particle_store<D, S>& ps, S dt) {
    const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(ps.size());
    std::ptrdiff_t bad = n;
#pragma omp parallel for schedule(static) reduction(min : bad) if (n > 4096)
    for (std::ptrdiff_t i = 0; i < n; ++i) {
      const std::uint8_t fix = ps.fixity[i];
      const S m = ps.inertial_mass[i];
      // Scalars in registers, each stored once: the velocity written component by component
      // and read back as a vector (position update, finiteness test) stalled on store
      // forwarding. The same floating-point operations in the same order as the plain form
      // (v += F_damped / m dt; x += v dt), so results are unchanged.
      S v[D::value], x[D::value];
      bool finite = true;
      for (int a = 0; a < D::value; ++a) {
        v[a] = ps.velocity[i][a];
        if (!(fix & (1u << a))) {
          const S f = Damp::damp(dp, ps.force[i][a] + ps.applied_force[i][a], v[a], m);
          v[a] += f / m * dt;
        }
        x[a] = ps.position[i][a] + v[a] * dt;
        ps.velocity[i][a] = v[a];
        ps.position[i][a] = x[a];
        finite = finite & std::isfinite(x[a]) & std::isfinite(v[a]);
      }
      if (p.rotation && !(fix & fix_rotation)) {
        const S inertia = ps.inertial_moment[i];
        if constexpr (std::is_same_v<D, dim2>) {
          const S mo = Damp::damp(dp, ps.moment[i] + ps.applied_moment[i], ps.spin[i], inertia);
          ps.spin[i] += mo / inertia * dt;
        } else {
          for (int a = 0; a < 3; ++a) {
            const S mo = Damp::damp(dp, ps.moment[i][a] + ps.applied_moment[i][a], ps.spin[i][a], inertia);
            ps.spin[i][a] += mo / inertia * dt;
          }
        }
      }
      ps.rotation[i] += ps.spin[i] * dt;
      // non-short-circuit finiteness test (no data-dependent branches in the loop)
      if constexpr (std::is_same_v<D, dim2>) finite = finite & std::isfinite(ps.spin[i]);
      else finite = finite & ps.spin[i].allFinite();
      if (!finite && i < bad) bad = i;
    }
    return static_cast<std::size_t>(bad);
  }
};

}  // namespace hfdem::integrate
