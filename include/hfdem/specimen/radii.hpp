// SPDX-License-Identifier: MIT
/// \file Disc radii of a specimen (SPEC.md §2, MODEL.md §6): uniform in [R_min, ratio R_min],
/// drawn with hfdem::uniform from the project generator (never a std:: distribution), either
/// a given number of them or as many as fill a given solid area.
#pragma once
#include <hfdem/core/error.hpp>
#include <hfdem/core/random.hpp>
#include <hfdem/core/scalar.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

namespace hfdem::specimen {

/// Particle-size distribution: radii uniform in [r_min, ratio r_min].
struct radius_params {
  double r_min = 0.3e-3;  ///< smallest radius R_min [m], > 0 (SPEC.md §2: 0.3 mm)
  double ratio = 1.66;    ///< R_max / R_min [-], >= 1 (SPEC.md §2: 1.66)

  double r_max() const { return ratio * r_min; }
  /// Mean radius of the distribution (R_min + R_max) / 2 [m].
  double mean() const { return 0.5 * (r_min + r_max()); }
  /// Expected disc area pi E[R^2] = pi (a^2 + a b + b^2) / 3 [m^2].
  double mean_area() const {
    const double a = r_min, b = r_max();
    return hfdem::pi * (a * a + a * b + b * b) / 3.0;
  }
  void validate() const {
    require_positive("r_min", r_min);
    require_at_least("ratio", ratio, 1.0);
  }
};

/// n radii uniform in [r_min, ratio r_min) (MODEL.md §6).
inline std::vector<double> draw_radii(rng& g, const radius_params& p, std::size_t n) {
  p.validate();
  std::vector<double> r(n);
  for (auto& x : r) x = uniform(g, p.r_min, p.r_max());
  return r;
}

/// \brief Radii whose disc areas sum to `area` [m^2] (2D, per unit thickness): uniform draws
/// until less than two largest discs remain, then two last discs sized so the sum is exact
/// (possible when ratio^2 > 2; otherwise the draws stop at the nearest total and the sum is
/// within one disc area). Every radius lies in [r_min, ratio r_min].
inline std::vector<double> draw_radii_for_area(rng& g, const radius_params& p, double area) {
  p.validate();
  require_positive("area", area);
  const double a2 = p.r_min * p.r_min, b2 = p.r_max() * p.r_max();
  std::vector<double> r;
  r.reserve(static_cast<std::size_t>(area / p.mean_area() * 1.05) + 4);
  double left = area / hfdem::pi;  // remaining sum of R^2
  const bool exact = b2 > 2.0 * a2;
  if (exact) {
    while (left > 2.0 * b2) {
      const double x = uniform(g, p.r_min, p.r_max());
      r.push_back(x);
      left -= x * x;
    }
    if (left > b2) {
      // Split the rest into two discs in [a^2, b^2]: first R^2 uniform in the feasible range.
      const double lo = std::max(a2, left - b2), hi = std::min(b2, left - a2);
      const double x2 = uniform(g, lo, hi);
      r.push_back(std::sqrt(x2));
      r.push_back(std::clamp(std::sqrt(left - x2), p.r_min, p.r_max()));
    } else if (left >= a2) {
      r.push_back(std::sqrt(left));
    }
    // (left < a^2 only when area itself is smaller than one disc: nothing fits.)
  } else {
    while (left > 0) {
      const double x = uniform(g, p.r_min, p.r_max());
      if (x * x > left && x * x - left > left) break;  // adding it would overshoot more than stopping
      r.push_back(x);
      left -= x * x;
    }
  }
  return r;
}

}  // namespace hfdem::specimen
