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

/// Throws for a series of the wrong length: `name`.size() = got, allowed [lo, hi] (bounded) or
/// [lo, inf). Out of line: the message is built only on this cold path (and g++ 12 reports false
/// string-overflow warnings when the formatting is inlined into callers with known sizes).
[[noreturn, gnu::noinline, gnu::cold]] inline void throw_bad_size(std::string_view name, std::size_t got, std::size_t lo,
                                                                 std::size_t hi, bool bounded, std::string_view note) {
  std::string range = "[";
  range += std::to_string(lo);
  range += ", ";
  range += bounded ? std::to_string(hi) + "]" : std::string("inf)");
  range += note;
  std::string n(name);
  n += ".size()";
  throw_invalid(n, static_cast<double>(got), range);
}

/// A series with at least `min_size` values, all finite.
inline void require_series(std::string_view name, std::span<const double> v, std::size_t min_size) {
  if (v.size() < min_size) throw_bad_size(name, v.size(), min_size, 0, false, "");
  for (double x : v) require_finite(name, x);
}

/// Two series of equal length.
inline void require_same_size(std::string_view name, std::span<const double> v, std::size_t n) {
  if (v.size() != n) throw_bad_size(name, v.size(), n, n, true, " (same length as the other series)");
}

}  // namespace hfdem::analysis::detail
