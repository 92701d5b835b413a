// SPDX-License-Identifier: MIT
// Tests of analysis/pressure_events.hpp on synthetic wellbore-pressure curves with a known knee.
#include <doctest/doctest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <hfdem/analysis/pressure_events.hpp>
#include <hfdem/core/random.hpp>

namespace a = hfdem::analysis;

namespace {
// Linear ramp of 0.01 MPa/s to t = 1000 s (10 MPa); quadratic roll-over whose rate falls
// linearly to 0 at t = 1400 s (peak 12 MPa); a linear drop to 6 MPa over 100 s; plateau to 3000 s.
constexpr double slope = 0.01e6;  // Pa/s
constexpr double t_knee = 1000.0, t_peak = 1400.0, P_peak = 12e6, P_plateau = 6e6;
// Analytic initiation: dP/dt = slope (1 - (t - 1000)/400) = 0.95 slope  ->  t = 1020 s.
constexpr double t_init = t_knee + 0.05 * (t_peak - t_knee);

double pressure(double t) {
  if (t <= t_knee) return slope * t;
  if (t <= t_peak) {
    const double u = t - t_knee;
    return slope * t_knee + slope * (u - u * u / (2 * (t_peak - t_knee)));
  }
  if (t <= t_peak + 100) return P_peak - (P_peak - P_plateau) * (t - t_peak) / 100;
  return P_plateau;
}

struct record { std::vector<double> t, P; };
record make(double noise_sd, std::uint64_t seed) {
  hfdem::rng g(seed);
  record r;
  for (int i = 0; i <= 3000; ++i) {
    r.t.push_back(i);
    r.P.push_back(pressure(i) + noise_sd * hfdem::standard_normal(g));
  }
  return r;
}
}  // namespace

TEST_CASE("pressure events on the noise-free curve") {
  const record r = make(0.0, 1);
  // the test's own analytic knee: centred difference of the curve there is 0.95 slope
  CHECK((pressure(t_init + 1e-3) - pressure(t_init - 1e-3)) / 2e-3 == doctest::Approx(0.95 * slope).epsilon(1e-6));
  const auto ev = a::find_pressure_events(r.t, r.P);
  CHECK(ev.breakdown_time == t_peak);          // exact: the maximum is a sample
  CHECK(ev.breakdown_pressure == P_peak);
  CHECK(ev.breakdown_index == 1400);
  CHECK(ev.initial_slope == doctest::Approx(slope).epsilon(2e-3));
  CHECK(ev.initiation_before_breakdown);
  INFO("initiation at " << ev.initiation_time << " s, analytic " << t_init << " s");
  CHECK(std::abs(ev.initiation_time - t_init) < 3.0);  // stated tolerance: 3 s (0.75 % of the roll-over)
  CHECK(ev.initiation_pressure == doctest::Approx(pressure(ev.initiation_time)).epsilon(1e-6));
  CHECK(ev.initiation_time <= ev.breakdown_time);
  CHECK(ev.stabilised);
  CHECK(ev.stabilised_pressure == P_plateau);
  // interpolation helper (crack-based initiation reading): linear part and a sample
  CHECK(a::pressure_at_time(r.t, r.P, 123.25) == doctest::Approx(slope * 123.25));
  CHECK(a::pressure_at_time(r.t, r.P, 3000.0) == P_plateau);
  CHECK(a::pressure_at_time(r.t, r.P, 1400.0) == P_peak);
  CHECK(ev.ramp_start_time == 0.0);
  CHECK(ev.rate_window == doctest::Approx(70.0));
}

TEST_CASE("pressure events with 0.2 % Gaussian noise") {
  const double sd = 0.002 * P_peak;
  for (std::uint64_t seed : {11u, 12u, 13u, 14u, 15u}) {
    const record r = make(sd, seed);
    const auto ev = a::find_pressure_events(r.t, r.P);
    INFO("seed " << seed << ": initiation " << ev.initiation_time << " s, breakdown " << ev.breakdown_time
                 << " s, " << ev.breakdown_pressure);
    CHECK(std::abs(ev.breakdown_pressure - P_peak) < 5 * sd);
    CHECK(std::abs(ev.breakdown_time - t_peak) < 100.0);  // where the curve is within 5 sd of the peak
    CHECK(ev.initial_slope == doctest::Approx(slope).epsilon(0.01));
    CHECK(std::abs(ev.initiation_time - t_init) < 25.0);  // stated tolerance: 25 s
    CHECK(ev.initiation_time <= ev.breakdown_time);
    CHECK(ev.stabilised);
    CHECK(std::abs(ev.stabilised_pressure - P_plateau) < 0.5 * sd);
  }
}

TEST_CASE("pressure events: smoothed rate and configuration") {
  const record r = make(0.0, 1);
  // centred LS slope is exact on the linear and the quadratic parts
  const auto rate = a::pressurisation_rate(r.t, r.P, 40.0);
  CHECK(rate[500] == doctest::Approx(slope).epsilon(1e-9));
  CHECK(rate[1200] == doctest::Approx(slope * 0.5).epsilon(1e-9));
  CHECK(rate[2500] == doctest::Approx(0.0).scale(1.0));
  // A lower rate fraction moves initiation later: 0.5 -> analytic t = 1200 s.
  const auto ev = a::find_pressure_events(r.t, r.P, {.rate_fraction = 0.5});
  CHECK(std::abs(ev.initiation_time - 1200.0) < 3.0);
  // Straight ramp followed by an instantaneous drop: the rate never leaves the trend before the
  // smoothing window reaches the drop, and initiation never exceeds breakdown.
  record s;
  for (int i = 0; i <= 2000; ++i) {
    s.t.push_back(i);
    s.P.push_back(i <= 1000 ? slope * i : 3e6);
  }
  const auto ev2 = a::find_pressure_events(s.t, s.P);
  CHECK(ev2.breakdown_time == 1000.0);
  CHECK(ev2.initiation_time <= ev2.breakdown_time);
  CHECK(ev2.initiation_time > 1000.0 - ev2.rate_window);
  CHECK(ev2.stabilised_pressure == 3e6);
  // A record that ends before it settles: no stabilised pressure.
  record u;
  for (int i = 0; i <= 1500; ++i) { u.t.push_back(i); u.P.push_back(pressure(i)); }
  const auto ev3 = a::find_pressure_events(u.t, u.P);
  CHECK_FALSE(ev3.stabilised);
  CHECK(std::isnan(ev3.stabilised_pressure));
  // Ramp start after an idle period: same knee.
  record v;
  for (int i = 0; i <= 3500; ++i) { v.t.push_back(i); v.P.push_back(i < 500 ? 0.0 : pressure(i - 500)); }
  const auto ev4 = a::find_pressure_events(v.t, v.P, {.ramp_start_time = 500.0});
  CHECK(std::abs(ev4.initiation_time - (t_init + 500)) < 3.0);
}

TEST_CASE("pressure events: bad input names the parameter") {
  auto msg = [](auto&& f) {
    try { f(); } catch (const hfdem::invalid_parameter& e) { return std::string(e.what()); }
    return std::string("no throw");
  };
  const record r = make(0.0, 1);
  CHECK(msg([&] { a::find_pressure_events(r.t, r.P, {.rate_fraction = 1.5}); }).find("rate_fraction") != std::string::npos);
  CHECK(msg([&] { a::find_pressure_events(r.t, r.P, {.plateau_fraction = 0.0}); }).find("plateau_fraction") != std::string::npos);
  CHECK(msg([&] { a::find_pressure_events(r.t, r.P, {.ramp_start_time = 2000.0}); }).find("ramp_start_time") != std::string::npos);
  std::vector<double> t = {0, 1, 1, 3}, P = {0, 1, 2, 3};
  CHECK(msg([&] { a::find_pressure_events(t, P); }).find("'t") != std::string::npos);
  std::vector<double> t2 = {0, 1, 2, 3}, P2 = {0, 1, 2};
  CHECK(msg([&] { a::find_pressure_events(t2, P2); }).find("'P") != std::string::npos);
  CHECK(msg([&] { a::pressurisation_rate(r.t, r.P, -1.0); }).find("width") != std::string::npos);
  CHECK(msg([&] { a::pressure_at_time(r.t, r.P, 4000.0); }).find("time") != std::string::npos);
}
