// SPDX-License-Identifier: MIT
/// \file Concept atoms shared by every policy role (STYLE C3): a policy has an aggregate
/// `params` that validates itself, and (for contact laws) a plain-data `state`.
#pragma once
#include <hfdem/core/scalar.hpp>

#include <concepts>
#include <type_traits>

namespace hfdem {

template <class T>
concept HasParams = requires { typename T::params; } && std::is_aggregate_v<typename T::params> &&
                    requires(const typename T::params& p) { p.validate(); };

/// Per-contact history: default-constructible, copyable, standard layout. Checkpoints copy its
/// bytes, so it must own no heap memory (not checkable for Eigen members, which are not
/// formally trivially copyable; keep states to scalars, flags and fixed-size Eigen vectors).
template <class T>
concept HasContactState = requires { typename T::state; } &&
                          std::default_initializable<typename T::state> &&
                          std::copyable<typename T::state> &&
                          std::is_standard_layout_v<typename T::state>;

}  // namespace hfdem
