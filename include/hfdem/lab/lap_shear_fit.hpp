// SPDX-License-Identifier: MIT
/// \file Fit of a filling's joint strength to its lap-shear strength tau_0 (SPEC.md §5,
/// MODEL.md §4.4; docs/lap_shear.md): a 1D root search on the cohesion s = sj_coh, with
/// sj_ten = ten_ratio x s tied to it, for tau(s) - tau_0 = 0, where tau(s) is the mean
/// lap-shear strength (lab/lap_shear.hpp) over a few prepared specimens (packing seeds; a
/// packing does not depend on the strengths, so each is built once and copied for every
/// evaluation). The root is bracketed from the uniform-shear guess s_0 = tau_0 A / sum A^j and
/// solved by Boost.Math's bracket_and_solve_root (TOMS 748 inside the bracket); tau rises with s.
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

/// One evaluation of the search (a lap-shear run per specimen).
struct lap_shear_evaluation {
  double sj_coh = 0;          ///< [Pa]
  double sj_ten = 0;          ///< [Pa]
  double shear_strength = 0;  ///< mean measured tau over the specimens [Pa]
  std::vector<double> per_specimen;  ///< tau of each specimen [Pa]
};

/// Outcome of a fit.
struct lap_shear_fit_result {
  typename contact::smooth_joint<dim2, double>::params joint{};  ///< fitted joint (strengths set)
  std::vector<lap_shear_result> tests;  ///< the lap-shear runs of the fitted joint, one per specimen
  double shear_strength = 0;      ///< their mean tau [Pa]
  std::vector<lap_shear_evaluation> evaluations;  ///< every run, in order
  double relative_error = 0;      ///< (tau - tau_0) / tau_0 of the fitted joint [-]
  bool accepted = false;          ///< |relative_error| <= tolerance
};

/// Mean shear strength of runs [Pa].
inline double mean_shear_strength(const std::vector<lap_shear_result>& runs) {
  double t = 0;
  for (const auto& r : runs) t += r.shear_strength;
  return runs.empty() ? 0.0 : t / double(runs.size());
}

/// \brief Lap-shear runs of the joint parameters `joint` (strengths, stiffness; the normal of
/// each prepared set is kept) on copies of the prepared simulations, one per specimen.
template <class M>
std::vector<lap_shear_result> run_lap_shear_set(const std::vector<simulation<M>>& prepared,
                                                const std::vector<lap_shear_specimen>& s, const lap_shear_params& p,
                                                const typename simulation<M>::joint_law::params& joint) {
  if (prepared.empty() || prepared.size() != s.size())
    throw_invalid("prepared specimens", double(prepared.size()), "[1, inf), one per specimen description");
  std::vector<lap_shear_result> out;
  for (std::size_t k = 0; k < prepared.size(); ++k) {
    if (s[k].joint_set >= prepared[k].joint_sets.size())
      throw_invalid("joint_set", double(s[k].joint_set), "[0, number of joint sets)");
    simulation<M> sim = prepared[k];
    auto& jp = sim.joint_sets[s[k].joint_set];
    const auto normal = jp.joint_normal;
    jp = joint;
    jp.joint_normal = normal;
    out.push_back(run_lap_shear(sim, s[k], p));
  }
  return out;
}

/// \brief Fits sj_coh (and sj_ten = ten_ratio sj_coh) of the joint sets of the prepared
/// simulations `prepared` (build_lap_shear, not yet loaded; specimens `s`) so the mean
/// lap-shear strength is f.target. `on_evaluation` is called after every evaluation. The fitted
/// joint is the evaluated one with the smallest |tau - tau_0|.
template <class M>
lap_shear_fit_result fit_lap_shear(const std::vector<simulation<M>>& prepared, const std::vector<lap_shear_specimen>& s,
                                   const lap_shear_params& p, const lap_shear_fit_params& f,
                                   const std::function<void(const lap_shear_evaluation&)>& on_evaluation = {}) {
  p.validate();
  f.validate();
  if (prepared.empty() || prepared.size() != s.size())
    throw_invalid("prepared specimens", double(prepared.size()), "[1, inf), one per specimen description");
  lap_shear_fit_result out;
  const auto base = prepared.front().joint_sets.at(s.front().joint_set);
  std::map<double, std::vector<lap_shear_result>> runs;  // s -> runs (the solver may ask twice)
  auto run = [&](double coh) -> const std::vector<lap_shear_result>& {
    if (auto it = runs.find(coh); it != runs.end()) return it->second;
    if (int(runs.size()) >= f.max_evaluations) {
      std::ostringstream os;
      os << "hfdem: lap-shear fit: no strength within the bracket tolerance after " << f.max_evaluations
         << " evaluations (parameter 'max_evaluations')";
      throw simulation_error(os.str());
    }
    auto jp = base;
    jp.sj_coh = coh;
    jp.sj_ten = f.ten_ratio * coh;
    const auto& r = runs.emplace(coh, run_lap_shear_set(prepared, s, p, jp)).first->second;
    lap_shear_evaluation e{coh, jp.sj_ten, mean_shear_strength(r), {}};
    for (const auto& t : r) e.per_specimen.push_back(t.shear_strength);
    out.evaluations.push_back(e);
    if (on_evaluation) on_evaluation(out.evaluations.back());
    return r;
  };
  auto residual = [&](double coh) { return mean_shear_strength(run(coh)) - f.target; };
  // Uniform shear over the joints: tau A = s sum A^j.
  double ratio = 0;
  for (const auto& x : s) ratio += x.overlap_area / x.joint_area;
  const double guess = f.target * ratio / double(s.size());
  auto narrow = [&](double a, double b) { return std::abs(b - a) <= f.bracket_width * 0.5 * std::abs(a + b); };
  std::uintmax_t iterations = std::uintmax_t(f.max_evaluations);
  try {
    (void)boost::math::tools::bracket_and_solve_root(residual, guess, f.bracket_factor, true, narrow, iterations);
  } catch (const boost::math::evaluation_error& e) {
    throw simulation_error(std::string("hfdem: lap-shear fit: Boost.Math root search failed: ") + e.what());
  }
  // The best evaluated strength.
  auto miss = [&](double coh) { return std::abs(mean_shear_strength(runs.at(coh)) - f.target); };
  double best = runs.begin()->first;
  for (const auto& [coh, r] : runs)
    if (miss(coh) < miss(best)) best = coh;
  out.joint = base;
  out.joint.sj_coh = best;
  out.joint.sj_ten = f.ten_ratio * best;
  out.tests = runs.at(best);
  out.shear_strength = mean_shear_strength(out.tests);
  out.relative_error = (out.shear_strength - f.target) / f.target;
  out.accepted = std::abs(out.relative_error) <= f.tolerance;
  return out;
}

}  // namespace hfdem::lab
