// SPDX-License-Identifier: MIT
// Tests of analysis/linear_flow.hpp against MODEL.md §10.3 values, the small-time erfc
// similarity solution and an independent Crank–Nicolson solution of the heat equation.
#include <doctest/doctest.h>

#include <cmath>
#include <string>
#include <vector>

#include <hfdem/analysis/linear_flow.hpp>

namespace a = hfdem::analysis;

namespace {
constexpr double millidarcy = 9.869233e-16;  // m^2

// Solves a tridiagonal system (sub a, diag b, super c, rhs d) in place; result in d.
void thomas(std::vector<double> a, std::vector<double> b, std::vector<double> c, std::vector<double>& d) {
  const std::size_t n = d.size();
  for (std::size_t i = 1; i < n; ++i) {
    const double m = a[i] / b[i - 1];
    b[i] -= m * c[i - 1];
    d[i] -= m * d[i - 1];
  }
  d[n - 1] /= b[n - 1];
  for (std::size_t i = n - 1; i-- > 0;) d[i] = (d[i] - c[i] * d[i + 1]) / b[i];
}

// One theta-scheme step of u_t = u_xx on [0,1], u(0)=0, u(1)=1 (theta = 1/2 CN, 1 Euler).
void heat_step(std::vector<double>& u, double dx, double dt, double theta) {
  const std::size_t n = u.size() - 2;  // interior unknowns
  const double r = dt / (dx * dx);
  std::vector<double> a(n, -theta * r), b(n, 1 + 2 * theta * r), c(n, -theta * r), d(n);
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t i = k + 1;
    d[k] = u[i] + (1 - theta) * r * (u[i - 1] - 2 * u[i] + u[i + 1]);
  }
  d[n - 1] += theta * r * u[n + 1];  // u(1) = 1 boundary, u(0) = 0 adds nothing
  thomas(a, b, c, d);
  for (std::size_t k = 0; k < n; ++k) u[k + 1] = d[k];
}
}  // namespace

TEST_CASE("linear_flow_pd: initial and steady limits") {
  for (double x : {0.1, 0.3, 0.5, 0.7, 0.9}) {
    CHECK(a::linear_flow_pd(x, 0.0) == 0.0);
    CHECK(std::abs(a::linear_flow_pd(x, 1e-8)) < 1e-10);   // interior untouched at t_D -> 0
    CHECK(a::linear_flow_pd(x, 5.0) == doctest::Approx(x).epsilon(1e-14));  // steady P_D = x_D
  }
  CHECK(std::abs(a::linear_flow_pd(0.99, 1e-6)) < 1e-9);    // erfc(5) ~ 1.5e-12
  CHECK(a::linear_flow_pd(1.0, 0.3) == doctest::Approx(1.0));
  CHECK(a::linear_flow_pd(0.0, 0.3) == doctest::Approx(0.0));
}

TEST_CASE("linear_flow_pd: small-time similarity solution erfc((1-x)/(2 sqrt t))") {
  // Near x = 1 and for small t_D the slab behaves as a half-space: P_D = erfc((1-x_D)/(2 sqrt t_D)).
  for (double t : {1e-5, 1e-4, 5e-4}) {
    for (double x : {0.95, 0.98, 0.99, 0.999}) {
      const double ref = std::erfc((1.0 - x) / (2.0 * std::sqrt(t)));
      CHECK(a::linear_flow_pd(x, t) == doctest::Approx(ref).epsilon(1e-9).scale(1.0));
    }
  }
}

TEST_CASE("linear_flow_td: thesis Table 4-2 times") {
  const double k = 2.67e3 * millidarcy, phi = 0.2, mu = 1.0, ct = 1e-9, L = 13.5;
  const double times[] = {67, 267, 667, 1467, 3067, 15067};
  const double td_ref[] = {0.00484, 0.01931, 0.04823, 0.10608, 0.22178, 1.08951};
  for (int i = 0; i < 6; ++i) {
    const double td = a::linear_flow_td(k, times[i], phi, mu, ct, L);
    CHECK(td == doctest::Approx(td_ref[i]).epsilon(0.005));
    CHECK(a::linear_flow_time(td, k, phi, mu, ct, L) == doctest::Approx(times[i]).epsilon(1e-13));
  }
}

TEST_CASE("darcy_linear_permeability inverts q = k A dp/(mu L)") {
  const double k = 2.67e3 * millidarcy, A = 13.5, dp = 1e6, mu = 1.0, L = 13.5;
  const double q = k * A * dp / (mu * L);
  CHECK(q == doctest::Approx(2.6350852e-6).epsilon(1e-6));  // 2.67e3 md * 1e6 Pa
  CHECK(a::darcy_linear_permeability(q, A, dp, mu, L) == doctest::Approx(k).epsilon(1e-14));
}

TEST_CASE("linear_flow_pd agrees with a Crank-Nicolson solution on 400 nodes") {
  const std::size_t nodes = 400;
  const double dx = 1.0 / double(nodes - 1);
  std::vector<double> u(nodes, 0.0);
  u.back() = 1.0;
  const double targets[] = {0.00484, 0.01931, 0.04823, 0.10608, 0.22178, 1.08951};
  const double dt = 2e-5;
  double t = 0.0;
  int step = 0;
  for (double target : targets) {
    while (t < target - 1e-15) {
      const double h = std::min(dt, target - t);
      // Rannacher start: four backward-Euler half steps damp the initial corner discontinuity.
      if (step < 4) {
        heat_step(u, dx, 0.5 * h, 1.0);
        heat_step(u, dx, 0.5 * h, 1.0);
      } else {
        heat_step(u, dx, h, 0.5);
      }
      t += h;
      ++step;
    }
    double worst = 0.0;
    for (std::size_t i = 0; i < nodes; ++i) {
      const double x = double(i) * dx;
      worst = std::max(worst, std::abs(u[i] - a::linear_flow_pd(std::min(x, 1.0), target)));
    }
    INFO("t_D = " << target << ", max |FD - series| = " << worst);
    CHECK(worst < 1e-3);
  }
}

TEST_CASE("linear flow: bad input names the parameter") {
  auto msg = [](auto&& f) {
    try { f(); } catch (const hfdem::invalid_parameter& e) { return std::string(e.what()); }
    return std::string("no throw");
  };
  CHECK(msg([] { a::linear_flow_pd(1.5, 0.1); }).find("x_D") != std::string::npos);
  CHECK(msg([] { a::linear_flow_pd(0.5, -1.0); }).find("t_D") != std::string::npos);
  CHECK(msg([] { a::linear_flow_td(1e-12, 1.0, 0.0, 1.0, 1e-9, 1.0); }).find("porosity") != std::string::npos);
  CHECK(msg([] { a::linear_flow_td(1e-12, 1.0, 0.2, 1.0, 1e-9, -1.0); }).find("length") != std::string::npos);
  CHECK(msg([] { a::darcy_linear_permeability(1e-6, 1.0, 0.0, 1.0, 1.0); }).find("pressure_drop") != std::string::npos);
}
