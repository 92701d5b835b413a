// SPDX-License-Identifier: MIT
/// \file Fit of a filling's joint strength to its lap-shear strength tau_0 (SPEC.md §5,
/// MODEL.md §4.4; docs/lap_shear.md): a 1D root search on the cohesion s = sj_coh, with
/// sj_ten = ten_ratio x s tied to it, for tau(s) - tau_0 = 0, where tau(s) is measured by the
/// lap-shear twin (lab/lap_shear.hpp) on one prepared specimen (the packing does not depend on
/// the strengths, so it is built once and copied for every evaluation). The root is bracketed
/// from the uniform-shear guess s_0 = tau_0 A / sum A^j and solved by Boost.Math's
/// bracket_and_solve_root (TOMS 748 inside the bracket); tau rises with s.
#pragma once
#include <hfdem/core/error.hpp>
#include <hfdem/lab/lap_shear.hpp>

#include <boost/math/tools/roots.hpp>

#include <cmath>
#include <cstdint>
#include <functional>
#include <map>
#include <sstream>
#include <vector>

namespace hfdem::lab {

/// Settings of a strength fit.
struct lap_shear_fit_params {
  double target = 0;          ///< tau_0 [Pa] > 0
  double ten_ratio = 1;       ///< sj_ten / sj_coh, fixed during the fit [-] >= 0
  double tolerance = 0.05;    ///< accepted |tau - tau_0| / tau_0 [-] in (0, 1)
  /// The search stops once the bracket on s is narrower than this fraction of s [-] in (0, 0.1].
  double bracket_width = 2e-3;
  double bracket_factor = 1.25;  ///< the guess is multiplied / divided by this until tau - tau_0 changes sign [-] > 1
  int max_evaluations = 16;   ///< lap-shear runs at most [-] >= 2

  void validate() const {
    require_positive("target", target);
    require_non_negative("ten_ratio", ten_ratio);
    require_open("tolerance", tolerance, 0, 1);
    require_open("bracket_width", bracket_width, 0, 0.1 + 1e-15);
    if (!(bracket_factor > 1) || !std::isfinite(bracket_factor)) throw_invalid("bracket_factor", bracket_factor, "(1, inf)");
    if (max_evaluations < 2) throw_invalid("max_evaluations", max_evaluations, "[2, inf)");
  }
};

/// One lap-shear run of the search.
struct lap_shear_evaluation {
  double sj_coh = 0;          ///< [Pa]
  double sj_ten = 0;          ///< [Pa]
  double shear_strength = 0;  ///< measured tau [Pa]
};

/// Outcome of a fit.
struct lap_shear_fit_result {
  typename contact::smooth_joint<dim2, double>::params joint{};  ///< fitted joint (strengths set)
  lap_shear_result test{};        ///< the lap-shear run of the fitted joint
  std::vector<lap_shear_evaluation> evaluations;  ///< every run, in order
  double relative_error = 0;      ///< (tau - tau_0) / tau_0 of the fitted joint [-]
  bool accepted = false;          ///< |relative_error| <= tolerance
};

/// \brief Fits sj_coh (and sj_ten = ten_ratio sj_coh) of the joint set of `s` in the prepared
/// simulation `prepared` (build_lap_shear, not yet loaded) so the lap-shear strength is
/// f.target. `on_evaluation` is called after every run. The fitted joint is the evaluated one
/// with the smallest |tau - tau_0|.
template <class M>
lap_shear_fit_result fit_lap_shear(const simulation<M>& prepared, const lap_shear_specimen& s,
                                   const lap_shear_params& p, const lap_shear_fit_params& f,
                                   const std::function<void(const lap_shear_evaluation&)>& on_evaluation = {}) {
  p.validate();
  f.validate();
  if (s.joint_set >= prepared.joint_sets.size())
    throw_invalid("joint_set", double(s.joint_set), "[0, number of joint sets)");
  lap_shear_fit_result out;
  std::map<double, lap_shear_result> runs;  // s -> run (the solver may ask twice)
  auto run = [&](double coh) -> const lap_shear_result& {
    if (auto it = runs.find(coh); it != runs.end()) return it->second;
    if (int(runs.size()) >= f.max_evaluations) {
      std::ostringstream os;
      os << "hfdem: lap-shear fit: no strength within the bracket tolerance after " << f.max_evaluations
         << " evaluations (parameter 'max_evaluations')";
      throw simulation_error(os.str());
    }
    simulation<M> sim = prepared;
    auto& jp = sim.joint_sets[s.joint_set];
    jp.sj_coh = coh;
    jp.sj_ten = f.ten_ratio * coh;
    const auto& r = runs.emplace(coh, run_lap_shear(sim, s, p)).first->second;
    out.evaluations.push_back({coh, f.ten_ratio * coh, r.shear_strength});
    if (on_evaluation) on_evaluation(out.evaluations.back());
    return r;
  };
  auto residual = [&](double coh) { return run(coh).shear_strength - f.target; };
  // Uniform shear over the joints: tau A = s sum A^j.
  const double guess = f.target * s.overlap_area / s.joint_area;
  auto narrow = [&](double a, double b) { return std::abs(b - a) <= f.bracket_width * 0.5 * std::abs(a + b); };
  std::uintmax_t iterations = std::uintmax_t(f.max_evaluations);
  try {
    (void)boost::math::tools::bracket_and_solve_root(residual, guess, f.bracket_factor, true, narrow, iterations);
  } catch (const boost::math::evaluation_error& e) {
    throw simulation_error(std::string("hfdem: lap-shear fit: Boost.Math root search failed: ") + e.what());
  }
  // The best evaluated strength.
  double best = runs.begin()->first;
  for (const auto& [coh, r] : runs)
    if (std::abs(r.shear_strength - f.target) < std::abs(runs.at(best).shear_strength - f.target)) best = coh;
  out.joint = prepared.joint_sets[s.joint_set];
  out.joint.sj_coh = best;
  out.joint.sj_ten = f.ten_ratio * best;
  out.test = runs.at(best);
  out.relative_error = (out.test.shear_strength - f.target) / f.target;
  out.accepted = std::abs(out.relative_error) <= f.tolerance;
  return out;
}

}  // namespace hfdem::lab
