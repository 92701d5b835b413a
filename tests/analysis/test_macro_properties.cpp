// SPDX-License-Identifier: MIT
// Tests of analysis/macro_properties.hpp on synthetic curves with known moduli, exact
// Mohr–Coulomb data, the tensile-strength formulas and input validation.
#include <doctest/doctest.h>
#include "support/invalid_input.hpp"

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include <hfdem/analysis/macro_properties.hpp>
#include <hfdem/core/random.hpp>

namespace a = hfdem::analysis;

namespace {
constexpr double E_ref = 20e9, nu_ref = 0.25;
constexpr double eps_lin = 1.6e-3, eps_peak = 2.0e-3;

// Linear to 32 MPa, hardening at E/10 to the peak (32.8 MPa at 2e-3), softening at -E after.
// Lateral strain -nu eps_1 on the linear branch, dilating faster beyond it.
struct curve { std::vector<double> e1, e2, s1; };
curve synthetic(double stress_noise, double strain_noise, std::uint64_t seed) {
  hfdem::rng g(seed);
  curve c;
  for (int i = 0; i <= 560; ++i) {
    const double e = i * 5e-6;
    double s, l;
    if (e <= eps_lin) { s = E_ref * e; l = -nu_ref * e; }
    else if (e <= eps_peak) { s = E_ref * eps_lin + 0.1 * E_ref * (e - eps_lin); l = -nu_ref * e - 2.0 * (e - eps_lin); }
    else { s = E_ref * eps_lin + 0.1 * E_ref * (eps_peak - eps_lin) - E_ref * (e - eps_peak); l = -nu_ref * e - 2.0 * (e - eps_lin); }
    c.e1.push_back(e);
    c.s1.push_back(s + stress_noise * hfdem::standard_normal(g));
    c.e2.push_back(l + strain_noise * hfdem::standard_normal(g));
  }
  return c;
}

using hfdem::test::message_of;
}  // namespace

TEST_CASE("peak stress and elastic moduli on a noise-free bilinear curve") {
  const curve c = synthetic(0, 0, 1);
  const auto pk = a::peak_stress(c.s1);
  CHECK(pk.value == doctest::Approx(32.8e6));
  CHECK(pk.index == 400);
  const auto f = a::elastic_moduli(c.e1, c.e2, c.s1);  // default 20 %–60 %, plane stress
  CHECK(f.young_2d == doctest::Approx(E_ref).epsilon(1e-9));
  CHECK(f.poisson_2d == doctest::Approx(nu_ref).epsilon(1e-9));
  CHECK(f.young == doctest::Approx(E_ref).epsilon(1e-9));
  CHECK(f.poisson == doctest::Approx(nu_ref).epsilon(1e-9));
  CHECK(f.peak_index == 400);
  // 20 %..60 % of 32.8 MPa = 6.56..19.68 MPa -> strains 3.28e-4..9.84e-4 -> samples 66..196
  CHECK(f.points == 131);
  // Plane strain reading: nu = 0.25/1.25 = 0.2, E = E2D * 1.5/1.5625 = 0.96 E2D = E2D (1 - nu^2)
  const auto ps = a::elastic_moduli(c.e1, c.e2, c.s1, {.convention = a::plane_convention::plane_strain});
  CHECK(ps.poisson == doctest::Approx(0.2).epsilon(1e-9));
  CHECK(ps.young == doctest::Approx(19.2e9).epsilon(1e-9));
  CHECK(ps.young == doctest::Approx(ps.young_2d * (1 - ps.poisson * ps.poisson)).epsilon(1e-12));
  // A window reaching into the hardening branch lowers the fitted modulus: the window matters.
  const auto wide = a::elastic_moduli(c.e1, c.e2, c.s1, {.lower_fraction = 0.2, .upper_fraction = 0.99});
  CHECK(wide.young_2d < 0.99 * E_ref);
  CHECK(wide.poisson_2d > 1.01 * nu_ref);
}

TEST_CASE("elastic moduli with noise from hfdem::rng") {
  for (std::uint64_t seed : {7u, 8u, 9u}) {
    const curve c = synthetic(0.05e6, 1e-7, seed);  // 0.15 % of peak in stress
    const auto f = a::elastic_moduli(c.e1, c.e2, c.s1);
    CHECK(f.young_2d == doctest::Approx(E_ref).epsilon(0.01));
    CHECK(f.poisson_2d == doctest::Approx(nu_ref).epsilon(0.02));
  }
}

TEST_CASE("Mohr–Coulomb fit recovers c and phi exactly") {
  const double c = 17.4e6, phi = 44.3 * std::numbers::pi / 180.0;
  const double q = (1 + std::sin(phi)) / (1 - std::sin(phi));
  const double C0 = 2 * c * std::sqrt(q);
  const std::vector<double> s3 = {0, 10e6, 15e6, 20e6, 25e6};
  std::vector<double> s1;
  for (double x : s3) s1.push_back(C0 + q * x);
  const auto f = a::fit_mohr_coulomb(s3, s1);
  CHECK(f.cohesion == doctest::Approx(c).epsilon(1e-6));
  CHECK(std::abs(f.friction_angle_deg - 44.3) < 1e-6);
  CHECK(f.c0 == doctest::Approx(C0).epsilon(1e-9));
  CHECK(f.q == doctest::Approx(q).epsilon(1e-9));
  CHECK(f.r_squared == doctest::Approx(1.0).epsilon(1e-12));
  // Same c, phi from the alternative form c = C0 (1 - sin phi)/(2 cos phi).
  const double sphi = std::sin(f.friction_angle_deg * std::numbers::pi / 180);
  CHECK(f.c0 * (1 - sphi) / (2 * std::cos(f.friction_angle_deg * std::numbers::pi / 180)) ==
        doctest::Approx(f.cohesion).epsilon(1e-12));
  // Scattered peaks: R^2 < 1.
  std::vector<double> s1n = s1;
  s1n[1] += 3e6;
  s1n[3] -= 3e6;
  CHECK(a::fit_mohr_coulomb(s3, s1n).r_squared < 0.999);
}

TEST_CASE("tensile strengths and mean_sd") {
  CHECK(a::brazilian_tensile_strength(15e3, 0.05) == doctest::Approx(190985.93).epsilon(1e-7));
  CHECK(a::brazilian_tensile_strength(15e3, 0.05, 0.5) == doctest::Approx(2 * 190985.93).epsilon(1e-7));
  CHECK(a::direct_tensile_strength(1e4, 0.05) == doctest::Approx(2e5));
  const std::vector<double> v = {1, 2, 3, 4, 5};
  const auto m = a::mean_sd(v);
  CHECK(m.mean == doctest::Approx(3.0));
  CHECK(m.sd == doctest::Approx(std::sqrt(2.5)));  // sample sd (n - 1)
  CHECK(m.n == 5);
}

TEST_CASE("flattened Brazilian disc: Wang et al. factor against the round disc and Hondros' arc load") {
  CHECK(a::flattened_brazilian_factor(0) == 1.0);
  CHECK(a::brazilian_tensile_strength(15e3, 0.05, 1.0, 0) == a::brazilian_tensile_strength(15e3, 0.05));
  // Independent check: Hondros' centre stress for a radial load over the arc 2a,
  // 2F/(pi D t) (sin 2a - a) / a, agrees with the flats' factor to second order in a.
  const double pi = 3.14159265358979323846;
  double last = 1.0;
  for (double deg : {2.0, 10.0, 20.0, 30.0}) {
    const double al = 0.5 * deg * pi / 180, hondros = (std::sin(2 * al) - al) / al;
    const double k = a::flattened_brazilian_factor(deg);
    CHECK(k < last);  // wider flats spread the load: the centre stress per unit force falls
    CHECK(k == doctest::Approx(hondros).epsilon(deg <= 20 ? 1e-3 : 4e-3));
    last = k;
  }
  CHECK(a::flattened_brazilian_factor(20) == doctest::Approx(0.9603).epsilon(2e-4));
  CHECK(a::brazilian_tensile_strength(15e3, 0.05, 1.0, 20) ==
        doctest::Approx(0.9603 * 190985.93).epsilon(2e-4));
  CHECK(message_of([] { a::flattened_brazilian_factor(61); }).find("loading_angle") != std::string::npos);
  CHECK(message_of([] { a::flattened_brazilian_factor(-1); }).find("loading_angle") != std::string::npos);
}

TEST_CASE("macro properties: bad input names the parameter") {
  const curve c = synthetic(0, 0, 1);
  CHECK(message_of([&] { a::elastic_moduli(c.e1, c.e2, c.s1, {.lower_fraction = 0.6, .upper_fraction = 0.2}); })
            .find("upper_fraction") != std::string::npos);
  CHECK(message_of([&] { a::elastic_moduli(c.e1, c.e2, c.s1, {.lower_fraction = 0.0}); })
            .find("lower_fraction") != std::string::npos);
  CHECK(message_of([&] { a::elastic_moduli(c.e1, c.e2, c.s1, {.upper_fraction = 1.0}); })
            .find("upper_fraction") != std::string::npos);
  const std::vector<double> one = {1.0};
  CHECK(message_of([&] { a::elastic_moduli(one, one, one); }).find("axial_stress") != std::string::npos);
  const std::vector<double> shortv(c.e1.begin(), c.e1.begin() + 10);
  CHECK(message_of([&] { a::elastic_moduli(shortv, c.e2, c.s1); }).find("axial_strain") != std::string::npos);
  // a window holding a single sample
  const std::vector<double> e = {0, 1e-3, 2e-3}, l = {0, -1e-4, -2e-4}, s = {0, 5e6, 20e6};
  CHECK(message_of([&] { a::elastic_moduli(e, l, s, {.lower_fraction = 0.1, .upper_fraction = 0.5}); })
            .find("axial_stress") != std::string::npos);
  CHECK(message_of([&] { a::fit_mohr_coulomb(one, one); }).find("sigma_3") != std::string::npos);
  CHECK(message_of([] { a::brazilian_tensile_strength(1e3, -0.05); }).find("diameter") != std::string::npos);
  CHECK(message_of([] { a::direct_tensile_strength(1e3, 0.0); }).find("width") != std::string::npos);
  CHECK(message_of([&] { a::mean_sd(one); }).find("values") != std::string::npos);
}
