// SPDX-License-Identifier: MIT
// Sector angles of the domain volumes from edge directions (edge_directions.hpp, MODEL.md §8.2):
// the series direction against std::atan2, the volumes against the per-vertex atan2 formula,
// and the result independent of the update history (one domain, a rebuilt network).
#include <doctest/doctest.h>

#include <hfdem/flow/domain_network.hpp>
#include <hfdem/flow/edge_directions.hpp>

#include <cmath>
#include <cstring>

#include "flow/packing.hpp"

using namespace hfdem::flow;
using flow_fixture::v2;

namespace {
using net_t = domain_network<double>;

net_t make(const flow_fixture::packing& p) {
  return net_t(std::span<const v2>(p.x), std::span<const double>(p.r), std::span<const edge>(p.e));
}

// The reference: polygon area minus sectors with alpha = atan2(cross, dot) at every vertex.
double reference_volume(const net_t& net, std::size_t d, const std::vector<v2>& x, const std::vector<double>& r) {
  double area = 0;
  for (std::size_t f : net.domain_faces(d)) {
    const auto c = net.face_cycle(f);
    const std::size_t n = c.size();
    const v2 o = x[c[0]];
    double poly = 0, sectors = 0;
    for (std::size_t k = 0; k < n; ++k) {
      const std::size_t u = c[k == 0 ? n - 1 : k - 1], v = c[k], w = c[k + 1 == n ? 0 : k + 1];
      poly += hfdem::flow::detail::cross2<double>(x[v] - o, x[w] - o);
      sectors += hfdem::flow::detail::face_angle<double>(x[u], x[v], x[w]) * r[v] * r[v];
    }
    area += (poly - sectors) / 2;
  }
  for (std::size_t q : net.domain_floaters(d)) area -= hfdem::pi * r[q] * r[q];
  return area;   // thickness 1
}

// |a - b| modulo 2 pi
double angle_gap(double a, double b) {
  const double d = std::remainder(a - b, 2 * hfdem::pi);
  return std::abs(d);
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }
}  // namespace

TEST_CASE("edge direction: the series rotation equals std::atan2 within 1e-15 rad, beyond it atan2 itself") {
  struct one { std::size_t i = 0, j = 1; };
  hfdem::rng g(17);
  for (int n = 0; n < 2000; ++n) {
    const double th0 = hfdem::uniform(g, -hfdem::pi, hfdem::pi);
    const double len = hfdem::uniform(g, 1e-4, 1e-2);
    std::vector<v2> x0 = {v2(0.3, -0.2), v2(0.3, -0.2) + len * v2(std::cos(th0), std::sin(th0))};
    edge_directions<double> dirs;
    dirs.reset(std::vector<one>{one{}}, std::span<const v2>(x0));
    // rotations inside the series range (|tan| <= 0.1) and beyond it, with a length change
    const double rot = n % 2 ? hfdem::uniform(g, -0.099, 0.099) : hfdem::uniform(g, -3.0, 3.0);
    const double th = th0 + rot, l2 = len * hfdem::uniform(g, 0.9, 1.1);
    const v2 d = l2 * v2(std::cos(th), std::sin(th));
    const double got = dirs.theta(0, d), want = std::atan2(d.y(), d.x());
    CHECK(angle_gap(got, want) <= 1e-15);
    if (std::abs(std::tan(rot)) > 0.1) CHECK(same_bits(got, want));
  }
}

TEST_CASE("domain volumes from edge directions equal the per-vertex atan2 formula within 1e-12 relative") {
  auto p = flow_fixture::hex_patch(14, 12, 1e-3, 0.03, 7);
  auto net = make(p);
  REQUIRE(net.num_domains() > 100);
  hfdem::rng g(3);
  std::vector<v2> x = p.x;
  SUBCASE("small motions (series path)") {
    for (auto& xi : x) xi += 2e-5 * v2(hfdem::uniform(g, -1, 1), hfdem::uniform(g, -1, 1));
  }
  SUBCASE("large motions of some discs (atan2 path) and a radius change") {
    for (std::size_t i = 0; i < x.size(); i += 7) x[i] += 3e-4 * v2(hfdem::uniform(g, -1, 1), hfdem::uniform(g, -1, 1));
    p.r[5] *= 1.01;
  }
  net.update_volumes(x, p.r);
  for (std::size_t d = 0; d < net.num_domains(); ++d) {
    const double ref = reference_volume(net, d, x, p.r);
    CHECK(std::abs(net.raw_volumes()[d] - ref) <= 1e-12 * std::abs(ref));
  }
}

TEST_CASE("domain volumes do not depend on the update history: one domain, two steps, a rebuilt network") {
  auto p = flow_fixture::hex_patch(12, 10, 1e-3, 0.03, 11);
  auto a = make(p), b = make(p), c = make(p);
  hfdem::rng g(8);
  std::vector<v2> x1 = p.x, x2 = p.x;
  for (auto& xi : x1) xi += 1e-5 * v2(hfdem::uniform(g, -1, 1), hfdem::uniform(g, -1, 1));
  for (std::size_t i = 0; i < x2.size(); ++i)
    x2[i] = x1[i] + (i % 5 ? 1e-5 : 4e-4) * v2(hfdem::uniform(g, -1, 1), hfdem::uniform(g, -1, 1));
  a.update_volumes(x1, p.r);
  a.update_volumes(x2, p.r);   // via x1
  b.update_volumes(x2, p.r);   // directly
  for (std::size_t d = 0; d < c.num_domains(); ++d) c.update_volume(d, x2, p.r);   // one domain at a time
  std::size_t same_ab = 0, same_bc = 0;
  for (std::size_t d = 0; d < a.num_domains(); ++d) {
    same_ab += same_bits(a.volume(d), b.volume(d));
    same_bc += same_bits(b.volume(d), c.volume(d));
  }
  CHECK(same_ab == a.num_domains());
  CHECK(same_bc == a.num_domains());
}

namespace {
// The volume formula as it was written before each side's direction was taken once per face
// (one theta evaluation for the side leaving a vertex and one more for the side arriving at the
// next): the reference the present pore_area must equal bit for bit.
double two_theta_volume(const net_t& net, const edge_directions<double>& dirs, std::size_t d,
                        const std::vector<v2>& x, const std::vector<double>& r) {
  const auto ed = net.edges();
  const auto theta = [&](std::size_t e) { return dirs.theta(e, x[ed[e].j] - x[ed[e].i]); };
  const auto dir = [&](std::size_t h) { return (h & 1) ? theta(h >> 1) + hfdem::pi : theta(h >> 1); };
  double area = 0;
  for (std::size_t f : net.domain_faces(d)) {
    const auto c = net.face_cycle(f);
    const auto hs = net.face_halfedges(f);
    const std::size_t n = c.size();
    const v2 o = x[c[0]];
    double poly = 0, sectors = 0, back = dir(hs[n - 1] ^ 1);
    for (std::size_t k = 0; k < n; ++k) {
      const std::size_t v = c[k], w = c[k + 1 == n ? 0 : k + 1];
      poly += hfdem::flow::detail::cross2<double>(x[v] - o, x[w] - o);
      double alpha = back - dir(hs[k]);
      if (alpha <= 0) alpha += 2 * hfdem::pi;
      if (alpha <= 0) alpha += 2 * hfdem::pi;
      if (alpha > 2 * hfdem::pi) alpha -= 2 * hfdem::pi;
      sectors += alpha * r[v] * r[v];
      back = dir(hs[k] ^ 1);
    }
    area += (poly - sectors) / 2;
  }
  for (std::size_t q : net.domain_floaters(d)) area -= hfdem::pi * r[q] * r[q];
  return std::max(area * net.thickness(), net.min_volume());
}
}  // namespace

TEST_CASE("domain volumes: one direction per side gives the bits of the two-evaluation formula, and a listed "
          "update (few or most domains) the full update's bits for the listed ones, the others kept") {
  auto p = flow_fixture::hex_patch(12, 10, 1e-3, 0.03, 5);
  auto full = make(p), few = make(p), most = make(p);
  edge_directions<double> dirs;
  dirs.reset(full.edges(), std::span<const v2>(p.x));
  hfdem::rng g(21);
  std::vector<v2> x = p.x;
  for (std::size_t i = 0; i < x.size(); ++i)   // series path for most edges, atan2 for some
    x[i] += (i % 6 ? 1e-5 : 4e-4) * v2(hfdem::uniform(g, -1, 1), hfdem::uniform(g, -1, 1));
  full.update_volumes(x, p.r);
  const std::size_t nd = full.num_domains();
  REQUIRE(nd > 50);
  std::size_t same_old = 0;
  for (std::size_t d = 0; d < nd; ++d) same_old += same_bits(full.volume(d), two_theta_volume(full, dirs, d, x, p.r));
  CHECK(same_old == nd);
  std::vector<std::size_t> list_few, list_most;   // a third of the domains; all but every fifth
  for (std::size_t d = 0; d < nd; ++d) {
    if (d % 3 == 0) list_few.push_back(d);
    if (d % 5 != 0) list_most.push_back(d);
  }
  REQUIRE(2 * list_few.size() < nd);
  REQUIRE(2 * list_most.size() >= nd);
  const std::vector<double> v_few0(few.volumes().begin(), few.volumes().end());
  const std::vector<double> v_most0(most.volumes().begin(), most.volumes().end());
  few.update_volumes(std::span<const std::size_t>(list_few), std::span<const v2>(x), std::span<const double>(p.r));
  most.update_volumes(std::span<const std::size_t>(list_most), std::span<const v2>(x), std::span<const double>(p.r));
  std::size_t ok_few = 0, ok_most = 0;
  for (std::size_t d = 0; d < nd; ++d) {
    ok_few += same_bits(few.volume(d), d % 3 == 0 ? full.volume(d) : v_few0[d]);
    ok_most += same_bits(most.volume(d), d % 5 != 0 ? full.volume(d) : v_most0[d]);
  }
  CHECK(ok_few == nd);
  CHECK(ok_most == nd);
  // the list is checked against the positions as the full update is
  CHECK_THROWS_AS(few.update_volumes(std::span<const std::size_t>(list_few), std::span<const v2>(x).first(3),
                                     std::span<const double>(p.r)),
                  hfdem::invalid_parameter);
}
