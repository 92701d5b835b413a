// SPDX-License-Identifier: MIT
/// \file Named exceptions for bad input and failed runs, and the parameter checks every
/// params struct uses at construction: the message names the parameter, its value and the
/// allowed range.
#pragma once
#include <charconv>
#include <cmath>
#include <system_error>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>

namespace hfdem {

/// A parameter outside its allowed range (or NaN).
struct invalid_parameter : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

/// A run that cannot continue (NaN state, lost particle, solver failure).
struct simulation_error : std::runtime_error {
  using std::runtime_error::runtime_error;
};

namespace detail {
/// Shortest text that reads back as v ("1e-06", not "9.9999999999999995e-07"); "nan", "inf".
inline std::string format_value(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  if (r.ec == std::errc()) return std::string(buf, r.ptr);
  std::ostringstream os;
  os.precision(17);
  os << v;
  return os.str();
}
}  // namespace detail

/// Throws invalid_parameter "parameter 'name' = value is outside the allowed range RANGE".
[[noreturn]] inline void throw_invalid(std::string_view name, double value, std::string_view range) {
  std::ostringstream os;
  os << "hfdem: parameter '" << name << "' = " << detail::format_value(value) << " is outside the allowed range "
     << range;
  throw invalid_parameter(os.str());
}

namespace detail {
[[noreturn]] inline void throw_interval(std::string_view name, double v, char open, double lo, double hi,
                                        char close) {
  std::ostringstream os;
  os << open << format_value(lo) << ", " << format_value(hi) << close;
  throw_invalid(name, v, os.str());
}
}  // namespace detail

inline void require_finite(std::string_view name, double v) {
  if (!std::isfinite(v)) throw_invalid(name, v, "(finite values only)");
}
/// v > 0 and finite.
inline void require_positive(std::string_view name, double v) {
  if (!(v > 0) || !std::isfinite(v)) throw_invalid(name, v, "(0, inf)");
}
/// v >= 0 and finite.
inline void require_non_negative(std::string_view name, double v) {
  if (!(v >= 0) || !std::isfinite(v)) throw_invalid(name, v, "[0, inf)");
}
/// lo <= v <= hi.
inline void require_closed(std::string_view name, double v, double lo, double hi) {
  if (!(v >= lo && v <= hi)) detail::throw_interval(name, v, '[', lo, hi, ']');
}
/// lo < v < hi.
inline void require_open(std::string_view name, double v, double lo, double hi) {
  if (!(v > lo && v < hi)) detail::throw_interval(name, v, '(', lo, hi, ')');
}
/// v >= lo and finite.
inline void require_at_least(std::string_view name, double v, double lo) {
  if (!(v >= lo) || !std::isfinite(v)) detail::throw_interval(name, v, '[', lo, INFINITY, ')');
}

}  // namespace hfdem
