// SPDX-License-Identifier: MIT
/// \file How a hydraulic-fracture wing meets a natural fracture (SPEC.md §5 R4 classes; MODEL.md
/// §4.4, §9): from the crack events (time, position), the natural-fracture traces, the state of
/// their joint contacts (slip, opening, bond, pipe pressure) and the wellbore pressure series,
/// one primary class per wing among no_intersection, arrest, straight_cross, offset_cross,
/// tip_start, parallel_propagation, shear_slippage, the other classes the wing shows, and the
/// times and pressures at intersection and re-initiation and the pressure rebound. The class
/// is computed by the rules below, never typed in; every threshold is a field of
/// interaction_params, in mean particle diameters d (pressures in Pa). Full statement and
/// reasoning: docs/natural_fractures.md, "Interaction classes and the decision rules".
///
/// Per wing (direction u from the wellbore centre c):
///  1. Wing cracks: (x - c) . u > 0, in time order. Replaying them, a crack joins the earlier
///     ones within `link`; a group touches the wellbore when a member lies within R_w + link
///     of c. Arrival: the first crack after which a wellbore group holds a crack within
///     `reach` of a fracture trace; that trace is the wing's fracture F, t_a the arrival
///     time, the group then the approach A. No arrival: no_intersection.
///  2. Frame of F: s along it from end a, h across it, negative on the wellbore's side.
///  3. Intersection point s_i: the least-squares line of the approach cracks with
///     -approach_length <= h < -reach met with h = 0 (when it makes >= min_line_angle with F;
///     the approach angle theta), else the median s of A's cracks within reach of F.
///  4. Later cracks P: time >= t_a, not in A.
///  5. Continuation: clusters (link) of P cracks with h > reach and -tip_radius <= s <=
///     L + tip_radius; one qualifies with >= min_cracks cracks, min h <= reinitiation_band and
///     max h >= continuation_length; the earliest-starting one is the continuation, its start
///     s_r (its line met with h = 0, else the median s of its cracks nearest F), offset
///     |s_r - s_i|, re-initiation time its first crack.
///  6. Tip start at an end that is a tip and lies more than tip_radius + offset_threshold from
///     s_i: >= min_cracks P cracks within tip_radius of it, leaving out the band |h| <= reach
///     inside 0 < s < L. Near/far: the tip nearer to / farther from c.
///  7. Parallel length: the chain of P cracks in the band |h| <= reach (-reach <= s <= L + reach)
///     linked (steps <= link along s) to s_i, its extent less the band footprint of the
///     crossing path, 2 reach cot(theta); parallel when >= parallel_min_length with >=
///     min_cracks cracks.
///  8. Joint runs along F (steps <= link): slipped (slip >= slip_threshold or at the slip
///     limit), opened, debonded, pressurised lengths; shear slippage when the slipped length
///     >= slip_min_length.
///  9. Primary: continuation -> straight_cross (offset <= offset_threshold), tip_start (the
///     continuation starts within tip_radius of a tip of step 6; also offset_cross), else
///     offset_cross; no continuation -> tip_start, parallel_propagation, shear_slippage (also
///     arrest), arrest, the first that applies. `also`: every other class of steps 5-8 shown.
/// 10. Pressures: P(t_a), P(t_r); rebound = largest rise after the minimum of P over
///     [t_a, t_r] (t_r = the series' end without re-initiation).
#pragma once
#include <hfdem/analysis/detail/checks.hpp>
#include <hfdem/analysis/detail/interaction_geometry.hpp>
#include <hfdem/analysis/fracture_metrics.hpp>
#include <hfdem/core/crack_log.hpp>
#include <hfdem/core/error.hpp>
#include <hfdem/core/param_fields.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace hfdem::analysis {

enum class interaction_class { no_intersection, arrest, straight_cross, offset_cross, tip_start, parallel_propagation, shear_slippage };

inline const char* to_string(interaction_class c) {
  switch (c) {
    case interaction_class::no_intersection: return "no_intersection";
    case interaction_class::arrest: return "arrest";
    case interaction_class::straight_cross: return "straight_cross";
    case interaction_class::offset_cross: return "offset_cross";
    case interaction_class::tip_start: return "tip_start";
    case interaction_class::parallel_propagation: return "parallel_propagation";
    case interaction_class::shear_slippage: return "shear_slippage";
  }
  return "?";
}

/// Which tip of the natural fracture a tip start used.
enum class fracture_tip { none, near, far };
inline const char* to_string(fracture_tip t) { return t == fracture_tip::near ? "near" : t == fracture_tip::far ? "far" : "none"; }

/// A crack event: time [s] and place [m] of a broken matrix bond.
struct crack_point {
  double time = 0;
  point2 position{};
};

/// A natural-fracture trace [m]; an end cut by the specimen outline is no tip.
struct fracture_line {
  point2 a{}, b{};
  bool a_is_tip = true, b_is_tip = true;
};

/// The state of one joint contact of a natural fracture.
struct joint_sample {
  std::size_t fracture = 0;    ///< index into interaction_input::fractures
  point2 position{};           ///< contact point [m]
  double slip = 0;             ///< shear slip since the injection started [m], >= 0
  bool at_slip_limit = false;  ///< at the Coulomb limit now
  double opening = 0;          ///< normal opening (gap) [m]; > 0 is open
  bool bond_broken = false;    ///< the filling's bond broke
  double pressure = 0;         ///< fluid pressure of the pipe on the contact [Pa]
};

/// Everything the classifier reads.
struct interaction_input {
  point2 wellbore{};            ///< centre c [m]
  double wellbore_radius = 0;   ///< R_w [m], >= 0
  double mean_diameter = 0;     ///< d, the unit of the thresholds [m], > 0
  std::array<double, 2> wing_azimuth = {0.0, 3.14159265358979323846};  ///< wing directions [rad]
  std::vector<crack_point> cracks;       ///< matrix bond breaks (joint bond breaks go in joints)
  std::vector<fracture_line> fractures;
  std::vector<joint_sample> joints;
  std::vector<double> time;      ///< wellbore pressure series: times [s], non-decreasing (may be empty)
  std::vector<double> pressure;  ///< [Pa]
};

/// Thresholds of the rules (file comment); lengths in mean particle diameters d. The ranges
/// are in interaction_fields (each field named once, core/param_fields.hpp).
struct interaction_params {
  double reach = 1.0;                ///< a crack this close to a trace has reached it; half-width of the band [d], > 0
  double link = 2.0;                 ///< cracks this close are connected [d], > 0
  double approach_length = 8.0;      ///< near-side cracks this close fit the approach line [d], > reach
  double reinitiation_band = 3.0;    ///< a continuation starts within this of the trace [d], > reach
  double continuation_length = 3.0;  ///< ... and reaches at least this far beyond it [d], > 0
  int min_cracks = 3;                ///< cracks of a continuation, tip or band chain [-], >= 1
  double offset_threshold = 3.0;     ///< larger start offsets are offset crosses [d], > 0
  double tip_radius = 3.0;           ///< cracks this close to a tip belong to it [d], > 0
  double parallel_min_length = 4.0;  ///< growth along the trace for parallel propagation [d], > 0
  double slip_threshold = 0.005;     ///< slip of a slipped joint [d] (1 % of the mean radius, MODEL.md §4.4), > 0
  double slip_min_length = 3.0;      ///< slipped length for shear slippage [d], > 0
  double min_line_angle = 20.0;      ///< smallest angle of a fitted line to the trace that is intersected [deg], (0, 90)
  double pressure_threshold = 0.0;   ///< a pipe above this pressure is pressurised [Pa], finite

  /// Every field of interaction_fields (the first bad one throws invalid_parameter naming it).
  void validate() const;
};

namespace detail {
/// A threshold that must exceed `reach` (a band wider than the fracture's own band).
template <auto M>
constexpr param_field<interaction_params> beyond_reach_field(std::string_view name) {
  return {name, [](const interaction_params& p, std::string_view n, std::string& out) { append_number(out, n, p.*M); },
          [](const interaction_params& p, std::string_view n) {
            if (!(p.*M > p.reach) || !std::isfinite(p.*M)) throw_invalid(n, p.*M, "(reach, inf)");
          }};
}
}  // namespace detail

/// The fields of interaction_params: name, check (the range) and parameter text. Callers that
/// name a field otherwise (a flag, a file key) call `check` with their own name.
inline constexpr std::array<param_field<interaction_params>, 13> interaction_fields = {{
    number_field<interaction_params, &interaction_params::reach, {param_range::positive}>("reach"),
    number_field<interaction_params, &interaction_params::link, {param_range::positive}>("link"),
    detail::beyond_reach_field<&interaction_params::approach_length>("approach_length"),
    detail::beyond_reach_field<&interaction_params::reinitiation_band>("reinitiation_band"),
    number_field<interaction_params, &interaction_params::continuation_length, {param_range::positive}>("continuation_length"),
    number_field<interaction_params, &interaction_params::min_cracks, {param_range::at_least, 1}>("min_cracks"),
    number_field<interaction_params, &interaction_params::offset_threshold, {param_range::positive}>("offset_threshold"),
    number_field<interaction_params, &interaction_params::tip_radius, {param_range::positive}>("tip_radius"),
    number_field<interaction_params, &interaction_params::parallel_min_length, {param_range::positive}>("parallel_min_length"),
    number_field<interaction_params, &interaction_params::slip_threshold, {param_range::positive}>("slip_threshold"),
    number_field<interaction_params, &interaction_params::slip_min_length, {param_range::positive}>("slip_min_length"),
    number_field<interaction_params, &interaction_params::min_line_angle, {param_range::open, 0, 90}>("min_line_angle"),
    number_field<interaction_params, &interaction_params::pressure_threshold, {param_range::finite}>("pressure_threshold"),
}};

inline void interaction_params::validate() const {
  validate_fields<interaction_params>(*this, interaction_fields);
}

/// The result for one wing (lengths [m], times [s], pressures [Pa]; NaN when not defined).
struct wing_interaction {
  int wing = 0;
  interaction_class primary = interaction_class::no_intersection;
  std::vector<interaction_class> also;
  int fracture = -1;                 ///< the fracture the wing met, -1 if none
  point2 intersection{detail::nan_v, detail::nan_v};
  double approach_angle = detail::nan_v;  ///< angle between the approach line and the fracture [deg]
  double offset = detail::nan_v;     ///< |s_r - s_i| of a continuation
  fracture_tip tip = fracture_tip::none;
  double parallel_length = 0, slipped_length = 0, opened_length = 0, debonded_length = 0, pressurised_length = 0;
  double intersection_time = detail::nan_v, intersection_pressure = detail::nan_v;
  double reinitiation_time = detail::nan_v, reinitiation_pressure = detail::nan_v;
  double pressure_rebound = detail::nan_v;
  bool shows(interaction_class c) const { return primary == c || std::find(also.begin(), also.end(), c) != also.end(); }
};

/// Matrix cracks of a crack log (bonded smooth-joint breaks are left out: they are joint state).
template <class S>
std::vector<crack_point> cracks_from_log(const crack_log<dim2, S>& log) {
  std::vector<crack_point> out;
  for (const auto& e : log.events)
    if (!e.on_joint) out.push_back({double(e.time), {double(e.position.x()), double(e.position.y())}});
  return out;
}

namespace detail {
inline void validate_input(const interaction_input& in) {
  require_finite("wellbore.x", in.wellbore.x);
  require_finite("wellbore.y", in.wellbore.y);
  require_non_negative("wellbore_radius", in.wellbore_radius);
  require_positive("mean_diameter", in.mean_diameter);
  for (double a : in.wing_azimuth) require_finite("wing_azimuth", a);
  for (const auto& c : in.cracks) {
    require_finite("cracks.time", c.time);
    require_finite("cracks.position.x", c.position.x);
    require_finite("cracks.position.y", c.position.y);
  }
  for (const auto& f : in.fractures) {
    for (double v : {f.a.x, f.a.y, f.b.x, f.b.y}) require_finite("fractures (end coordinate)", v);
    require_positive("fractures (length)", std::hypot(f.b.x - f.a.x, f.b.y - f.a.y));
  }
  for (const auto& j : in.joints) {
    if (j.fracture >= in.fractures.size())
      throw_invalid("joints.fracture", double(j.fracture), "[0, number of fractures)");
    require_finite("joints.position.x", j.position.x);
    require_finite("joints.position.y", j.position.y);
    require_non_negative("joints.slip", j.slip);
    require_finite("joints.opening", j.opening);
    require_finite("joints.pressure", j.pressure);
  }
  require_series("time", in.time, 0);
  require_same_size("pressure", in.pressure, in.time.size());
  require_series("pressure", in.pressure, 0);
  for (std::size_t k = 1; k < in.time.size(); ++k)
    if (in.time[k] < in.time[k - 1]) throw_invalid("time (non-decreasing)", in.time[k], "[previous time, inf)");
}

/// Distance from p to the segment a-b.
inline double segment_distance(point2 p, point2 a, point2 b) {
  const double dx = b.x - a.x, dy = b.y - a.y;
  const double t = std::clamp(((p.x - a.x) * dx + (p.y - a.y) * dy) / (dx * dx + dy * dy), 0.0, 1.0);
  return std::hypot(p.x - a.x - t * dx, p.y - a.y - t * dy);
}
}  // namespace detail

/// \brief Classify wing `wing` (0 or 1) of `in` (file comment).
inline wing_interaction classify_wing(const interaction_input& in, int wing, const interaction_params& prm = {}) {
  using namespace detail;
  prm.validate();
  validate_input(in);
  if (wing != 0 && wing != 1) throw_invalid("wing", wing, "{0, 1}");
  const double d = in.mean_diameter;
  const double reach = prm.reach * d, link = prm.link * d;
  wing_interaction out;
  out.wing = wing;
  const point2 c = in.wellbore;
  const double ux = std::cos(in.wing_azimuth[std::size_t(wing)]), uy = std::sin(in.wing_azimuth[std::size_t(wing)]);

  // Step 1: the wing's cracks replayed in time order.
  std::vector<std::size_t> w;
  for (std::size_t k = 0; k < in.cracks.size(); ++k)
    if ((in.cracks[k].position.x - c.x) * ux + (in.cracks[k].position.y - c.y) * uy > 0) w.push_back(k);
  std::stable_sort(w.begin(), w.end(), [&](std::size_t a, std::size_t b) { return in.cracks[a].time < in.cracks[b].time; });
  const std::size_t n = w.size();
  auto pos = [&](std::size_t q) { return in.cracks[w[q]].position; };
  std::vector<int> near_f(n, -1);  // fracture within reach (the first by index), -1 none
  for (std::size_t q = 0; q < n; ++q)
    for (std::size_t f = 0; f < in.fractures.size() && near_f[q] < 0; ++f)
      if (segment_distance(pos(q), in.fractures[f].a, in.fractures[f].b) <= reach) near_f[q] = int(f);
  union_find uf(n);
  std::vector<char> bore(n, 0);
  std::vector<std::ptrdiff_t> first_near(n, -1);  // per root: the earliest member within reach of a fracture
  std::ptrdiff_t arrival = -1;
  for (std::size_t q = 0; q < n && arrival < 0; ++q) {
    const point2 p = pos(q);
    bore[q] = std::hypot(p.x - c.x, p.y - c.y) <= in.wellbore_radius + link;
    first_near[q] = near_f[q] >= 0 ? std::ptrdiff_t(q) : -1;
    for (std::size_t r = 0; r < q; ++r) {
      const point2 o = pos(r);
      if (std::hypot(p.x - o.x, p.y - o.y) > link) continue;
      const std::size_t a = uf.find(q), b = uf.find(r);
      if (a == b) continue;
      const char bb = bore[a] || bore[b];
      std::ptrdiff_t fn = first_near[a];
      if (fn < 0 || (first_near[b] >= 0 && first_near[b] < fn)) fn = first_near[b];
      const std::size_t root = uf.unite(a, b);
      bore[root] = bb;
      first_near[root] = fn;
    }
    const std::size_t root = uf.find(q);
    if (bore[root] && first_near[root] >= 0) arrival = std::ptrdiff_t(q);
  }
  if (arrival < 0) return out;  // no_intersection
  const std::size_t qa = std::size_t(arrival);
  const std::size_t arrival_root = uf.find(qa);
  const int fi = near_f[std::size_t(first_near[arrival_root])];
  const fracture_line& fr = in.fractures[std::size_t(fi)];
  out.fracture = fi;
  const double t_a = in.cracks[w[qa]].time;
  out.intersection_time = t_a;

  // Step 2: the fracture's frame.
  const double len = std::hypot(fr.b.x - fr.a.x, fr.b.y - fr.a.y);
  const double tx = (fr.b.x - fr.a.x) / len, ty = (fr.b.y - fr.a.y) / len;
  double nx = -ty, ny = tx;
  const double hc = (c.x - fr.a.x) * nx + (c.y - fr.a.y) * ny;
  if (std::abs(hc) >= reach ? hc > 0 : nx * ux + ny * uy < 0) {
    nx = -nx;
    ny = -ny;
  }
  auto along = [&](point2 p) { return (p.x - fr.a.x) * tx + (p.y - fr.a.y) * ty; };
  auto across = [&](point2 p) { return (p.x - fr.a.x) * nx + (p.y - fr.a.y) * ny; };
  const double min_sin = std::sin(prm.min_line_angle * 3.14159265358979323846 / 180);
  // Where a fitted line meets h = 0 (NaN when it is too close to parallel to the fracture).
  auto line_hit = [&](const std::vector<double>& xs, const std::vector<double>& ys, double& sine) {
    const fitted_line l = fit_line(xs, ys);
    sine = l.ok ? std::abs(l.dx * nx + l.dy * ny) : 0.0;
    if (!l.ok || sine < min_sin) return nan_v;
    const point2 cc{l.cx, l.cy};
    return along(cc) - across(cc) * (l.dx * tx + l.dy * ty) / (l.dx * nx + l.dy * ny);
  };

  // Step 3: the intersection point.
  std::vector<char> in_a(n, 0);
  for (std::size_t q = 0; q <= qa; ++q) in_a[q] = uf.find(q) == arrival_root;
  std::vector<double> ax, ay, a_near;
  for (std::size_t q = 0; q <= qa; ++q) {
    if (!in_a[q]) continue;
    const double h = across(pos(q));
    if (h >= -prm.approach_length * d && h < -reach) {
      ax.push_back(pos(q).x);
      ay.push_back(pos(q).y);
    }
    if (std::abs(h) <= reach) a_near.push_back(along(pos(q)));
  }
  double sine_a = 0;
  double s_i = line_hit(ax, ay, sine_a);
  if (std::isnan(s_i)) {
    s_i = median(a_near);
    sine_a = 1;  // no approach line: the band footprint of a perpendicular path
  }
  out.approach_angle = std::asin(std::min(1.0, sine_a)) * 180 / 3.14159265358979323846;
  out.intersection = {fr.a.x + s_i * tx, fr.a.y + s_i * ty};

  // Step 4: the later cracks.
  std::vector<std::size_t> later;
  for (std::size_t q = 0; q < n; ++q)
    if (in.cracks[w[q]].time >= t_a && !in_a[q]) later.push_back(q);

  // Step 5: the continuation on the far side.
  std::vector<double> fx, fy;
  std::vector<std::size_t> fq;
  for (std::size_t q : later) {
    const double h = across(pos(q)), s = along(pos(q));
    if (h > reach && s >= -prm.tip_radius * d && s <= len + prm.tip_radius * d) {
      fx.push_back(pos(q).x);
      fy.push_back(pos(q).y);
      fq.push_back(q);
    }
  }
  const auto cid = clusters(fx, fy, link);
  std::ptrdiff_t best = -1;
  double best_t = 0;
  const std::size_t nclus = cid.empty() ? 0 : *std::max_element(cid.begin(), cid.end()) + 1;
  for (std::size_t k = 0; k < nclus; ++k) {
    int count = 0;
    double hmin = INFINITY, hmax = -INFINITY, t0 = INFINITY;
    for (std::size_t m = 0; m < fq.size(); ++m) {
      if (cid[m] != k) continue;
      ++count;
      const double h = across(pos(fq[m]));
      hmin = std::min(hmin, h);
      hmax = std::max(hmax, h);
      t0 = std::min(t0, in.cracks[w[fq[m]]].time);
    }
    if (count < prm.min_cracks || hmin > prm.reinitiation_band * d || hmax < prm.continuation_length * d) continue;
    if (best < 0 || t0 < best_t) {
      best = std::ptrdiff_t(k);
      best_t = t0;
    }
  }
  double s_r = nan_v;
  if (best >= 0) {
    std::vector<double> cx, cy;
    double hmin = INFINITY;
    for (std::size_t m = 0; m < fq.size(); ++m)
      if (cid[m] == std::size_t(best)) {
        cx.push_back(fx[m]);
        cy.push_back(fy[m]);
        hmin = std::min(hmin, across(pos(fq[m])));
      }
    double sine_r = 0;
    s_r = line_hit(cx, cy, sine_r);
    if (std::isnan(s_r)) {
      std::vector<double> ends;
      for (std::size_t m = 0; m < fq.size(); ++m)
        if (cid[m] == std::size_t(best) && across(pos(fq[m])) <= hmin + reach) ends.push_back(along(pos(fq[m])));
      s_r = median(ends);
    }
    out.offset = std::abs(s_r - s_i);
  }

  // Step 6: tip starts.
  const point2 tips[2] = {fr.a, fr.b};
  const bool is_tip[2] = {fr.a_is_tip, fr.b_is_tip};
  const double s_tip[2] = {0.0, len};
  const double dist_c[2] = {std::hypot(fr.a.x - c.x, fr.a.y - c.y), std::hypot(fr.b.x - c.x, fr.b.y - c.y)};
  int tip_hit = -1;
  double tip_t = INFINITY;
  bool tip_ok[2] = {false, false};
  double tip_t0[2] = {INFINITY, INFINITY};
  for (int e = 0; e < 2; ++e) {
    if (!is_tip[e] || std::abs(s_tip[e] - s_i) <= (prm.tip_radius + prm.offset_threshold) * d) continue;
    int count = 0;
    double t0 = INFINITY;
    for (std::size_t q : later) {
      const point2 p = pos(q);
      if (std::hypot(p.x - tips[e].x, p.y - tips[e].y) > prm.tip_radius * d) continue;
      const double s = along(p);
      if (std::abs(across(p)) <= reach && s > 0 && s < len) continue;  // the band inside the span
      ++count;
      t0 = std::min(t0, in.cracks[w[q]].time);
    }
    if (count >= prm.min_cracks) {
      tip_ok[e] = true;
      tip_t0[e] = t0;
      if (t0 < tip_t) {
        tip_t = t0;
        tip_hit = e;
      }
    }
  }
  auto tip_kind = [&](int e) { return dist_c[e] <= dist_c[1 - e] ? fracture_tip::near : fracture_tip::far; };

  // Step 7: growth along the fracture.
  std::vector<double> band;
  for (std::size_t q : later) {
    const double h = across(pos(q)), s = along(pos(q));
    if (std::abs(h) <= reach && s >= -reach && s <= len + reach) band.push_back(s);
  }
  std::sort(band.begin(), band.end());
  double lo = s_i, hi = s_i;
  int chain = 0;
  {
    const auto mid = std::lower_bound(band.begin(), band.end(), s_i);
    for (auto it = mid; it != band.end() && *it - hi <= link; ++it) {
      hi = std::max(hi, *it);
      ++chain;
    }
    for (auto it = mid; it != band.begin() && lo - *(it - 1) <= link;) {
      --it;
      lo = std::min(lo, *it);
      ++chain;
    }
  }
  const double cot_a = std::sqrt(std::max(0.0, 1 - sine_a * sine_a)) / std::max(sine_a, min_sin);
  out.parallel_length = std::max(0.0, (hi - lo) - 2 * reach * cot_a);
  const bool parallel = chain >= prm.min_cracks && out.parallel_length >= prm.parallel_min_length * d;

  // Step 8: the fracture's joints.
  std::vector<const joint_sample*> js;
  for (const auto& j : in.joints)
    if (j.fracture == std::size_t(fi)) js.push_back(&j);
  std::sort(js.begin(), js.end(), [&](const joint_sample* a, const joint_sample* b) { return along(a->position) < along(b->position); });
  std::vector<double> sj;
  for (const auto* j : js) sj.push_back(along(j->position));
  auto runs = [&](auto pred) {
    std::vector<char> flag;
    for (const auto* j : js) flag.push_back(pred(*j) ? 1 : 0);
    return run_length(sj, flag, link);
  };
  out.slipped_length = runs([&](const joint_sample& j) { return j.at_slip_limit || j.slip >= prm.slip_threshold * d; });
  out.opened_length = runs([](const joint_sample& j) { return j.opening > 0; });
  out.debonded_length = runs([](const joint_sample& j) { return j.bond_broken; });
  out.pressurised_length = runs([&](const joint_sample& j) { return j.pressure > prm.pressure_threshold; });
  const bool slipped = out.slipped_length >= prm.slip_min_length * d;

  // Step 9: the decision.
  using ic = interaction_class;
  double t_r = nan_v;
  if (best >= 0) {
    t_r = best_t;
    if (out.offset <= prm.offset_threshold * d) {
      out.primary = ic::straight_cross;
    } else {
      int at_tip = -1;
      for (int e = 0; e < 2; ++e)
        if (tip_ok[e] && std::abs(s_r - s_tip[e]) <= prm.tip_radius * d) at_tip = e;
      if (at_tip >= 0) {
        out.primary = ic::tip_start;
        out.tip = tip_kind(at_tip);
        out.also.push_back(ic::offset_cross);
        t_r = std::min(t_r, tip_t0[at_tip]);  // the first crack at the tip
      } else {
        out.primary = ic::offset_cross;
      }
    }
  } else if (tip_hit >= 0) {
    out.primary = ic::tip_start;
    out.tip = tip_kind(tip_hit);
    t_r = tip_t;
  } else if (parallel) {
    out.primary = ic::parallel_propagation;
  } else if (slipped) {
    out.primary = ic::shear_slippage;
    out.also.push_back(ic::arrest);
  } else {
    out.primary = ic::arrest;
  }
  if (tip_hit >= 0 && out.primary != ic::tip_start) {
    out.also.push_back(ic::tip_start);
    out.tip = tip_kind(tip_hit);
  }
  if (parallel && out.primary != ic::parallel_propagation) out.also.push_back(ic::parallel_propagation);
  if (slipped && out.primary != ic::shear_slippage) out.also.push_back(ic::shear_slippage);

  // Step 10: pressures.
  out.reinitiation_time = t_r;
  out.intersection_pressure = interpolate(in.time, in.pressure, t_a);
  out.reinitiation_pressure = std::isnan(t_r) ? nan_v : interpolate(in.time, in.pressure, t_r);
  if (!in.time.empty()) out.pressure_rebound = rebound(in.time, in.pressure, t_a, std::isnan(t_r) ? in.time.back() : t_r);
  return out;
}

/// Both wings.
inline std::array<wing_interaction, 2> classify_interactions(const interaction_input& in, const interaction_params& prm = {}) {
  return {classify_wing(in, 0, prm), classify_wing(in, 1, prm)};
}

}  // namespace hfdem::analysis
