// SPDX-License-Identifier: MIT
// Tests of analysis/radial_flow.hpp: eigenvalues and sample values of MODEL.md §10.4 (checked
// there with mpmath), the steady state, the thesis permeability, and an independent implicit
// finite-volume solution of the radial diffusion equation.
#include <doctest/doctest.h>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include <hfdem/analysis/radial_flow.hpp>

namespace a = hfdem::analysis;

namespace {
constexpr double millidarcy = 9.869233e-16;  // m^2
constexpr double R_De = 14.26;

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

// Finite volumes in s = ln r for u_t = (1/r)(r u_r)_r on [1, R]: r u_r = -1/ln R at r = 1
// (constant rate), u(R) = 0, u(r, 0) = 0. Nodes s_i = i ds, i = 0..N (u_N = 0 fixed).
struct radial_fv {
  std::size_t N;
  double ds, lnR;
  std::vector<double> u, V;
  radial_fv(double R, std::size_t n) : N(n), ds(std::log(R) / double(n)), lnR(std::log(R)), u(n + 1, 0.0), V(n) {
    V[0] = 0.5 * (std::exp(ds) - 1.0);                   // int_0^{ds/2} e^{2s} ds
    for (std::size_t i = 1; i < N; ++i) V[i] = std::exp(2.0 * i * ds) * std::sinh(ds);
  }
  // theta-scheme step (theta = 1 backward Euler, 0.5 Crank–Nicolson)
  void step(double dt, double theta) {
    const double g = 1.0 / ds;  // conductance between neighbouring nodes (r u_r = u_s)
    std::vector<double> lo(N, 0.0), di(N, 0.0), up(N, 0.0), rhs(N, 0.0);
    for (std::size_t i = 0; i < N; ++i) {
      // explicit part of the flux balance
      double flux = 0.0;
      if (i > 0) flux += g * (u[i - 1] - u[i]);
      flux += g * (u[i + 1] - u[i]);                      // u[N] = 0
      rhs[i] = V[i] * u[i] + (1 - theta) * dt * flux;
      if (i == 0) rhs[i] += dt / lnR;                       // well inflow r u_r = -1/ln R
      di[i] = V[i] + theta * dt * (i > 0 ? 2 * g : g);
      if (i > 0) lo[i] = -theta * dt * g;
      if (i + 1 < N) up[i] = -theta * dt * g;
    }
    thomas(lo, di, up, rhs);
    for (std::size_t i = 0; i < N; ++i) u[i] = rhs[i];
  }
  double at(double R_D) const {
    const double x = std::log(R_D) / ds;
    const std::size_t i = std::min<std::size_t>(std::size_t(x), N - 1);
    const double w = x - double(i);
    return (1 - w) * u[i] + w * u[i + 1];
  }
};
}  // namespace

TEST_CASE("radial eigenvalues for R_De = 14.26 (thesis Table 4-5)") {
  const auto l = a::radial_flow_eigenvalues(R_De, 10);
  const double ref[] = {0.17015, 0.39457, 0.62357, 0.85501, 1.08795,
                        1.32189, 1.55651, 1.79160, 2.02704, 2.26274};
  REQUIRE(l.size() == 10);
  for (int i = 0; i < 10; ++i) CHECK(std::abs(l[i] - ref[i]) < 1e-4);
  // Every root is a zero of the characteristic function and they are spaced ~ pi/(R_De - 1).
  const auto many = a::radial_flow_eigenvalues(R_De, 300);
  for (std::size_t i = 1; i < many.size(); ++i) {
    const double gap = many[i] - many[i - 1];
    CHECK(gap > 0.5 * std::numbers::pi / (R_De - 1));
    CHECK(gap < 1.5 * std::numbers::pi / (R_De - 1));
  }
  CHECK(many.back() - many[many.size() - 2] == doctest::Approx(std::numbers::pi / (R_De - 1)).epsilon(1e-3));
}

TEST_CASE("radial P_D sample values (MODEL.md §10.4)") {
  const a::radial_flow_series s(R_De, 200);
  const double rd[] = {1, 2, 5, 10};
  const double td[] = {1.67, 19.75, 334.97};
  const double ref[3][4] = {{0.362, 0.130, 0.003, 0.000},
                            {0.735, 0.478, 0.172, 0.029},
                            {1.000, 0.739, 0.394, 0.134}};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 4; ++j) {
      INFO("t_D = " << td[i] << ", R_D = " << rd[j]);
      CHECK(std::abs(s.pd(rd[j], td[i]) - ref[i][j]) < 0.005);
      CHECK(std::abs(a::radial_flow_pd(rd[j], td[i], R_De) - ref[i][j]) < 0.005);
    }
}

TEST_CASE("radial P_D: steady state and initial condition") {
  const a::radial_flow_series s(R_De, 200);
  for (double r : {1.0, 1.5, 3.0, 7.0, 14.26}) {
    const double steady = 1.0 - std::log(r) / std::log(R_De);
    CHECK(s.pd(r, 1e4) == doctest::Approx(steady).epsilon(1e-12).scale(1.0));
    CHECK(s.steady_pd(r) == doctest::Approx(steady).epsilon(1e-15).scale(1.0));
    CHECK(s.pd(r, 0.0) == 0.0);
  }
  // Small positive t_D: the series must reproduce the undisturbed initial state away from the well.
  CHECK(std::abs(a::radial_flow_pd(5.0, 1e-3, R_De)) < 1e-3);
  CHECK(std::abs(s.pd(14.26, 10.0)) < 1e-12);  // outer boundary held at P_i
}

TEST_CASE("radial t_D and steady permeability (thesis values)") {
  // thesis: k = 2.44e3 md, R_w = 0.964 m, phi = 0.2, mu = 1 Pa s, c_t = 1e-9 1/Pa, t = 120.03 s -> 1.56
  const double k = 2.44e3 * millidarcy;
  const double td = a::radial_flow_td(k, 120.03, 0.2, 1.0, 1e-9, 0.964);
  CHECK(td == doctest::Approx(1.556).epsilon(0.003));
  CHECK(a::radial_flow_time(td, k, 0.2, 1.0, 1e-9, 0.964) == doctest::Approx(120.03).epsilon(1e-13));
  // thesis steady radial test: q = 2e-5 m^3/s, h = 1 m, dp = 7 - 3.49 MPa, R_e = 13.8 m, R_w = 0.964 m
  const double kr = a::radial_permeability(2e-5, 1.0, 7e6 - 3.49e6, 1.0, 13.8, 0.964);
  CHECK(kr / millidarcy == doctest::Approx(2.445e3).epsilon(1e-3));
}

TEST_CASE("radial P_D agrees with an implicit finite-volume solution") {
  radial_fv fv(R_De, 800);
  const a::radial_flow_series s(R_De, 300);
  struct stage { double until, dt; };
  const stage stages[] = {{0.05, 1e-4}, {2.0, 1e-3}, {20.0, 1e-2}, {335.0, 0.1}};
  const double checks[] = {0.5, 1.67, 19.75, 334.97};
  double t = 0.0;
  int n_steps = 0, next = 0;
  for (const stage& st : stages) {
    while (t < st.until - 1e-12) {
      double h = std::min(st.dt, st.until - t);
      if (next < 4 && t + h > checks[next]) h = checks[next] - t;
      fv.step(h, n_steps < 10 ? 1.0 : 0.5);  // backward-Euler start, then Crank–Nicolson
      t += h;
      ++n_steps;
      if (next < 4 && std::abs(t - checks[next]) < 1e-12) {
        double worst = 0.0;
        for (double r : {1.0, 1.3, 2.0, 3.5, 5.0, 10.0, 13.0})
          worst = std::max(worst, std::abs(fv.at(r) - s.pd(r, checks[next])));
        INFO("t_D = " << checks[next] << ", max |FV - series| = " << worst);
        CHECK(worst < 0.01);
        ++next;
      }
    }
  }
  CHECK(next == 4);
}

TEST_CASE("radial flow: bad input names the parameter") {
  auto msg = [](auto&& f) {
    try { f(); } catch (const hfdem::invalid_parameter& e) { return std::string(e.what()); }
    return std::string("no throw");
  };
  CHECK(msg([] { a::radial_flow_eigenvalues(0.9, 5); }).find("R_De") != std::string::npos);
  CHECK(msg([] { a::radial_flow_series(14.0, 10).pd(20.0, 1.0); }).find("R_D") != std::string::npos);
  CHECK(msg([] { a::radial_flow_series(14.0, 10).pd(2.0, -1.0); }).find("t_D") != std::string::npos);
  CHECK(msg([] { a::radial_permeability(1e-5, 1, 1e6, 1, 0.5, 1.0); }).find("outer_radius") != std::string::npos);
  CHECK(msg([] { a::radial_flow_td(1e-12, 1, 1.5, 1, 1e-9, 1); }).find("porosity") != std::string::npos);
}
