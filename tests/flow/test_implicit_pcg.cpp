// SPDX-License-Identifier: MIT
// implicit_solver's preconditioned conjugate gradients (implicit_method::pcg, the default,
// preconditioned by the diagonal; implicit_method::pcg_ldlt, by an earlier step's LDL^T factor)
// against its direct LDL^T solve: the same pressures within the tolerance's bound, the ledger
// balanced, a step that does not converge falls back to the direct solve and reports it, the
// factor is reused while the matrix changes little and its restored copy continues bit for bit.
#include <doctest/doctest.h>

#include <hfdem/flow/aperture/residual_closure.hpp>
#include <hfdem/flow/explicit_solver.hpp>
#include <hfdem/flow/implicit_solver.hpp>
#include <hfdem/flow/flow_state.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <utility>
#include <vector>

#include "flow/packing.hpp"

using namespace hfdem::flow;
using flow_fixture::v2;

namespace {
using net_t = domain_network<double>;

// Jittered hex packing with residual-closure apertures from random normal forces, drained
// boundary at 0, one injecting domain and one fixed-pressure domain.
struct pcg_case {
  flow_fixture::packing p = flow_fixture::hex_patch(30, 26, 1e-3, 0.03, 5);
  net_t net{std::span<const v2>(p.x), std::span<const double>(p.r), std::span<const edge>(p.e)};
  flow_state<double> st{net, {.bulk_modulus = 2e9, .viscosity = 1e-3, .pressure_floor = false}, 1e5};
  pcg_case() {
    std::vector<aperture_input<double>> in(p.e.size());
    hfdem::rng g(9);
    for (auto& a : in) a.normal_force = hfdem::uniform(g, 0, 2000);
    update_conductances<residual_closure>(net, st, {.residual_aperture = 1e-6, .half_closure_force = 500, .tension_multiplier = 1},
                                          std::span<const aperture_input<double>>(in), std::span<const v2>(p.x),
                                          std::span<const double>(p.r));
    st.source[net.num_domains() / 2] = 1e-9;
    st.fixed[net.num_domains() / 3] = 1;
    st.pressure[net.num_domains() / 3] = 3e6;
  }
  double dt(double factor) const { return factor * explicit_solver<double>().critical_dt(net, st); }
};

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}
}  // namespace

// Largest pressure change of the reference step (p0 -> ref) and largest difference of the
// tested solve from the reference.
inline std::pair<double, double> step_change_and_difference(const std::vector<double>& p0,
                                                            const std::vector<double>& ref,
                                                            const std::vector<double>& other) {
  double change = 0, diff = 0;
  for (std::size_t d = 0; d < p0.size(); ++d) {
    change = std::max(change, std::abs(ref[d] - p0[d]));
    diff = std::max(diff, std::abs(other[d] - ref[d]));
  }
  return {change, diff};
}

TEST_CASE("implicit pcg: each step's pressure change equals the direct solve's within 1e-6 of it (tolerance 1e-8)") {
  pcg_case c;
  implicit_solver<double> cg({.method = implicit_method::pcg, .tolerance = 1e-8});
  implicit_solver<double> lu({.method = implicit_method::direct});
  // dt = 20 explicit critical steps: condition number ~ 80 (file comment of implicit_solver.hpp),
  // so |x - x*| <= sqrt(kappa) tolerance |dx| in the energy norm, well inside 1e-6
  const double dt = c.dt(20);
  flow_state<double> a = c.st;
  for (int n = 0; n < 30; ++n) {
    flow_state<double> b = a;
    const std::vector<double> p0 = a.pressure;
    lu.step(c.net, a, dt);
    cg.step(c.net, b, dt);
    const auto [change, diff] = step_change_and_difference(p0, a.pressure, b.pressure);
    REQUIRE(change > 0);
    CHECK(diff <= 1e-6 * change);
    CHECK(cg.stats().last_iterations > 0);
    CHECK_FALSE(cg.stats().last_fallback);
    CHECK(std::abs(b.ledger.imbalance()) <= 1e-9 * b.ledger.scale());
  }
  CHECK(cg.stats().steps == 30);
  CHECK(cg.stats().fallbacks == 0);
  CHECK(lu.stats().cg_iterations == 0);
}

TEST_CASE("implicit pcg: a step that does not converge within max_iterations falls back to the direct solve and says so") {
  pcg_case c;
  implicit_solver<double> cg({.method = implicit_method::pcg, .tolerance = 1e-12, .max_iterations = 2});
  implicit_solver<double> lu({.method = implicit_method::direct});
  flow_state<double> a = c.st, b = c.st;
  const double dt = c.dt(1e4);   // stiff: far more than two iterations
  lu.step(c.net, a, dt);
  cg.step(c.net, b, dt);
  CHECK(cg.stats().fallbacks == 1);
  CHECK(cg.stats().last_fallback);
  CHECK(cg.stats().last_iterations == 2);
  CHECK(same_bits(a.pressure, b.pressure));   // the direct solve's pressures, bit for bit
  // the next, converging step clears the flag
  implicit_solver<double> loose({.method = implicit_method::pcg, .tolerance = 1e-3, .max_iterations = 1000});
  loose.step(c.net, b, c.dt(2));
  CHECK_FALSE(loose.stats().last_fallback);
  CHECK(loose.stats().fallbacks == 0);
}

TEST_CASE("implicit pcg: nothing to do when the last pressures already solve the step") {
  // a closed network at uniform pressure, no source, no volume change: r0 = 0
  pcg_case c;
  c.st.fixed.assign(c.st.fixed.size(), 0);
  c.st.source.assign(c.st.source.size(), 0.0);
  c.st.pressure.assign(c.st.pressure.size(), 0.0);
  implicit_solver<double> cg;
  cg.step(c.net, c.st, c.dt(5));
  CHECK(cg.stats().last_iterations == 0);
  CHECK(std::all_of(c.st.pressure.begin(), c.st.pressure.end(), [](double p) { return p == 0; }));
}

TEST_CASE("implicit_params are validated") {
  CHECK_THROWS_AS(implicit_solver<double>({.tolerance = 0}), hfdem::invalid_parameter);
  CHECK_THROWS_AS(implicit_solver<double>({.tolerance = 1e-2}), hfdem::invalid_parameter);
  CHECK_THROWS_AS(implicit_solver<double>({.tolerance = std::nan("")}), hfdem::invalid_parameter);
  CHECK_THROWS_AS(implicit_solver<double>({.max_iterations = 0}), hfdem::invalid_parameter);
  CHECK_THROWS_AS(implicit_solver<double>({.refactor_iterations = 0}), hfdem::invalid_parameter);
  CHECK_NOTHROW(implicit_solver<double>({.tolerance = 1e-3, .max_iterations = 1}));
  CHECK_NOTHROW(implicit_solver<double>({.refactor_iterations = 1}));
}

namespace {
// Scales every conductance by 1 + amplitude u, u uniform in [-1, 1] (the matrix of the next step
// differs from the factorised one by up to that ratio per pipe).
void perturb(flow_state<double>& st, hfdem::rng& g, double amplitude) {
  for (double& c : st.conductance) c *= 1 + amplitude * hfdem::uniform(g, -1, 1);
}
}  // namespace

TEST_CASE("implicit pcg_ldlt: conductances changing 2 % per step reuse the factor, pressures as the direct solve's") {
  pcg_case c;
  implicit_solver<double> cg({.method = implicit_method::pcg_ldlt, .tolerance = 1e-8});
  implicit_solver<double> lu({.method = implicit_method::direct});
  REQUIRE(implicit_solver<double>().parameters().method == implicit_method::pcg);   // the default
  const double dt = c.dt(20);
  flow_state<double> a = c.st;
  hfdem::rng g(3);
  for (int n = 0; n < 30; ++n) {
    perturb(a, g, 0.02);
    if (n == 15) a.fixed[c.net.num_domains() / 4] = 1;   // a new Dirichlet row on the old factor
    flow_state<double> b = a;
    const std::vector<double> p0 = a.pressure;
    lu.step(c.net, a, dt);
    cg.step(c.net, b, dt);
    const auto [change, diff] = step_change_and_difference(p0, a.pressure, b.pressure);
    REQUIRE(change > 0);
    // M^-1 A has its spectrum in [1 - 2a, 1 + 2a] x the drift since the factorisation, so
    // the error bound is the tolerance's (file comment), far inside 1e-6
    CHECK(diff <= 1e-6 * change);
    CHECK_FALSE(cg.stats().last_fallback);
    CHECK(std::abs(b.ledger.imbalance()) <= 1e-9 * b.ledger.scale());
    a = b;   // both continue from the pcg_ldlt state
  }
  CHECK(cg.stats().fallbacks == 0);
  // the first step factorises; with the drift of 2 % per step (a random walk) the factor is
  // reused for about three steps (11 factorisations in 30 steps measured): at most every second
  CHECK(cg.stats().factorisations >= 1);
  CHECK(cg.stats().factorisations <= 15);
  CHECK(cg.stats().cg_iterations > 0);
  CHECK(lu.stats().factorisations == 30);
}

TEST_CASE("implicit pcg_ldlt: a step not converged within refactor_iterations factorises and equals the direct solve") {
  pcg_case c;
  implicit_solver<double> cg({.method = implicit_method::pcg_ldlt, .tolerance = 1e-10, .refactor_iterations = 2});
  implicit_solver<double> lu({.method = implicit_method::direct});
  const double dt = c.dt(20);
  hfdem::rng g(4);
  cg.step(c.net, c.st, dt);   // no factor yet: factorise
  CHECK(cg.stats().factorisations == 1);
  CHECK(cg.stats().last_iterations == 0);
  perturb(c.st, g, 0.9);   // conductances x 0.1 .. 1.9: more than two iterations on the old factor
  flow_state<double> a = c.st;
  cg.step(c.net, c.st, dt);
  lu.step(c.net, a, dt);
  CHECK(cg.stats().factorisations == 2);
  CHECK(cg.stats().last_iterations == 2);
  CHECK_FALSE(cg.stats().last_fallback);
  CHECK(same_bits(a.pressure, c.st.pressure));   // the direct solve's pressures, bit for bit
  cg.step(c.net, c.st, dt);   // the same matrix: the new factor is exact, one iteration at most
  CHECK(cg.stats().factorisations == 2);
  CHECK(cg.stats().last_iterations <= 1);
}

TEST_CASE("implicit pcg_ldlt: a solver given another's factor_values() continues bit for bit") {
  pcg_case c;
  const double dt = c.dt(20);
  hfdem::rng g(5);
  const implicit_params<double> ldlt{.method = implicit_method::pcg_ldlt};
  implicit_solver<double> first(ldlt);
  for (int n = 0; n < 3; ++n) {
    perturb(c.st, g, 0.02);
    first.step(c.net, c.st, dt);
  }
  REQUIRE_FALSE(first.factor_values().empty());
  implicit_solver<double> second(ldlt);   // the restart (flow/coupling_checkpoint.hpp)
  second.restore_factor(std::vector<double>(first.factor_values().begin(), first.factor_values().end()));
  flow_state<double> a = c.st, b = c.st;
  const auto iterations_before = first.stats().cg_iterations, factorisations_before = first.stats().factorisations;
  for (int n = 0; n < 3; ++n) {
    perturb(a, g, 0.02);
    b.conductance = a.conductance;
    first.step(c.net, a, dt);
    second.step(c.net, b, dt);
    CHECK(same_bits(a.pressure, b.pressure));
  }
  CHECK(second.stats().cg_iterations == first.stats().cg_iterations - iterations_before);
  CHECK(second.stats().factorisations == first.stats().factorisations - factorisations_before);
  // a factor of another pattern is refused by name at the next step
  implicit_solver<double> wrong(ldlt);
  wrong.restore_factor(std::vector<double>(3, 1.0));
  CHECK_THROWS_AS(wrong.step(c.net, b, dt), hfdem::invalid_parameter);
}
