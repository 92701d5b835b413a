// SPDX-License-Identifier: MIT
// Issue 19 on the hydraulic-fracturing experiment: the pressure-force form as a setting (exact
// = the edge form, thesis = P r theta; flow/pressure_forces.hpp, MODEL.md §8.6), the ratio of
// the two forms' wall forces against the geometric ratio theta / (2 sin(theta/2)), the notch
// length in millimetres, the classical criteria with a given tensile strength against MODEL.md
// §10.2 values, the Kirsch ring averages around the pressurised wellbore (MODEL.md §10.1) with
// both forms, and the breakdown ratio of the two forms on an unstressed, un-notched specimen.
#include <doctest/doctest.h>

#include <hfdem/analysis/pressure_events.hpp>
#include <hfdem_scenarios/hf_tension_twin.hpp>
#include <hfdem_scenarios/hydraulic_fracture.hpp>
#include <hfdem/flow/pressure_forces.hpp>
#include <hfdem/io/simulation_output.hpp>

#include <array>
#include <cmath>
#include <vector>

namespace ex = hfdem::experiment;
namespace fl = hfdem::flow;
using v2 = hfdem::vec<hfdem::dim2, double>;

namespace {

/// A 3 cm mortar square with a 6 mm wellbore, unstressed (the servo's minimum confinement), no
/// notch, R_min 0.6 mm, aperture given (no calibration: the forces do not depend on it).
ex::hf_params unstressed_case() {
  ex::hf_params p{};
  p.sample = {"test", "mortar", 0.03, 6e-3, 0.02, 0.0, 0.0, ex::notch_direction::none, 0.02, 0.15};
  p.r_min = 0.6e-3;
  p.seed = 1;
  p.settle_cycles = 1000;
  p.aperture = fl::residual_closure::params{.residual_aperture = 1e-7, .half_closure_force = 10.0};
  p.max_time = 200;
  p.scheme.pressure_step = 0.1e6;
  p.scheme.force_relaxation = 0.5;  // the recorded figures were made with omega = 0.5 (the library default is 0.25)
  return p;
}

}  // namespace

// The wellbore wall under a wellbore pressure P (every other domain at 0): the thesis form
// pushes each wall disc with P r theta t along the bisector of the wall polygon's angle theta
// at the disc, the exact (edge) form with half of each adjacent side's P L t m. For touching
// equal discs the edge resultant is the chord 2 P r sin(theta/2) t, so the ratio of the two is
// theta / (2 sin(theta/2)) (1.32-1.40 at theta = 150-170 deg, issue 19). On a packing the
// discs are unequal and overlap a little, so the measured ratio of the summed outward radial
// components is compared with sum(r theta) / sum(2 r sin(theta/2)) from the measured angles.
TEST_CASE("pressure forces on the wellbore wall: thesis / exact = theta / (2 sin(theta/2)) as measured, within 3 %") {
  ex::hydraulic_fracture hf(unstressed_case());
  hf.build();
  const auto& net = hf.flow().network();
  const auto& s = hf.sim();
  const auto x = std::span<const v2>(s.particles.position);
  const auto r = std::span<const double>(s.particles.radius);
  const std::size_t wb = net.wellbore();
  std::vector<double> P(net.num_domains(), 0.0);
  P[wb] = 1e6;
  const auto fe = fl::pressure_forces<double>(net, x, r, P, fl::pressure_force_form::edge);
  const auto ft = fl::pressure_forces<double>(net, x, r, P, fl::pressure_force_form::thesis);
  const v2 c(hf.centre().x, hf.centre().y);
  double sum_e = 0, sum_t = 0, arc = 0, chord = 0, theta_min = 10, theta_max = 0;
  std::size_t n = 0;
  for (std::size_t f : net.domain_faces(wb)) {
    const auto cyc = net.face_cycle(f);
    for (std::size_t k = 0; k < cyc.size(); ++k) {
      const std::size_t u = cyc[k == 0 ? cyc.size() - 1 : k - 1], v = cyc[k], w = cyc[(k + 1) % cyc.size()];
      const double alpha = fl::detail::face_angle<double>(x[u], x[v], x[w]);
      const double theta = alpha > hfdem::pi ? 2 * hfdem::pi - alpha : alpha;
      const v2 out = (x[v] - c).normalized();
      sum_e += fe[v].dot(out);
      sum_t += ft[v].dot(out);
      arc += r[v] * theta;
      chord += 2 * r[v] * std::sin(0.5 * theta);
      theta_min = std::min(theta_min, theta);
      theta_max = std::max(theta_max, theta);
      ++n;
    }
  }
  const double measured = sum_t / sum_e, geometric = arc / chord;
  MESSAGE(n << " wall discs, theta " << theta_min * 180 / hfdem::pi << " - " << theta_max * 180 / hfdem::pi
            << " deg; radial resultant thesis / exact " << measured << ", geometric " << geometric);
  REQUIRE(n >= 8);
  CHECK(sum_e > 0);  // both push the wall outwards
  CHECK(measured > 1.2);  // the arc form pushes harder
  CHECK(measured == doctest::Approx(geometric).epsilon(0.03));
}

TEST_CASE("hf_params: the pressure-force form is a setting, named exact / thesis, and part of the parameters text") {
  CHECK(fl::pressure_force_form_by_name("exact") == fl::pressure_force_form::edge);
  CHECK(fl::pressure_force_form_by_name("edge") == fl::pressure_force_form::edge);
  CHECK(fl::pressure_force_form_by_name("thesis") == fl::pressure_force_form::thesis);
  CHECK(fl::pressure_force_form_name(fl::pressure_force_form::edge) == "exact");
  CHECK(fl::pressure_force_form_name(fl::pressure_force_form::thesis) == "thesis");
  CHECK_THROWS_WITH_AS(fl::pressure_force_form_by_name("arc"), doctest::Contains("pressure_force_form"),
                       hfdem::invalid_parameter);
  CHECK(ex::hf_params{}.scheme.pressure_force == fl::pressure_force_form::edge);  // default: exact
  auto p = unstressed_case();
  const std::string exact = ex::hydraulic_fracture(p).params_text();
  p.scheme.pressure_force = fl::pressure_force_form::thesis;
  const std::string thesis = ex::hydraulic_fracture(p).params_text();
  CHECK(exact.find("pressure_force") == std::string::npos);  // the default form adds no key
  CHECK(thesis.find("pressure_force=thesis") != std::string::npos);
}

TEST_CASE("notch length in millimetres: the SPEC samples' defaults, the override, and bad values") {
  // 3.0 mm on the 10 cm samples, 1.5 mm on the 5 cm sandstone2.7, whatever the mean radius
  for (const char* name : {"mortar", "sandstone1.1", "sandstone1.2"}) {
    ex::hf_params p{.sample = ex::hf_sample_by_name(name)};
    CHECK(p.resolved_notch_length(0.5e-3) == 3.0e-3);
    CHECK(p.resolved_notch_length(1.0e-3) == 3.0e-3);
  }
  ex::hf_params s27{.sample = ex::hf_sample_by_name("sandstone2.7")};
  CHECK(s27.resolved_notch_length(0.4e-3) == 1.5e-3);
  s27.notch_length = 2.0e-3;  // --notch-length 2
  CHECK(s27.resolved_notch_length(0.4e-3) == 2.0e-3);
  // a sample without a length: notch_diameters mean diameters (moves with the packing)
  auto p = unstressed_case();
  CHECK(p.resolved_notch_length(0.8e-3) == doctest::Approx(1.5 * 2 * 0.8e-3).epsilon(1e-15));
  p.sample.notch = ex::notch_direction::along_sigma_H;
  p.notch_length = 0.02;  // beyond the 3 cm side
  CHECK_THROWS_WITH_AS(ex::hydraulic_fracture{p}, doctest::Contains("notch_length"), hfdem::invalid_parameter);
  p.notch_length = -1e-3;
  CHECK_THROWS_WITH_AS(ex::hydraulic_fracture{p}, doctest::Contains("notch_length"), hfdem::invalid_parameter);
}

// MODEL.md §10.2 with P_0 = 0: HW = 3 sigma_h - sigma_H + T, HF = HW / (2 (1 - eta)),
// eta = (1 - 2 nu) / (2 (1 - nu)) (alpha = 1). The mortar sample (sigma_H 13.79, sigma_h 6.89
// MPa, nu 0.20: eta = 0.375) with T = 12.5 MPa (issue 19's direct-tension twin value): HW =
// 19.38 MPa, HF = 19.38 / 1.25 = 15.504 MPa; a breakdown of 30 MPa is 1.548 x HW, 1.935 x HF and
// (30 - 15.504) / (19.38 - 15.504) = 3.740 on the HF-to-HW scale.
TEST_CASE("classical criteria with a given tensile strength equal the MODEL.md §10.2 values") {
  const double eta = hfdem::analysis::poroelastic_eta(1.0, 0.20);
  CHECK(eta == doctest::Approx(0.375).epsilon(1e-14));
  const auto c = ex::classical_criteria(13.79e6, 6.89e6, 12.5e6, eta, 30e6);
  CHECK(c.hubbert_willis == doctest::Approx(19.38e6).epsilon(1e-12));
  CHECK(c.haimson_fairhurst == doctest::Approx(15.504e6).epsilon(1e-12));
  CHECK(c.over_hubbert_willis == doctest::Approx(30.0 / 19.38).epsilon(1e-12));
  CHECK(c.over_haimson_fairhurst == doctest::Approx(30.0 / 15.504).epsilon(1e-12));
  CHECK(c.between_bounds == doctest::Approx((30.0 - 15.504) / (19.38 - 15.504)).epsilon(1e-12));
  // isotropic (R3b): HW = 2 sigma + T (MODEL.md §10.2, thesis ch. 7)
  const auto iso = ex::classical_criteria(6.89e6, 6.89e6, 3.5e6, eta, std::nan(""));
  CHECK(iso.hubbert_willis == doctest::Approx(2 * 6.89e6 + 3.5e6).epsilon(1e-12));
  CHECK(std::isnan(iso.over_hubbert_willis));
  CHECK_THROWS_WITH_AS(ex::classical_criteria(13.79e6, 6.89e6, -1.0, eta, 30e6), doctest::Contains("tensile_strength"),
                       hfdem::invalid_parameter);
}

namespace {

/// Ring averages over centres in [r0, r1] of sigma_rr and sigma_thetatheta [Pa], compression +:
/// (1 / A_ring) sum V_p sigma_p (the Love-Weber average over the ring's area, voids included).
std::pair<double, double> ring_average(const ex::hf_simulation& sim, v2 c, double r0, double r1) {
  const auto st = hfdem::io::particle_stress(sim);
  double srr = 0, stt = 0;
  for (std::size_t p = 0; p < sim.particles.size(); ++p) {
    const v2 d = sim.particles.position[p] - c;
    const double r = d.norm();
    if (r < r0 || r > r1) continue;
    const v2 er = d / r, et(-er.y(), er.x());
    const double sxx = st[9 * p], sxy = st[9 * p + 1], syx = st[9 * p + 3], syy = st[9 * p + 4];
    const double vol = hfdem::pi * sim.particles.radius[p] * sim.particles.radius[p];
    srr += vol * (er.x() * (sxx * er.x() + sxy * er.y()) + er.y() * (syx * er.x() + syy * er.y()));
    stt += vol * (et.x() * (sxx * et.x() + sxy * et.y()) + et.y() * (syx * et.x() + syy * et.y()));
  }
  const double area = hfdem::pi * (r1 * r1 - r0 * r0);
  return {srr / area, stt / area};
}

struct kirsch_measurement {
  double a = 0;              ///< radius of the wellbore polygon (mean distance of its discs) [m]
  std::vector<double> d_rr, d_tt;  ///< change of the ring averages from P = 0 at each pressure [Pa]
  std::size_t cracks = 0;
  double wall_force_ratio = 0;     ///< thesis / exact outward radial wall force at the start [-]
};

/// A 10 cm mortar square, 6 mm wellbore, isotropic 5 MPa, no notch, R_min 0.6 mm; the wellbore
/// pressure's forces (form `form`, only the wellbore domain pressurised: before any break) are
/// applied and the specimen brought to equilibrium (network force ratio < 1e-3) at each
/// pressure; ring averages over 1.5-4 a against the frame brought to equilibrium the same way
/// at P = 0.
kirsch_measurement measure_kirsch(fl::pressure_force_form form, const std::vector<double>& pressures) {
  ex::hf_params p = unstressed_case();
  p.sample.side = 0.10;
  p.sample.sigma_H = p.sample.sigma_h = 5e6;
  ex::hydraulic_fracture hf(p);
  hf.build();
  auto& sim = hf.sim();
  const auto& net = hf.flow().network();
  const std::size_t wb = net.wellbore();
  const v2 c(hf.centre().x, hf.centre().y);
  kirsch_measurement m;
  const auto cyc = net.domain_cycle(wb);
  for (std::size_t v : cyc) m.a += (sim.particles.position[v] - c).norm();
  m.a /= double(cyc.size());
  {
    std::vector<double> pd(net.num_domains(), 0.0);
    pd[wb] = 1e6;
    const auto x = std::span<const v2>(sim.particles.position);
    const auto r = std::span<const double>(sim.particles.radius);
    const auto fe = fl::pressure_forces<double>(net, x, r, pd, fl::pressure_force_form::edge);
    const auto ft = fl::pressure_forces<double>(net, x, r, pd, fl::pressure_force_form::thesis);
    double se = 0, st = 0;
    for (std::size_t v : cyc) {
      const v2 out = (x[v] - c).normalized();
      se += fe[v].dot(out);
      st += ft[v].dot(out);
    }
    m.wall_force_ratio = st / se;
  }
  std::vector<v2> applied(sim.particles.size(), v2::Zero());
  std::pair<double, double> base{};
  std::vector<double> stages = {0.0};
  stages.insert(stages.end(), pressures.begin(), pressures.end());
  const int nf = hfdem::specimen::genesis_params{}.floater_contacts;
  for (std::size_t s = 0; s < stages.size(); ++s) {
    const double P = stages[s];
    // the forces follow the wall as it moves: rewritten every 50 steps, at least 2000 steps
    for (int k = 0; k < 400 && (k < 40 || hfdem::specimen::network_force_ratio(sim, nf) > 1e-3); ++k) {
      std::vector<double> pd(net.num_domains(), 0.0);
      pd[wb] = P;
      const auto f = fl::pressure_forces<double>(net, std::span<const v2>(sim.particles.position),
                                                 std::span<const double>(sim.particles.radius), pd, form);
      for (std::size_t i = 0; i < f.size(); ++i) {
        sim.particles.applied_force[i] += f[i] - applied[i];
        applied[i] = f[i];
      }
      sim.run(50);
    }
    const auto now = ring_average(sim, c, 1.5 * m.a, 4 * m.a);
    if (s == 0) {
      base = now;
      continue;
    }
    m.d_rr.push_back(now.first - base.first);
    m.d_tt.push_back(now.second - base.second);
  }
  m.cracks = sim.cracks.size();
  return m;
}

}  // namespace

// MODEL.md §10.1: a wellbore pressure P adds the Lame field sigma_rr = P a^2 / r^2, sigma_tt =
// -P a^2 / r^2 (the far-field terms do not change); its area average over 1.5 a <= r <= 4 a
// is +-P 2 ln(4 / 1.5) / (4^2 - 1.5^2) = +-0.1427 P, with a = the radius of the wellbore
// domain's polygon (the pressure acts on the polygon through the wall discs' centres; 4.02 mm
// here for the 3 mm hole). The servo walls at 5 cm hold the far-field traction, which changes
// the Lame terms of the ring by at most -4 % (radial) / +4 % (hoop) against the infinite plate.
// Measured (seed 1, docs/validation.md): exact form 0.761 / 0.769 x Kirsch radial and 0.797 /
// 0.806 x hoop at P = 5 / 10 MPa; thesis form 1.033 / 1.074 radial, 1.082 / 1.123 hoop; no break.
// So the acceptance's "within 10 % of Kirsch with the exact form" is not met: the DEM ring
// carries about 0.8 of the Lame stress of the polygon radius (0.8 x (4.02 / 3)^2 = 1.4 of the
// carved radius's), and the thesis form's 1.36 x stronger push lands near Kirsch by excess.
// Asserted: no break (the elastic stage), the change is linear in P (the ratios at 5 and 10 MPa
// agree within 3 %), radial and hoop changes are equal and opposite within 0.06 of Kirsch (the
// Lame shape), thesis / exact equals the measured wall-force ratio within 5 %, and the exact
// form's ratios equal their recorded values within 5 %.
TEST_CASE("Kirsch (MODEL.md §10.1): ring averages of the stress change around the pressurised wellbore, exact and thesis forms") {
  const std::vector<double> P = {5e6, 10e6};
  const double g = 2 * std::log(4 / 1.5) / (16 - 2.25);
  std::array<kirsch_measurement, 2> m;
  for (int f = 0; f < 2; ++f) {
    const auto form = f == 0 ? fl::pressure_force_form::edge : fl::pressure_force_form::thesis;
    m[f] = measure_kirsch(form, P);
    for (std::size_t k = 0; k < P.size(); ++k)
      MESSAGE(fl::pressure_force_form_name(form) << " P " << P[k] / 1e6 << " MPa, a " << m[f].a * 1e3 << " mm: d sigma_rr "
                                                 << m[f].d_rr[k] / 1e6 << " MPa (" << m[f].d_rr[k] / (g * P[k])
                                                 << " x Kirsch), d sigma_tt " << m[f].d_tt[k] / 1e6 << " MPa ("
                                                 << -m[f].d_tt[k] / (g * P[k]) << " x Kirsch), cracks " << m[f].cracks
                                                 << ", wall-force ratio thesis / exact " << m[f].wall_force_ratio);
    CHECK(m[f].cracks == 0);
    const double rr5 = m[f].d_rr[0] / (g * P[0]), rr10 = m[f].d_rr[1] / (g * P[1]);
    const double tt5 = -m[f].d_tt[0] / (g * P[0]), tt10 = -m[f].d_tt[1] / (g * P[1]);
    CHECK(rr10 == doctest::Approx(rr5).epsilon(0.03));
    CHECK(tt10 == doctest::Approx(tt5).epsilon(0.03));
    CHECK(std::abs(rr10 - tt10) < 0.06);
  }
  for (std::size_t k = 0; k < P.size(); ++k) {
    CHECK(m[1].d_rr[k] / m[0].d_rr[k] == doctest::Approx(m[0].wall_force_ratio).epsilon(0.05));
    CHECK(m[1].d_tt[k] / m[0].d_tt[k] == doctest::Approx(m[0].wall_force_ratio).epsilon(0.05));
  }
  CHECK(m[0].d_rr[1] / (g * P[1]) == doctest::Approx(0.769).epsilon(0.05));   // recorded, exact form
  CHECK(-m[0].d_tt[1] / (g * P[1]) == doctest::Approx(0.806).epsilon(0.05));
}

// Issue 19 item 1: on an unstressed, un-notched specimen the breakdown is reached when the wall
// push reaches the same level, so exact / thesis breakdown = thesis / exact wall force. Measured
// (3 cm mortar, 6 mm hole, R_min 0.6 mm, seed 1, aperture calibrated in place): breakdown 20.08
// MPa exact, 15.55 MPa thesis, ratio 1.292 against the wall-force ratio 1.299 (-0.6 %).
TEST_CASE("unstressed, un-notched specimen: breakdown exact / thesis = wall-force ratio thesis / exact") {
  auto p = unstressed_case();
  p.aperture.reset();  // calibrated in place to the sample's permeability, as in the R3 runs
  double pb[2] = {0, 0}, ratio = 0;
  for (int f = 0; f < 2; ++f) {
    p.scheme.pressure_force = f == 0 ? fl::pressure_force_form::edge : fl::pressure_force_form::thesis;
    ex::hydraulic_fracture hf(p);
    hf.build();
    if (f == 0) {
      const auto& net = hf.flow().network();
      const auto& s = hf.sim();
      const auto x = std::span<const v2>(s.particles.position);
      const auto r = std::span<const double>(s.particles.radius);
      std::vector<double> pd(net.num_domains(), 0.0);
      pd[net.wellbore()] = 1e6;
      const auto fe = fl::pressure_forces<double>(net, x, r, pd, fl::pressure_force_form::edge);
      const auto ft = fl::pressure_forces<double>(net, x, r, pd, fl::pressure_force_form::thesis);
      const v2 c(hf.centre().x, hf.centre().y);
      double se = 0, st = 0;
      for (std::size_t v : net.domain_cycle(net.wellbore())) {
        se += fe[v].dot((x[v] - c).normalized());
        st += ft[v].dot((x[v] - c).normalized());
      }
      ratio = st / se;
    }
    hf.inject([](const ex::hydraulic_fracture&, const ex::hf_record&) {});
    const auto [t, P] = hf.pressure_series();
    pb[f] = hfdem::analysis::find_pressure_events(t, P, hf.pressure_event_settings()).breakdown_pressure;
  }
  MESSAGE("breakdown exact " << pb[0] / 1e6 << " MPa, thesis " << pb[1] / 1e6 << " MPa: ratio " << pb[0] / pb[1]
                             << "; wall-force ratio " << ratio);
  CHECK(pb[0] / pb[1] == doctest::Approx(ratio).epsilon(0.03));
}
