// SPDX-License-Identifier: MIT
/// \file Automatic calibration (issue 5 item 5): searches a material's micro-parameters (particle
/// and bond moduli, stiffness ratios, bond cohesion, bond friction angle, particle friction,
/// bond tensile strength) until the macro-properties measured by the calibration suite
/// (calibration.hpp) meet target values (E, nu, UCS, tensile / Brazilian strength, cohesion,
/// friction angle), then confirms the result with more seeds.
///
/// The search works on coordinates x: ln emod (pb_emod tied to it by the start ratio, or free),
/// ln kratio (pb_kratio tied or free), ln pb_coh, ln tan pb_fa, fric (linear: it may start at
/// 0), ln pb_ten; and on residuals rho: ln(figure / target) for every property but nu, for which
/// rho = nu - nu_target. The objective is sum_k w_k (rho_k / tol_k)^2 over the fitted properties (fit_params::objective_power p: (sum w |rho/tol|^p)^(2/p)).
/// 1. start: the given micro-parameters are evaluated.
/// 2. guess: one Gauss–Newton step with the prior sensitivity matrix of the known scalings (E
///    follows emod, nu follows kratio, the strengths follow pb_coh, phi follows pb_fa and fric):
///    emod x E_t/E, pb_coh x c_t/c, ...
/// 3. secant: Levenberg–Marquardt steps (trust region in coordinate units) on a local linear
///    model refitted after every evaluation from all evaluations so far (ridge regression pulled
///    towards the prior matrix, nearer evaluations weighted more), i.e. a multi-secant method.
/// 4. nelder_mead: if the secant phase stalls, the Nelder–Mead simplex (optimize/nelder_mead.hpp)
///    on the objective, from the best point.
/// The search stops as soon as every fitted property is within `search_fraction` x its
/// tolerance, at the evaluation cap, or when the time budget leaves just the confirmation.
/// 5. confirm: the best point is evaluated with the confirmation settings (more seeds). If it
///    misses a tolerance and confirmations remain, the difference between the confirmed and the
///    search figures at that point is taken as a bias of the search settings, the search targets
///    are shifted by it, a few more secant steps are made ("correction") and the new best point
///    is confirmed. The result is the confirmed point with the smallest confirmed objective.
/// The evaluator is a template parameter (any callable (material, calibration_params) ->
/// calibration_result), so the driver can be tested on a cheap synthetic surrogate; the default
/// runs the suite (run_calibration). Every evaluation is reported to an observer as it finishes;
/// fit_log writes them to fit_iterations.csv.
///
/// Length (over 600 lines): the five phases share the evaluation record, the local linear model
/// and the stop rules, and a split would pass them all between headers.
#pragma once
#include <hfdem/core/error.hpp>
#include <hfdem_scenarios/calibration.hpp>
#include <hfdem_scenarios/parameter_file.hpp>
#include <hfdem/io/csv.hpp>
#include <hfdem/optimize/nelder_mead.hpp>
#include <hfdem/specimen/materials.hpp>

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <functional>
#include <limits>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace hfdem::experiment {

/// The macro-properties a fit can target (the order of fit_vector).
enum class fit_property : std::size_t { young, poisson, ucs, tensile, brazilian, cohesion, friction_angle };
inline constexpr std::size_t fit_property_count = 7;
/// Names used in CSV columns and messages, in fit_property order.
inline constexpr std::array<std::string_view, fit_property_count> fit_property_names = {
    "E", "nu", "UCS", "tensile", "brazilian", "cohesion", "friction"};
/// One number per property, in fit_property order.
using fit_vector = std::array<double, fit_property_count>;

/// Measured figures of a suite run: means over the seeds [Pa; nu -; friction angle deg]; NaN where
/// a test was not run.
inline fit_vector figures_of(const calibration_result& r) {
  return {r.young.mean, r.poisson.mean, r.ucs.mean, r.tensile.mean, r.brazilian.mean, r.cohesion.mean,
          r.friction_angle.mean};
}

/// Targets as a fit_vector [Pa; -; deg] (NaN where not given).
inline fit_vector target_vector(const calibration_targets& t) {
  return {t.young, t.poisson, t.ucs, t.tensile, t.brazilian, t.cohesion, t.friction_angle};
}

/// Acceptance tolerance per property: relative |figure/target - 1| for all but nu, absolute
/// |nu - nu_target| for nu. Defaults: the acceptance of issue 5 item 5.
struct fit_tolerances {
  double young = 0.05;           ///< [-] > 0
  double poisson = 0.03;         ///< [-] > 0 (absolute)
  double ucs = 0.10;             ///< [-] > 0
  double tensile = 0.15;         ///< [-] > 0
  double brazilian = 0.15;       ///< [-] > 0
  double cohesion = 0.15;        ///< [-] > 0
  double friction_angle = 0.15;  ///< [-] > 0 (relative to the angle in degrees)
  fit_vector vector() const { return {young, poisson, ucs, tensile, brazilian, cohesion, friction_angle}; }
  void validate() const {
    const auto v = vector();
    for (std::size_t k = 0; k < fit_property_count; ++k)
      require_positive("tolerance." + std::string(fit_property_names[k]), v[k]);
  }
};

/// Weight of each property in the objective [-] >= 0; a property is fitted when its weight is
/// > 0 and its target is finite. The Brazilian strength is reported, not fitted, by default
/// (its half-size records scatter between seeds, docs/calibration.md).
struct fit_weights {
  double young = 1, poisson = 1, ucs = 1, tensile = 1, brazilian = 0, cohesion = 1, friction_angle = 1;
  fit_vector vector() const { return {young, poisson, ucs, tensile, brazilian, cohesion, friction_angle}; }
  void validate() const {
    const auto v = vector();
    for (std::size_t k = 0; k < fit_property_count; ++k)
      require_non_negative("weight." + std::string(fit_property_names[k]), v[k]);
  }
};

/// The micro-parameters the search may move (the others keep the start values).
enum class micro_parameter { emod, pb_emod, kratio, pb_kratio, pb_coh, pb_fa, fric, pb_ten, rr_fric };
inline constexpr std::array<std::string_view, 9> micro_parameter_names = {
    "emod", "pb_emod", "kratio", "pb_kratio", "pb_coh", "pb_fa", "fric", "pb_ten", "rr_fric"};

/// Which micro-parameters are free.
struct fit_free {
  bool emod = true;
  bool kratio = true;
  bool pb_coh = true;
  bool pb_fa = true;
  bool fric = true;
  bool pb_ten = true;           ///< only when a tensile or Brazilian target is fitted, or with pb_ten_always
  /// pb_ten free without a tensile/Brazilian target too: a finite bond tensile strength lowers
  /// phi and straightens the Mohr-Coulomb envelope (sandstone 1, docs/calibration.md "Sandstone 1:
  /// why rolling resistance").
  bool pb_ten_always = false;
  /// Rolling resistance rr_fric searched too (docs/rolling_resistance.md); off by default, since
  /// the SPEC rocks' PFC2D models have none.
  bool rr_fric = false;
  bool tie_pb_emod = true;      ///< pb_emod = emod x (start pb_emod / start emod); false: its own coordinate
  bool tie_pb_kratio = true;    ///< pb_kratio = kratio x (start ratio); false: its own coordinate
};

/// Search settings derived from the suite's: `suite` with only UCS and biaxial at 10 and 25 MPa
/// (the line through 0, 10 and 25 MPa gives c and phi within about 2 % / 0.3 deg of the
/// four-confinement fit, docs/calibration.md), specimens x `size_factor`, every test at `rate`
/// per cycle (x elastic_speedup before the first crack; rate 0: the suite's rates, UCS at
/// loading.strain_rate and biaxial at biaxial_rate) and seeds 1 ... `seeds`. Everything else
/// (r_min, the E/nu window, loading increment, stop rules, threads) is the suite's, so a search
/// measures the same figures as its confirmation. Validated as calibration_params.
inline calibration_params search_settings_from(const calibration_params& suite, double size_factor, double rate,
                                               unsigned seeds) {
  if (seeds < 1) throw_invalid("search seeds", seeds, "[1, inf)");
  calibration_params p = suite;
  p.tension = p.brazilian = false;
  p.ucs = p.biaxial = true;
  p.confinements = {10e6, 25e6};
  p.seeds.clear();
  for (unsigned s = 1; s <= seeds; ++s) p.seeds.push_back(s);
  p.size_factor = size_factor;
  require_non_negative("search rate", rate);
  if (rate > 0) {
    p.loading.strain_rate = rate;
    p.biaxial_rate = 0;  // every test at `rate`
  }
  p.validate();
  return p;
}

/// Search settings of the default fit: the suite defaults searched on half-size specimens,
/// seeds 1 and 2, rate 3e-7 per cycle for every test.
inline calibration_params default_fit_search_settings() {
  return search_settings_from(calibration_params{}, 0.5, 3e-7, 2);
}

/// Confirmation settings of the default fit: the suite itself (calibration_params defaults:
/// SPEC specimen size, the suite's rates, seeds 1-5, the four SPEC confinements), UCS and
/// biaxial; issue 5 asks for the final fit confirmed on full-size specimens with 5 seeds.
inline calibration_params default_fit_confirm_settings() {
  calibration_params p;
  p.tension = false;
  p.brazilian = false;
  return p;
}

/// `c` whose rate planning (calibration_params::expected, loading_params::cycles_to_peak)
/// expects the strengths of `t` where `c` leaves them unset (NaN): a fit loads its specimens
/// for the rock it is fitted to.
inline calibration_params expecting(calibration_params c, const calibration_targets& t) {
  auto set = [](double& v, double target) {
    if (std::isnan(v)) v = target;
  };
  set(c.expected.ucs, t.ucs);
  set(c.expected.cohesion, t.cohesion);
  set(c.expected.friction_angle, t.friction_angle);
  return c;
}

/// Relative cost of one suite run with these settings (for the fit's time planning): about
/// (specimen area) x (loading cycles, ~ 1 / rate) per test, plus the genesis of each seed
/// (about a quarter of a UCS at 1e-7 per cycle, docs/performance.md "Calibration").
inline double suite_cost(const calibration_params& c) {
  const double r = c.loading.strain_rate, rb = c.biaxial_loading().strain_rate;
  double tests = ((c.ucs ? 1 : 0) + (c.tension ? 0.2 : 0) + (c.brazilian ? 1 : 0)) * 1e-7 / r;
  if (c.biaxial) tests += double(c.confinements.size()) * 2.5 * 1e-7 / rb;  // confined runs go further
  return double(c.seeds.size()) * c.size_factor * c.size_factor * (tests + 0.25);
}

/// Everything a fit needs besides the start material and the evaluator.
struct fit_params {
  calibration_targets targets{};   ///< target values (targets_of / targets_from)
  fit_tolerances tolerance{};      ///< acceptance per property
  fit_weights weights{};           ///< objective weights; 0 = report only
  fit_free free{};                 ///< free micro-parameters
  /// The search ends when every fitted property is within this x its tolerance [-] in (0, 1]
  /// (tighter than the acceptance: the confirmation adds seed noise).
  double search_fraction = 0.6;
  std::size_t max_evaluations = 30;       ///< search evaluations before the first confirmation [-], >= 1
  std::size_t secant_evaluations = 20;    ///< of which at most this many before Nelder–Mead [-], >= 1
  std::size_t max_confirmations = 2;      ///< confirmations [-], >= 1
  std::size_t correction_evaluations = 4; ///< search evaluations after a failed confirmation [-], >= 0
  /// Wall time of the whole fit [s] > 0: no search evaluation is started that would leave less
  /// than the expected time of a confirmation (estimated from the search evaluations' times
  /// until one has been measured), and no further confirmation that would end after it.
  double time_budget = 3300;
  double range_factor = 8;   ///< log-scaled parameters stay within start / f .. start x f [-] > 1
  double fric_max = 2;       ///< upper bound of fric [-] > 0
  double rr_fric_max = 1;    ///< upper bound of rr_fric [-] in [1e-6, 10] (with fit_free::rr_fric)
  double pb_fa_min = 1;      ///< bounds of pb_fa [deg], 0 < min < max < 90
  double pb_fa_max = 88;
  double max_step = 0.7;     ///< trust radius of a secant step [coordinate units] > 0
  double simplex_step = 0.15;  ///< initial Nelder–Mead step [coordinate units] > 0
  /// Power p of the objective (sum_k w_k |rho_k/tol_k|^p)^(2/p) [-] in [2, 64]. 2: least
  /// squares, which, when two fitted properties conflict, leaves the one with the larger
  /// tolerance nearer its edge (rho_k/tol_k proportional to tol_k); a large p approaches the
  /// largest |rho/tol| and centres such a fit in the acceptance box (docs/calibration.md).
  double objective_power = 2;
  calibration_params search = default_fit_search_settings();    ///< settings of one search evaluation
  calibration_params confirm = default_fit_confirm_settings();  ///< settings of the confirmation

  void validate() const {
    tolerance.validate();
    weights.validate();
    require_open("search_fraction", search_fraction, 0, 1 + 1e-12);
    if (max_evaluations < 1) throw_invalid("max_evaluations", 0, "[1, inf)");
    if (secant_evaluations < 1) throw_invalid("secant_evaluations", 0, "[1, inf)");
    if (max_confirmations < 1) throw_invalid("max_confirmations", 0, "[1, inf)");
    require_positive("time_budget", time_budget);
    if (!(range_factor > 1) || !std::isfinite(range_factor)) throw_invalid("range_factor", range_factor, "(1, inf)");
    require_positive("fric_max", fric_max);
    require_closed("rr_fric_max", rr_fric_max, 1e-6, 10);
    require_open("pb_fa_min", pb_fa_min, 0, 90);
    require_open("pb_fa_max", pb_fa_max, pb_fa_min, 90);
    require_positive("max_step", max_step);
    require_positive("simplex_step", simplex_step);
    require_closed("objective_power", objective_power, 2, 64);
    search.validate();
    confirm.validate();
    const auto t = target_vector(targets), w = weights.vector();
    std::size_t fitted = 0;
    for (std::size_t k = 0; k < fit_property_count; ++k) {
      if (std::isnan(t[k])) continue;
      const std::string name = "targets." + std::string(fit_property_names[k]);
      if (k == std::size_t(fit_property::poisson)) require_open(name, t[k], -1, 0.5);
      else require_positive(name, t[k]);
      if (w[k] > 0) ++fitted;
    }
    if (fitted == 0) throw_invalid("targets (fitted properties with a weight > 0)", 0, "[1, 7]");
  }
};

/// One evaluation of the fit.
struct fit_iteration {
  /// Phases (the `phase` column of fit_iterations.csv).
  enum phase_t { start = 0, guess = 1, secant = 2, nelder_mead = 3, correction = 4, confirm = 5 };
  std::size_t index = 0;        ///< 0, 1, ... over all evaluations
  phase_t phase = start;
  specimen::material micro{};   ///< the micro-parameters evaluated
  fit_vector figures{};         ///< measured [Pa; -; deg]
  fit_vector errors{};          ///< relative error (nu: absolute); NaN for properties not fitted
  double objective = 0;         ///< sum w (rho/tol)^2 (objective_power: see fit_params) against the (shifted) targets of the phase
  /// Every fitted property within its tolerance (search rows: x search_fraction, against the
  /// targets of the phase, shifted by the bias in correction rows; `errors` are always against
  /// the true targets).
  bool within = false;
  double wall_time = 0;         ///< of this evaluation [s]
  double elapsed = 0;           ///< since the fit started [s]
};

/// "start", "guess", "secant", "nelder_mead", "correction", "confirm".
inline std::string_view phase_name(fit_iteration::phase_t p) {
  static constexpr std::array<std::string_view, 6> n = {"start", "guess", "secant", "nelder_mead", "correction",
                                                        "confirm"};
  return n[std::size_t(p)];
}

/// Result of fit_material.
struct fit_result {
  specimen::material fitted{};      ///< confirmed micro-parameters (best confirmed objective)
  calibration_result confirmation;  ///< the suite run that confirmed them
  fit_vector figures{};             ///< confirmed figures
  fit_vector errors{};              ///< confirmed errors (NaN: not fitted)
  std::array<bool, fit_property_count> fitted_property{};  ///< which properties were fitted
  std::array<bool, fit_property_count> accepted_property{};  ///< within tolerance (fitted ones)
  bool accepted = false;            ///< every fitted property within tolerance
  std::vector<fit_iteration> iterations;
  std::size_t search_evaluations = 0;
  std::size_t confirmations = 0;
  std::string stop_reason;          ///< why the (last) search ended
  double wall_time = 0;             ///< [s]
  /// The settings the search evaluations and the confirmations ran with: fit_params::search and
  /// ::confirm with the tests a fitted strength needs (tension, Brazilian) and the targets as the
  /// expected strengths (expecting()). Report these, not fit_params' own.
  calibration_params search_settings, confirm_settings;
};

/// Observer called after every evaluation (e.g. fit_log::write).
using fit_observer = std::function<void(const fit_iteration&)>;

/// The default evaluator: runs the calibration suite on the simulation model M (E and nu with
/// the window of `p.fit`, crack-free when `p.fit.end_before_first_crack`: extract_properties).
template <class M = specimen::genesis_model>
struct simulation_evaluator {
  calibration_progress progress{};
  calibration_result operator()(const specimen::material& m, const calibration_params& p) const {
    return run_calibration<M>(m, p, progress);
  }
};

namespace detail {

/// Solves the n x n system A x = b (A row-major, symmetric positive semi-definite plus a
/// positive diagonal: the normal equations of the local model and of the damped Gauss-Newton
/// step) with Eigen's LDLT (Cholesky with symmetric pivoting); false if A is singular.
inline bool solve_symmetric(const std::vector<double>& a, const std::vector<double>& b, std::size_t n,
                            std::vector<double>& x) {
  using matrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  const Eigen::LDLT<matrix> ldlt(Eigen::Map<const matrix>(a.data(), Eigen::Index(n), Eigen::Index(n)));
  if (ldlt.info() != Eigen::Success || !(ldlt.vectorD().cwiseAbs().minCoeff() > 1e-300)) return false;
  x.resize(n);
  Eigen::Map<Eigen::VectorXd>(x.data(), Eigen::Index(n)) =
      ldlt.solve(Eigen::Map<const Eigen::VectorXd>(b.data(), Eigen::Index(n)));
  return true;
}

/// One search coordinate: which parameter, how it is mapped, its bounds and trust scale.
struct fit_coordinate {
  micro_parameter what;
  double lo, hi;   ///< bounds [coordinate units]
  double scale;    ///< one trust / simplex unit [coordinate units]
};

constexpr double deg = 3.14159265358979323846 / 180.0;

/// The parameter map between coordinates and a material.
struct fit_map {
  specimen::material base{};
  std::vector<fit_coordinate> coords;
  std::vector<double> x0;  ///< coordinates of `base` (evaluated as `base` itself, no round trip)
  double pb_emod_ratio = 1, pb_kratio_ratio = 1;
  bool tie_e = true, tie_k = true;

  static double get(const specimen::material& m, micro_parameter w) {
    switch (w) {
      case micro_parameter::emod: return std::log(m.emod);
      case micro_parameter::pb_emod: return std::log(m.pb_emod);
      case micro_parameter::kratio: return std::log(m.kratio);
      case micro_parameter::pb_kratio: return std::log(m.pb_kratio);
      case micro_parameter::pb_coh: return std::log(m.pb_coh);
      case micro_parameter::pb_fa: return std::log(std::tan(m.pb_fa * deg));
      case micro_parameter::fric: return m.fric;
      case micro_parameter::pb_ten: return std::log(m.pb_ten);
      case micro_parameter::rr_fric: return m.rr_fric;
    }
    return 0;
  }
  std::vector<double> coordinates(const specimen::material& m) const {
    std::vector<double> x;
    for (const auto& c : coords) x.push_back(std::clamp(get(m, c.what), c.lo, c.hi));
    return x;
  }
  specimen::material material(const std::vector<double>& x) const {
    specimen::material m = base;
    for (std::size_t i = 0; i < coords.size(); ++i) {
      const double v = std::clamp(x[i], coords[i].lo, coords[i].hi);
      switch (coords[i].what) {
        case micro_parameter::emod: m.emod = std::exp(v); break;
        case micro_parameter::pb_emod: m.pb_emod = std::exp(v); break;
        case micro_parameter::kratio: m.kratio = std::exp(v); break;
        case micro_parameter::pb_kratio: m.pb_kratio = std::exp(v); break;
        case micro_parameter::pb_coh: m.pb_coh = std::exp(v); break;
        case micro_parameter::pb_fa: m.pb_fa = std::atan(std::exp(v)) / deg; break;
        case micro_parameter::fric: m.fric = std::max(0.0, v); break;
        case micro_parameter::pb_ten: m.pb_ten = std::exp(v); break;
        case micro_parameter::rr_fric: m.rr_fric = std::max(0.0, v); break;
      }
    }
    if (tie_e) m.pb_emod = m.emod * pb_emod_ratio;
    if (tie_k) m.pb_kratio = m.kratio * pb_kratio_ratio;
    return m;
  }
  std::vector<double> project(std::vector<double> x) const {
    for (std::size_t i = 0; i < coords.size(); ++i) x[i] = std::clamp(x[i], coords[i].lo, coords[i].hi);
    return x;
  }
};

/// Prior sensitivity d rho_k / d x_j of the known scalings (docs/calibration.md "Automatic
/// calibration"): E ~ emod, nu rises with kratio, strengths ~ pb_coh, the cap of the tensile
/// bond strength c/tan(phi_b) falls with pb_fa, phi rises with pb_fa and fric.
inline fit_vector prior_column(micro_parameter w, bool tie_e, bool tie_k, bool pb_ten_always) {
  using P = fit_property;
  fit_vector c{};
  auto at = [&](P p) -> double& { return c[std::size_t(p)]; };
  switch (w) {
    case micro_parameter::emod: at(P::young) = tie_e ? 1.0 : 0.5; break;
    case micro_parameter::pb_emod: at(P::young) = 0.5; break;
    case micro_parameter::kratio:
      at(P::young) = tie_k ? -0.3 : -0.2;
      at(P::poisson) = tie_k ? 0.2 : 0.14;
      break;
    case micro_parameter::pb_kratio:
      at(P::young) = -0.1;
      at(P::poisson) = 0.06;
      break;
    case micro_parameter::pb_coh:
      at(P::ucs) = at(P::cohesion) = at(P::tensile) = at(P::brazilian) = 1.0;
      break;
    case micro_parameter::pb_fa:
      at(P::ucs) = -0.3;
      at(P::cohesion) = -0.45;
      at(P::friction_angle) = 0.29;
      at(P::tensile) = at(P::brazilian) = -0.7;
      break;
    case micro_parameter::fric:
      // measured (sandstone 1, fric 0.03 -> 0.5 -> 1.0, docs/calibration.md "Automatic
      // calibration"), mean slope over fric 0..1: UCS rises much more than c (c/UCS falls),
      // phi and E rise, nu falls (sliding contacts carry shear)
      at(P::young) = 0.14;
      at(P::poisson) = -0.10;
      at(P::ucs) = 0.5;
      at(P::cohesion) = 0.12;
      at(P::friction_angle) = 0.11;
      break;
    case micro_parameter::pb_ten:
      if (pb_ten_always) {  // fit_free::pb_ten_always: pb_ten searched to shape the envelope
        // UCS, c, phi: measured where tensile breaks shape the envelope (sandstone 1, pb_rmul
        // 1.3, pb_ten 25 -> 40 -> 1000 MPa, docs/calibration.md "Automatic calibration"), the
        // mean of the two slopes; tensile: assumed (not measured), below the shear cap T follows
        // pb_ten
        at(P::ucs) = 0.35;
        at(P::cohesion) = 0.25;
        at(P::friction_angle) = 0.12;
        at(P::tensile) = at(P::brazilian) = 0.6;
        break;
      }
      at(P::tensile) = at(P::brazilian) = 0.3;
      at(P::ucs) = 0.05;
      break;
    case micro_parameter::rr_fric:
      // measured (sandstone 1, half size, rr_fric 0 -> 0.3 at two points, docs/calibration.md
      // "Automatic calibration"), the mean of the two slopes per unit rr_fric
      at(P::ucs) = 0.3;
      at(P::cohesion) = 0.37;
      at(P::friction_angle) = 0.12;
      break;
  }
  return c;
}

/// Residual rho_k: ln(figure/target) (nu: figure - target); NaN if not measurable.
inline double residual(std::size_t k, double figure, double target) {
  if (!std::isfinite(figure)) return std::numeric_limits<double>::quiet_NaN();
  if (k == std::size_t(fit_property::poisson)) return figure - target;
  if (!(figure > 0)) return std::numeric_limits<double>::quiet_NaN();
  return std::log(figure / target);
}

/// The error that is checked against the tolerance: figure/target - 1 (nu: figure - target).
inline double error_of(std::size_t k, double figure, double target) {
  if (k == std::size_t(fit_property::poisson)) return figure - target;
  return figure / target - 1.0;
}

}  // namespace detail

/// Writes every evaluation of a fit as one row of a CSV file (io/csv.hpp, flushed per row):
/// iteration, phase (0 start, 1 guess, 2 secant, 3 nelder_mead, 4 correction, 5 confirm), the
/// micro-parameters emod_Pa, pb_emod_Pa, kratio, pb_kratio, pb_coh_Pa, pb_fa_deg, fric, pb_ten_Pa,
/// rr_fric, the figures E_GPa, nu, UCS_MPa, tensile_MPa, brazilian_MPa, cohesion_MPa, friction_deg, the
/// errors err_<property> (relative; nu absolute; NaN when not fitted), objective, within (0/1),
/// wall_time_s, elapsed_s.
class fit_log {
 public:
  explicit fit_log(const std::string& path)
      : w_(path,
           {"iteration", "phase", "emod_Pa", "pb_emod_Pa", "kratio", "pb_kratio", "pb_coh_Pa", "pb_fa_deg", "fric",
            "pb_ten_Pa", "rr_fric", "E_GPa", "nu", "UCS_MPa", "tensile_MPa", "brazilian_MPa", "cohesion_MPa", "friction_deg",
            "err_E", "err_nu", "err_UCS", "err_tensile", "err_brazilian", "err_cohesion", "err_friction", "objective",
            "within", "wall_time_s", "elapsed_s"},
           io::csv_options{.flush_every_rows = 1, .flush_every_seconds = 0}) {}

  void write(const fit_iteration& it) {
    const auto& m = it.micro;
    const auto& f = it.figures;
    const auto& e = it.errors;
    std::vector<double> row = {double(it.index), double(it.phase), m.emod, m.pb_emod, m.kratio, m.pb_kratio,
                               m.pb_coh, m.pb_fa, m.fric, m.pb_ten, m.rr_fric, f[0] / 1e9, f[1], f[2] / 1e6, f[3] / 1e6,
                               f[4] / 1e6, f[5] / 1e6, f[6]};
    row.insert(row.end(), e.begin(), e.end());
    row.insert(row.end(), {it.objective, it.within ? 1.0 : 0.0, it.wall_time, it.elapsed});
    w_.row(std::span<const double>(row));
  }
  void close() { w_.close(); }
  const std::string& path() const { return w_.path(); }

 private:
  io::csv_writer w_;
};

/// \brief Fits the micro-parameters of `start` to `p.targets` (see the file comment).
/// \param evaluate callable `calibration_result(const specimen::material&, const calibration_params&)`.
template <class Evaluator>
fit_result fit_material(const specimen::material& start, const fit_params& p, Evaluator&& evaluate,
                        const fit_observer& observer = {}) {
  p.validate();
  (void)specimen::contact_params(start);
  using clock = std::chrono::steady_clock;
  const auto t0 = clock::now();
  auto elapsed = [&] { return std::chrono::duration<double>(clock::now() - t0).count(); };
  constexpr std::size_t K = fit_property_count;
  const fit_vector target = target_vector(p.targets), w = p.weights.vector(), tol = p.tolerance.vector();
  fit_result out;
  std::vector<std::size_t> fitted;  // indices of the fitted properties
  for (std::size_t k = 0; k < K; ++k) {
    out.fitted_property[k] = std::isfinite(target[k]) && w[k] > 0;
    if (out.fitted_property[k]) fitted.push_back(k);
  }
  const bool strength_t = out.fitted_property[std::size_t(fit_property::tensile)];
  const bool strength_b = out.fitted_property[std::size_t(fit_property::brazilian)];
  // A fitted strength needs its test in both; a test the caller asked for stays in (the
  // confirmation does not take the search's flags, which would drop e.g. --tests tension).
  calibration_params search = expecting(p.search, p.targets), confirm = expecting(p.confirm, p.targets);
  search.tension = search.tension || strength_t;
  confirm.tension = confirm.tension || strength_t;
  search.brazilian = search.brazilian || strength_b;
  confirm.brazilian = confirm.brazilian || strength_b;
  out.search_settings = search;
  out.confirm_settings = confirm;

  // The parameter map.
  detail::fit_map map;
  map.base = start;
  map.tie_e = p.free.tie_pb_emod;
  map.tie_k = p.free.tie_pb_kratio;
  map.pb_emod_ratio = start.pb_emod / start.emod;
  map.pb_kratio_ratio = start.pb_kratio / start.kratio;
  const double lr = std::log(p.range_factor);
  auto add_log = [&](micro_parameter what, double value) {
    require_positive(std::string(micro_parameter_names[std::size_t(what)]) + " (start value of a free parameter)", value);
    map.coords.push_back({what, std::log(value) - lr, std::log(value) + lr, 1.0});
  };
  if (p.free.emod) add_log(micro_parameter::emod, start.emod);
  if (p.free.emod && !p.free.tie_pb_emod) add_log(micro_parameter::pb_emod, start.pb_emod);
  if (p.free.kratio) add_log(micro_parameter::kratio, start.kratio);
  if (p.free.kratio && !p.free.tie_pb_kratio) add_log(micro_parameter::pb_kratio, start.pb_kratio);
  if (p.free.pb_coh) add_log(micro_parameter::pb_coh, start.pb_coh);
  if (p.free.pb_fa) {
    require_open("pb_fa (start value of a free parameter)", start.pb_fa, 0, 90);
    map.coords.push_back({micro_parameter::pb_fa, std::log(std::tan(p.pb_fa_min * detail::deg)),
                          std::log(std::tan(p.pb_fa_max * detail::deg)), 1.0});
  }
  if (p.free.fric) map.coords.push_back({micro_parameter::fric, 0.0, p.fric_max, 0.5});
  if (p.free.pb_ten && (strength_t || strength_b || p.free.pb_ten_always)) add_log(micro_parameter::pb_ten, start.pb_ten);
  if (p.free.rr_fric) map.coords.push_back({micro_parameter::rr_fric, 0.0, p.rr_fric_max, 0.25});
  const std::size_t n = map.coords.size();
  if (n == 0) throw_invalid("free (number of free micro-parameters)", 0, "[1, 9]");
  std::vector<fit_vector> prior(n);
  for (std::size_t j = 0; j < n; ++j)
    prior[j] = detail::prior_column(map.coords[j].what, map.tie_e, map.tie_k, p.free.pb_ten_always);

  // Evaluations of the search settings: coordinates, figures, time.
  struct record { std::vector<double> x; fit_vector fig; double objective; bool valid; };
  std::vector<record> recs;
  fit_vector offset{};  // bias of the search settings (confirm - search residual), added to rho
  auto residuals = [&](const fit_vector& fig, const fit_vector& off, bool& valid) {
    fit_vector r{};
    valid = true;
    for (std::size_t k : fitted) {
      r[k] = detail::residual(k, fig[k], target[k]) + off[k];
      if (!std::isfinite(r[k])) valid = false;
    }
    return r;
  };
  auto objective_of = [&](const fit_vector& fig, const fit_vector& off) {
    bool valid = true;
    const auto r = residuals(fig, off, valid);
    if (!valid) return 1e6;
    // (sum_k w_k |rho_k/tol_k|^p)^(2/p): p = 2 is least squares; the power 2/p keeps the
    // scale of a squared tolerance fraction for every p
    const double pw = p.objective_power;
    double s = 0;
    for (std::size_t k : fitted) s += w[k] * std::pow(std::abs(r[k] / tol[k]), pw);
    return pw == 2 ? s : std::pow(s, 2 / pw);
  };
  // Search errors are judged against the shifted targets: error of exp(rho) - 1 (nu: rho).
  auto within_of = [&](const fit_vector& fig, const fit_vector& off, double fraction) {
    bool valid = true;
    const auto r = residuals(fig, off, valid);
    if (!valid) return false;
    for (std::size_t k : fitted) {
      const double e = k == std::size_t(fit_property::poisson) ? r[k] : std::exp(r[k]) - 1.0;
      if (!(std::abs(e) <= fraction * tol[k])) return false;
    }
    return true;
  };
  std::size_t index = 0;
  double search_seconds = 0;
  std::size_t search_count = 0;
  double confirm_seconds = -1;  // measured time of a confirmation, once known
  auto expected_confirm = [&] {
    if (confirm_seconds >= 0) return confirm_seconds;
    if (search_count == 0) return 0.0;
    return search_seconds / double(search_count) * suite_cost(confirm) / suite_cost(search);
  };
  auto make_iteration = [&](fit_iteration::phase_t ph, const specimen::material& m, const fit_vector& fig,
                            const fit_vector& off, double secs, double fraction) {
    fit_iteration it;
    it.index = index++;
    it.phase = ph;
    it.micro = m;
    it.figures = fig;
    for (std::size_t k = 0; k < K; ++k)
      it.errors[k] = out.fitted_property[k] ? detail::error_of(k, fig[k], target[k])
                                            : std::numeric_limits<double>::quiet_NaN();
    it.objective = objective_of(fig, off);
    it.within = within_of(fig, off, fraction);
    it.wall_time = secs;
    it.elapsed = elapsed();
    out.iterations.push_back(it);
    if (observer) observer(it);
    return it;
  };
  std::size_t budget_left = p.max_evaluations;
  bool converged = false;
  std::string reason;
  // One more search evaluation must leave the time of one confirmation (a correction and a
  // further confirmation only run in the time that is left after the first one).
  auto time_left_for_one = [&] {
    const double per = search_count ? search_seconds / double(search_count) : 0.0;
    return elapsed() + per + expected_confirm() <= p.time_budget;
  };
  auto can_search = [&] {
    if (converged) return false;
    if (budget_left == 0) { reason = "evaluation cap"; return false; }
    if (!time_left_for_one()) { reason = "time budget"; return false; }
    return true;
  };
  auto evaluate_search = [&](std::vector<double> x, fit_iteration::phase_t ph) {
    x = map.project(x);
    const specimen::material m = x == map.x0 ? start : map.material(x);
    const auto ts = clock::now();
    const calibration_result r = evaluate(m, search);
    const double secs = std::chrono::duration<double>(clock::now() - ts).count();
    search_seconds += secs;
    ++search_count;
    ++out.search_evaluations;
    if (budget_left > 0) --budget_left;
    const fit_vector fig = figures_of(r);
    bool valid = true;
    (void)residuals(fig, offset, valid);
    recs.push_back({x, fig, objective_of(fig, offset), valid});
    const auto it = make_iteration(ph, m, fig, offset, secs, p.search_fraction);
    if (it.within) {
      converged = true;
      reason = "within the search tolerance";
    }
    return recs.back().objective;
  };
  // Best evaluation: within the search tolerance first, then the smallest objective.
  auto best_index = [&] {
    std::size_t b = 0;
    bool bw = within_of(recs[0].fig, offset, p.search_fraction);
    for (std::size_t i = 1; i < recs.size(); ++i) {
      const bool wi = within_of(recs[i].fig, offset, p.search_fraction);
      if ((wi && !bw) || (wi == bw && recs[i].objective < recs[b].objective)) {
        b = i;
        bw = wi;
      }
    }
    return b;
  };
  // Local linear model around recs[b]: rows J_k (d rho_k / d x, scaled coordinates).
  auto local_model = [&](std::size_t b, bool prior_only) {
    std::vector<fit_vector> J = prior;  // J[j][k]
    for (std::size_t j = 0; j < n; ++j)
      for (std::size_t k = 0; k < K; ++k) J[j][k] *= map.coords[j].scale;
    if (prior_only || !recs[b].valid) return J;
    bool vb = true;
    const auto rb = residuals(recs[b].fig, offset, vb);
    const double lambda = 0.01;  // prior weight: like one evaluation 0.1 away along each coordinate
    std::vector<double> A(n * n, 0.0);
    std::vector<std::vector<double>> rhs(K, std::vector<double>(n, 0.0));
    for (std::size_t i = 0; i < recs.size(); ++i) {
      if (i == b || !recs[i].valid) continue;
      bool vi = true;
      const auto ri = residuals(recs[i].fig, offset, vi);
      std::vector<double> dx(n);
      double d2 = 0;
      for (std::size_t j = 0; j < n; ++j) {
        dx[j] = (recs[i].x[j] - recs[b].x[j]) / map.coords[j].scale;
        d2 += dx[j] * dx[j];
      }
      if (d2 < 1e-12) continue;
      const double om = 1.0 / (1.0 + d2 / 0.25);  // nearer evaluations count more
      for (std::size_t a = 0; a < n; ++a) {
        for (std::size_t c = 0; c < n; ++c) A[a * n + c] += om * dx[a] * dx[c];
        for (std::size_t k : fitted) rhs[k][a] += om * dx[a] * (ri[k] - rb[k]);
      }
    }
    for (std::size_t a = 0; a < n; ++a) A[a * n + a] += lambda;
    for (std::size_t k : fitted) {
      std::vector<double> bvec(n), sol;
      for (std::size_t a = 0; a < n; ++a) bvec[a] = rhs[k][a] + lambda * J[a][k];
      if (detail::solve_symmetric(A, bvec, n, sol))
        for (std::size_t a = 0; a < n; ++a) J[a][k] = sol[a];
    }
    return J;
  };
  // Levenberg–Marquardt step from recs[b] on the model J within the trust radius (scaled units).
  auto lm_step = [&](std::size_t b, const std::vector<fit_vector>& J, double radius) {
    bool vb = true;
    const auto rb = residuals(recs[b].fig, offset, vb);
    // damped Gauss-Newton step minimising sum_k s_k (rho_k + J_k . d)^2 inside the radius
    auto solve = [&](const fit_vector& s) {
      std::vector<double> H(n * n, 0.0), g(n, 0.0);
      for (std::size_t k : fitted) {
        for (std::size_t a = 0; a < n; ++a) {
          g[a] -= s[k] * J[a][k] * rb[k];
          for (std::size_t c = 0; c < n; ++c) H[a * n + c] += s[k] * J[a][k] * J[c][k];
        }
      }
      double trace = 0;
      for (std::size_t a = 0; a < n; ++a) trace += H[a * n + a];
      double mu = 1e-6 * std::max(trace, 1e-12);
      std::vector<double> d(n, 0.0);
      for (int it = 0; it < 60; ++it, mu *= 3) {
        auto Hm = H;
        for (std::size_t a = 0; a < n; ++a) Hm[a * n + a] += mu;
        if (!detail::solve_symmetric(Hm, g, n, d)) continue;
        double mx = 0;
        for (double v : d) mx = std::max(mx, std::abs(v));
        if (mx <= radius) break;
      }
      double mx = 0;
      for (double v : d) mx = std::max(mx, std::abs(v));
      if (mx > radius)
        for (double& v : d) v *= radius / mx;
      return d;
    };
    fit_vector s{};
    for (std::size_t k : fitted) s[k] = w[k] / (tol[k] * tol[k]);
    auto d = solve(s);
    // objective_power p > 2: the p-norm of the linear model by iteratively reweighted least
    // squares (weights |rho/tol|^(p-2) of the predicted residuals), each solution taken with
    // the factor 1/(p-1), which makes the iteration Newton's method on the p-norm (Burrus,
    // "Iterative reweighted least squares", OpenStax CNX 2012).
    const double pw = p.objective_power;
    if (pw > 2)
      for (int it = 0; it < 80; ++it) {
        fit_vector q{};
        double big = 0;
        for (std::size_t k : fitted) {
          double r = rb[k];
          for (std::size_t a = 0; a < n; ++a) r += J[a][k] * d[a];
          q[k] = std::abs(r / tol[k]);
          big = std::max(big, q[k]);
        }
        if (!(big > 0)) break;
        for (std::size_t k : fitted) s[k] = w[k] / (tol[k] * tol[k]) * std::pow(std::max(q[k] / big, 1e-3), pw - 2);
        const auto dn = solve(s);
        double change = 0;
        for (std::size_t a = 0; a < n; ++a) {
          const double step = (dn[a] - d[a]) / (pw - 1);
          d[a] += step;
          change = std::max(change, std::abs(step));
        }
        if (change < 1e-6) break;
      }
    std::vector<double> x = recs[b].x;
    for (std::size_t a = 0; a < n; ++a) x[a] += d[a] * map.coords[a].scale;
    return map.project(x);
  };
  auto seen = [&](const std::vector<double>& x) {
    for (const auto& r : recs) {
      double mx = 0;
      for (std::size_t j = 0; j < n; ++j) mx = std::max(mx, std::abs(r.x[j] - x[j]) / map.coords[j].scale);
      if (mx < 1e-3) return true;
    }
    return false;
  };
  // Secant phase: returns when converged, out of budget, or stalled.
  double radius = p.max_step;
  // Stalled: the trust radius has shrunk below 0.02, the model's step is below 0.02, or three
  // steps in a row improved the best objective by less than 2 %.
  auto secant_phase = [&](std::size_t max_steps, fit_iteration::phase_t ph) {
    std::size_t flat = 0;
    for (std::size_t s = 0; s < max_steps && can_search(); ++s) {
      const std::size_t b = best_index();
      const auto J = local_model(b, false);
      const auto x = lm_step(b, J, radius);
      double step = 0;
      for (std::size_t j = 0; j < n; ++j) step = std::max(step, std::abs(x[j] - recs[b].x[j]) / map.coords[j].scale);
      if (step < 0.02) { reason = "secant steps stalled"; return; }
      if (seen(x)) {
        radius *= 0.5;
        if (radius < 0.02) { reason = "secant steps stalled"; return; }
        continue;
      }
      const double before = recs[b].objective;
      const double f = evaluate_search(x, ph);
      if (f < before) radius = std::min(p.max_step, radius * 1.5);
      else radius *= 0.5;
      flat = f < 0.98 * before ? 0 : flat + 1;
      if (radius < 0.02 || flat >= 3) { reason = "secant steps stalled"; return; }
    }
  };

  // 1. start, 2. first guess from the scalings.
  map.x0 = map.coordinates(start);
  const std::vector<double> x_start = map.x0;
  evaluate_search(x_start, fit_iteration::start);
  if (can_search() && recs[0].valid) {
    const auto J0 = local_model(0, true);
    evaluate_search(lm_step(0, J0, 2.0 * p.max_step), fit_iteration::guess);
  }
  // 3. secant, 4. Nelder–Mead.
  secant_phase(p.secant_evaluations > out.search_evaluations ? p.secant_evaluations - out.search_evaluations : 0,
               fit_iteration::secant);
  if (can_search()) {
    const std::size_t b = best_index();
    optimize::nelder_mead_params nm;
    nm.max_evaluations = budget_left;
    nm.steps.resize(n);
    for (std::size_t j = 0; j < n; ++j) {
      nm.steps[j] = p.simplex_step * map.coords[j].scale;
      nm.lower.push_back(map.coords[j].lo);
      nm.upper.push_back(map.coords[j].hi);
    }
    nm.initial_value = recs[b].objective;  // the start vertex is evaluated already
    nm.x_tolerance = 1e-3;
    nm.f_tolerance = 1e-3;
    (void)optimize::nelder_mead([&](const std::vector<double>& x) { return evaluate_search(x, fit_iteration::nelder_mead); },
                                recs[b].x, nm, [&] { return !can_search(); });
    if (!converged && reason.empty()) reason = "Nelder-Mead converged outside the tolerance";
  }
  if (reason.empty()) reason = converged ? "within the search tolerance" : "search ended";

  // 5. confirmation(s).
  double best_confirmed = std::numeric_limits<double>::infinity();
  const fit_vector no_offset{};
  for (std::size_t c = 0; c < p.max_confirmations; ++c) {
    const std::size_t b = best_index();
    const specimen::material m = recs[b].x == map.x0 ? start : map.material(recs[b].x);
    const auto ts = clock::now();
    calibration_result r = evaluate(m, confirm);
    const double secs = std::chrono::duration<double>(clock::now() - ts).count();
    confirm_seconds = secs;
    ++out.confirmations;
    const fit_vector fig = figures_of(r);
    const auto it = make_iteration(fit_iteration::confirm, m, fig, no_offset, secs, 1.0);
    if (it.objective < best_confirmed) {
      best_confirmed = it.objective;
      out.fitted = m;
      out.confirmation = std::move(r);
      out.figures = fig;
      out.errors = it.errors;
      out.accepted = it.within;
      out.stop_reason = reason;
    }
    if (it.within || c + 1 == p.max_confirmations) break;
    // Bias of the search settings at this point, then a few corrected secant steps.
    bool v1 = true, v2 = true;
    const auto rc = residuals(fig, no_offset, v1);
    const auto rs = residuals(recs[b].fig, no_offset, v2);
    if (!v1 || !v2) break;
    for (std::size_t k : fitted) offset[k] = rc[k] - rs[k];
    for (auto& rec : recs) rec.objective = rec.valid ? objective_of(rec.fig, offset) : 1e6;
    converged = false;
    reason.clear();
    budget_left = p.correction_evaluations;
    radius = p.max_step;
    secant_phase(p.correction_evaluations, fit_iteration::correction);
    if (reason.empty()) reason = converged ? "within the search tolerance" : "correction steps done";
    if (best_index() == b) break;                            // no better point to confirm
    if (elapsed() + confirm_seconds > p.time_budget) break;  // no time for another confirmation
  }
  for (std::size_t k = 0; k < K; ++k)
    out.accepted_property[k] =
        out.fitted_property[k] && std::isfinite(out.errors[k]) && std::abs(out.errors[k]) <= tol[k];
  out.wall_time = elapsed();
  return out;
}

/// fit_material with the simulation evaluator (run_calibration on model M).
template <class M = specimen::genesis_model>
fit_result fit_by_simulation(const specimen::material& start, const fit_params& p, const fit_observer& observer = {},
                             const calibration_progress& progress = {}) {
  return fit_material(start, p, simulation_evaluator<M>{progress}, observer);
}

}  // namespace hfdem::experiment
