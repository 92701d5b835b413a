// SPDX-License-Identifier: MIT
// Tests of analysis/breakdown_criteria.hpp: Kirsch boundary conditions, far field and
// equilibrium (checked by finite differences), and the relations between the criteria.
#include <doctest/doctest.h>

#include <cmath>
#include <numbers>
#include <string>

#include <hfdem/analysis/breakdown_criteria.hpp>

namespace a = hfdem::analysis;

namespace {
const a::kirsch_params base{.radius = 0.005, .well_pressure = 4e6, .sigma_H = 13.79e6, .sigma_h = 6.89e6};

struct cart { double xx, yy, xy; };
cart to_cartesian(const a::polar_stress& s, double th) {
  const double c = std::cos(th), n = std::sin(th);
  return {s.rr * c * c + s.tt * n * n - 2 * s.rt * n * c,
          s.rr * n * n + s.tt * c * c + 2 * s.rt * n * c,
          (s.rr - s.tt) * n * c + s.rt * (c * c - n * n)};
}
}  // namespace

TEST_CASE("Kirsch: wall values") {
  for (double th = 0.0; th < 2 * std::numbers::pi; th += 0.37) {
    const auto s = a::kirsch_stress(base, base.radius, th);
    const double hoop = base.sigma_H + base.sigma_h - 2 * (base.sigma_H - base.sigma_h) * std::cos(2 * th) -
                        base.well_pressure;
    CHECK(s.tt == doctest::Approx(hoop).epsilon(1e-12));
    CHECK(s.rr == doctest::Approx(base.well_pressure).epsilon(1e-12));  // fluid pressure on the wall
    CHECK(std::abs(s.rt) < 1e-6);                                       // traction-free in shear
  }
  // Minimum hoop stress at theta = 0 (fracture plane contains sigma_H).
  const double min_hoop = a::kirsch_min_wall_hoop_stress(base);
  CHECK(min_hoop == doctest::Approx(3 * 6.89e6 - 13.79e6 - 4e6));
  CHECK(a::kirsch_stress(base, base.radius, 0.0).tt == doctest::Approx(min_hoop));
  CHECK(a::kirsch_stress(base, base.radius, std::numbers::pi).tt == doctest::Approx(min_hoop));
  for (double th = 0.05; th < std::numbers::pi; th += 0.1) CHECK(a::kirsch_stress(base, base.radius, th).tt > min_hoop);
  // Maximum 3 sigma_H - sigma_h - P_w at theta = pi/2.
  CHECK(a::kirsch_stress(base, base.radius, std::numbers::pi / 2).tt == doctest::Approx(3 * 13.79e6 - 6.89e6 - 4e6));
}

TEST_CASE("Kirsch: far field recovers sigma_H along x and sigma_h along y") {
  const double r = 1e4 * base.radius;
  for (double th = 0.0; th < 2 * std::numbers::pi; th += 0.41) {
    const cart c = to_cartesian(a::kirsch_stress(base, r, th), th);
    CHECK(c.xx == doctest::Approx(base.sigma_H).epsilon(1e-6));
    CHECK(c.yy == doctest::Approx(base.sigma_h).epsilon(1e-6));
    CHECK(std::abs(c.xy) < 1e-6 * base.sigma_H);
  }
  // On theta = pi/2 the hoop direction is x: sigma_tt -> sigma_H, sigma_rr -> sigma_h.
  const auto s = a::kirsch_stress(base, r, std::numbers::pi / 2);
  CHECK(s.tt == doctest::Approx(base.sigma_H).epsilon(1e-6));
  CHECK(s.rr == doctest::Approx(base.sigma_h).epsilon(1e-6));
}

TEST_CASE("Kirsch: the field satisfies polar equilibrium (finite differences)") {
  // d(s_rr)/dr + (1/r) d(t_rt)/dth + (s_rr - s_tt)/r = 0
  // d(t_rt)/dr + (1/r) d(s_tt)/dth + 2 t_rt/r = 0
  const double hr = 1e-7, ht = 1e-6;
  for (double r : {1.2 * base.radius, 2.0 * base.radius, 5.0 * base.radius}) {
    for (double th : {0.3, 1.1, 2.5, 4.0}) {
      const auto c = a::kirsch_stress(base, r, th);
      const auto rp = a::kirsch_stress(base, r + hr, th), rm = a::kirsch_stress(base, r - hr, th);
      const auto tp = a::kirsch_stress(base, r, th + ht), tm = a::kirsch_stress(base, r, th - ht);
      const double e1 = (rp.rr - rm.rr) / (2 * hr) + (tp.rt - tm.rt) / (2 * ht) / r + (c.rr - c.tt) / r;
      const double e2 = (rp.rt - rm.rt) / (2 * hr) + (tp.tt - tm.tt) / (2 * ht) / r + 2 * c.rt / r;
      const double scale = base.sigma_H / r;  // size of each term
      CHECK(std::abs(e1) < 1e-5 * scale);
      CHECK(std::abs(e2) < 1e-5 * scale);
    }
  }
}

TEST_CASE("breakdown criteria") {
  const a::breakdown_params p{.sigma_H = 13.79e6, .sigma_h = 6.89e6, .tensile_strength = 4e6};
  const double hw = a::hubbert_willis(p);
  CHECK(hw == doctest::Approx(3 * 6.89e6 - 13.79e6 + 4e6));
  // Hubbert–Willis = the well pressure that brings the minimum Kirsch wall hoop stress to -T.
  const a::kirsch_params k{.radius = 0.005, .well_pressure = hw, .sigma_H = p.sigma_H, .sigma_h = p.sigma_h};
  CHECK(a::kirsch_min_wall_hoop_stress(k) == doctest::Approx(-p.tensile_strength));
  // Isotropic: 2 sigma + T (thesis Fig 7-3 intercept reading).
  const a::breakdown_params iso{.sigma_H = 10e6, .sigma_h = 10e6, .tensile_strength = 3e6};
  CHECK(a::hubbert_willis(iso) == doctest::Approx(2 * 10e6 + 3e6));
  // Haimson–Fairhurst with eta = 0 and P_0 = 0 is half of Hubbert–Willis.
  CHECK(a::haimson_fairhurst(p, 0.0) == doctest::Approx(0.5 * hw));
  // eta from alpha and nu
  CHECK(a::poroelastic_eta(1.0, 0.25) == doctest::Approx(1.0 / 3.0));
  CHECK(a::poroelastic_eta(1.0, 0.5) == doctest::Approx(0.0));
  CHECK(a::poroelastic_eta(0.0, 0.2) == doctest::Approx(0.0));
  CHECK(a::biot_coefficient(1e-11, 4e-11) == doctest::Approx(0.75));
  // With pore pressure: the full Haimson–Fairhurst expression (thesis eq. 2-2).
  const a::breakdown_params wet{.sigma_H = 20e6, .sigma_h = 12e6, .tensile_strength = 5e6, .pore_pressure = 3e6};
  const double eta = 0.3;
  CHECK(a::haimson_fairhurst(wet, eta) ==
        doctest::Approx((3 * 12e6 - 20e6 + 5e6 - 2 * eta * 3e6) / (2 * (1 - eta))));
  // Detournay–Cheng bounds: h = 0 -> Hubbert–Willis, h = 1 -> Haimson–Fairhurst, monotone between.
  CHECK(a::detournay_cheng(wet, eta, 0.0) == doctest::Approx(a::hubbert_willis(wet)));
  CHECK(a::detournay_cheng(wet, eta, 1.0) == doctest::Approx(a::haimson_fairhurst(wet, eta)));
  double prev = a::detournay_cheng(wet, eta, 0.0);
  for (double h = 0.1; h <= 1.0; h += 0.1) {
    const double v = a::detournay_cheng(wet, eta, h);
    CHECK(v < prev);
    prev = v;
  }
}

TEST_CASE("breakdown criteria: bad input names the parameter") {
  auto msg = [](auto&& f) {
    try { f(); } catch (const hfdem::invalid_parameter& e) { return std::string(e.what()); }
    return std::string("no throw");
  };
  CHECK(msg([] { a::hubbert_willis({.sigma_H = 5e6, .sigma_h = 6e6}); }).find("sigma_h") != std::string::npos);
  CHECK(msg([] { a::hubbert_willis({.sigma_H = 5e6, .sigma_h = 4e6, .tensile_strength = -1}); }).find("tensile_strength") != std::string::npos);
  CHECK(msg([] { a::haimson_fairhurst({.sigma_H = 5e6, .sigma_h = 4e6}, 0.7); }).find("eta") != std::string::npos);
  CHECK(msg([] { a::poroelastic_eta(1.2, 0.2); }).find("biot_alpha") != std::string::npos);
  CHECK(msg([] { a::poroelastic_eta(1.0, 0.6); }).find("poisson") != std::string::npos);
  CHECK(msg([] { a::kirsch_stress({.radius = -1.0}, 1.0, 0.0); }).find("radius") != std::string::npos);
  CHECK(msg([] { a::kirsch_stress({.radius = 1.0}, 0.5, 0.0); }).find("'r'") != std::string::npos);
  CHECK(msg([] { a::detournay_cheng({.sigma_H = 5e6, .sigma_h = 4e6}, 0.2, 2.0); }).find("'h'") != std::string::npos);
}
