// SPDX-License-Identifier: MIT
/// \file The injectable wall clock of the output layer: a `std::function<double()>` giving
/// seconds from an arbitrary origin. The CSV writer (time-based flushing) and the progress
/// reporter (rate, ETA) take one so tests can drive them with a fake clock; the default is
/// `std::chrono::steady_clock`. Called once per output event, never in a per-particle loop.
#pragma once
#include <chrono>
#include <functional>

namespace hfdem::io {

/// Seconds [s] from an arbitrary, fixed origin; must never decrease.
using wall_clock = std::function<double()>;

/// Monotonic wall time [s] from std::chrono::steady_clock.
inline double steady_seconds() {
  using namespace std::chrono;
  return duration<double>(steady_clock::now().time_since_epoch()).count();
}

/// The default clock (steady_seconds).
inline wall_clock default_clock() { return &steady_seconds; }

}  // namespace hfdem::io
