// SPDX-License-Identifier: MIT
/// \file Calibration metrics from laboratory-test records (MODEL.md §7, SPEC §2): peak stress,
/// Young's modulus and Poisson's ratio from the pre-peak linear branch of a stress–strain
/// curve (with the plane-stress / plane-strain reading of 2D values), the Mohr–Coulomb fit of
/// peak stresses, Brazilian and direct tensile strengths, and mean ± sample standard deviation
/// over seeds. Compression positive: axial strain and axial stress are positive in compression,
/// lateral strain is negative when the specimen widens. SI units [Pa, N, m].
#pragma once
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <span>

#include <hfdem/analysis/detail/checks.hpp>
#include <hfdem/core/error.hpp>

namespace hfdem::analysis {

/// How the in-plane 2D moduli E_2D, nu_2D are read as 3D constants (MODEL.md §7).
enum class plane_convention {
  plane_stress,  ///< E = E_2D, nu = nu_2D (what the PFC fishtank reports, MODEL.md §7 [U])
  plane_strain   ///< nu = nu_2D/(1 + nu_2D), E = E_2D (1 + 2 nu_2D)/(1 + nu_2D)^2
};

/// Young's modulus [Pa] and Poisson's ratio [-].
struct elastic_constants {
  double young = 0.0;
  double poisson = 0.0;
};

/// \brief 3D constants from the 2D (in-plane) ones under a convention, MODEL.md §7.
inline elastic_constants from_2d(double young_2d, double poisson_2d, plane_convention convention) {
  require_finite("young_2d", young_2d);
  require_finite("poisson_2d", poisson_2d);
  if (convention == plane_convention::plane_stress) return {young_2d, poisson_2d};
  if (!(poisson_2d > -1.0)) throw_invalid("poisson_2d", poisson_2d, "(-1, inf)");
  const double onep = 1.0 + poisson_2d;
  // MODEL.md §7 [D]: nu = nu2D/(1+nu2D), E = E2D (1 - nu^2) = E2D (1 + 2 nu2D)/(1 + nu2D)^2
  return {young_2d * (1.0 + 2.0 * poisson_2d) / (onep * onep), poisson_2d / onep};
}

/// Peak of a series and the index of its first occurrence.
struct peak_value {
  double value = 0.0;
  std::size_t index = 0;
};

/// \brief Peak axial stress [Pa] and its index (UCS when sigma_3 = 0, MODEL.md §7).
inline peak_value peak_stress(std::span<const double> axial_stress) {
  detail::require_series("axial_stress", axial_stress, 1);
  const auto it = std::max_element(axial_stress.begin(), axial_stress.end());
  return {*it, static_cast<std::size_t>(it - axial_stress.begin())};
}

/// Fit window on the pre-peak branch, as fractions of the peak axial stress.
struct elastic_fit_params {
  double lower_fraction = 0.2;   ///< lo, 0 < lo < hi
  double upper_fraction = 0.6;   ///< hi, lo < hi < 1
  plane_convention convention = plane_convention::plane_stress;
  /// Only for the elastic_moduli overload that takes crack counts (the others ignore it): end
  /// the window below the first crack, upper = min(upper_fraction, sigma at the first crack /
  /// peak), lower = min(lower_fraction, upper / 2). Default false (the 20-60 % window as is).
  bool end_before_first_crack = false;
  void validate() const {
    require_open("lower_fraction", lower_fraction, 0.0, 1.0);
    require_open("upper_fraction", upper_fraction, 0.0, 1.0);
    if (!(lower_fraction < upper_fraction))
      throw_invalid("upper_fraction", upper_fraction, "(lower_fraction, 1)");
  }
};

/// Result of elastic_moduli.
struct elastic_fit {
  double young_2d = 0.0;     ///< least-squares d sigma_1/d eps_1 [Pa]
  double poisson_2d = 0.0;   ///< least-squares -d eps_2/d eps_1 [-]
  double young = 0.0;        ///< E under the chosen convention [Pa]
  double poisson = 0.0;      ///< nu under the chosen convention [-]
  double peak_stress = 0.0;  ///< [Pa]
  std::size_t peak_index = 0;
  std::size_t points = 0;    ///< samples used in the fit
};

namespace detail {
/// Least-squares slope of y on x over the samples with mask true.
struct ls_sums {
  double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0, syy = 0;
  void add(double x, double y) { n += 1; sx += x; sy += y; sxx += x * x; sxy += x * y; syy += y * y; }
  double sxx_c() const { return sxx - sx * sx / n; }
  double sxy_c() const { return sxy - sx * sy / n; }
  double syy_c() const { return syy - sy * sy / n; }
  double slope() const { return sxy_c() / sxx_c(); }
  double intercept() const { return (sy - slope() * sx) / n; }
};
}  // namespace detail

/// \brief Young's modulus and Poisson's ratio from the linear pre-peak branch (MODEL.md §7):
/// least-squares slopes E_2D = d sigma_1/d eps_1 and nu_2D = -d eps_2/d eps_1 over the samples
/// before the peak whose axial stress lies in [lo, hi] x peak, then the plane convention.
/// \throws invalid_parameter for mismatched lengths, a bad window, or fewer than 2 samples in it.
inline elastic_fit elastic_moduli(std::span<const double> axial_strain,
                                  std::span<const double> lateral_strain,
                                  std::span<const double> axial_stress,
                                  const elastic_fit_params& params = {}) {
  params.validate();
  detail::require_series("axial_stress", axial_stress, 2);
  detail::require_same_size("axial_strain", axial_strain, axial_stress.size());
  detail::require_same_size("lateral_strain", lateral_strain, axial_stress.size());
  detail::require_series("axial_strain", axial_strain, 2);
  detail::require_series("lateral_strain", lateral_strain, 2);
  const peak_value pk = peak_stress(axial_stress);
  if (!(pk.value > 0)) throw_invalid("peak axial_stress", pk.value, "(0, inf)");
  const double lo = params.lower_fraction * pk.value, hi = params.upper_fraction * pk.value;
  detail::ls_sums e, v;
  for (std::size_t i = 0; i <= pk.index; ++i) {
    if (axial_stress[i] < lo || axial_stress[i] > hi) continue;
    e.add(axial_strain[i], axial_stress[i]);
    v.add(axial_strain[i], lateral_strain[i]);
  }
  if (e.n < 2) throw_invalid("axial_stress (samples in the fit window)", e.n, "[2, inf)");
  if (!(e.sxx_c() > 0)) throw_invalid("axial_strain (spread in the fit window)", e.sxx_c(), "(0, inf)");
  elastic_fit out;
  out.young_2d = e.slope();      // MODEL.md §7: E_2D = d sigma_1/d eps_1
  out.poisson_2d = -v.slope();   // MODEL.md §7: nu_2D = -d eps_2/d eps_1
  const elastic_constants c = from_2d(out.young_2d, out.poisson_2d, params.convention);
  out.young = c.young;
  out.poisson = c.poisson;
  out.peak_stress = pk.value;
  out.peak_index = pk.index;
  out.points = static_cast<std::size_t>(e.n);
  return out;
}

/// \brief End of the crack-free branch as a fraction of the peak axial stress: the largest
/// stress of the samples before the first one whose crack count is > 0, over the peak (1 when
/// no crack before the peak; 0 when the first sample has cracks).
inline double crack_free_fraction(std::span<const double> axial_stress, std::span<const double> cracks) {
  detail::require_series("axial_stress", axial_stress, 1);
  detail::require_same_size("cracks", cracks, axial_stress.size());
  const peak_value pk = peak_stress(axial_stress);
  if (!(pk.value > 0)) throw_invalid("peak axial_stress", pk.value, "(0, inf)");
  double top = 0;
  for (std::size_t i = 0; i <= pk.index; ++i) {
    if (cracks[i] > 0) return top / pk.value;
    top = std::max(top, axial_stress[i]);
  }
  return 1.0;
}

/// \brief elastic_moduli with the crack counts of the record (cracks[i] = bonds broken up to
/// sample i): with `params.end_before_first_crack` the window ends below the first crack (see
/// elastic_fit_params), so the slopes are those of the crack-free branch; otherwise as above.
inline elastic_fit elastic_moduli(std::span<const double> axial_strain, std::span<const double> lateral_strain,
                                  std::span<const double> axial_stress, std::span<const double> cracks,
                                  const elastic_fit_params& params) {
  params.validate();
  if (!params.end_before_first_crack) return elastic_moduli(axial_strain, lateral_strain, axial_stress, params);
  elastic_fit_params q = params;
  q.end_before_first_crack = false;
  const double f = crack_free_fraction(axial_stress, cracks);
  q.upper_fraction = std::min(params.upper_fraction, f);
  q.lower_fraction = std::min(params.lower_fraction, 0.5 * q.upper_fraction);
  if (!(q.upper_fraction > 0)) throw_invalid("cracks (crack-free fraction of the peak)", f, "(0, 1]");
  return elastic_moduli(axial_strain, lateral_strain, axial_stress, q);
}

/// Result of fit_mohr_coulomb: sigma_1 = C0 + q sigma_3.
struct mohr_coulomb_fit {
  double c0 = 0.0;                  ///< intercept C0 (fitted UCS) [Pa]
  double q = 0.0;                   ///< slope (passive coefficient) [-]
  double cohesion = 0.0;            ///< c = C0/(2 sqrt q) [Pa]
  double friction_angle_deg = 0.0;  ///< phi = asin((q-1)/(q+1)) [deg]
  double r_squared = 0.0;           ///< coefficient of determination of the line [-]
};

/// \brief Mohr–Coulomb envelope from (sigma_3, peak sigma_1) pairs by least squares,
/// MODEL.md §7: sigma_1 = C0 + q sigma_3, sin phi = (q-1)/(q+1), c = C0/(2 sqrt q).
/// \throws invalid_parameter for fewer than 2 pairs, mismatched lengths, no spread in sigma_3,
/// or q < 1 (no positive friction angle).
inline mohr_coulomb_fit fit_mohr_coulomb(std::span<const double> sigma_3,
                                         std::span<const double> sigma_1_peak) {
  detail::require_series("sigma_3", sigma_3, 2);
  detail::require_same_size("sigma_1_peak", sigma_1_peak, sigma_3.size());
  detail::require_series("sigma_1_peak", sigma_1_peak, 2);
  detail::ls_sums s;
  for (std::size_t i = 0; i < sigma_3.size(); ++i) s.add(sigma_3[i], sigma_1_peak[i]);
  if (!(s.sxx_c() > 0)) throw_invalid("sigma_3 (spread)", s.sxx_c(), "(0, inf)");
  mohr_coulomb_fit f;
  f.q = s.slope();
  f.c0 = s.intercept();
  if (!(f.q >= 1.0)) throw_invalid("q (fitted slope of sigma_1 on sigma_3)", f.q, "[1, inf)");
  constexpr double pi = 3.14159265358979323846;
  f.friction_angle_deg = std::asin((f.q - 1.0) / (f.q + 1.0)) * 180.0 / pi;  // MODEL.md §7
  f.cohesion = f.c0 / (2.0 * std::sqrt(f.q));                                 // MODEL.md §7
  const double syy = s.syy_c();
  f.r_squared = syy > 0 ? (s.sxy_c() * s.sxy_c()) / (s.sxx_c() * syy) : 1.0;
  return f;
}

/// \brief Brazilian tensile strength T = 2 F/(pi D t) [Pa] (ISRM; MODEL.md §7).
/// \param peak_force F [N] >= 0; \param diameter D [m] > 0; \param thickness t [m] > 0 (1 in 2D).
inline double brazilian_tensile_strength(double peak_force, double diameter, double thickness = 1.0) {
  require_non_negative("peak_force", peak_force);
  require_positive("diameter", diameter);
  require_positive("thickness", thickness);
  constexpr double pi = 3.14159265358979323846;
  return 2.0 * peak_force / (pi * diameter * thickness);  // MODEL.md §7 (ISRM)
}

/// \brief Correction k of the flattened Brazilian disc, T = k 2 F/(pi D t) (Wang, Jia, Kou,
/// Zhang & Lin 2004, IJRMMS 41:245, eq. for the centre stress of a disc with two parallel flats):
/// k = (2 cos^3 a + cos a + sin a / a)^2 / (8 (cos a + sin a / a)) * a / sin a, a = half the
/// loading angle. k -> 1 as the flats vanish; k(20 deg) = 0.960 (Hondros' arc load: 0.960 too).
/// \param loading_angle 2a [deg] in [0, 60]: the angle each flat subtends at the centre.
inline double flattened_brazilian_factor(double loading_angle) {
  require_closed("loading_angle", loading_angle, 0, 60);
  if (loading_angle == 0) return 1.0;
  constexpr double pi = 3.14159265358979323846;
  const double a = 0.5 * loading_angle * pi / 180.0;
  const double c = std::cos(a), sa = std::sin(a) / a;
  const double num = 2 * c * c * c + c + sa;
  return num * num / (8 * (c + sa)) / sa;
}

/// \brief Brazilian tensile strength of a flattened disc, k 2 F/(pi D t) [Pa]
/// (flattened_brazilian_factor); loading_angle 0 is the round disc of the ISRM formula.
inline double brazilian_tensile_strength(double peak_force, double diameter, double thickness, double loading_angle) {
  return flattened_brazilian_factor(loading_angle) * brazilian_tensile_strength(peak_force, diameter, thickness);
}

/// \brief Direct tensile strength T = F/(W t) [Pa] (MODEL.md §7).
/// \param peak_force F [N] >= 0; \param width W [m] > 0; \param thickness t [m] > 0 (1 in 2D).
inline double direct_tensile_strength(double peak_force, double width, double thickness = 1.0) {
  require_non_negative("peak_force", peak_force);
  require_positive("width", width);
  require_positive("thickness", thickness);
  return peak_force / (width * thickness);  // MODEL.md §7
}

/// Mean and sample standard deviation (n - 1 in the denominator).
struct mean_sd_result {
  double mean = 0.0;
  double sd = 0.0;
  std::size_t n = 0;
};

/// \brief Mean and sample standard deviation of >= 2 values ("mean ± sd over 5 seeds", SPEC §2).
inline mean_sd_result mean_sd(std::span<const double> values) {
  detail::require_series("values", values, 2);
  double m = 0.0;
  for (double x : values) m += x;
  m /= static_cast<double>(values.size());
  double ss = 0.0;
  for (double x : values) ss += (x - m) * (x - m);
  return {m, std::sqrt(ss / static_cast<double>(values.size() - 1)), values.size()};
}

}  // namespace hfdem::analysis
