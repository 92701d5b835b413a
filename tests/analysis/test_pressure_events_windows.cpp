// SPDX-License-Identifier: MIT
// Tests of the two windows of analysis/pressure_events.hpp (breakdown_before_time,
// plateau_start_time) and of stabilised_pressure() on synthetic curves with known answers:
// a ramp to a peak, a higher spike after the "fracture reached a side" time t_r that must be
// ignored, and after it an exponential decay to a known plateau, a still-falling line, or a
// flat tail.
#include <doctest/doctest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <span>
#include <string>
#include <vector>

#include <hfdem/analysis/pressure_events.hpp>

namespace a = hfdem::analysis;

namespace {
constexpr double unset = std::numeric_limits<double>::quiet_NaN();
// Ramp 0.01 MPa/s to 1000 s (10 MPa), quadratic roll-over to the peak 12 MPa at 1400 s (rate
// falls linearly to 0: analytic initiation 0.95 s_0 at 1020 s), linear drop to 9 MPa at
// 1500 s, flat to t_r = 2000 s (the fracture reaches a side); then a spike to 20 MPa at
// 2005 s (2001-2009), and from 2010 s on the tail `tail(t - 2010)`.
constexpr double slope = 0.01e6, t_knee = 1000, t_peak = 1400, P_peak = 12e6, t_reach = 2000;
constexpr double t_init = t_knee + 0.05 * (t_peak - t_knee);
constexpr double P_rise = P_peak;  // P(t_s = 0) = 0

double before_reach(double t) {
  if (t <= t_knee) return slope * t;
  if (t <= t_peak) {
    const double u = t - t_knee;
    return slope * t_knee + slope * (u - u * u / (2 * (t_peak - t_knee)));
  }
  if (t <= 1500) return P_peak - 3e6 * (t - t_peak) / 100;
  return 9e6;
}

struct record { std::vector<double> t, P; };
/// Samples every second from 0 to t_end with `tail(u)`, u = t - 2010 s, after the spike.
record make(double t_end, const std::function<double(double)>& tail) {
  record r;
  for (int i = 0; i <= int(t_end); ++i) {
    const double t = i;
    double P = before_reach(t);
    if (t > t_reach && t < 2010) P = 20e6 - 2e6 * std::abs(t - 2005);  // 12-20 MPa spike
    if (t >= 2010) P = tail(t - 2010);
    r.t.push_back(t);
    r.P.push_back(P);
  }
  return r;
}

// The exponential approach P_inf + A exp(-u / tau) after the spike.
constexpr double P_inf = 5e6, A = 8e6, tau = 100;
double decay(double u) { return P_inf + A * std::exp(-u / tau); }

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const hfdem::invalid_parameter& e) {
    return e.what();
  }
  return "(no invalid_parameter thrown)";
}
}  // namespace

TEST_CASE("breakdown_before_time: a higher spike after it is not the breakdown, initiation as on the record up to it") {
  const record r = make(2600, decay);
  const auto whole = a::find_pressure_events(r.t, r.P);
  CHECK(whole.breakdown_pressure == 20e6);   // without the window the spike is the maximum
  CHECK(whole.breakdown_time == 2005);
  const auto ev = a::find_pressure_events(r.t, r.P, {.breakdown_before_time = t_reach});
  CHECK(ev.breakdown_pressure == P_peak);    // exact: the peak is a sample
  CHECK(ev.breakdown_time == t_peak);
  CHECK(ev.breakdown_index == 1400);
  CHECK(ev.initial_slope == doctest::Approx(slope).epsilon(2e-3));
  INFO("initiation at " << ev.initiation_time << " s, analytic " << t_init << " s");
  CHECK(ev.initiation_before_breakdown);
  CHECK(std::abs(ev.initiation_time - t_init) < 3.0);  // the same 3 s tolerance as test_pressure_events
  // steps 1-5 read only the samples up to t_r: identical to the record cut there (the reading
  // the examples made by hand before the field existed)
  const std::size_t n_r = 2001;  // samples 0 ... 2000 s
  const auto cut = a::find_pressure_events(std::span<const double>(r.t).first(n_r), std::span<const double>(r.P).first(n_r));
  CHECK(ev.initiation_time == cut.initiation_time);
  CHECK(ev.initiation_pressure == cut.initiation_pressure);
  CHECK(ev.initial_slope == cut.initial_slope);
  CHECK(ev.rate_window == cut.rate_window);
  // a time between samples counts the samples up to it; past the end = the whole record
  CHECK(a::find_pressure_events(r.t, r.P, {.breakdown_before_time = t_reach + 0.5}).breakdown_pressure == P_peak);
  CHECK(a::find_pressure_events(r.t, r.P, {.breakdown_before_time = 1e6}).breakdown_pressure == 20e6);
  // a window ending on the ramp: breakdown = its last sample, initiation = breakdown
  const auto ramp = a::find_pressure_events(r.t, r.P, {.breakdown_before_time = 500});
  CHECK(ramp.breakdown_time == 500);
  CHECK(ramp.breakdown_pressure == doctest::Approx(5e6).epsilon(1e-12));
  CHECK_FALSE(ramp.initiation_before_breakdown);
}

TEST_CASE("plateau_start_time: the window is the last plateau_fraction of the post-reach record") {
  // Record to 2600 s: post-reach span 600 s, window = the last 120 s = [2480, 2600] s, i.e.
  // u in [470, 590] s: excess over P_inf 8 exp(-4.7) = 0.073 MPa at its start; LS drift
  // < 0.073 MPa << 0.05 x 12 MPa; median = the middle sample, u = 530 s.
  const record r = make(2600, decay);
  const a::pressure_event_params p{.breakdown_before_time = t_reach, .plateau_start_time = t_reach};
  const auto ev = a::find_pressure_events(r.t, r.P, p);
  REQUIRE(ev.stabilised);
  CHECK(ev.plateau_window_start == 2480);
  CHECK(ev.stabilised_pressure == doctest::Approx(decay(530)).epsilon(1e-12));  // the middle sample
  // stated tolerance: within 1 % of P_inf (observed 0.8 %: 5.040 MPa)
  CHECK(std::abs(ev.stabilised_pressure - P_inf) < 0.01 * P_inf);
  // and within the file comment's bound for an exponential approach, drift e^(w/2tau)/(1-e^(-w/tau))
  const double w = 120;
  CHECK(ev.plateau_drift > 0);
  CHECK(ev.stabilised_pressure - P_inf <= ev.plateau_drift * std::exp(w / (2 * tau)) / (1 - std::exp(-w / tau)));
  // the whole-record window (the default: the last 20 % of [0, 2600] s = [2080, 2600] s) mixes
  // in the early decay (excess 3.97 MPa at its start): drift above 0.05 x 12 MPa, not stabilised
  const auto mixed = a::find_pressure_events(r.t, r.P, {.breakdown_before_time = t_reach});
  CHECK(mixed.plateau_window_start == 2080);
  CHECK(mixed.plateau_drift > 0.05 * P_rise);
  CHECK_FALSE(mixed.stabilised);
  CHECK(std::isnan(mixed.stabilised_pressure));
  // a longer record converges: to 4000 s the window [3600, 4000] s has an excess < 1e-6 P_inf
  const record longer = make(4000, decay);
  const auto ev2 = a::find_pressure_events(longer.t, longer.P, p);
  REQUIRE(ev2.stabilised);
  CHECK(ev2.stabilised_pressure == doctest::Approx(P_inf).epsilon(1e-6));
  // plateau_start_time = the first sample is the default reading
  const auto def = a::find_pressure_events(r.t, r.P, {.breakdown_before_time = t_reach, .plateau_start_time = 0.0});
  CHECK(def.plateau_window_start == mixed.plateau_window_start);
  CHECK(def.stabilised == mixed.stabilised);
}

TEST_CASE("plateau rule: a tail still falling faster than the tolerance is not stabilised, the threshold is exact") {
  // After the spike a line P = 9 MPa - r u. Record to 2600 s, window [2480, 2600] s (120 s),
  // the LS slope of a line is exact: drift = 120 r; tolerance 0.05 x 12 MPa = 0.6 MPa, so
  // r_crit = 5000 Pa/s.
  const a::pressure_event_params p{.breakdown_before_time = t_reach, .plateau_start_time = t_reach};
  const double r_crit = 0.05 * P_rise / 120;
  const record slow = make(2600, [&](double u) { return 9e6 - 0.9 * r_crit * u; });
  const auto ok = a::find_pressure_events(slow.t, slow.P, p);
  CHECK(ok.plateau_drift == doctest::Approx(0.9 * 0.6e6).epsilon(1e-9));
  REQUIRE(ok.stabilised);
  CHECK(ok.stabilised_pressure == doctest::Approx(9e6 - 0.9 * r_crit * 530).epsilon(1e-12));  // the window's middle
  const record fast = make(2600, [&](double u) { return 9e6 - 1.1 * r_crit * u; });
  const auto no = a::find_pressure_events(fast.t, fast.P, p);
  CHECK(no.plateau_drift == doctest::Approx(1.1 * 0.6e6).epsilon(1e-9));
  CHECK_FALSE(no.stabilised);
  CHECK(std::isnan(no.stabilised_pressure));
  // A slow exponential (tau = 2000 s) is still far from P_inf at 2600 s: drift over the window
  // 8 MPa (e^(-470/2000) - e^(-590/2000)) = 0.37 MPa. The default tolerance (0.6 MPa) accepts
  // it, and the median then misses P_inf by 6.1 MPa, inside the file comment's bound
  // drift e^(w/2tau) / (1 - e^(-w/tau)) = 17.7 drift: the rule reads a drift, not a limit.
  // A tighter tolerance (0.02 x 12 MPa = 0.24 MPa) rejects it.
  const double tau_slow = 2000;
  const record slow_exp = make(2600, [&](double u) { return P_inf + A * std::exp(-u / tau_slow); });
  const auto se = a::find_pressure_events(slow_exp.t, slow_exp.P, p);
  REQUIRE(se.stabilised);
  CHECK(se.plateau_drift == doctest::Approx(A * (std::exp(-470 / tau_slow) - std::exp(-590 / tau_slow))).epsilon(0.01));
  const double bound = se.plateau_drift * std::exp(120 / (2 * tau_slow)) / (1 - std::exp(-120 / tau_slow));
  CHECK(se.stabilised_pressure - P_inf > 6e6);
  CHECK(se.stabilised_pressure - P_inf <= bound);
  auto tight = p;
  tight.plateau_drift_tolerance = 0.02;
  CHECK_FALSE(a::find_pressure_events(slow_exp.t, slow_exp.P, tight).stabilised);
}

TEST_CASE("plateau rule: the window must start after breakdown, stabilised_pressure() is the same reading") {
  // ramp to 10 MPa at 1000 s, flat with a one-sample peak of 10.001 MPa at 1100 s
  record r;
  for (int i = 0; i <= 1200; ++i) {
    r.t.push_back(i);
    r.P.push_back(i <= 1000 ? slope * i : (i == 1100 ? 10.001e6 : 10e6));
  }
  const a::pressure_event_params p{.plateau_start_time = 1000.0};
  const auto ev = a::find_pressure_events(r.t, r.P, p);  // window [1160, 1200] s, after the peak
  CHECK(ev.breakdown_time == 1100);
  REQUIRE(ev.stabilised);
  CHECK(ev.stabilised_pressure == 10e6);
  const std::size_t n = 1121;  // to 1120 s: window [1096, 1120] s holds the peak: not accepted, drift ~0
  const auto early = a::find_pressure_events(std::span<const double>(r.t).first(n), std::span<const double>(r.P).first(n), p);
  CHECK(early.plateau_window_start == 1096);
  CHECK(early.plateau_drift < 1e-3 * early.breakdown_pressure);
  CHECK_FALSE(early.stabilised);
  // stabilised_pressure() gives the reading of find_pressure_events (same code), on every curve above
  const auto sp = a::stabilised_pressure(r.t, r.P, p);
  CHECK(sp.stabilised == ev.stabilised);
  CHECK(sp.pressure == ev.stabilised_pressure);
  CHECK(sp.window_start == ev.plateau_window_start);
  CHECK(sp.drift == ev.plateau_drift);
  CHECK(sp.allowed_drift == doctest::Approx(0.05 * 10.001e6).epsilon(1e-12));
  CHECK(sp.samples == 41);
  const a::pressure_event_params q{.breakdown_before_time = t_reach, .plateau_start_time = t_reach};
  for (const double t_end : {2600.0, 4000.0}) {
    const record d = make(t_end, decay);
    const auto e1 = a::find_pressure_events(d.t, d.P, q);
    const auto e2 = a::stabilised_pressure(d.t, d.P, q);
    CHECK(e1.stabilised == e2.stabilised);
    CHECK(e1.stabilised_pressure == e2.pressure);
    CHECK(e1.plateau_drift == e2.drift);
  }
  // no rise (flat record): find_pressure_events throws, stabilised_pressure() says "not stabilised"
  const std::vector<double> tf{0, 1, 2, 3, 4, 5}, Pf(6, 1e6);
  CHECK_THROWS_AS(a::find_pressure_events(tf, Pf), hfdem::invalid_parameter);
  const auto flat = a::stabilised_pressure(tf, Pf);
  CHECK_FALSE(flat.stabilised);
  CHECK(std::isnan(flat.pressure));
}

TEST_CASE("window parameters: bad values throw invalid_parameter naming the field") {
  const record r = make(2600, decay);
  const double inf = std::numeric_limits<double>::infinity();
  // the same checks through find_pressure_events and stabilised_pressure
  auto names = [&](const a::pressure_event_params& p, const std::string& field) {
    const bool f = message_of([&] { a::find_pressure_events(r.t, r.P, p); }).find(field) != std::string::npos;
    const bool s = message_of([&] { a::stabilised_pressure(r.t, r.P, p); }).find(field) != std::string::npos;
    return f && s;
  };
  CHECK(names({.breakdown_before_time = inf}, "breakdown_before_time"));
  CHECK(names({.breakdown_before_time = 1.5}, "breakdown_before_time"));  // 2 samples up to it
  CHECK(names({.breakdown_before_time = -1.0}, "breakdown_before_time"));
  CHECK(names({.plateau_start_time = -inf}, "plateau_start_time"));
  CHECK(names({.plateau_start_time = -1.0}, "plateau_start_time"));
  CHECK(names({.plateau_start_time = 2600.5}, "plateau_start_time"));
  // a ramp start at or after the breakdown of the window
  CHECK(names({.ramp_start_time = 1500.0, .breakdown_before_time = t_reach}, "ramp_start_time"));
  // NaN = unset; the window limits t.back() and t[2] are accepted
  CHECK_NOTHROW(a::find_pressure_events(r.t, r.P, {.breakdown_before_time = unset, .plateau_start_time = unset}));
  CHECK_NOTHROW(a::find_pressure_events(r.t, r.P, {.plateau_start_time = 2600.0}));
  CHECK_FALSE(a::stabilised_pressure(r.t, r.P, {.plateau_start_time = 2600.0}).stabilised);  // empty window
  CHECK_NOTHROW(a::stabilised_pressure(r.t, r.P, {.breakdown_before_time = 2.0}));
}
