// SPDX-License-Identifier: MIT
/// \file Events on a recorded wellbore-pressure curve P_w(t) (MODEL.md §9, SPEC §4): the
/// smoothed pressurisation rate, the breakdown pressure (maximum), the initiation pressure in
/// the "leaves its linear trend" reading, and the stabilised pressure after breakdown.
/// Works on any (t, P) series; no per-sample tuning. SI units [s, Pa].
///
/// Algorithm (all constants are fields of pressure_event_params):
/// 0. Breakdown window: the samples with t <= `breakdown_before_time` (all samples when unset,
///    NaN; at least 3). Steps 1-5 read only these samples (the smoothed rate too), e.g. the
///    record up to the fracture reaching a side, so a later spike is not a breakdown.
/// 1. Breakdown: the first sample of the breakdown window where P is maximal (MODEL.md §9:
///    there dP/dt = 0).
/// 2. Ramp start t_s: `ramp_start_time`, or the first sample when unset (NaN). The pressure
///    rise is dP = P_b - P(t_s).
/// 3. Initial linear slope s_0: least-squares slope of P on t from t_s to the first sample where
///    P reaches P(t_s) + f dP, starting at f = `initial_window_fraction` and growing f by
///    `window_growth_step` while the slope of the grown window stays within
///    `linearity_tolerance` (relative) of the slope of the first window. s_0 is the slope of the
///    last accepted window.
/// 4. Smoothed rate r(t_i): least-squares slope of P over the samples with |t - t_i| <= w/2
///    (truncated at the ends of the breakdown window, at least 3 samples), w = `rate_window`, or
///    `rate_window_fraction` (t_b - t_s) when `rate_window` is 0. The LS slope of a centred
///    window is exact for a quadratic, so a uniformly decelerating ramp is not biased.
/// 5. Initiation: the last time before breakdown at which r crosses `rate_fraction` s_0
///    downwards, i.e. the first time after t_s from which r stays below that level up to the
///    breakdown sample; linear interpolation between the two samples around the crossing.
///    If r is still above the level at the breakdown sample, initiation = breakdown (flag
///    `initiation_before_breakdown` false). Always t_s <= initiation time <= breakdown time.
/// 6. Stabilised pressure (plateau rule, also stabilised_pressure()): the window is the last
///    `plateau_fraction` of [t_p, t_end] (t_p = `plateau_start_time`, or the first sample when
///    unset, NaN; e.g. the time the fracture reached a side, so that only the post-reach record
///    counts), from its first sample on, over the whole record (also past
///    `breakdown_before_time`). It is accepted when it starts after the breakdown sample, holds
///    3 samples or more, dP > 0, and the LS drift over it, |slope| x (t_end - window start), is
///    at most `plateau_drift_tolerance` dP; the stabilised pressure is then the median of P over
///    it, otherwise NaN. For an exponential approach P_inf + A exp(-t/tau) the median misses
///    P_inf by at most drift exp(w / (2 tau)) / (1 - exp(-w / tau)) (w the window duration; the
///    median of a monotone series is its middle sample).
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
  /// Breakdown and initiation only from the samples with t <= this [s] (step 0), finite, at
  /// least 3 samples up to it; NaN = the whole record.
  double breakdown_before_time = std::numeric_limits<double>::quiet_NaN();
  /// Start t_p of the span whose last plateau_fraction is the stabilised-pressure window [s]
  /// (step 6), finite, in [t.front(), t.back()]; NaN = the first sample (the whole record).
  double plateau_start_time = std::numeric_limits<double>::quiet_NaN();
  void validate() const {
    if (!std::isnan(ramp_start_time)) require_finite("ramp_start_time", ramp_start_time);
    if (!std::isnan(breakdown_before_time)) require_finite("breakdown_before_time", breakdown_before_time);
    if (!std::isnan(plateau_start_time)) require_finite("plateau_start_time", plateau_start_time);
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
  double plateau_window_start = std::numeric_limits<double>::quiet_NaN();  ///< first sample of the window [s] (NaN: empty)
  double plateau_drift = std::numeric_limits<double>::quiet_NaN();  ///< |LS slope| x window duration [Pa] (NaN: < 3 samples)
};

/// The stabilised-pressure reading of a record (step 6 of the file comment).
struct plateau_reading {
  double window_start = std::numeric_limits<double>::quiet_NaN();  ///< first sample of the window [s] (NaN: empty)
  std::size_t samples = 0;        ///< samples in the window
  double drift = std::numeric_limits<double>::quiet_NaN();  ///< |LS slope| x window duration [Pa] (NaN: < 3 samples)
  double allowed_drift = 0.0;     ///< plateau_drift_tolerance x rise [Pa]
  double pressure = std::numeric_limits<double>::quiet_NaN();  ///< median over the window [Pa], NaN if not stabilised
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

/// Steps 0-2 of the file comment: the breakdown window [0, n_b), breakdown b, ramp start s and
/// the rise P[b] - P[s] (not checked for sign here).
struct breakdown_search {
  std::size_t n_b = 0, b = 0, s = 0;
  double rise = 0.0;
};
inline breakdown_search locate_breakdown(std::span<const double> t, std::span<const double> P,
                                         const pressure_event_params& params) {
  breakdown_search r;
  r.n_b = t.size();
  if (!std::isnan(params.breakdown_before_time)) {
    r.n_b = static_cast<std::size_t>(
        std::upper_bound(t.begin(), t.end(), params.breakdown_before_time) - t.begin());
    if (r.n_b < 3)
      throw_invalid("breakdown_before_time", params.breakdown_before_time,
                    "[t[2], inf): at least 3 samples up to it");
  }
  const auto end = P.begin() + static_cast<std::ptrdiff_t>(r.n_b);
  r.b = static_cast<std::size_t>(std::max_element(P.begin(), end) - P.begin());
  if (!std::isnan(params.ramp_start_time)) {
    if (!(params.ramp_start_time >= t.front() && params.ramp_start_time < t[r.b]))
      throw_invalid("ramp_start_time", params.ramp_start_time, "[t.front(), breakdown time)");
    r.s = static_cast<std::size_t>(std::lower_bound(t.begin(), t.end(), params.ramp_start_time) -
                                   t.begin());
  }
  r.rise = P[r.b] - P[r.s];
  return r;
}

/// Step 6 of the file comment on the whole record (pre: its prefix sums).
inline plateau_reading plateau_window(std::span<const double> t, std::span<const double> P,
                                      const slope_prefix& pre, const breakdown_search& bs,
                                      const pressure_event_params& params) {
  const std::size_t n = t.size();
  double t_p = t.front();
  if (!std::isnan(params.plateau_start_time)) {
    if (!(params.plateau_start_time >= t.front() && params.plateau_start_time <= t.back()))
      throw_invalid("plateau_start_time", params.plateau_start_time, "[t.front(), t.back()]");
    t_p = params.plateau_start_time;
  }
  plateau_reading pr;
  pr.allowed_drift = params.plateau_drift_tolerance * bs.rise;
  const double t_tail = t.back() - params.plateau_fraction * (t.back() - t_p);
  const std::size_t a = static_cast<std::size_t>(std::lower_bound(t.begin(), t.end(), t_tail) - t.begin());
  pr.samples = n - a;
  if (a < n) pr.window_start = t[a];
  if (pr.samples >= 3) pr.drift = std::abs(pre.slope(a, n - 1)) * (t.back() - t[a]);
  if (a > bs.b && pr.samples >= 3 && bs.rise > 0.0 && pr.drift <= pr.allowed_drift) {
    std::vector<double> tail(P.begin() + static_cast<std::ptrdiff_t>(a), P.end());
    const std::size_t m = tail.size() / 2;
    std::nth_element(tail.begin(), tail.begin() + static_cast<std::ptrdiff_t>(m), tail.end());
    double med = tail[m];
    if (tail.size() % 2 == 0)
      med = 0.5 * (med + *std::max_element(tail.begin(), tail.begin() + static_cast<std::ptrdiff_t>(m)));
    pr.pressure = med;
    pr.stabilised = true;
  }
  return pr;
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
  pressure_events ev;

  // 0.-2. breakdown window, breakdown = maximum (MODEL.md §9), ramp start
  const detail::breakdown_search bs = detail::locate_breakdown(t, P, params);
  const std::size_t b = bs.b, s = bs.s;
  ev.breakdown_index = b;
  ev.breakdown_time = t[b];
  ev.breakdown_pressure = P[b];
  ev.ramp_start_time = t[s];
  const double rise = bs.rise;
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
  const std::vector<double> r = detail::smoothed_rate(t.first(bs.n_b), pre, width);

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

  // 6. stabilised pressure: median over the tail once the rate is near zero (plateau rule)
  const plateau_reading pr = detail::plateau_window(t, P, pre, bs, params);
  ev.stabilised = pr.stabilised;
  ev.stabilised_pressure = pr.pressure;
  ev.plateau_window_start = pr.window_start;
  ev.plateau_drift = pr.drift;
  return ev;
}

/// \brief The plateau rule alone (steps 0-2 and 6 of the file comment, the same code as
/// find_pressure_events): whether the record has stabilised after breakdown, and at what
/// pressure. Unlike find_pressure_events it does not throw for a record without a pressure
/// rise (reported as not stabilised), so a running experiment can ask it after every step.
/// \param t sample times [s], strictly increasing; \param P pressure [Pa].
inline plateau_reading stabilised_pressure(std::span<const double> t, std::span<const double> P,
                                           const pressure_event_params& params = {}) {
  params.validate();
  detail::require_time_series(t, P);
  const detail::breakdown_search bs = detail::locate_breakdown(t, P, params);
  return detail::plateau_window(t, P, detail::slope_prefix(t, P), bs, params);
}

}  // namespace hfdem::analysis
