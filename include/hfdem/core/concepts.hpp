// SPDX-License-Identifier: MIT
/// \file Concept atoms shared by every policy role (STYLE C3): a policy has an aggregate
/// `params` that validates itself, and (for contact laws) a trivially copyable `state`.
#pragma once
#include <hfdem/core/scalar.hpp>

#include <concepts>
#include <type_traits>

namespace hfdem {

template <class T>
concept HasParams = requires { typename T::params; } && std::is_aggregate_v<typename T::params> &&
                    requires(const typename T::params& p) { p.validate(); };

template <class T>
concept HasContactState = requires { typename T::state; } &&
                          std::default_initializable<typename T::state> &&
                          std::is_trivially_copyable_v<typename T::state>;

}  // namespace hfdem
