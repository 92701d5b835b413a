// SPDX-License-Identifier: MIT
// Positive and negative compile-time checks of the flow concepts (STYLE C3).
#include <doctest/doctest.h>

#include <hfdem/flow/aperture/constant_aperture.hpp>
#include <hfdem/flow/aperture/per_class.hpp>
#include <hfdem/flow/aperture/residual_closure.hpp>
#include <hfdem/flow/concepts.hpp>
#include <hfdem/flow/cubic_law.hpp>
#include <hfdem/flow/explicit_solver.hpp>
#include <hfdem/flow/implicit_solver.hpp>

namespace f = hfdem::flow;

namespace {
struct no_params { static double aperture(int, const f::aperture_input<double>&) { return 1; } };
struct no_validate {
  struct params { double w = 1; };
  static double aperture(const params& p, const f::aperture_input<double>&) { return p.w; }
};
struct wrong_signature {
  struct params { void validate() const {} };
  static double aperture(const params&) { return 1; }
};
struct not_a_solver { void step(double) {} };
}  // namespace

static_assert(f::ApertureLaw<f::residual_closure>);
static_assert(f::ApertureLaw<f::constant_aperture, float>);
static_assert(f::ApertureLaw<f::per_class<f::residual_closure, f::constant_aperture>>);
static_assert(!f::ApertureLaw<no_params>);
static_assert(!f::ApertureLaw<no_validate>);
static_assert(!f::ApertureLaw<wrong_signature>);
static_assert(f::ConductanceLaw<f::cubic_law>);
static_assert(!f::ConductanceLaw<f::residual_closure>);
static_assert(f::PoreFlowSolver<f::explicit_solver<double>>);
static_assert(f::PoreFlowSolver<f::implicit_solver<double>>);
static_assert(f::PoreFlowSolver<f::explicit_solver<float>, float>);
static_assert(!f::PoreFlowSolver<not_a_solver>);

TEST_CASE("flow concepts: the static_asserts above compiled") { CHECK(f::ApertureLaw<f::residual_closure>); }
