// SPDX-License-Identifier: MIT
/// \file Closed-form linear transient flow used to validate the pore-domain network
/// (MODEL.md §10.3, thesis eq. 4-55): the dimensionless pressure series P_D(x_D, t_D),
/// the dimensionless time t_D = k t/(phi mu c_t L^2) and its inverse, and the Darcy
/// permeability of a specimen from a steady linear flow rate (MODEL.md §10.5). SI units.
///
/// Problem: dP/dt = (k/(phi mu c_t)) d2P/dx2 on 0 < x < L, P(x,0) = P(0,t) = P_1,
/// P(L,t) = P_2. With P_D = (P_1 - P)/(P_1 - P_2), x_D = x/L:
///   P_D = x_D + (2/pi) sum_{n>=1} (-1)^n/n exp(-n^2 pi^2 t_D) sin(n pi x_D).
#pragma once
#include <cmath>
#include <cstddef>

#include <hfdem/analysis/detail/checks.hpp>
#include <hfdem/core/error.hpp>

namespace hfdem::analysis {

namespace detail {
/// Number of series terms after which exp(-n^2 pi^2 t_D)/n < 1e-17 (negligible against
/// P_D = O(1)); at least 200 terms for t_D < 1e-3 as MODEL.md §10.3 asks, capped at 1e7.
inline std::size_t linear_flow_auto_terms(double t_D) {
  constexpr double pi = 3.14159265358979323846;
  const double log_eps = std::log(1e17);  // exp(-n^2 pi^2 t_D) < 1e-17
  double n = 1.0;
  if (t_D > 0) n = std::ceil(std::sqrt(log_eps / (pi * pi * t_D))) + 1.0;
  else n = 1e7;
  if (t_D < 1e-3 && n < 200) n = 200;
  if (n > 1e7) n = 1e7;
  return static_cast<std::size_t>(n);
}
}  // namespace detail

/// \brief Dimensionless pressure of 1D transient flow, MODEL.md §10.3 (thesis eq. 4-55).
/// \param x_D   position x/L in [0, 1] (x_D = 0 is the side held at the initial pressure P_1)
/// \param t_D   dimensionless time >= 0 (see linear_flow_td)
/// \param terms number of series terms; 0 (default) chooses them from t_D so that the
///              omitted terms are below 1e-17 (>= 200 for t_D < 1e-3). At t_D = 0 the initial
///              condition (0 inside, 1 at x_D = 1) is returned exactly.
/// \return P_D = (P_1 - P)/(P_1 - P_2), in [0, 1].
inline double linear_flow_pd(double x_D, double t_D, std::size_t terms = 0) {
  require_closed("x_D", x_D, 0.0, 1.0);
  require_non_negative("t_D", t_D);
  if (t_D == 0.0) return x_D == 1.0 ? 1.0 : 0.0;  // initial condition, boundary at x_D = 1
  constexpr double pi = 3.14159265358979323846;
  const std::size_t n_max = terms == 0 ? detail::linear_flow_auto_terms(t_D) : terms;
  double sum = 0.0;
  for (std::size_t n = 1; n <= n_max; ++n) {
    const double dn = static_cast<double>(n);
    const double decay = std::exp(-dn * dn * pi * pi * t_D) / dn;
    if (decay < 1e-17) break;  // every later term is smaller still
    const double sign = (n % 2 == 1) ? -1.0 : 1.0;
    sum += sign * decay * std::sin(dn * pi * x_D);
  }
  return x_D + 2.0 / pi * sum;  // MODEL.md §10.3 eq. (4-55)
}

/// \brief Dimensionless time t_D = k t/(phi mu c_t L^2), MODEL.md §10.3.
/// \param permeability k [m^2]; \param time t [s]; \param porosity phi [-] in (0, 1];
/// \param viscosity mu [Pa s]; \param total_compressibility c_t [1/Pa]; \param length L [m].
inline double linear_flow_td(double permeability, double time, double porosity, double viscosity,
                             double total_compressibility, double length) {
  require_positive("permeability", permeability);
  require_non_negative("time", time);
  detail::require_porosity(porosity);
  require_positive("viscosity", viscosity);
  require_positive("total_compressibility", total_compressibility);
  require_positive("length", length);
  // MODEL.md §10.3: t_D = alpha^2 t / L^2, alpha^2 = k/(phi mu c_t)
  return permeability * time / (porosity * viscosity * total_compressibility * length * length);
}

/// \brief Inverse of linear_flow_td: physical time [s] at which the dimensionless time is t_D.
inline double linear_flow_time(double t_D, double permeability, double porosity, double viscosity,
                               double total_compressibility, double length) {
  require_non_negative("t_D", t_D);
  require_positive("permeability", permeability);
  detail::require_porosity(porosity);
  require_positive("viscosity", viscosity);
  require_positive("total_compressibility", total_compressibility);
  require_positive("length", length);
  // MODEL.md §10.3, solved for t
  return t_D * porosity * viscosity * total_compressibility * length * length / permeability;
}

/// \brief Permeability [m^2] from a steady linear Darcy flow q = k A dp/(mu L) (MODEL.md §10.5).
/// \param flow_rate q [m^3/s] (> 0); \param area A [m^2] (cross-section, thickness 1 m in 2D);
/// \param pressure_drop dp = P_1 - P_2 [Pa] (> 0); \param viscosity mu [Pa s]; \param length L [m].
inline double darcy_linear_permeability(double flow_rate, double area, double pressure_drop,
                                        double viscosity, double length) {
  require_positive("flow_rate", flow_rate);
  require_positive("area", area);
  require_positive("pressure_drop", pressure_drop);
  require_positive("viscosity", viscosity);
  require_positive("length", length);
  return flow_rate * viscosity * length / (area * pressure_drop);  // MODEL.md §10.5, k = q mu L/(A dp)
}

}  // namespace hfdem::analysis
