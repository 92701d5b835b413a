// SPDX-License-Identifier: MIT
/// \file Events on a recorded wellbore-pressure curve P_w(t) (MODEL.md §9, SPEC §4): the
/// smoothed pressurisation rate, the breakdown pressure (maximum), the initiation pressure in
/// the "leaves its linear trend" reading, and the stabilised pressure after breakdown.
/// Works on any (t, P) series; no per-sample tuning. SI units [s, Pa].
///
/// Algorithm (all constants are fields of pressure_event_params):
/// 1. Breakdown: the first sample where P is maximal (MODEL.md §9: there dP/dt = 0).
/// 2. Ramp start t_s: `ramp_start_time`, or the first sample when unset (NaN). The pressure
///    rise is dP = P_b - P(t_s).
/// 3. Initial linear slope s_0: least-squares slope of P on t from t_s to the first sample where
///    P reaches P(t_s) + f dP, starting at f = `initial_window_fraction` and growing f by
///    `window_growth_step` while the slope of the grown window stays within
///    `linearity_tolerance` (relative) of the slope of the first window. s_0 is the slope of the
///    last accepted window.
/// 4. Smoothed rate r(t_i): least-squares slope of P over the samples with |t - t_i| <= w/2
///    (truncated at the record ends, at least 3 samples), w = `rate_window`, or
///    `rate_window_fraction` (t_b - t_s) when `rate_window` is 0. The LS slope of a centred
///    window is exact for a quadratic, so a uniformly decelerating ramp is not biased.
/// 5. Initiation: the last time before breakdown at which r crosses `rate_fraction` s_0
///    downwards, i.e. the first time after t_s from which r stays below that level up to the
///    breakdown sample; linear interpolation between the two samples around the crossing.
///    If r is still above the level at the breakdown sample, initiation = breakdown (flag
///    `initiation_before_breakdown` false). Always t_s <= initiation time <= breakdown time.
/// 6. Stabilised pressure: median of P over the last `plateau_fraction` of the record duration,
///    accepted when that window starts after breakdown and the LS drift over it,
///    |slope| x window duration, is at most `plateau_drift_tolerance` dP; otherwise NaN.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <span>
#include <vector>

#include <hfdem/analysis/detail/checks.hpp>
#include <hfdem/core/error.hpp>

namespace hfdem::analysis {

/// Settings of find_pressure_events (see the file comment for the algorithm).
struct pressure_event_params {
  double ramp_start_time = std::numeric_limits<double>::quiet_NaN();  ///< t_s [s]; NaN = first sample
  double initial_window_fraction = 0.3;  ///< first slope window, fraction of the rise, (0, 1)
  double window_growth_step = 0.05;      ///< growth per trial, fraction of the rise, (0, 1)
  double linearity_tolerance = 0.003;    ///< relative slope change that stops the growth, (0, 1)
  double rate_window = 0.0;              ///< smoothing window width [s], >= 0 (0 = from fraction)
  double rate_window_fraction = 0.05;    ///< window width / (t_b - t_s) when rate_window = 0, (0, 1)
  double rate_fraction = 0.95;           ///< initiation when r < rate_fraction s_0, (0, 1)
  double plateau_fraction = 0.2;         ///< tail of the record for the stabilised pressure, (0, 1)
  double plateau_drift_tolerance = 0.05; ///< allowed drift over the tail / rise, (0, 1)
  void validate() const {
    if (!std::isnan(ramp_start_time)) require_finite("ramp_start_time", ramp_start_time);
    require_open("initial_window_fraction", initial_window_fraction, 0.0, 1.0);
    require_open("window_growth_step", window_growth_step, 0.0, 1.0);
    require_open("linearity_tolerance", linearity_tolerance, 0.0, 1.0);
    require_non_negative("rate_window", rate_window);
    require_open("rate_window_fraction", rate_window_fraction, 0.0, 1.0);
    require_open("rate_fraction", rate_fraction, 0.0, 1.0);
    require_open("plateau_fraction", plateau_fraction, 0.0, 1.0);
    require_open("plateau_drift_tolerance", plateau_drift_tolerance, 0.0, 1.0);
  }
};

/// Events found on a pressure record.
struct pressure_events {
  double ramp_start_time = 0.0;       ///< t_s [s]
  double initial_slope = 0.0;         ///< s_0 [Pa/s]
  double initial_window_end = 0.0;    ///< end of the accepted linear window [s]
  double rate_window = 0.0;           ///< smoothing width actually used [s]
  double initiation_time = 0.0;       ///< [s]
  double initiation_pressure = 0.0;   ///< P at initiation_time (interpolated) [Pa]
  bool initiation_before_breakdown = false;  ///< false: the rate never left the trend before the peak
  double breakdown_time = 0.0;        ///< [s]
  double breakdown_pressure = 0.0;    ///< [Pa]
  std::size_t breakdown_index = 0;
  double stabilised_pressure = std::numeric_limits<double>::quiet_NaN();  ///< [Pa], NaN if none
  bool stabilised = false;
};

namespace detail {
inline void require_time_series(std::span<const double> t, std::span<const double> P) {
  require_series("t", t, 3);
  require_same_size("P", P, t.size());
  require_series("P", P, 3);
  for (std::size_t i = 1; i < t.size(); ++i)
    if (!(t[i] > t[i - 1])) throw_invalid("t (strictly increasing)", t[i], "(t[i-1], inf)");
}

/// Prefix sums for O(1) least-squares slopes over index ranges (long double, time shifted).
struct slope_prefix {
  std::vector<long double> su, sp, suu, sup;
  double t0 = 0.0;
  slope_prefix(std::span<const double> t, std::span<const double> P)
      : su(t.size() + 1, 0), sp(t.size() + 1, 0), suu(t.size() + 1, 0), sup(t.size() + 1, 0),
        t0(t.front()) {
    for (std::size_t i = 0; i < t.size(); ++i) {
      const long double u = static_cast<long double>(t[i]) - t0, p = P[i];
      su[i + 1] = su[i] + u;
      sp[i + 1] = sp[i] + p;
      suu[i + 1] = suu[i] + u * u;
      sup[i + 1] = sup[i] + u * p;
    }
  }
  /// LS slope over samples [a, b] inclusive (b >= a + 1).
  double slope(std::size_t a, std::size_t b) const {
    const long double n = static_cast<long double>(b - a + 1);
    const long double Su = su[b + 1] - su[a], Sp = sp[b + 1] - sp[a];
    const long double Suu = suu[b + 1] - suu[a], Sup = sup[b + 1] - sup[a];
    const long double sxx = Suu - Su * Su / n, sxy = Sup - Su * Sp / n;
    return static_cast<double>(sxy / sxx);
  }
};

inline std::vector<double> smoothed_rate(std::span<const double> t, const slope_prefix& pre,
                                         double width) {
  const std::size_t n = t.size();
  std::vector<double> r(n);
  std::size_t lo = 0, hi = 0;  // window [lo, hi] for sample i
  for (std::size_t i = 0; i < n; ++i) {
    while (t[i] - t[lo] > 0.5 * width) ++lo;
    if (hi < i) hi = i;
    while (hi + 1 < n && t[hi + 1] - t[i] <= 0.5 * width) ++hi;
    std::size_t a = lo, b = hi;
    while (b - a + 1 < 3) {  // at least three samples
      if (a > 0) --a;
      if (b - a + 1 < 3 && b + 1 < n) ++b;
    }
    r[i] = pre.slope(a, b);
  }
  return r;
}
}  // namespace detail

/// \brief Smoothed pressurisation rate dP/dt [Pa/s] at every sample: centred moving
/// least-squares slope over a window of `width` seconds (step 4 of the file comment).
inline std::vector<double> pressurisation_rate(std::span<const double> t, std::span<const double> P,
                                               double width) {
  detail::require_time_series(t, P);
  require_non_negative("width", width);
  return detail::smoothed_rate(t, detail::slope_prefix(t, P), width);
}

/// \brief P at an arbitrary time by linear interpolation between samples [Pa], e.g. the
/// wellbore pressure at the first bond break on the wellbore wall (the crack-based initiation
/// reading of MODEL.md §9). \param time in [t.front(), t.back()] [s].
inline double pressure_at_time(std::span<const double> t, std::span<const double> P, double time) {
  detail::require_time_series(t, P);
  require_closed("time", time, t.front(), t.back());
  const std::size_t j = static_cast<std::size_t>(std::upper_bound(t.begin(), t.end(), time) - t.begin());
  if (j >= t.size()) return P.back();
  const double w = (time - t[j - 1]) / (t[j] - t[j - 1]);
  return P[j - 1] + w * (P[j] - P[j - 1]);
}

/// \brief Breakdown, initiation and stabilised pressure of a wellbore-pressure record
/// (MODEL.md §9, SPEC §4); the algorithm is in the file comment.
/// \param t sample times [s], strictly increasing; \param P wellbore pressure [Pa].
inline pressure_events find_pressure_events(std::span<const double> t, std::span<const double> P,
                                            const pressure_event_params& params = {}) {
  params.validate();
  detail::require_time_series(t, P);
  const std::size_t n = t.size();
  pressure_events ev;

  // 1. breakdown = maximum (MODEL.md §9)
  const std::size_t b = static_cast<std::size_t>(std::max_element(P.begin(), P.end()) - P.begin());
  ev.breakdown_index = b;
  ev.breakdown_time = t[b];
  ev.breakdown_pressure = P[b];

  // 2. ramp start
  std::size_t s = 0;
  if (!std::isnan(params.ramp_start_time)) {
    if (!(params.ramp_start_time >= t.front() && params.ramp_start_time < t[b]))
      throw_invalid("ramp_start_time", params.ramp_start_time, "[t.front(), breakdown time)");
    s = static_cast<std::size_t>(std::lower_bound(t.begin(), t.end(), params.ramp_start_time) -
                                 t.begin());
  }
  ev.ramp_start_time = t[s];
  const double rise = P[b] - P[s];
  if (!(rise > 0.0) || b < s + 2)
    throw_invalid("P (rise from ramp start to the maximum, 3 samples or more)", rise, "(0, inf)");

  // 3. initial linear slope from a growing early window
  const detail::slope_prefix pre(t, P);
  auto window_end = [&](double f) {
    const double level = P[s] + f * rise;
    std::size_t e = s;
    while (e < b && P[e] < level) ++e;
    return std::max(e, s + 2);
  };
  std::size_t e = window_end(params.initial_window_fraction);
  const double s_ref = pre.slope(s, e);
  double s0 = s_ref;
  for (double f = params.initial_window_fraction + params.window_growth_step; f <= 1.0 + 1e-12;
       f += params.window_growth_step) {
    const std::size_t e2 = window_end(std::min(f, 1.0));
    if (e2 == e) continue;
    const double s2 = pre.slope(s, e2);
    if (std::abs(s2 - s_ref) > params.linearity_tolerance * std::abs(s_ref)) break;
    e = e2;
    s0 = s2;
  }
  if (!(s0 > 0.0)) throw_invalid("P (initial pressurisation slope)", s0, "(0, inf)");
  ev.initial_slope = s0;
  ev.initial_window_end = t[e];

  // 4. smoothed rate
  const double width = params.rate_window > 0 ? params.rate_window
                                              : params.rate_window_fraction * (t[b] - t[s]);
  ev.rate_window = width;
  const std::vector<double> r = detail::smoothed_rate(t, pre, width);

  // 5. initiation: last downward crossing of rate_fraction s0 before breakdown (MODEL.md §9)
  const double level = params.rate_fraction * s0;
  std::size_t k = b + 1;  // last index in [s, b] with r >= level
  for (std::size_t i = b + 1; i-- > s;) {
    if (r[i] >= level) { k = i; break; }
  }
  if (k == b) {
    ev.initiation_time = t[b];
    ev.initiation_pressure = P[b];
    ev.initiation_before_breakdown = false;
  } else if (k == b + 1) {  // below the level from the ramp start on
    ev.initiation_time = t[s];
    ev.initiation_pressure = P[s];
    ev.initiation_before_breakdown = true;
  } else {
    const double w = (r[k] - level) / (r[k] - r[k + 1]);  // in [0, 1)
    ev.initiation_time = t[k] + w * (t[k + 1] - t[k]);
    ev.initiation_pressure = P[k] + w * (P[k + 1] - P[k]);
    ev.initiation_before_breakdown = true;
  }

  // 6. stabilised pressure: median over the tail once the rate is near zero
  const double t_tail = t.back() - params.plateau_fraction * (t.back() - t.front());
  const std::size_t a = static_cast<std::size_t>(std::lower_bound(t.begin(), t.end(), t_tail) - t.begin());
  if (a > b && n - a >= 3) {
    const double drift = std::abs(pre.slope(a, n - 1)) * (t.back() - t[a]);
    if (drift <= params.plateau_drift_tolerance * rise) {
      std::vector<double> tail(P.begin() + static_cast<std::ptrdiff_t>(a), P.end());
      const std::size_t m = tail.size() / 2;
      std::nth_element(tail.begin(), tail.begin() + static_cast<std::ptrdiff_t>(m), tail.end());
      double med = tail[m];
      if (tail.size() % 2 == 0)
        med = 0.5 * (med + *std::max_element(tail.begin(), tail.begin() + static_cast<std::ptrdiff_t>(m)));
      ev.stabilised_pressure = med;
      ev.stabilised = true;
    }
  }
  return ev;
}

}  // namespace hfdem::analysis
