// SPDX-License-Identifier: MIT
/// \file Contracts of the integrator, damping and timestep roles (STYLE C3).
#pragma once
#include <hfdem/core/concepts.hpp>
#include <hfdem/core/particle_store.hpp>

#include <concepts>
#include <cstdint>
#include <span>

namespace hfdem::integrate {

/// Damping: a force correction per degree of freedom, damp(params, F, v, m) -> F + F_d.
template <class T, class S = double>
concept Damping = HasParams<T> && requires(const typename T::params& p, S f, S v, S m) {
  { T::damp(p, f, v, m) } -> std::convertible_to<S>;
};

/// Timestep policy: given per-particle translational and rotational stiffness sums (MODEL.md
/// §1.4) returns the step to use, and may rescale inertial masses (density scaling, §1.5).
template <class T, class D = dim2, class S = double>
concept TimestepPolicy = HasParams<T> &&
    requires(const typename T::params& p, particle_store<D, S>& ps, std::span<const S> k) {
      { T::update(p, ps, k, k) } -> std::convertible_to<S>;
      { T::needs_stiffness } -> std::convertible_to<bool>;
      { p.interval } -> std::convertible_to<std::uint64_t>;
    };

/// Integrator: advance velocities and positions of every free degree of freedom by dt with the
/// given damping, returning the index of the first particle whose state became non-finite
/// (or size() when all are finite).
template <class T, class Damp, class D = dim2, class S = double>
concept Integrator = HasParams<T> && Damping<Damp, S> &&
    requires(const typename T::params& p, const typename Damp::params& dp, particle_store<D, S>& ps, S dt) {
      { T::template advance<Damp>(p, dp, ps, dt) } -> std::convertible_to<std::size_t>;
    };

}  // namespace hfdem::integrate
