// SPDX-License-Identifier: MIT
/// \file Geometry of a hydraulic fracture from its crack positions (SPEC.md §4 outputs; issue 6
/// item 3): the fracture axis (principal direction of the crack positions about the wellbore
/// centre), the split into two wings, each wing's azimuth, tip distance and the fluid lag
/// (tip minus fluid front), fracture length against time, and whether a matrix crack has
/// reached a side of the specimen. Plain points in, numbers out; no threshold is tuned to a
/// sample. Angles [rad] counter-clockwise from +x (sigma_H direction of
/// the experiment), lengths [m], times [s].
///
/// Definitions:
///  * axis: the eigenvector of the largest eigenvalue of M = sum_i r_i r_i^T, r_i = x_i - c
///    (the line through the wellbore centre c that best fits the cracks in the least-squares
///    sense of distances to a line through c); its angle is reported in (-pi/2, pi/2].
///  * wings: wing 0 = cracks with r . u >= 0, wing 1 = the others (u = axis direction).
///  * wing azimuth: the axis of the wing's own M, turned to point into the wing, in (-pi, pi].
///  * tip distance of a wing: the largest |r| over its cracks; crack length of the wing =
///    tip distance - R_w (from the wellbore wall).
///  * fluid front of a wing: the largest |r| of the pressurised points (e.g. domain centroids
///    with P > 0) in the wing's half-plane r . u_w > 0 within the wing's band (perpendicular
///    distance to the wing axis <= band); fluid lag = tip distance - front (>= 0 when the
///    fluid trails the crack tip).
#pragma once
#include <hfdem/core/error.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <span>
#include <vector>

namespace hfdem::analysis {

/// A point of the plane [m].
struct point2 {
  double x = 0, y = 0;
};

namespace detail {
/// Angle of the major principal axis of the 2x2 symmetric matrix [[a, b], [b, c]] in (-pi/2, pi/2].
inline double principal_angle(double a, double b, double c) {
  double t = 0.5 * std::atan2(2 * b, a - c);  // eigenvector of the largest eigenvalue
  if (t <= -0.5 * 3.14159265358979323846) t += 3.14159265358979323846;
  return t;
}
inline double wrap_half(double a) {  // to (-pi/2, pi/2]
  const double pi = 3.14159265358979323846;
  while (a > 0.5 * pi) a -= pi;
  while (a <= -0.5 * pi) a += pi;
  return a;
}
}  // namespace detail

/// Axis angle (-pi/2, pi/2] of the points about the centre c (file comment); 0 with no points.
inline double fracture_axis(std::span<const point2> pts, point2 c) {
  double a = 0, b = 0, d = 0;
  for (const auto& p : pts) {
    const double rx = p.x - c.x, ry = p.y - c.y;
    a += rx * rx;
    b += rx * ry;
    d += ry * ry;
  }
  return pts.empty() ? 0.0 : detail::principal_angle(a, b, d);
}

/// Wing index (0 or 1) of every point for the axis angle `axis` [rad] (file comment).
inline std::vector<int> split_wings(std::span<const point2> pts, point2 c, double axis) {
  const double ux = std::cos(axis), uy = std::sin(axis);
  std::vector<int> w(pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) w[i] = (pts[i].x - c.x) * ux + (pts[i].y - c.y) * uy >= 0 ? 0 : 1;
  return w;
}

/// Summary of one wing.
struct wing_metrics {
  std::size_t cracks = 0;
  double azimuth = std::numeric_limits<double>::quiet_NaN();  ///< direction into the wing (-pi, pi] [rad]
  double tip_distance = 0;   ///< largest |r| [m]
};

/// Both wings and the overall axis.
struct fracture_geometry {
  double axis = 0;                 ///< overall axis (-pi/2, pi/2] [rad]
  std::array<wing_metrics, 2> wing{};
};

/// \brief Axis, wing split, wing azimuths and tip distances of crack points about c.
inline fracture_geometry fracture_wings(std::span<const point2> pts, point2 c) {
  fracture_geometry g;
  g.axis = fracture_axis(pts, c);
  const auto w = split_wings(pts, c, g.axis);
  const double ux = std::cos(g.axis), uy = std::sin(g.axis);
  for (int k = 0; k < 2; ++k) {
    double a = 0, b = 0, d = 0, mx = 0, my = 0;
    auto& wm = g.wing[std::size_t(k)];
    for (std::size_t i = 0; i < pts.size(); ++i) {
      if (w[i] != k) continue;
      const double rx = pts[i].x - c.x, ry = pts[i].y - c.y;
      a += rx * rx;
      b += rx * ry;
      d += ry * ry;
      mx += rx;
      my += ry;
      ++wm.cracks;
      wm.tip_distance = std::max(wm.tip_distance, std::hypot(rx, ry));
    }
    if (wm.cracks == 0) continue;
    double t = detail::principal_angle(a, b, d);
    // point into the wing: the side of its mean position (or of the overall direction)
    const double sx = wm.cracks ? mx : (k == 0 ? ux : -ux), sy = wm.cracks ? my : (k == 0 ? uy : -uy);
    if (std::cos(t) * sx + std::sin(t) * sy < 0) t += 3.14159265358979323846;
    if (t > 3.14159265358979323846) t -= 2 * 3.14159265358979323846;
    wm.azimuth = t;
  }
  return g;
}

/// Acute signed angle (-pi/2, pi/2] [rad] between a line of angle `a` and the reference line `ref`.
inline double angle_to_reference(double a, double ref = 0) { return detail::wrap_half(a - ref); }

/// \brief Fluid front of a wing: largest |r| of the points in the half-plane r . u > 0 of the
/// wing direction `azimuth` [rad] whose distance from the wing line is <= band [m] (0 if none).
inline double fluid_front(std::span<const point2> pressurised, point2 c, double azimuth, double band) {
  require_non_negative("band", band);
  const double ux = std::cos(azimuth), uy = std::sin(azimuth);
  double front = 0;
  for (const auto& p : pressurised) {
    const double rx = p.x - c.x, ry = p.y - c.y;
    const double along = rx * ux + ry * uy;
    if (along <= 0) continue;
    if (std::abs(-rx * uy + ry * ux) > band) continue;
    front = std::max(front, std::hypot(rx, ry));
  }
  return front;
}

/// \brief Fracture length against time: at each t of `times`, the sum over the two wings of
/// (tip distance - r_w)^+ of the cracks with time <= t, the wings split by the final axis
/// `axis` [rad]. crack_times [s] parallel to pts.
inline std::vector<double> fracture_length_history(std::span<const point2> pts, std::span<const double> crack_times,
                                                   point2 c, double axis, double r_w, std::span<const double> times) {
  if (crack_times.size() != pts.size())
    throw invalid_parameter("hfdem: parameter 'crack_times' has " + std::to_string(crack_times.size()) +
                            " entries, 'pts' " + std::to_string(pts.size()));
  require_non_negative("r_w", r_w);
  const auto w = split_wings(pts, c, axis);
  std::vector<std::size_t> order(pts.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return crack_times[a] < crack_times[b]; });
  std::vector<double> out(times.size(), 0.0);
  std::array<double, 2> tip{0, 0};
  std::size_t k = 0;
  std::vector<std::size_t> idx(times.size());
  for (std::size_t i = 0; i < idx.size(); ++i) idx[i] = i;
  std::sort(idx.begin(), idx.end(), [&](std::size_t a, std::size_t b) { return times[a] < times[b]; });
  for (std::size_t q : idx) {
    while (k < order.size() && crack_times[order[k]] <= times[q]) {
      const std::size_t i = order[k++];
      tip[std::size_t(w[i])] = std::max(tip[std::size_t(w[i])], std::hypot(pts[i].x - c.x, pts[i].y - c.y));
    }
    out[q] = std::max(0.0, tip[0] - r_w) + std::max(0.0, tip[1] - r_w);
  }
  return out;
}

/// \brief The stop rule's "reached a side" (docs/hydraulic_fracture.md "Stop rule"): whether a
/// crack of `events` (core/crack_log.hpp crack_event) from index `from` on lies closer than
/// `margin` [m] to a side of the box `b` (members x0, x1, y0, y1 [m]). Only matrix cracks count:
/// a broken natural-fracture filling (crack_event::on_joint) where a fracture meets a side is not
/// the hydraulic fracture reaching it (issue 21: the R5b set members cut the specimen's edges
/// and their fillings broke in shear there seconds after breakdown, ending the runs early).
template <class Event, class Box>
bool matrix_crack_near_boundary(const std::vector<Event>& events, const Box& b, double margin, std::size_t from) {
  for (std::size_t k = from; k < events.size(); ++k) {
    const auto& e = events[k];
    if (e.on_joint) continue;
    const double x = double(e.position[0]), y = double(e.position[1]);
    if (x - b.x0 < margin || b.x1 - x < margin || y - b.y0 < margin || b.y1 - y < margin) return true;
  }
  return false;
}

}  // namespace hfdem::analysis
