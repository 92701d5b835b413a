// SPDX-License-Identifier: MIT
// The undrained split of flow/staggered_scheme.hpp on a synthetic scalar staggered
// scheme: one closed pore (volume V = V0 + A x) whose wall is a damped piston on a spring k_m,
// filled at rate Q; per flow step quasi-static mechanical sub-steps, then one backward-Euler
// pressure update, then P_r += omega (P - P_r). With the fluid-over-mechanical stiffness ratio
// k_f c = K_f A^2 / (V0 k_m) = 20 the drained split (forces of P_r frozen in the sub-steps)
// diverges at omega = 0.25 (and at 0.05: the sub-steps are not quasi-static for the soft mode), the
// undrained split (forces of undrained_pressure) follows the quasi-static ramp
// dP/dt = Q K_f / (V0 (1 + k_f c)) (fluid and pore storage in series).
#include <doctest/doctest.h>

#include <hfdem/flow/staggered_scheme.hpp>

#include <cmath>
#include <filesystem>

namespace {

struct piston_result {
  double rate = 0;      // dP/dt over the last 20 flow steps [Pa/s]
  double residual = 0;  // |P - P_r| after the last flow step [Pa]
};

piston_result run_piston(double omega, bool undrained, int flow_steps = 80) {
  const double kf = 1e9, v0 = 1e-6, a = 1e-3;  // K_f [Pa], pore volume [m^2 per m], wall length [m]
  const double km = kf * a * a / v0 / 20;      // k_f c = 20
  const double mass = 3e10, h = 1.0;           // piston mass, mechanical step (h sqrt(21 km / m) = 0.19)
  const double q = 1e-10, dt = 1.0;            // fill rate [m^2/s], flow step [s]
  double x = 0, v = 0, p = 0, pr = 0, v_ref = v0;
  double p_mid = 0, t_mid = 0;
  for (int n = 0; n < flow_steps; ++n) {
    double p_app = pr;
    for (int k = 0; k < 200; ++k) {  // quasi-static mechanics (local damping 0.7 as the DEM)
      if (undrained) p_app = hfdem::flow::undrained_pressure(pr, v_ref, v0 + a * x, kf);  // undrained_interval 1
      const double f = a * p_app - km * x;
      const double fd = f - 0.7 * std::abs(f) * (v * f > 0 ? 1.0 : (v * f < 0 ? -1.0 : 0.0));
      v += h * fd / mass;
      x += h * v;
    }
    const double vol = v0 + a * x;
    p += kf / vol * (q * dt - (vol - v_ref));  // MODEL.md §8.4 eq. (4-5), closed pore
    v_ref = vol;
    pr += omega * (p - pr);
    if (n == flow_steps - 21) {
      p_mid = p;
      t_mid = (n + 1) * dt;
    }
  }
  return {(p - p_mid) / (flow_steps * dt - t_mid), std::abs(p - pr)};
}

}  // namespace

TEST_CASE("undrained split: k_f c = 20, omega 0.25: the drained staggered scheme diverges, the undrained one follows the quasi-static ramp") {
  const double exact = 1e-10 * 1e9 / (1e-6 * 21);  // Q K_f / (V0 (1 + k_f c)) [Pa/s]
  const auto drained = run_piston(0.25, false), drained_long = run_piston(0.25, false, 160);
  const auto slow = run_piston(0.05, false);  // a smaller omega does not cure it (the mechanics lag)
  const auto undrained = run_piston(0.25, true), undrained_long = run_piston(0.25, true, 160);
  MESSAGE("exact " << exact << " Pa/s; undrained " << undrained.rate << ", drained " << drained.rate << " (omega 0.05: "
                   << slow.rate << "); |P - P_r| drained " << drained.residual << " -> " << drained_long.residual << " Pa");
  CHECK(drained_long.residual > 3 * drained.residual);   // the residual grows: divergence
  CHECK(drained.residual > 10 * undrained.residual);
  CHECK(!(std::abs(drained.rate - exact) < exact));       // the ramp is lost
  CHECK(!(std::abs(slow.rate - exact) < exact));
  CHECK(undrained.rate == doctest::Approx(exact).epsilon(0.01));
  CHECK(undrained_long.rate == doctest::Approx(exact).epsilon(0.01));
  CHECK(undrained_long.residual < 2e4);   // P_r lags P by a bounded amount (ramp step 4.8e3 Pa x (1 - omega) / omega)
}

TEST_CASE("undrained split: undrained_pressure is p_r + K_f (V_ref - V) / V_ref, floored at 0") {
  CHECK(hfdem::flow::undrained_pressure(2e6, 1e-6, 0.999e-6, 1e9) == doctest::Approx(3e6));   // 0.1 % closure: +1 MPa
  CHECK(hfdem::flow::undrained_pressure(2e6, 1e-6, 1.001e-6, 1e9) == doctest::Approx(1e6));   // 0.1 % opening: -1 MPa
  CHECK(hfdem::flow::undrained_pressure(2e6, 1e-6, 1.01e-6, 1e9) == 0.0);                    // cavitates
}
