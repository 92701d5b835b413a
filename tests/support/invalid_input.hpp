// SPDX-License-Identifier: MIT
// Shared checks for bad input: the call throws hfdem::invalid_parameter whose message names
// the parameter and shows its value ("parameter 'name' = value is outside the allowed range").
#pragma once
#include <doctest/doctest.h>
#include <hfdem/core/error.hpp>

#include <limits>
#include <string>

namespace hfdem::test {

inline constexpr double nan_v = std::numeric_limits<double>::quiet_NaN();

/// f() throws invalid_parameter naming `name` with `value`.
template <class F>
void throws_named(F&& f, const std::string& name, const std::string& value) {
  CAPTURE(name);
  CAPTURE(value);
  bool thrown = false;
  try {
    f();
  } catch (const invalid_parameter& e) {
    thrown = true;
    const std::string w = e.what();
    CHECK(w.find("'" + name + "'") != std::string::npos);
    CHECK(w.find(value) != std::string::npos);
  }
  CHECK(thrown);
}

/// The message of the invalid_parameter f() throws, or "(no invalid_parameter thrown)".
template <class F>
std::string message_of(F&& f) {
  try {
    f();
  } catch (const invalid_parameter& e) {
    return e.what();
  }
  return "(no invalid_parameter thrown)";
}

/// p.validate() throws invalid_parameter naming `name` with `value`.
template <class P>
void rejects(const P& p, const std::string& name, const std::string& value) {
  throws_named([&] { p.validate(); }, name, value);
}

/// A copy of `ok` changed by `change` fails validate() naming `name` with `value`.
template <class P, class F>
void rejects(const P& ok, F&& change, const std::string& name, const std::string& value) {
  P p = ok;
  change(p);
  rejects(p, name, value);
}

}  // namespace hfdem::test
