// SPDX-License-Identifier: MIT
/// \file Closed-form radial transient flow used to validate the pore-domain network
/// (MODEL.md §10.4, thesis eq. 4-101): the eigenvalues lambda_n, the dimensionless
/// pressure series P_D(R_D, t_D), the dimensionless time t_D = k t/(phi mu c_t R_w^2) and
/// the steady-state permeability from the wellbore pressure (MODEL.md §10.5). SI units.
///
/// Problem: constant rate Q into the well at r = R_w, P = P_i at r = R_e and at t = 0.
/// R_D = r/R_w, R_De = R_e/R_w, P_D = (P_i - P)/(P_i - P_w,ss):
///   P_D = 1 - ln R_D/ln R_De
///       + (1/ln R_De) sum_n pi J0^2(l_n R_De) / (l_n [J1^2(l_n) - J0^2(l_n R_De)])
///                     [Y1(l_n) J0(l_n R_D) - J1(l_n) Y0(l_n R_D)] exp(-l_n^2 t_D),
/// l_n the positive roots of Y1(l) J0(l R_De) - J1(l) Y0(l R_De) = 0.
///
/// Eigenvalues: the characteristic function is continuous on (0, inf), tends to -inf as
/// l -> 0 and its roots are simple and spaced about pi/(R_De - 1) apart. They are found by
/// scanning from l = 0+ with a step of 1/50 of that spacing, bracketing each sign change
/// and refining it with Boost.Math's TOMS 748 solver to full double precision.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include <boost/math/special_functions/bessel.hpp>
#include <boost/math/tools/roots.hpp>

#include <hfdem/analysis/detail/checks.hpp>
#include <hfdem/core/error.hpp>

namespace hfdem::analysis {

namespace detail {
inline void require_radius_ratio(double R_De) {
  if (!(R_De > 1.0) || !std::isfinite(R_De)) throw_invalid("R_De", R_De, "(1, inf)");
}
inline double bessel_j(int order, double x) { return boost::math::cyl_bessel_j(order, x); }
inline double bessel_y(int order, double x) { return boost::math::cyl_neumann(order, x); }

/// Characteristic function of MODEL.md §10.4: Y1(l) J0(l R_De) - J1(l) Y0(l R_De).
inline double radial_characteristic(double lambda, double R_De) {
  return bessel_y(1, lambda) * bessel_j(0, lambda * R_De) -
         bessel_j(1, lambda) * bessel_y(0, lambda * R_De);
}
}  // namespace detail

/// \brief The first `count` eigenvalues lambda_n of MODEL.md §10.4, ascending.
/// \param R_De outer-to-well radius ratio R_e/R_w (> 1).
inline std::vector<double> radial_flow_eigenvalues(double R_De, std::size_t count) {
  detail::require_radius_ratio(R_De);
  require_closed("count", static_cast<double>(count), 1.0, 1e6);
  constexpr double pi = 3.14159265358979323846;
  const double spacing = pi / (R_De - 1.0);  // asymptotic root spacing
  const double step = spacing / 50.0;
  std::vector<double> roots;
  roots.reserve(count);
  auto f = [R_De](double l) { return detail::radial_characteristic(l, R_De); };
  double a = step * 1e-3;
  double fa = f(a);
  while (roots.size() < count) {
    const double b = a + step;
    const double fb = f(b);
    if (fb == 0.0) {
      roots.push_back(b);
    } else if ((fa < 0.0) != (fb < 0.0)) {
      std::uintmax_t max_iter = 200;
      const auto bracket = boost::math::tools::toms748_solve(
          f, a, b, fa, fb, boost::math::tools::eps_tolerance<double>(52), max_iter);
      roots.push_back(0.5 * (bracket.first + bracket.second));
    }
    a = b;
    fa = fb;
  }
  return roots;
}

/// \brief P_D(R_D, t_D) of MODEL.md §10.4 with a fixed number of precomputed terms; build it
/// once and evaluate it many times. The truncation error grows as t_D -> 0: the omitted terms
/// carry exp(-lambda_n^2 t_D), lambda_n ~ n pi/(R_De - 1); see min_terms().
class radial_flow_series {
 public:
  /// \param R_De  R_e/R_w (> 1); \param terms number of eigen-terms kept (>= 1).
  explicit radial_flow_series(double R_De, std::size_t terms = 200)
      : R_De_(R_De), log_R_De_(std::log(R_De)), lambda_(radial_flow_eigenvalues(R_De, terms)) {
    // radial_flow_eigenvalues has validated R_De and terms
    constexpr double pi = 3.14159265358979323846;
    coef_.reserve(terms);
    y1_.reserve(terms);
    j1_.reserve(terms);
    for (double l : lambda_) {
      const double j0e = detail::bessel_j(0, l * R_De_);
      const double j1w = detail::bessel_j(1, l);
      // MODEL.md §10.4 eq. (4-101): pi J0^2(l R_De) / (l [J1^2(l) - J0^2(l R_De)]) / ln R_De
      coef_.push_back(pi * j0e * j0e / (l * (j1w * j1w - j0e * j0e)) / log_R_De_);
      y1_.push_back(detail::bessel_y(1, l));
      j1_.push_back(j1w);
    }
  }

  /// Terms needed so that exp(-lambda_N^2 t_D) < 1e-16 for the first omitted term.
  static std::size_t min_terms(double R_De, double t_D) {
    constexpr double pi = 3.14159265358979323846;
    if (!(t_D > 0)) return 1000000;
    const double lambda_needed = std::sqrt(std::log(1e16) / t_D);
    return static_cast<std::size_t>(std::ceil(lambda_needed * (R_De - 1.0) / pi)) + 10;
  }

  /// Steady state 1 - ln R_D / ln R_De.
  double steady_pd(double R_D) const {
    require_closed("R_D", R_D, 1.0, R_De_);
    return 1.0 - std::log(R_D) / log_R_De_;  // MODEL.md §10.4, t_D -> inf
  }

  /// \brief Dimensionless pressure drop P_D = (P_i - P)/(P_i - P_w,ss), MODEL.md §10.4.
  /// \param R_D r/R_w in [1, R_De]; \param t_D dimensionless time >= 0 (0 gives exactly 0).
  double pd(double R_D, double t_D) const {
    require_closed("R_D", R_D, 1.0, R_De_);
    require_non_negative("t_D", t_D);
    if (t_D == 0.0) return 0.0;  // initial condition
    double sum = 0.0;
    for (std::size_t n = 0; n < lambda_.size(); ++n) {
      const double l = lambda_[n];
      const double decay = std::exp(-l * l * t_D);
      if (decay < 1e-300) break;
      const double phi = y1_[n] * detail::bessel_j(0, l * R_D) - j1_[n] * detail::bessel_y(0, l * R_D);
      sum += coef_[n] * phi * decay;
    }
    return steady_pd(R_D) + sum;  // MODEL.md §10.4 eq. (4-101)
  }

  std::span<const double> eigenvalues() const { return lambda_; }
  double outer_radius_ratio() const { return R_De_; }

 private:
  double R_De_;
  double log_R_De_;
  std::vector<double> lambda_;
  std::vector<double> coef_, y1_, j1_;
};

/// \brief One-off evaluation of P_D(R_D, t_D) for R_De; `terms` = 0 picks
/// radial_flow_series::min_terms(R_De, t_D) (capped at 20000). Prefer radial_flow_series
/// for repeated evaluations (the eigenvalues are recomputed on every call here).
inline double radial_flow_pd(double R_D, double t_D, double R_De, std::size_t terms = 0) {
  detail::require_radius_ratio(R_De);
  require_closed("R_D", R_D, 1.0, R_De);
  require_non_negative("t_D", t_D);
  if (t_D == 0.0) return 0.0;
  const std::size_t n =
      terms == 0 ? std::min<std::size_t>(radial_flow_series::min_terms(R_De, t_D), 20000) : terms;
  return radial_flow_series(R_De, n).pd(R_D, t_D);
}

/// \brief Dimensionless time t_D = k t/(phi mu c_t R_w^2), MODEL.md §10.4.
/// \param permeability k [m^2]; \param time t [s]; \param porosity phi in (0, 1];
/// \param viscosity mu [Pa s]; \param total_compressibility c_t [1/Pa]; \param well_radius R_w [m].
inline double radial_flow_td(double permeability, double time, double porosity, double viscosity,
                             double total_compressibility, double well_radius) {
  require_positive("permeability", permeability);
  require_non_negative("time", time);
  detail::require_porosity(porosity);
  require_positive("viscosity", viscosity);
  require_positive("total_compressibility", total_compressibility);
  require_positive("well_radius", well_radius);
  // MODEL.md §10.4
  return permeability * time /
         (porosity * viscosity * total_compressibility * well_radius * well_radius);
}

/// \brief Inverse of radial_flow_td: physical time [s] for a dimensionless time t_D.
inline double radial_flow_time(double t_D, double permeability, double porosity, double viscosity,
                               double total_compressibility, double well_radius) {
  require_non_negative("t_D", t_D);
  require_positive("permeability", permeability);
  detail::require_porosity(porosity);
  require_positive("viscosity", viscosity);
  require_positive("total_compressibility", total_compressibility);
  require_positive("well_radius", well_radius);
  return t_D * porosity * viscosity * total_compressibility * well_radius * well_radius /
         permeability;  // MODEL.md §10.4, solved for t
}

/// \brief Permeability [m^2] from steady radial flow, Q = 2 pi k h dp/(mu ln(R_e/R_w))
/// (MODEL.md §10.4–10.5), i.e. k = Q mu ln(R_e/R_w)/(2 pi h dp).
/// \param flow_rate Q [m^3/s] injected at the well; \param height h [m] (1 m in 2D);
/// \param pressure_drop dp = P_w - P_e [Pa] (> 0); \param viscosity mu [Pa s];
/// \param outer_radius R_e [m]; \param well_radius R_w [m] (< R_e).
inline double radial_permeability(double flow_rate, double height, double pressure_drop,
                                  double viscosity, double outer_radius, double well_radius) {
  require_positive("flow_rate", flow_rate);
  require_positive("height", height);
  require_positive("pressure_drop", pressure_drop);
  require_positive("viscosity", viscosity);
  require_positive("well_radius", well_radius);
  if (!(outer_radius > well_radius) || !std::isfinite(outer_radius))
    throw_invalid("outer_radius", outer_radius, "(well_radius, inf)");
  constexpr double pi = 3.14159265358979323846;
  return flow_rate * viscosity * std::log(outer_radius / well_radius) /
         (2.0 * pi * height * pressure_drop);  // MODEL.md §10.4
}

}  // namespace hfdem::analysis
