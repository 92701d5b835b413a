// SPDX-License-Identifier: MIT
// Pressure forces on discs from domain pressures (MODEL.md §8.6, §11.8).
#include <doctest/doctest.h>

#include <hfdem/flow/pressure_forces.hpp>

#include <cmath>

#include "flow/packing.hpp"

using namespace hfdem::flow;
using flow_fixture::v2;

TEST_CASE("uniform pressure: zero net force on interior discs, boundary traction = P x length") {
  const double R = 1e-3, P = 3e6, t = 0.5;
  const int nx = 14, ny = 11;   // ny odd: bottom and top rows are both unshifted
  const auto p = flow_fixture::hex_patch(nx, ny, R);
  const domain_network<double> net(std::span<const v2>(p.x), std::span<const double>(p.r),
                                   std::span<const edge>(p.e), {.thickness = t}, sealed_boundary{});
  const std::vector<double> pres(net.num_domains(), P);
  const auto F = pressure_forces<double>(net, p.x, p.r, pres);
  // boundary discs: the vertices of the outer face
  std::vector<char> on_boundary(p.x.size(), 0);
  for (std::size_t f = 0; f < net.num_faces(); ++f)
    if (net.kind(f) == face_kind::outer)
      for (std::size_t v : net.face_cycle(f)) on_boundary[v] = 1;
  const double scale = P * R * t;
  v2 total = v2::Zero();
  std::size_t interior = 0;
  for (std::size_t i = 0; i < p.x.size(); ++i) {
    total += F[i];
    if (!on_boundary[i]) { CHECK(F[i].norm() <= 1e-9 * scale); ++interior; }
    else CHECK(F[i].norm() > 0.5 * scale);
  }
  CHECK(interior == std::size_t((nx - 2) * (ny - 2)));
  CHECK(total.norm() <= 1e-9 * scale);
  // right half of the patch (cut between columns, away from any centre): the x resultant is
  // P t (y_top - y_bottom); the cut crosses the straight top and bottom rows
  const double xc = 2 * R * 6 + 0.5 * R + 0.25 * R;
  double fx = 0;
  for (std::size_t i = 0; i < p.x.size(); ++i)
    if (p.x[i].x() > xc) fx += F[i].x();
  const double height = std::sqrt(3.0) * R * (ny - 1);
  CHECK(fx == doctest::Approx(P * t * height).epsilon(1e-9));
  // top half (cut between two rows): the y resultant is P t x (distance between the midpoints of
  // the two zig-zag side edges the cut crosses) = P t 2 R (nx - 1)
  const double yc = std::sqrt(3.0) * R * 5.5;
  double fy = 0;
  for (std::size_t i = 0; i < p.x.size(); ++i)
    if (p.x[i].y() > yc) fy += F[i].y();
  CHECK(fy == doctest::Approx(P * t * 2 * R * (nx - 1)).epsilon(1e-9));
  // magnitudes: each boundary disc gets at most P t (L1 + L2) / 2, so the sum is below P t perimeter
  double sum_mag = 0, perimeter = 0;
  for (std::size_t i = 0; i < p.x.size(); ++i)
    if (on_boundary[i]) sum_mag += F[i].norm();
  for (std::size_t f = 0; f < net.num_faces(); ++f)
    if (net.kind(f) == face_kind::outer) {
      const auto c = net.face_cycle(f);
      for (std::size_t k = 0; k < c.size(); ++k) perimeter += (p.x[c[(k + 1) % c.size()]] - p.x[c[k]]).norm();
    }
  CHECK(perimeter == doctest::Approx(2 * R * (2 * (nx - 1) + 2 * (ny - 1))).epsilon(1e-12));
  CHECK(sum_mag <= P * t * perimeter * (1 + 1e-12));
  CHECK(sum_mag > 0.8 * P * t * perimeter);
}

TEST_CASE("three discs: edge form = chord resultant, thesis form = P r theta along the bisector") {
  const double R = 0.01, P = 1e6;
  flow_fixture::packing p;
  p.x = {v2(0, 0), v2(2 * R, 0), v2(R, std::sqrt(3.0) * R)};
  p.r = {R, R, R};
  p.e = {{0, 1}, {1, 2}, {0, 2}};
  const domain_network<double> net(std::span<const v2>(p.x), std::span<const double>(p.r), std::span<const edge>(p.e));
  const std::vector<double> pres{P};
  const auto Fe = pressure_forces<double>(net, p.x, p.r, pres, pressure_force_form::edge);
  const auto Ft = pressure_forces<double>(net, p.x, p.r, pres, pressure_force_form::thesis);
  const v2 centroid = (p.x[0] + p.x[1] + p.x[2]) / 3;
  for (int i = 0; i < 3; ++i) {
    const v2 away = (p.x[i] - centroid).normalized();
    // chord of the 60 degree arc: 2 P R sin(30 deg) = P R, directed away from the domain
    CHECK(Fe[i].norm() == doctest::Approx(2 * P * R * std::sin(hfdem::pi / 6)).epsilon(1e-13));
    CHECK(Fe[i].dot(away) == doctest::Approx(Fe[i].norm()).epsilon(1e-13));
    CHECK(Ft[i].norm() == doctest::Approx(P * R * hfdem::pi / 3).epsilon(1e-13));
    CHECK(Ft[i].dot(away) == doctest::Approx(Ft[i].norm()).epsilon(1e-13));
    CHECK(Ft[i].norm() / Fe[i].norm() == doctest::Approx(1.0472).epsilon(1e-4));  // MODEL.md §8.6 ratio
  }
  // add_ accumulates
  std::vector<v2> acc(3, v2(1, 2));
  add_pressure_forces<double>(net, p.x, p.r, pres, acc);
  CHECK((acc[0] - v2(1, 2) - Fe[0]).norm() < 1e-12 * P * R);
  std::vector<v2> small(2, v2::Zero());
  CHECK_THROWS_AS(add_pressure_forces<double>(net, p.x, p.r, pres, small), hfdem::invalid_parameter);
}
