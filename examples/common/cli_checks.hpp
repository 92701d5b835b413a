// SPDX-License-Identifier: MIT
/// \file Strict whole-number flags for CLI11 (docs/failure.md "Validation"): `whole(lo, hi)`
/// accepts decimal digits only, so "-1" is refused instead of wrapping to 2^64 - 1 in an
/// unsigned variable, a value past the variable's range is refused instead of overflowing, and
/// "010" reads as ten (CLI11 itself would read a leading 0 as octal: eight). The refusal is
/// CLI11's ValidationError, whose message starts with the flag; example_exit::parse turns it
/// into exit status 2. `with_flag(flag, f)` runs a library call on a flag's value and names
/// the flag in the invalid_parameter it may throw (the library names its own field).
#pragma once
#include <CLI/CLI.hpp>

#include <hfdem/core/error.hpp>

#include <charconv>
#include <cstdint>
#include <limits>
#include <string>
#include <string_view>
#include <system_error>

namespace example_cli {

/// CLI11 transform for an integer flag in [lo, hi] (decimal; leading zeros allowed and ignored).
inline CLI::Validator whole(std::uint64_t lo = 0, std::uint64_t hi = std::numeric_limits<std::uint64_t>::max()) {
  const std::string range = "[" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  return CLI::Validator(
      [lo, hi, range](std::string& s) -> std::string {
        if (s.empty() || s.find_first_not_of("0123456789") != std::string::npos)
          return "'" + s + "' is not a whole number (decimal digits only); allowed range " + range;
        std::uint64_t v = 0;
        const auto r = std::from_chars(s.data(), s.data() + s.size(), v, 10);
        if (r.ec == std::errc::result_out_of_range || v < lo || v > hi)
          return "'" + s + "' is outside the allowed range " + range;
        s = std::to_string(v);  // without leading zeros: CLI11 reads "010" as octal
        return {};
      },
      "INT in " + range, "whole");
}

/// `message` with its first "parameter 'field'" written as "parameter 'flag' (field)".
inline std::string name_flag(std::string message, std::string_view flag) {
  const std::string key = "parameter '";
  const auto a = message.find(key);
  if (a == std::string::npos) return message;
  const auto b = message.find('\'', a + key.size());
  if (b == std::string::npos) return message;
  const std::string field = message.substr(a + key.size(), b - a - key.size());
  if (field == flag) return message;
  return message.replace(a, b + 1 - a, key + std::string(flag) + "' (" + field + ")");
}

/// f(), with an invalid_parameter it throws renamed to `flag` (name_flag).
template <class F>
decltype(auto) with_flag(std::string_view flag, F&& f) {
  try {
    return f();
  } catch (const hfdem::invalid_parameter& e) {
    throw hfdem::invalid_parameter(name_flag(e.what(), flag));
  }
}

}  // namespace example_cli
