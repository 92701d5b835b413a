// SPDX-License-Identifier: MIT
/// \file Input checks shared by the analysis headers (ranges that core/error.hpp has no
/// one-call helper for).
#pragma once
#include <cstddef>
#include <span>
#include <string>
#include <string_view>

#include <hfdem/core/error.hpp>

namespace hfdem::analysis::detail {

/// Porosity in (0, 1].
inline void require_porosity(double porosity) {
  if (!(porosity > 0.0 && porosity <= 1.0)) throw_invalid("porosity", porosity, "(0, 1]");
}

/// A series with at least `min_size` values, all finite.
inline void require_series(std::string_view name, std::span<const double> v, std::size_t min_size) {
  if (v.size() < min_size)
    throw_invalid(std::string(name) + ".size()", static_cast<double>(v.size()),
                  "[" + std::to_string(min_size) + ", inf)");
  for (double x : v) require_finite(name, x);
}

/// Two series of equal length.
inline void require_same_size(std::string_view name, std::span<const double> v, std::size_t n) {
  if (v.size() != n)
    throw_invalid(std::string(name) + ".size()", static_cast<double>(v.size()),
                  "[" + std::to_string(n) + ", " + std::to_string(n) + "] (same length as the other series)");
}

}  // namespace hfdem::analysis::detail
