// SPDX-License-Identifier: MIT
/// \file Natural fractures (SPEC.md §5 R4, §6 R5; MODEL.md §4.3; docs/natural_fractures.md):
/// single fractures (a segment by centre, length and angle, or a line through the whole
/// specimen) and fracture sets (angle, spacing or count, fixed or distributed length, seed),
/// clipped to the specimen outline, checked (missing the specimen, zero length, cutting the
/// wellbore, overlapping a parallel fracture of the same call: named errors), and installed as
/// smooth joints: on every contact whose centre line crosses the trace now (bonded or not) and,
/// through simulation::register_joint_segment, on every pair that comes within reach across it
/// later. All fracture geometry is Boost.Geometry (clipping `intersection`, `within`,
/// `distance`, an R-tree for the overlap search); this is the one specimen header that
/// includes it (STYLE C1.9: its headers cost seconds per translation unit).
#pragma once
#include <hfdem/core/error.hpp>
#include <hfdem/core/random.hpp>
#include <hfdem/model/simulation.hpp>
#include <hfdem/specimen/joints.hpp>

// g++ 12 reports -Wmaybe-uninitialized inside Boost.Geometry 1.74 (policies/robustness/
// rescale_policy.hpp) where intersection() is instantiated; silenced for these headers only.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <boost/geometry/algorithms/correct.hpp>
#include <boost/geometry/algorithms/distance.hpp>
#include <boost/geometry/algorithms/envelope.hpp>
#include <boost/geometry/algorithms/intersection.hpp>
#include <boost/geometry/algorithms/is_valid.hpp>
#include <boost/geometry/algorithms/within.hpp>
#include <boost/geometry/geometries/box.hpp>
#include <boost/geometry/geometries/linestring.hpp>
#include <boost/geometry/geometries/multi_linestring.hpp>
#include <boost/geometry/geometries/point_xy.hpp>
#include <boost/geometry/geometries/polygon.hpp>
#include <boost/geometry/geometries/segment.hpp>
#include <boost/geometry/index/rtree.hpp>
#include <boost/geometry/strategies/strategies.hpp>
#pragma GCC diagnostic pop

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <utility>
#include <vector>

namespace hfdem::specimen {

using point2d = vec<dim2, double>;

/// The region fractures are clipped to: the specimen outline and its wellbore.
struct specimen_outline {
  std::vector<point2d> corners;      ///< outline vertices in order (either sense), >= 3 [m]
  point2d wellbore_centre = point2d::Zero();  ///< [m]
  double wellbore_radius = 0;        ///< R_w [m], >= 0 (0: no wellbore)
};

/// The rectangle [x0, x1] x [y0, y1] with a wellbore of radius rw at c (rw = 0: none).
inline specimen_outline rectangle_outline(double x0, double y0, double x1, double y1,
                                          point2d c = point2d::Zero(), double rw = 0) {
  return {{point2d(x0, y0), point2d(x1, y0), point2d(x1, y1), point2d(x0, y1)}, c, rw};
}

/// One natural fracture: a segment, or a line through the whole specimen.
struct natural_fracture {
  double x = 0;          ///< centre of the segment (a point of the line when `through`) [m]
  double y = 0;          ///< [m]
  double angle = 0;      ///< trace direction, counter-clockwise from +x [deg]
  double length = 0;     ///< [m], > 0 (unused when `through`)
  bool through = false;  ///< a line across the whole specimen, clipped to its outline
};

/// Length distribution of a fracture set (parameters `length` = mean, `length_sd`).
enum class length_law {
  fixed,     ///< every member has `length`
  uniform,   ///< uniform on length -+ sqrt(3) length_sd
  normal,    ///< normal, redrawn until positive (the truncation raises the mean slightly)
  lognormal  ///< ln L normal with s^2 = ln(1 + (sd/mean)^2), mu = ln(mean) - s^2/2
};

/// A set of parallel fractures. Line positions across the set (coordinate p along the set's
/// normal, p_mid the middle of the outline's extent in p, o = offset):
///  * count and spacing: p_k = p_mid + o + (k - (count-1)/2) spacing, k = 0..count-1;
///  * count only: spacing = extent / count, p_k = p_min + (k + 1/2) spacing + o;
///  * spacing only: p_k = p_mid + o + k spacing for every integer k inside the extent.
/// A finite member is centred on the middle of its line's chord through the outline, or
/// uniformly along the chord (`random_centre`). One rng(seed) draws, member by member, the
/// length, then the centre.
struct fracture_set {
  double angle = 0;          ///< trace direction, counter-clockwise from +x [deg]
  double spacing = 0;        ///< perpendicular spacing [m], >= 0
  int count = 0;             ///< number of members, >= 0 (spacing or count > 0)
  double offset = 0;         ///< shift of the set along its normal from the middle of the specimen [m]
  bool through = false;      ///< members are lines through the specimen (length fields unused)
  double length = 0;         ///< mean length [m], > 0 unless through
  length_law law = length_law::fixed;
  double length_sd = 0;      ///< standard deviation of the length [m], >= 0 (uniform: < length / sqrt 3)
  bool random_centre = false;
  std::uint64_t seed = 1;

  void validate() const {
    require_finite("angle", angle);
    require_non_negative("spacing", spacing);
    if (count < 0) throw_invalid("count", count, "[0, inf)");
    if (count == 0 && !(spacing > 0)) throw_invalid("spacing", spacing, "(0, inf) when count = 0");
    require_finite("offset", offset);
    if (through) return;
    require_positive("length", length);
    require_non_negative("length_sd", length_sd);
    if (law == length_law::uniform && !(std::sqrt(3.0) * length_sd < length))
      throw_invalid("length_sd", length_sd, "[0, length / sqrt(3)) for a uniform length");
  }
};

/// Checks of a fracture_traces call.
struct fracture_options {
  double wellbore_clearance = 0;    ///< a trace must stay farther than R_w + this from the wellbore centre [m], >= 0
  double min_separation = 0;        ///< parallel traces this close or closer overlap [m], >= 0
  double parallel_tolerance = 1e-9; ///< |sin| of the angle between two parallel traces [-], [0, 1)
  std::size_t max_fractures = 100000;  ///< largest number of traces [-], >= 1

  void validate() const {
    require_non_negative("wellbore_clearance", wellbore_clearance);
    require_non_negative("min_separation", min_separation);
    if (!(parallel_tolerance >= 0 && parallel_tolerance < 1)) throw_invalid("parallel_tolerance", parallel_tolerance, "[0, 1)");
    if (max_fractures < 1) throw_invalid("max_fractures", double(max_fractures), "[1, inf)");
  }
};

/// A fracture clipped to the specimen.
struct fracture_trace {
  point2d a = point2d::Zero(), b = point2d::Zero();  ///< ends [m]
  bool a_is_tip = true;   ///< the end lies inside the specimen (false: cut by the outline)
  bool b_is_tip = true;
  std::size_t source = 0; ///< index of the fracture: the call's single fractures, then the sets' members in order
  int set = -1;           ///< index of its set, -1 for a single fracture
  double length() const { return (b - a).norm(); }
  point2d normal() const { return segment_normal(a, b); }
};

namespace detail {
namespace bg = boost::geometry;
using bg_point = bg::model::d2::point_xy<double>;
using bg_segment = bg::model::segment<bg_point>;
using bg_linestring = bg::model::linestring<bg_point>;
using bg_polygon = bg::model::polygon<bg_point>;
using bg_box = bg::model::box<bg_point>;

inline bg_point to_bg(const point2d& p) { return {p.x(), p.y()}; }
inline point2d from_bg(const bg_point& p) { return {p.x(), p.y()}; }
inline point2d direction(double angle_deg) {
  const double t = angle_deg * hfdem::pi / 180.0;
  return {std::cos(t), std::sin(t)};
}

/// The outline as a valid, closed, correctly oriented Boost.Geometry polygon.
inline bg_polygon outline_polygon(const specimen_outline& o) {
  if (o.corners.size() < 3) throw_invalid("outline corners", double(o.corners.size()), "[3, inf)");
  bg_polygon poly;
  for (const auto& c : o.corners) {
    require_finite("outline corner x", c.x());
    require_finite("outline corner y", c.y());
    bg::append(poly.outer(), to_bg(c));
  }
  bg::correct(poly);
  if (!bg::is_valid(poly)) throw_invalid("outline (valid simple polygon)", 0, "[1, 1] (a simple polygon of non-zero area)");
  require_finite("wellbore_radius", o.wellbore_radius);
  require_non_negative("wellbore_radius", o.wellbore_radius);
  if (o.wellbore_radius > 0 && !bg::within(to_bg(o.wellbore_centre), poly))
    throw_invalid("wellbore_centre inside the outline", 0, "[1, 1]");
  return poly;
}

/// A fracture before clipping: a segment (a line is a segment longer than the outline).
struct raw_fracture {
  point2d a, b;
  bool a_inside = false, b_inside = false;  ///< the end is strictly inside the outline
  std::string name;
  int set = -1;
};

/// Half-length of a segment through `p` that spans the whole outline along any direction.
inline double spanning_half_length(const bg_polygon& poly, const point2d& p) {
  bg_box box;
  bg::envelope(poly, box);
  const point2d lo = from_bg(box.min_corner()), hi = from_bg(box.max_corner());
  return (hi - lo).norm() + (p - 0.5 * (lo + hi)).norm() + 1.0;
}

inline raw_fracture make_raw(const bg_polygon& poly, const point2d& c, double angle, double length, bool through,
                             std::string name, int set) {
  const point2d d = direction(angle);
  const double h = through ? spanning_half_length(poly, c) : 0.5 * length;
  raw_fracture r{c - h * d, c + h * d, false, false, std::move(name), set};
  if (!through) {
    r.a_inside = bg::within(to_bg(r.a), poly);
    r.b_inside = bg::within(to_bg(r.b), poly);
  }
  return r;
}

/// Lengths of n members of a set (fracture_set comment), drawn from g in member order.
inline double draw_length(const fracture_set& s, rng& g) {
  switch (s.law) {
    case length_law::fixed: return s.length;
    case length_law::uniform: {
      const double h = std::sqrt(3.0) * s.length_sd;
      return uniform(g, s.length - h, s.length + h);
    }
    case length_law::normal:
      for (int attempt = 0; attempt < 1000; ++attempt) {
        const double l = s.length + s.length_sd * standard_normal(g);
        if (l > 0) return l;
      }
      throw_invalid("length_sd", s.length_sd, "[0, inf) with a positive length in 1000 draws");
    case length_law::lognormal: {
      const double s2 = std::log1p((s.length_sd / s.length) * (s.length_sd / s.length));
      return std::exp(std::log(s.length) - 0.5 * s2 + std::sqrt(s2) * standard_normal(g));
    }
  }
  return s.length;
}

/// Chord of the line {x : x . nrm = p} through the outline: parameters [t_lo, t_hi] of
/// x = p nrm + t d over all pieces; false when the line misses the outline.
inline bool chord(const bg_polygon& poly, const point2d& d, const point2d& nrm, double p, double& t_lo, double& t_hi) {
  const point2d base = p * nrm;
  const double h = spanning_half_length(poly, base);
  bg_linestring line{to_bg(base - h * d), to_bg(base + h * d)};
  bg::model::multi_linestring<bg_linestring> pieces;
  bg::intersection(line, poly, pieces);
  bool any = false;
  for (const auto& piece : pieces)
    for (const auto& q : piece) {
      const double t = (from_bg(q) - base).dot(d);
      if (!any) t_lo = t_hi = t;
      t_lo = std::min(t_lo, t);
      t_hi = std::max(t_hi, t);
      any = true;
    }
  return any && t_hi > t_lo;
}

/// The members of set `si` before clipping (fracture_set comment).
inline std::vector<raw_fracture> set_members(const bg_polygon& poly, const fracture_set& s, std::size_t si,
                                             std::size_t max_fractures) {
  const std::string tag = "sets[" + std::to_string(si) + "]";
  try {
    s.validate();
  } catch (const invalid_parameter& e) {
    throw invalid_parameter(std::string(e.what()) + " (" + tag + ")");
  }
  const point2d d = direction(s.angle), nrm(-d.y(), d.x());
  double p_min = 0, p_max = 0;
  bool first = true;
  for (const auto& q : poly.outer()) {
    const double p = from_bg(q).dot(nrm);
    p_min = first ? p : std::min(p_min, p);
    p_max = first ? p : std::max(p_max, p);
    first = false;
  }
  const double p_mid = 0.5 * (p_min + p_max);
  std::vector<double> ps;
  if (s.count > 0) {
    if (static_cast<std::size_t>(s.count) > max_fractures) throw_invalid(tag + ".count", s.count, "[1, max_fractures]");
    const double sp = s.spacing > 0 ? s.spacing : (p_max - p_min) / s.count;
    for (int k = 0; k < s.count; ++k)
      ps.push_back(s.spacing > 0 ? p_mid + s.offset + (k - 0.5 * (s.count - 1)) * sp
                                 : p_min + (k + 0.5) * sp + s.offset);
  } else {
    const double k_lo = std::ceil((p_min - p_mid - s.offset) / s.spacing);
    const double k_hi = std::floor((p_max - p_mid - s.offset) / s.spacing);
    if (k_hi - k_lo + 1 > double(max_fractures)) throw_invalid(tag + ".spacing", s.spacing, "(extent / max_fractures, inf)");
    for (double k = k_lo; k <= k_hi; k += 1) {
      const double p = p_mid + s.offset + k * s.spacing;
      if (p > p_min && p < p_max) ps.push_back(p);
    }
    if (ps.empty()) throw_invalid(tag + ".offset", s.offset, "(a value that puts a member inside the specimen)");
  }
  rng g(s.seed);
  std::vector<raw_fracture> out;
  for (std::size_t k = 0; k < ps.size(); ++k) {
    const std::string name = tag + "[" + std::to_string(k) + "]";
    double t_lo = 0, t_hi = 0;
    const bool hit = chord(poly, d, nrm, ps[k], t_lo, t_hi);
    const double len = s.through ? 0.0 : draw_length(s, g);
    const double t = !hit ? 0.0 : s.random_centre ? uniform(g, t_lo, t_hi) : 0.5 * (t_lo + t_hi);
    const point2d c = ps[k] * nrm + t * d;
    out.push_back(make_raw(poly, c, s.angle, len, s.through, name, int(si)));
  }
  return out;
}
}  // namespace detail

/// \brief The traces of `fractures` and of the members of `sets` clipped to the outline, in
/// that order, checked. Throws invalid_parameter (naming "fractures[k]" or "sets[s][m]")
/// for: a bad parameter, zero length, a fracture that misses the specimen, a trace whose
/// distance to the wellbore centre is <= R_w + wellbore_clearance (it would cut the hole), and
/// two parallel traces (|sin| of their angle <= parallel_tolerance) at distance <=
/// min_separation (they overlap). Non-parallel traces may cross. An outline that is not convex
/// may cut a fracture into several traces (same `source`).
inline std::vector<fracture_trace> fracture_traces(const specimen_outline& outline,
                                                   std::span<const natural_fracture> fractures,
                                                   std::span<const fracture_set> sets = {},
                                                   const fracture_options& opt = {}) {
  namespace bg = boost::geometry;
  using namespace detail;
  opt.validate();
  const bg_polygon poly = outline_polygon(outline);
  std::vector<raw_fracture> raw;
  for (std::size_t k = 0; k < fractures.size(); ++k) {
    const auto& f = fractures[k];
    const std::string name = "fractures[" + std::to_string(k) + "]";
    require_finite(name + ".x", f.x);
    require_finite(name + ".y", f.y);
    require_finite(name + ".angle", f.angle);
    if (!f.through) require_positive(name + ".length", f.length);
    raw.push_back(make_raw(poly, point2d(f.x, f.y), f.angle, f.length, f.through, name, -1));
  }
  for (std::size_t s = 0; s < sets.size(); ++s) {
    auto m = set_members(poly, sets[s], s, opt.max_fractures);
    raw.insert(raw.end(), m.begin(), m.end());
  }
  if (raw.size() > opt.max_fractures) throw_invalid("number of fractures", double(raw.size()), "[0, max_fractures]");

  // Clip to the outline (Boost.Geometry intersection of a linestring with the polygon).
  std::vector<fracture_trace> out;
  std::vector<std::string> names;
  for (std::size_t k = 0; k < raw.size(); ++k) {
    const auto& r = raw[k];
    const double scale = std::max(1.0, r.a.norm() + r.b.norm());
    const double eps = 1e-12 * scale;
    bg_linestring line{to_bg(r.a), to_bg(r.b)};
    bg::model::multi_linestring<bg_linestring> pieces;
    bg::intersection(line, poly, pieces);
    std::size_t kept = 0;
    for (const auto& piece : pieces) {
      if (piece.size() < 2) continue;
      point2d a = from_bg(piece.front()), b = from_bg(piece.back());
      if (!((b - a).norm() > eps)) continue;  // touches the outline at a point
      if ((b - a).dot(r.b - r.a) < 0) std::swap(a, b);  // keep the fracture's sense
      fracture_trace t;
      t.a = a;
      t.b = b;
      t.a_is_tip = r.a_inside && (a - r.a).norm() <= 1e-9 * scale;
      t.b_is_tip = r.b_inside && (b - r.b).norm() <= 1e-9 * scale;
      if (t.a_is_tip) t.a = r.a;  // exact ends where nothing was clipped
      if (t.b_is_tip) t.b = r.b;
      t.source = k;
      t.set = r.set;
      out.push_back(t);
      names.push_back(r.name);
      ++kept;
    }
    if (kept == 0) throw_invalid(r.name + " (length inside the specimen)", 0.0, "(0, inf): it misses the specimen");
  }

  // The wellbore: a trace at distance <= R_w + clearance from the centre cuts (or grazes) it.
  if (outline.wellbore_radius > 0) {
    const double lim = outline.wellbore_radius + opt.wellbore_clearance;
    for (std::size_t k = 0; k < out.size(); ++k) {
      const double dist = bg::distance(to_bg(outline.wellbore_centre), bg_segment(to_bg(out[k].a), to_bg(out[k].b)));
      if (!(dist > lim))
        throw_invalid(names[k] + " (distance to the wellbore centre)", dist,
                      "(" + hfdem::detail::format_value(lim) + ", inf) (R_w + wellbore_clearance)");
    }
  }

  // Overlap: parallel traces closer than min_separation; candidates from an R-tree of boxes.
  namespace bgi = boost::geometry::index;
  using entry = std::pair<bg_box, std::size_t>;
  std::vector<entry> boxes;
  for (std::size_t k = 0; k < out.size(); ++k) {
    bg_box b;
    bg::envelope(bg_segment(to_bg(out[k].a), to_bg(out[k].b)), b);
    boxes.emplace_back(b, k);
  }
  const bgi::rtree<entry, bgi::quadratic<16>> tree(boxes.begin(), boxes.end());
  std::vector<entry> hits;
  for (std::size_t k = 0; k < out.size(); ++k) {
    bg_box q = boxes[k].first;
    q.min_corner().x(q.min_corner().x() - opt.min_separation);
    q.min_corner().y(q.min_corner().y() - opt.min_separation);
    q.max_corner().x(q.max_corner().x() + opt.min_separation);
    q.max_corner().y(q.max_corner().y() + opt.min_separation);
    hits.clear();
    tree.query(bgi::intersects(q), std::back_inserter(hits));
    for (const auto& h : hits) {
      const std::size_t j = h.second;
      if (j <= k || out[j].source == out[k].source) continue;
      const point2d u = out[k].b - out[k].a, v = out[j].b - out[j].a;
      const double sine = std::abs(u.x() * v.y() - u.y() * v.x()) / (u.norm() * v.norm());
      if (sine > opt.parallel_tolerance) continue;
      const double dist = bg::distance(bg_segment(to_bg(out[k].a), to_bg(out[k].b)),
                                       bg_segment(to_bg(out[j].a), to_bg(out[j].b)));
      if (dist <= opt.min_separation)
        throw_invalid(names[j] + " (distance to the parallel " + names[k] + ")", dist,
                      "(" + hfdem::detail::format_value(opt.min_separation) + ", inf) (min_separation)");
    }
  }
  return out;
}

/// Installation of one trace.
struct fracture_install_report {
  std::size_t set = 0;       ///< joint set in simulation::joint_sets (one per trace: its normal)
  std::size_t contacts = 0;  ///< contacts with surface gap <= gap_tol turned into joints (jp's bond)
  std::size_t formed = 0;    ///< further pairs of the contact list across it, now dormant joints
};

/// \brief Install every trace as a smooth joint with the filling's params `jp` (its normal is
/// replaced by the trace's): install_joint_segment on the contacts with surface gap <= gap_tol
/// [m] whose centre line crosses the trace (bonded or not; they get jp's bond), then
/// simulation::register_joint_segment, which makes every other pair of the contact list across
/// it, and every pair that enters the list later, a joint of the same set (unbonded, dormant
/// until its discs touch). A contact crossing two traces belongs to the first. jp is checked
/// before anything is installed.
template <class M>
std::vector<fracture_install_report> install_natural_fractures(simulation<M>& sim, std::span<const fracture_trace> traces,
                                                               typename simulation<M>::joint_law::params jp,
                                                               double gap_tol = 0) {
  static_assert(std::is_same_v<typename M::dimension, dim2>, "install_natural_fractures: 2D only");
  using S = typename M::scalar;
  require_non_negative("gap_tol", gap_tol);
  for (const auto& t : traces) {
    jp.joint_normal = t.normal().template cast<S>();
    jp.validate();
  }
  std::vector<fracture_install_report> out;
  for (const auto& t : traces) {
    const auto jr = install_joint_segment(sim, t.a, t.b, jp, gap_tol);
    fracture_install_report r{jr.set, jr.contacts, 0};
    r.formed = sim.register_joint_segment(jr.set, t.a.template cast<S>(), t.b.template cast<S>());
    out.push_back(r);
  }
  return out;
}

}  // namespace hfdem::specimen
