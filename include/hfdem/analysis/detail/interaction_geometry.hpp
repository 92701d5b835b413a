// SPDX-License-Identifier: MIT
/// \file Helpers of the interaction classifier (analysis/interaction_classifier.hpp): a
/// union-find, single-linkage clusters of points, a least-squares line, runs along a
/// fracture, and a piecewise-linear pressure series. Plain geometry of a few hundred points.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <numeric>
#include <span>
#include <vector>

namespace hfdem::analysis::detail {

inline constexpr double nan_v = std::numeric_limits<double>::quiet_NaN();

/// Disjoint sets with path halving and union by size.
struct union_find {
  std::vector<std::size_t> parent, size;
  explicit union_find(std::size_t n) : parent(n), size(n, 1) { std::iota(parent.begin(), parent.end(), 0); }
  std::size_t find(std::size_t i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  }
  /// Joins the sets of i and j; returns the new root.
  std::size_t unite(std::size_t i, std::size_t j) {
    i = find(i);
    j = find(j);
    if (i == j) return i;
    if (size[i] < size[j]) std::swap(i, j);
    parent[j] = i;
    size[i] += size[j];
    return i;
  }
};

/// Single-linkage clusters of the points (x[k], y[k]): two points closer than `link` are in
/// one cluster. Returns the cluster index of every point (clusters numbered by their first point).
inline std::vector<std::size_t> clusters(std::span<const double> x, std::span<const double> y, double link) {
  const std::size_t n = x.size();
  union_find uf(n);
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return x[a] < x[b]; });
  for (std::size_t p = 0; p < n; ++p)
    for (std::size_t q = p + 1; q < n && x[order[q]] - x[order[p]] <= link; ++q)
      if (std::hypot(x[order[q]] - x[order[p]], y[order[q]] - y[order[p]]) <= link) uf.unite(order[p], order[q]);
  std::vector<std::size_t> id(n), root_id(n, n);
  std::size_t next = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t r = uf.find(k);
    if (root_id[r] == n) root_id[r] = next++;
    id[k] = root_id[r];
  }
  return id;
}

/// Least-squares line through points: centroid and unit direction (major principal axis).
struct fitted_line {
  double cx = 0, cy = 0, dx = 1, dy = 0;
  bool ok = false;  ///< at least two distinct points
};
inline fitted_line fit_line(std::span<const double> x, std::span<const double> y) {
  fitted_line l;
  const std::size_t n = x.size();
  if (n < 2) return l;
  for (std::size_t k = 0; k < n; ++k) {
    l.cx += x[k];
    l.cy += y[k];
  }
  l.cx /= double(n);
  l.cy /= double(n);
  double a = 0, b = 0, c = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const double u = x[k] - l.cx, v = y[k] - l.cy;
    a += u * u;
    b += u * v;
    c += v * v;
  }
  if (!(a + c > 0)) return l;
  const double t = 0.5 * std::atan2(2 * b, a - c);
  l.dx = std::cos(t);
  l.dy = std::sin(t);
  l.ok = true;
  return l;
}

/// Median of v (NaN when empty); v is reordered.
inline double median(std::vector<double> v) {
  if (v.empty()) return nan_v;
  const std::size_t m = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + std::ptrdiff_t(m), v.end());
  const double hi = v[m];
  if (v.size() % 2 == 1) return hi;
  return 0.5 * (hi + *std::max_element(v.begin(), v.begin() + std::ptrdiff_t(m)));
}

/// Total length of runs of consecutive flagged positions along a fracture: the positions s
/// (sorted by the caller) are split where a position is not flagged or the step to the next
/// exceeds `max_step`; each run of two or more flagged positions adds s_last - s_first.
inline double run_length(std::span<const double> s, std::span<const char> flagged, double max_step) {
  double total = 0;
  std::size_t k = 0;
  while (k < s.size()) {
    if (!flagged[k]) {
      ++k;
      continue;
    }
    std::size_t e = k;
    while (e + 1 < s.size() && flagged[e + 1] && s[e + 1] - s[e] <= max_step) ++e;
    total += s[e] - s[k];
    k = e + 1;
  }
  return total;
}

/// P(t) by linear interpolation in the series (t non-decreasing); NaN outside it or when empty.
inline double interpolate(std::span<const double> t, std::span<const double> p, double at) {
  if (t.empty() || !(at >= t.front() && at <= t.back())) return nan_v;
  const auto it = std::lower_bound(t.begin(), t.end(), at);
  const std::size_t k = std::size_t(it - t.begin());
  if (t[k] == at || k == 0) return p[k];
  const double w = (at - t[k - 1]) / (t[k] - t[k - 1]);
  return p[k - 1] + w * (p[k] - p[k - 1]);
}

/// Pressure rebound in [t0, t1]: the largest rise max P(t'') - P(t') over t' <= t'' with
/// t' the time of the minimum of P over the window (interpolated ends included); NaN when
/// the window is not inside the series.
inline double rebound(std::span<const double> t, std::span<const double> p, double t0, double t1) {
  const double p0 = interpolate(t, p, t0), p1 = interpolate(t, p, t1);
  if (std::isnan(p0) || std::isnan(p1) || t1 < t0) return nan_v;
  std::vector<double> w = {p0};
  for (std::size_t k = 0; k < t.size(); ++k)
    if (t[k] > t0 && t[k] < t1) w.push_back(p[k]);
  w.push_back(p1);
  const auto lo = std::min_element(w.begin(), w.end());
  return *std::max_element(lo, w.end()) - *lo;
}

}  // namespace hfdem::analysis::detail
