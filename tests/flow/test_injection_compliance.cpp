// SPDX-License-Identifier: MIT
// Extra per-domain storage of the implicit solver (implicit_solver::set_extra_compliance):
// analytic decay and ramp with the storage V / K_f + C, exact ledger, bit-identical default (the
// injection-system compliance of the hydraulic-fracturing experiment built on it:
// tests/scenarios/test_hf_scheme.cpp).
#include <doctest/doctest.h>

#include <hfdem/flow/implicit_solver.hpp>
#include <hfdem/flow/flow_state.hpp>

#include <cmath>
#include <vector>

#include "flow/packing.hpp"

using namespace hfdem::flow;
using flow_fixture::v2;

namespace {
using net_t = domain_network<double>;

// Two triangles sharing edge 0-1: one internal pipe, sealed outer boundary, V1 != V2.
struct two_domains {
  flow_fixture::packing p;
  net_t net;
  flow_state<double> st;
  static flow_fixture::packing make() {
    flow_fixture::packing p;
    p.x = {v2(0, 0), v2(2, 0), v2(1, 1.8), v2(1.2, -2.6)};
    p.r = {1, 1, 1, 1};
    p.e = {{0, 1}, {0, 2}, {1, 2}, {0, 3}, {1, 3}};
    return p;
  }
  explicit two_domains(bool floor = false)
      : p(make()),
        net(std::span<const v2>(p.x), std::span<const double>(p.r), std::span<const edge>(p.e), network_params<double>{},
            sealed_boundary{}),
        st(net, {.bulk_modulus = 1e9, .viscosity = 1e-3, .pressure_floor = floor}) {
    REQUIRE(net.num_domains() == 2);
    set_uniform_aperture<cubic_law>(net, st, 1e-4, std::span<const double>(p.r));
  }
};


}  // namespace

TEST_CASE("implicit solver, extra compliance: decay with storage V/K_f + C, ramp Q / (V/K_f + C), exact ledger") {
  two_domains c;
  const double kf = c.st.fluid.bulk_modulus, cp = c.st.conductance[0];
  const std::vector<double> extra{3 * c.net.volume(0) / kf, 0.5 * c.net.volume(1) / kf};
  const double s0 = c.net.volume(0) / kf + extra[0], s1 = c.net.volume(1) / kf + extra[1];
  implicit_solver<double> s;
  s.set_extra_compliance(extra);
  CHECK(s.extra_compliance().size() == 2);
  SUBCASE("decay: dP_n = dP_0 (1 + lambda h)^-n, lambda = C_p (1/S_0 + 1/S_1); S_0 P_0 + S_1 P_1 conserved") {
    c.st.pressure = {2e6, 1e6};
    const double lambda = cp * (1 / s0 + 1 / s1), h = 0.1 / lambda;
    const double stored = s0 * 2e6 + s1 * 1e6;
    for (int n = 0; n < 30; ++n) s.step(c.net, c.st, h);
    CHECK(c.st.pressure[0] - c.st.pressure[1] == doctest::Approx(1e6 * std::pow(1 + lambda * h, -30)).epsilon(1e-9));
    CHECK(s0 * c.st.pressure[0] + s1 * c.st.pressure[1] == doctest::Approx(stored).epsilon(1e-12));
    CHECK(std::abs(c.st.ledger.compressed) < 1e-12 * stored);   // closed: the ledger's storage nets to zero
  }
  SUBCASE("ramp: a source Q fills S_0 + S_1: sum S_d dP_d = Q t, and the ledger's storage includes C dP") {
    c.st.source = {1e-6, 0};
    for (int n = 0; n < 10; ++n) s.step(c.net, c.st, 0.5);
    CHECK(s0 * c.st.pressure[0] + s1 * c.st.pressure[1] == doctest::Approx(1e-6 * 5).epsilon(1e-12));
    CHECK(c.st.ledger.compressed == doctest::Approx(1e-6 * 5).epsilon(1e-12));
    CHECK(std::abs(c.st.ledger.imbalance()) < 1e-12 * c.st.ledger.scale());
  }
  SUBCASE("the P >= 0 floor books (V/K_f + C) (0 - P): the ledger still balances") {
    two_domains f(true);
    implicit_solver<double> sf;
    sf.set_extra_compliance(extra);
    f.st.source = {-1e-6, 0};   // draining domain 0 below zero
    sf.step(f.net, f.st, 1.0);
    CHECK(f.st.pressure[0] == 0.0);
    CHECK(sf.floor_added()[0] > 0);
    CHECK(std::abs(f.st.ledger.imbalance()) < 1e-12 * f.st.ledger.scale());
  }
}

TEST_CASE("implicit solver, extra compliance: empty = bit-identical to the plain solver; bad input throws") {
  two_domains a, b;
  a.st.pressure = b.st.pressure = {2e6, 1e6};
  a.st.source = b.st.source = {1e-7, 0};
  implicit_solver<double> plain, cleared;
  cleared.set_extra_compliance(std::vector<double>{1e-15, 1e-15});
  cleared.set_extra_compliance(std::span<const double>{});   // removed again
  for (int n = 0; n < 5; ++n) {
    plain.step(a.net, a.st, 0.01);
    cleared.step(b.net, b.st, 0.01);
  }
  CHECK(a.st.pressure[0] == b.st.pressure[0]);
  CHECK(a.st.pressure[1] == b.st.pressure[1]);
  CHECK(a.st.ledger.compressed == b.st.ledger.compressed);
  implicit_solver<double> s;
  CHECK_THROWS_WITH_AS(s.set_extra_compliance(std::vector<double>{1e-15, -1e-15}), doctest::Contains("extra_compliance"),
                       hfdem::invalid_parameter);
  s.set_extra_compliance(std::vector<double>{1e-15});   // one entry, two domains
  CHECK_THROWS_WITH_AS(s.step(a.net, a.st, 0.01), doctest::Contains("extra_compliance"), hfdem::invalid_parameter);
}
