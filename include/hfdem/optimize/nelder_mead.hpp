// SPDX-License-Identifier: MIT
/// \file Derivative-free minimisation by the Nelder–Mead simplex method (Nelder & Mead 1965,
/// Comput. J. 7:308; the standard coefficients and the ordering / tie rules of Lagarias et al.
/// 1998, SIAM J. Optim. 9:112) inside a box: every trial point is projected onto
/// [lower, upper]. Used by the automatic calibration (hfdem_scenarios/calibration_fit.hpp) over
/// log-scaled micro-parameters, where one objective value is a set of simulations, so the
/// evaluation cap, a target value and a caller's stop predicate end the search as well as the
/// usual simplex-size and value-spread tolerances.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <functional>
#include <limits>
#include <numeric>
#include <string>
#include <vector>

#include <hfdem/core/error.hpp>

namespace hfdem::optimize {

/// Settings of nelder_mead().
struct nelder_mead_params {
  /// Initial simplex: x0 and x0 + steps[i] e_i (one step per coordinate, != 0 each; an empty
  /// vector means `initial_step` for every coordinate) [units of x].
  std::vector<double> steps{};
  double initial_step = 0.1;            ///< default step [units of x], != 0
  std::size_t max_evaluations = 500;    ///< objective calls [-], >= 1 (the start included)
  double x_tolerance = 1e-8;            ///< stop when every vertex is within this of the best, per coordinate [units of x], >= 0
  double f_tolerance = 1e-10;           ///< ... and the values span less than this [units of f], >= 0
  double f_target = -std::numeric_limits<double>::infinity();  ///< stop as soon as a value <= this
  /// f(x0) when the caller knows it (NaN: evaluate it); saves one objective call.
  double initial_value = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> lower{};          ///< box lower bounds (empty: none); size of x0 otherwise
  std::vector<double> upper{};          ///< box upper bounds (empty: none)
  double reflection = 1.0;              ///< rho > 0
  double expansion = 2.0;               ///< chi > max(1, rho)
  double contraction = 0.5;             ///< gamma in (0, 1)
  double shrink = 0.5;                  ///< sigma in (0, 1)

  void validate(std::size_t n) const {
    if (n < 1) throw_invalid("x0 (size)", 0, "[1, inf)");
    if (!steps.empty() && steps.size() != n) throw_invalid("steps (size)", double(steps.size()), "[size of x0]");
    for (double s : steps)
      if (!(s != 0) || !std::isfinite(s)) throw_invalid("steps", s, "(finite, != 0)");
    if (steps.empty() && (!(initial_step != 0) || !std::isfinite(initial_step)))
      throw_invalid("initial_step", initial_step, "(finite, != 0)");
    if (max_evaluations < 1) throw_invalid("max_evaluations", 0, "[1, inf)");
    require_non_negative("x_tolerance", x_tolerance);
    require_non_negative("f_tolerance", f_tolerance);
    if (!lower.empty() && lower.size() != n) throw_invalid("lower (size)", double(lower.size()), "[size of x0]");
    if (!upper.empty() && upper.size() != n) throw_invalid("upper (size)", double(upper.size()), "[size of x0]");
    if (!lower.empty() && !upper.empty())
      for (std::size_t i = 0; i < n; ++i)
        if (!(lower[i] < upper[i])) throw_invalid("upper", upper[i], "(lower, inf) per coordinate");
    require_positive("reflection", reflection);
    if (!(expansion > std::max(1.0, reflection))) throw_invalid("expansion", expansion, "(max(1, reflection), inf)");
    require_open("contraction", contraction, 0.0, 1.0);
    require_open("shrink", shrink, 0.0, 1.0);
  }
};

/// Why nelder_mead() stopped.
enum class nelder_mead_stop { tolerance, target, evaluations, caller };

/// Result of nelder_mead().
struct nelder_mead_result {
  std::vector<double> x;          ///< best point found
  double f = std::numeric_limits<double>::infinity();  ///< its value
  std::size_t evaluations = 0;    ///< objective calls made
  std::size_t iterations = 0;     ///< simplex transformations
  nelder_mead_stop reason = nelder_mead_stop::evaluations;
};

/// \brief Minimises f over the box from x0 by the Nelder–Mead simplex method.
/// \param f objective, `double f(const std::vector<double>&)`; a non-finite value counts as +inf.
/// \param stop optional predicate checked after every evaluation; true ends the search.
template <class F>
nelder_mead_result nelder_mead(F&& f, std::vector<double> x0, const nelder_mead_params& p = {},
                               const std::function<bool()>& stop = {}) {
  const std::size_t n = x0.size();
  p.validate(n);
  for (double v : x0) require_finite("x0", v);
  auto project = [&](std::vector<double>& x) {
    for (std::size_t i = 0; i < n; ++i) {
      if (!p.lower.empty()) x[i] = std::max(x[i], p.lower[i]);
      if (!p.upper.empty()) x[i] = std::min(x[i], p.upper[i]);
    }
  };
  nelder_mead_result out;
  bool halt = false;
  auto eval = [&](const std::vector<double>& x) {
    double v = f(x);
    if (!std::isfinite(v)) v = std::numeric_limits<double>::infinity();
    ++out.evaluations;
    if (v < out.f) {
      out.f = v;
      out.x = x;
    }
    if (v <= p.f_target) {
      out.reason = nelder_mead_stop::target;
      halt = true;
    } else if (stop && stop()) {
      out.reason = nelder_mead_stop::caller;
      halt = true;
    } else if (out.evaluations >= p.max_evaluations) {
      out.reason = nelder_mead_stop::evaluations;
      halt = true;
    }
    return v;
  };
  project(x0);
  std::vector<std::vector<double>> v(n + 1, x0);
  std::vector<double> fv(n + 1, std::numeric_limits<double>::infinity());
  if (std::isnan(p.initial_value)) {
    fv[0] = eval(v[0]);
  } else {
    fv[0] = std::isfinite(p.initial_value) ? p.initial_value : std::numeric_limits<double>::infinity();
    out.f = fv[0];
    out.x = v[0];
  }
  for (std::size_t i = 0; i < n && !halt; ++i) {
    const double s = p.steps.empty() ? p.initial_step : p.steps[i];
    v[i + 1][i] += s;
    project(v[i + 1]);
    if (v[i + 1][i] == x0[i]) v[i + 1][i] -= s;  // step ran into the bound: go the other way
    project(v[i + 1]);
    fv[i + 1] = eval(v[i + 1]);
  }
  std::vector<std::size_t> order(n + 1);
  auto point = [&](const std::vector<double>& c, const std::vector<double>& w, double t) {
    std::vector<double> x(n);
    for (std::size_t i = 0; i < n; ++i) x[i] = c[i] + t * (w[i] - c[i]);
    project(x);
    return x;
  };
  while (!halt) {
    std::iota(order.begin(), order.end(), std::size_t{0});
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return fv[a] < fv[b]; });
    const std::size_t best = order.front(), worst = order.back(), second = order[n - 1];
    // Convergence: simplex size and value spread both small.
    double size = 0;
    for (std::size_t k = 0; k <= n; ++k)
      for (std::size_t i = 0; i < n; ++i) size = std::max(size, std::abs(v[k][i] - v[best][i]));
    if (size <= p.x_tolerance && fv[worst] - fv[best] <= p.f_tolerance) {
      out.reason = nelder_mead_stop::tolerance;
      break;
    }
    ++out.iterations;
    std::vector<double> c(n, 0.0);  // centroid of all but the worst
    for (std::size_t k = 0; k <= n; ++k)
      if (k != worst)
        for (std::size_t i = 0; i < n; ++i) c[i] += v[k][i] / double(n);
    // Nelder & Mead 1965 / Lagarias et al. 1998: reflect x_r = c + rho (c - x_w) ...
    const auto xr = point(c, v[worst], -p.reflection);
    const double fr = eval(xr);
    if (halt) break;
    if (fr < fv[best]) {
      const auto xe = point(c, v[worst], -p.reflection * p.expansion);  // ... expand
      const double fe = eval(xe);
      if (fe < fr) { v[worst] = xe; fv[worst] = fe; }
      else { v[worst] = xr; fv[worst] = fr; }
      continue;
    }
    if (fr < fv[second]) {
      v[worst] = xr;
      fv[worst] = fr;
      continue;
    }
    if (halt) break;
    const bool outside = fr < fv[worst];  // ... contract outside or inside
    const auto xc = outside ? point(c, v[worst], -p.reflection * p.contraction) : point(c, v[worst], p.contraction);
    const double fc = eval(xc);
    if (outside ? fc <= fr : fc < fv[worst]) {
      v[worst] = xc;
      fv[worst] = fc;
      continue;
    }
    if (halt) break;
    for (std::size_t k = 0; k <= n && !halt; ++k) {  // ... or shrink towards the best
      if (k == best) continue;
      v[k] = point(v[best], v[k], p.shrink);
      fv[k] = eval(v[k]);
    }
  }
  if (out.x.empty()) out.x = x0;
  return out;
}

}  // namespace hfdem::optimize
