// SPDX-License-Identifier: MIT
// The crack-free E/nu window of analysis/macro_properties.hpp (elastic_fit_params::
// end_before_first_crack with crack counts): on a synthetic record that is linear elastic
// (E = 10 GPa, nu = 0.3) until the first crack at 40 % of the peak and dilates afterwards
// (d eps_2 / d eps_1 = -0.9), the crack-free window recovers E and nu exactly while the
// default 20-60 % window does not; default behaviour unchanged; bad input named.
#include <doctest/doctest.h>

#include <hfdem/analysis/macro_properties.hpp>

#include "../support/invalid_input.hpp"

#include <vector>

using namespace hfdem;
using namespace hfdem::analysis;

namespace {
struct record {
  std::vector<double> e1, e2, s, cracks;
};
/// Elastic to 16 MPa (eps_1 = 1.6e-3), then softer and dilatant up to the peak of 40 MPa at
/// eps_1 = 1.6e-3 + D (D = 9.6e-3), then softening.
record synthetic() {
  record r;
  const double E = 10e9, nu = 0.3, e_crack = 1.6e-3, D = 9.6e-3;
  for (int i = 0; i <= 1300; ++i) {
    const double e = 1e-5 * i;
    double s, lat, c;
    if (e <= e_crack) {
      s = E * e;
      lat = -nu * e;
      c = 0;
    } else {
      const double d = e - e_crack;
      s = E * e_crack + 0.5 * E * d * (1 - d / (2 * D));
      lat = -nu * e_crack - 0.9 * (e - e_crack);
      c = 1 + 1e4 * (e - e_crack);
    }
    r.e1.push_back(e);
    r.e2.push_back(lat);
    r.s.push_back(s);
    r.cracks.push_back(c);
  }
  return r;
}
}  // namespace

TEST_CASE("elastic window: ending before the first crack recovers the elastic E and nu") {
  const auto r = synthetic();
  // the last crack-free sample is at 16 MPa (or one 1e-5 step below), the peak 40 MPa
  CHECK(crack_free_fraction(r.s, r.cracks) <= 0.4 + 1e-12);
  CHECK(crack_free_fraction(r.s, r.cracks) >= 0.4 * (1 - 1e-5 / 1.6e-3) - 1e-12);
  const auto crack_free = elastic_moduli(r.e1, r.e2, r.s, r.cracks, {.end_before_first_crack = true});
  CHECK(crack_free.young == doctest::Approx(10e9).epsilon(1e-9));
  CHECK(crack_free.poisson == doctest::Approx(0.3).epsilon(1e-9));
  // the default window mixes in the dilatant branch
  const auto plain = elastic_moduli(r.e1, r.e2, r.s, r.cracks, {});
  const auto four = elastic_moduli(r.e1, r.e2, r.s);
  CHECK(plain.poisson == four.poisson);  // flag off: the crack counts change nothing
  CHECK(plain.young == four.young);
  CHECK(plain.poisson > 0.4);
  // no crack before the peak: the window stays 20-60 %
  std::vector<double> none(r.s.size(), 0.0);
  const auto uncracked = elastic_moduli(r.e1, r.e2, r.s, none, {.end_before_first_crack = true});
  CHECK(uncracked.poisson == four.poisson);
  CHECK(crack_free_fraction(r.s, none) == 1.0);
}

TEST_CASE("elastic window: bad crack series are named") {
  const auto r = synthetic();
  std::vector<double> short_cracks(3, 0.0);
  CHECK(test::message_of([&] { (void)crack_free_fraction(r.s, short_cracks); }).find("cracks") != std::string::npos);
  CHECK(test::message_of([&] {
          (void)elastic_moduli(r.e1, r.e2, r.s, short_cracks, {.end_before_first_crack = true});
        }).find("cracks") != std::string::npos);
}
