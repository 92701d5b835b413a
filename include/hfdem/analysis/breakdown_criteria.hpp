// SPDX-License-Identifier: MIT
/// \file Classical references for a pressurised borehole: the Kirsch stress field
/// (MODEL.md §10.1) and the breakdown-pressure criteria of Hubbert–Willis, Haimson–Fairhurst
/// and Detournay–Cheng (MODEL.md §10.2, thesis §2.1). Compression positive, SI units [Pa, m];
/// sigma_H acts along theta = 0 (the x axis), sigma_h along theta = pi/2.
#pragma once
#include <cmath>

#include <hfdem/core/error.hpp>

namespace hfdem::analysis {

/// Borehole of radius `radius` [m] with internal pressure `well_pressure` [Pa] in a plane-strain
/// far field sigma_H (along theta = 0) and sigma_h (along theta = pi/2) [Pa], compression positive.
struct kirsch_params {
  double radius = 0.005;        ///< hole radius a [m], > 0
  double well_pressure = 0.0;   ///< P_w [Pa], finite
  double sigma_H = 0.0;         ///< far-field stress along theta = 0 [Pa], finite
  double sigma_h = 0.0;         ///< far-field stress along theta = pi/2 [Pa], finite
  void validate() const {
    require_positive("radius", radius);
    require_finite("well_pressure", well_pressure);
    require_finite("sigma_H", sigma_H);
    require_finite("sigma_h", sigma_h);
  }
};

/// Polar stress components [Pa], compression positive.
struct polar_stress {
  double rr = 0.0;  ///< radial normal stress
  double tt = 0.0;  ///< hoop (tangential) normal stress
  double rt = 0.0;  ///< shear stress tau_r_theta
};

/// \brief Kirsch stresses at (r, theta), MODEL.md §10.1 (no pore-pressure term).
/// \param r distance from the hole centre [m], >= radius; \param theta angle from sigma_H [rad].
inline polar_stress kirsch_stress(const kirsch_params& p, double r, double theta) {
  p.validate();
  if (!(r >= p.radius) || !std::isfinite(r)) throw_invalid("r", r, "[radius, inf)");
  require_finite("theta", theta);
  const double s = p.sigma_H + p.sigma_h, d = p.sigma_H - p.sigma_h;
  const double a2 = (p.radius / r) * (p.radius / r), a4 = a2 * a2;
  const double c2 = std::cos(2.0 * theta), s2 = std::sin(2.0 * theta);
  polar_stress out;
  // MODEL.md §10.1 (Kirsch 1898, plus the Lamé term of the well pressure)
  out.rr = 0.5 * s * (1.0 - a2) + 0.5 * d * (1.0 - 4.0 * a2 + 3.0 * a4) * c2 + p.well_pressure * a2;
  out.tt = 0.5 * s * (1.0 + a2) - 0.5 * d * (1.0 + 3.0 * a4) * c2 - p.well_pressure * a2;
  out.rt = -0.5 * d * (1.0 + 2.0 * a2 - 3.0 * a4) * s2;
  return out;
}

/// \brief Minimum hoop stress at the wall, 3 sigma_h - sigma_H - P_w, reached at theta = 0, pi
/// (MODEL.md §10.1).
inline double kirsch_min_wall_hoop_stress(const kirsch_params& p) {
  p.validate();
  return 3.0 * p.sigma_h - p.sigma_H - p.well_pressure;  // MODEL.md §10.1
}

/// In-situ state and rock strength for the breakdown criteria (compression positive).
struct breakdown_params {
  double sigma_H = 0.0;            ///< maximum horizontal stress [Pa], >= sigma_h
  double sigma_h = 0.0;            ///< minimum horizontal stress [Pa], finite
  double tensile_strength = 0.0;   ///< T [Pa], >= 0
  double pore_pressure = 0.0;      ///< P_0 [Pa], finite (0 for drained dry DEM specimens)
  void validate() const {
    require_finite("sigma_H", sigma_H);
    require_finite("sigma_h", sigma_h);
    if (!(sigma_h <= sigma_H)) throw_invalid("sigma_h", sigma_h, "(-inf, sigma_H]");
    require_non_negative("tensile_strength", tensile_strength);
    require_finite("pore_pressure", pore_pressure);
  }
};

/// \brief Biot coefficient alpha = 1 - C_r/C_b (thesis eq. 2-4, MODEL.md §10.2).
/// \param grain_compressibility C_r [1/Pa] >= 0; \param bulk_compressibility C_b [1/Pa] >= C_r.
inline double biot_coefficient(double grain_compressibility, double bulk_compressibility) {
  require_non_negative("grain_compressibility", grain_compressibility);
  require_positive("bulk_compressibility", bulk_compressibility);
  if (!(grain_compressibility <= bulk_compressibility))
    throw_invalid("grain_compressibility", grain_compressibility, "[0, bulk_compressibility]");
  return 1.0 - grain_compressibility / bulk_compressibility;  // MODEL.md §10.2 eq. (2-4)
}

/// \brief Poroelastic stress coefficient eta = alpha (1 - 2 nu)/(2 (1 - nu)) in [0, 1/2]
/// (thesis eq. 2-3, MODEL.md §10.2).
/// \param biot_alpha alpha in [0, 1]; \param poisson nu in (-1, 0.5].
inline double poroelastic_eta(double biot_alpha, double poisson) {
  require_closed("biot_alpha", biot_alpha, 0.0, 1.0);
  if (!(poisson > -1.0 && poisson <= 0.5)) throw_invalid("poisson", poisson, "(-1, 0.5]");
  return biot_alpha * (1.0 - 2.0 * poisson) / (2.0 * (1.0 - poisson));  // MODEL.md §10.2 eq. (2-3)
}

/// \brief Hubbert–Willis breakdown pressure P_b = 3 sigma_h - sigma_H + T - P_0 [Pa]
/// (non-penetrating fluid / fast pressurisation; thesis eq. 2-1, MODEL.md §10.2).
inline double hubbert_willis(const breakdown_params& p) {
  p.validate();
  return 3.0 * p.sigma_h - p.sigma_H + p.tensile_strength - p.pore_pressure;  // eq. (2-1)
}

/// \brief Haimson–Fairhurst breakdown pressure (penetrating fluid; thesis eq. 2-2, MODEL.md §10.2):
/// P_b = (3 sigma_h - sigma_H + T - 2 eta P_0)/(2 (1 - eta)) [Pa].
/// \param eta poroelastic coefficient in [0, 0.5] (poroelastic_eta()).
inline double haimson_fairhurst(const breakdown_params& p, double eta) {
  p.validate();
  require_closed("eta", eta, 0.0, 0.5);
  return (3.0 * p.sigma_h - p.sigma_H + p.tensile_strength - 2.0 * eta * p.pore_pressure) /
         (2.0 * (1.0 - eta));  // MODEL.md §10.2 eq. (2-2)
}

/// \brief Detournay–Cheng breakdown pressure (thesis eq. 2-18–2-20, MODEL.md §10.2):
/// p_b - p_0 = (3 sigma_h - sigma_H - 2 p_0 + T)/(1 + (1 - 2 eta) h), with the rate function
/// h in [0, 1]: h = 1 (slow pressurisation) is the Haimson–Fairhurst lower bound, h = 0 (fast)
/// the Hubbert–Willis upper bound. The rate dependence h(zeta) itself is not implemented.
inline double detournay_cheng(const breakdown_params& p, double eta, double h) {
  p.validate();
  require_closed("eta", eta, 0.0, 0.5);
  require_closed("h", h, 0.0, 1.0);
  return p.pore_pressure +
         (3.0 * p.sigma_h - p.sigma_H - 2.0 * p.pore_pressure + p.tensile_strength) /
             (1.0 + (1.0 - 2.0 * eta) * h);  // MODEL.md §10.2 eq. (2-18)
}

}  // namespace hfdem::analysis
