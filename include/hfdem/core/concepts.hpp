// SPDX-License-Identifier: MIT
/// \file Concept atoms shared by every policy role (STYLE C3): a policy has an aggregate
/// `params` that validates itself, (for contact laws) a plain-data `state`, and a name.
#pragma once
#include <hfdem/core/scalar.hpp>

#include <concepts>
#include <string_view>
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

/// A policy that names itself: `static constexpr std::string_view name()`. A checkpoint records
/// the names of a model's policies (model/policies.hpp model_tag), so that a file written by
/// another composition is refused by name rather than misread.
template <class T>
concept NamedPolicy = requires {
  { T::name() } -> std::convertible_to<std::string_view>;
};

}  // namespace hfdem
