// SPDX-License-Identifier: MIT
// Nelder–Mead minimiser (optimize/nelder_mead.hpp): known minima of Rosenbrock's function and of
// quadratics, the box projection, the stop rules, bad settings.
#include <doctest/doctest.h>

#include <hfdem/optimize/nelder_mead.hpp>

#include "../support/invalid_input.hpp"

#include <cmath>
#include <vector>

using namespace hfdem;
using optimize::nelder_mead;
using optimize::nelder_mead_params;
using optimize::nelder_mead_stop;

TEST_CASE("nelder_mead: Rosenbrock's valley from the classical start (-1.2, 1) ends at (1, 1)") {
  std::size_t calls = 0;
  auto rosen = [&](const std::vector<double>& x) {
    ++calls;
    return 100 * (x[1] - x[0] * x[0]) * (x[1] - x[0] * x[0]) + (1 - x[0]) * (1 - x[0]);
  };
  const auto r = nelder_mead(rosen, {-1.2, 1.0}, {.initial_step = 0.5, .max_evaluations = 2000,
                                                  .x_tolerance = 1e-9, .f_tolerance = 1e-16});
  CHECK(r.reason == nelder_mead_stop::tolerance);
  CHECK(r.x[0] == doctest::Approx(1.0).epsilon(1e-5));
  CHECK(r.x[1] == doctest::Approx(1.0).epsilon(1e-5));
  CHECK(r.f < 1e-10);
  CHECK(r.evaluations == calls);
  CHECK(r.evaluations < 1000);
}

TEST_CASE("nelder_mead: an ill-scaled 4D quadratic reaches its minimiser") {
  const std::vector<double> c = {0.3, -2.0, 5.0, 1.0}, w = {1.0, 10.0, 0.1, 3.0};
  auto q = [&](const std::vector<double>& x) {
    double s = 0;
    for (std::size_t i = 0; i < x.size(); ++i) s += w[i] * (x[i] - c[i]) * (x[i] - c[i]);
    s += 0.5 * (x[0] - c[0]) * (x[1] - c[1]);  // coupling keeps the Hessian positive definite
    return s;
  };
  const auto r = nelder_mead(q, {0, 0, 0, 0}, {.initial_step = 1.0, .max_evaluations = 5000,
                                               .x_tolerance = 1e-8, .f_tolerance = 1e-14});
  CHECK(r.reason == nelder_mead_stop::tolerance);
  for (std::size_t i = 0; i < 4; ++i) CHECK(r.x[i] == doctest::Approx(c[i]).epsilon(1e-5).scale(1));
  CHECK(r.f < 1e-10);
}

TEST_CASE("nelder_mead: the box holds the minimiser of a quadratic whose free minimum is outside") {
  // min (x-3)^2 + (y+1)^2 over [0, 2] x [0, 5] is at (2, 0) with value 1 + 1 = 2.
  auto q = [](const std::vector<double>& x) { return (x[0] - 3) * (x[0] - 3) + (x[1] + 1) * (x[1] + 1); };
  std::vector<double> seen_min = {1e9, 1e9}, seen_max = {-1e9, -1e9};
  auto logged = [&](const std::vector<double>& x) {
    for (int i = 0; i < 2; ++i) {
      seen_min[i] = std::min(seen_min[i], x[i]);
      seen_max[i] = std::max(seen_max[i], x[i]);
    }
    return q(x);
  };
  const auto r = nelder_mead(logged, {1.0, 4.0},
                             {.initial_step = 0.7, .max_evaluations = 3000, .x_tolerance = 1e-9, .f_tolerance = 1e-14,
                              .lower = {0, 0}, .upper = {2, 5}});
  CHECK(r.x[0] == doctest::Approx(2.0).epsilon(1e-6));
  CHECK(r.x[1] == doctest::Approx(0.0).scale(1).epsilon(1e-6));
  CHECK(r.f == doctest::Approx(2.0).epsilon(1e-9));
  CHECK(seen_min[0] >= 0.0);  // no trial point left the box
  CHECK(seen_max[0] <= 2.0);
  CHECK(seen_min[1] >= 0.0);
  CHECK(seen_max[1] <= 5.0);
}

TEST_CASE("nelder_mead: target value, evaluation cap and the caller's predicate stop it") {
  auto q = [](const std::vector<double>& x) { return x[0] * x[0] + x[1] * x[1]; };
  // target: stops at the first value <= 0.5 (start value 8)
  const auto t = nelder_mead(q, {2.0, 2.0}, {.initial_step = 0.5, .f_target = 0.5});
  CHECK(t.reason == nelder_mead_stop::target);
  CHECK(t.f <= 0.5);
  CHECK(t.f > 0.0);
  // cap: exactly max_evaluations calls
  std::size_t calls = 0;
  const auto c = nelder_mead([&](const std::vector<double>& x) { ++calls; return q(x); }, {2.0, 2.0},
                             {.initial_step = 0.5, .max_evaluations = 7});
  CHECK(c.reason == nelder_mead_stop::evaluations);
  CHECK(c.evaluations == 7);
  CHECK(calls == 7);
  CHECK(c.f <= 8.0);
  // predicate: stop after the 5th call
  std::size_t k = 0;
  const auto s = nelder_mead([&](const std::vector<double>& x) { ++k; return q(x); }, {2.0, 2.0},
                             {.initial_step = 0.5}, [&] { return k >= 5; });
  CHECK(s.reason == nelder_mead_stop::caller);
  CHECK(s.evaluations == 5);
  // a known start value is not evaluated again: the first call is a simplex vertex
  std::vector<std::vector<double>> calls_at;
  const auto known = nelder_mead([&](const std::vector<double>& x) { calls_at.push_back(x); return q(x); }, {2.0, 2.0},
                                 {.initial_step = 0.5, .max_evaluations = 2, .initial_value = 8.0});
  REQUIRE(calls_at.size() == 2);  // the two other vertices only
  CHECK(calls_at[0] == std::vector<double>{2.5, 2.0});
  CHECK(calls_at[1] == std::vector<double>{2.0, 2.5});
  CHECK(known.f == 8.0);  // both vertices are worse (10.25) than the known start
  CHECK(known.x == std::vector<double>{2.0, 2.0});
  // a non-finite value is treated as +inf and never chosen as the best
  const auto nan = nelder_mead([](const std::vector<double>& x) { return x[0] > 2.2 ? NAN : (x[0] - 1) * (x[0] - 1); },
                               {2.0}, {.initial_step = 0.5, .max_evaluations = 200, .x_tolerance = 1e-7});
  CHECK(nan.x[0] == doctest::Approx(1.0).epsilon(1e-5));
}

TEST_CASE("nelder_mead: bad settings name the parameter") {
  auto q = [](const std::vector<double>& x) { return x[0] * x[0]; };
  using test::message_of;
  CHECK(message_of([&] { (void)nelder_mead(q, {}, {}); }).find("x0") != std::string::npos);
  CHECK(message_of([&] { (void)nelder_mead(q, {1.0}, {.steps = {0.0}}); }).find("steps") != std::string::npos);
  CHECK(message_of([&] { (void)nelder_mead(q, {1.0}, {.max_evaluations = 0}); }).find("max_evaluations") !=
        std::string::npos);
  CHECK(message_of([&] { (void)nelder_mead(q, {1.0}, {.lower = {2.0}, .upper = {1.0}}); }).find("upper") !=
        std::string::npos);
  CHECK(message_of([&] { (void)nelder_mead(q, {1.0}, {.contraction = 1.5}); }).find("contraction") !=
        std::string::npos);
  CHECK(message_of([&] { (void)nelder_mead(q, {NAN}, {}); }).find("x0") != std::string::npos);
}
