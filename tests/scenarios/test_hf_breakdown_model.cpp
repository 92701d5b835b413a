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

#include "support/hf_rigs.hpp"

#include <array>
#include <cmath>
#include <string>
#include <vector>

namespace ex = hfdem::experiment;
namespace fl = hfdem::flow;
using v2 = hfdem::vec<hfdem::dim2, double>;

namespace {

/// A 3 cm mortar square with a 6 mm wellbore, unstressed (the servo's minimum confinement), no
/// notch, R_min 0.6 mm, aperture given (no calibration: the forces do not depend on it).
ex::hf_params unstressed_case() {
  auto p = hfdem::test::small_hf_rig(0.0, 0.0, ex::notch_direction::none);
  p.seed = 1;
  p.settle_cycles = 1000;
  p.aperture = fl::residual_closure::params{.residual_aperture = 1e-7, .half_closure_force = 10.0};
  p.max_time = 200;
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

/// Hoop force across the rays from the centre, per unit thickness, averaged over `rays` rays:
/// the sum of f . e_theta over the contacts whose branch (centre to centre) crosses a ray at a
/// radius in [r0, r1], f the force on the disc on the +theta side (compression +). Equals the
/// integral of sigma_tt dr over [r0, r1] without any averaging volume.
double hoop_force(const ex::hf_simulation& sim, v2 c, double r0, double r1, int rays = 72) {
  double tot = 0;
  for (int q = 0; q < rays; ++q) {
    const double th = 2 * hfdem::pi * q / rays;
    const v2 u(std::cos(th), std::sin(th)), e(-u.y(), u.x());
    for (std::size_t k = 0; k < sim.contacts.size(); ++k) {
      const auto [i, j] = sim.contacts.pair[k];
      const v2 xi = sim.particles.position[i] - c, xj = sim.particles.position[j] - c;
      const double si = xi.dot(e), sj = xj.dot(e);
      if ((si < 0) == (sj < 0)) continue;
      const double rr = (xi + si / (si - sj) * (xj - xi)).dot(u);
      if (rr < r0 || rr > r1) continue;
      tot += (sj < 0 ? -1.0 : 1.0) * v2(sim.contacts.force[k]).dot(e);  // contacts.force acts on j
    }
  }
  return tot / rays / sim.particles.thickness;
}

struct kirsch_measurement {
  double a = 0;                    ///< radius of the wellbore polygon (mean distance of its discs) [m]
  std::vector<double> d_rr, d_tt;  ///< change of the ring averages from P = 0 at each pressure [Pa]
  std::size_t cracks = 0;
  double wall_force_ratio = 0;     ///< thesis / exact outward radial wall force at the start [-]
  std::vector<double> d_layer;     ///< change of the hoop force in the wall layer, rays over 0 .. 1.5 a [N/m]
};

/// Brings `sim` to equilibrium (network force ratio < 1e-3) under the wellbore pressure P's forces
/// of `form` (only the wellbore domain pressurised: before any break); the forces follow the
/// wall as it moves (rewritten every 50 steps, at least 2000 steps). `applied` holds the forces
/// added to applied_force so far.
void settle_under(ex::hydraulic_fracture& hf, fl::pressure_force_form form, double P, std::vector<v2>& applied) {
  auto& sim = hf.sim();
  const auto& net = hf.flow().network();
  const int nf = hfdem::specimen::genesis_params{}.floater_contacts;
  for (int k = 0; k < 400 && (k < 40 || hfdem::specimen::network_force_ratio(sim, nf) > 1e-3); ++k) {
    std::vector<double> pd(net.num_domains(), 0.0);
    pd[net.wellbore()] = P;
    const auto f = fl::pressure_forces<double>(net, std::span<const v2>(sim.particles.position),
                                               std::span<const double>(sim.particles.radius), pd, form);
    for (std::size_t i = 0; i < f.size(); ++i) {
      sim.particles.applied_force[i] += f[i] - applied[i];
      applied[i] = f[i];
    }
    sim.run(50);
  }
}

/// A 10 cm mortar square, 6 mm wellbore, isotropic 5 MPa, no notch, R_min `r_min`, seed 1 (R_min
/// 0.4 mm: about 9 200 discs, 32 on the wellbore wall); built once. For each of the `forms`
/// (1: exact; 2: exact, thesis): from the built state, the frame brought to equilibrium at P =
/// 0, then at each pressure; ring averages over 1.5-4 a and the wall layer's hoop force.
std::array<kirsch_measurement, 2> measure_kirsch(const std::vector<double>& pressures, double r_min, int forms = 2) {
  ex::hf_params p = unstressed_case();
  p.sample.side = 0.10;
  p.sample.sigma_H = p.sample.sigma_h = 5e6;
  p.r_min = r_min;
  ex::hydraulic_fracture hf(p);
  hf.build();
  const ex::hf_simulation built = hf.sim();
  const auto& net = hf.flow().network();
  const std::size_t wb = net.wellbore();
  const v2 c(hf.centre().x, hf.centre().y);
  const auto cyc = net.domain_cycle(wb);
  std::array<kirsch_measurement, 2> out;
  for (int f = 0; f < forms; ++f) {
    const auto form = f == 0 ? fl::pressure_force_form::edge : fl::pressure_force_form::thesis;
    hf.sim() = built;
    auto& sim = hf.sim();
    kirsch_measurement& m = out[f];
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
        const v2 o = (x[v] - c).normalized();
        se += fe[v].dot(o);
        st += ft[v].dot(o);
      }
      m.wall_force_ratio = st / se;
    }
    std::vector<v2> applied(sim.particles.size(), v2::Zero());
    settle_under(hf, form, 0.0, applied);
    const auto base = ring_average(sim, c, 1.5 * m.a, 4 * m.a);
    const double layer0 = hoop_force(sim, c, 0, 1.5 * m.a);
    for (double P : pressures) {
      settle_under(hf, form, P, applied);
      const auto now = ring_average(sim, c, 1.5 * m.a, 4 * m.a);
      m.d_rr.push_back(now.first - base.first);
      m.d_tt.push_back(now.second - base.second);
      m.d_layer.push_back(hoop_force(sim, c, 0, 1.5 * m.a) - layer0);
    }
    m.cracks = sim.cracks.size();
  }
  return out;
}

}  // namespace

// MODEL.md §10.1: a wellbore pressure P adds the Lame field; on a body whose outer boundary at b
// holds its traction (the servo walls) it is sigma_rr = P a^2/(b^2 - a^2) (b^2/r^2 - 1), sigma_tt
// = -P a^2/(b^2 - a^2) (b^2/r^2 + 1) (b -> infinity: +-P a^2/r^2). Its area average over 1.5 a
// <= r <= 4 a with <1/r^2> = 2 ln(4/1.5) / ((16 - 2.25) a^2) is the reference, a = the radius of
// the wellbore domain's polygon (the pressure acts on the polygon through the wall discs'
// centres), b = half the side (the square's inscribed circle; it moves the reference by -4 %
// radial / +4 % hoop against the infinite plate). Why R_min 0.4 mm and not the coarser 0.6 mm
// (docs/validation.md "Kirsch"): with 17 wall discs on a 4 mm polygon (R_min 0.6 mm, seeds 1
// and 2) the first disc layer carries 1.3 x the Lame hoop force between a and 1.5 a, so only
// 0.73-0.78 (radial) / 0.80-0.82 (hoop) of the Lame field reaches the ring; with 32 wall discs
// (R_min 0.4 mm) the layer carries 0.95 x and the ring follows the finite-body solution.
// Measured (seed 1): exact form 0.98 / 0.97 x the reference (radial / hoop), thesis form 1.3 x
// (its push on the wall is 1.35 x the exact resultant). Asserted: no break (the elastic stage),
// exact form within 10 % of the reference at both pressures (the acceptance), linear in P (the
// ratios at 5 and 10 MPa agree within 3 %), thesis / exact = the measured wall-force ratio
// within 5 %, and the thesis form more than 20 % above the reference (how far it departs).
TEST_CASE("Kirsch (MODEL.md §10.1): ring averages around the pressurised wellbore within 10 % with the exact form, and the thesis form's departure") {
  const std::vector<double> P = {5e6, 10e6};
  const auto m = measure_kirsch(P, 0.4e-3);
  const double b = 0.05, g = 2 * std::log(4 / 1.5) / (16 - 2.25);
  double ratio[2][2][2];  // [form][pressure][rr, tt] measured / reference
  for (int f = 0; f < 2; ++f) {
    const double a = m[f].a, k = a * a / (b * b - a * a), inv = g / (a * a);
    const double ref_rr = k * (b * b * inv - 1), ref_tt = k * (b * b * inv + 1);  // per unit P
    for (std::size_t q = 0; q < P.size(); ++q) {
      ratio[f][q][0] = m[f].d_rr[q] / (ref_rr * P[q]);
      ratio[f][q][1] = -m[f].d_tt[q] / (ref_tt * P[q]);
      MESSAGE(std::string(f == 0 ? "exact" : "thesis") << " P " << P[q] / 1e6 << " MPa, a " << a * 1e3 << " mm: d sigma_rr "
                                            << m[f].d_rr[q] / 1e6 << " MPa (" << ratio[f][q][0]
                                            << " x finite Lame), d sigma_tt " << m[f].d_tt[q] / 1e6 << " MPa ("
                                            << ratio[f][q][1] << " x), infinite-plate Kirsch "
                                            << m[f].d_rr[q] / (g * P[q]) << " / " << -m[f].d_tt[q] / (g * P[q])
                                            << ", wall layer's hoop force " << -m[f].d_layer[q] / (P[q] * a / 3)
                                            << " x Lame, cracks " << m[f].cracks << ", wall-force ratio "
                                            << m[f].wall_force_ratio);
    }
    CHECK(m[f].cracks == 0);
    CHECK(ratio[f][1][0] == doctest::Approx(ratio[f][0][0]).epsilon(0.03));
    CHECK(ratio[f][1][1] == doctest::Approx(ratio[f][0][1]).epsilon(0.03));
  }
  for (std::size_t q = 0; q < P.size(); ++q) {
    CHECK(std::abs(ratio[0][q][0] - 1) < 0.10);  // the acceptance: exact form within 10 %
    CHECK(std::abs(ratio[0][q][1] - 1) < 0.10);
    CHECK(ratio[1][q][0] > 1.2);  // the thesis form departs by its excess push
    CHECK(ratio[1][q][1] > 1.2);
    CHECK(m[1].d_rr[q] / m[0].d_rr[q] == doctest::Approx(m[0].wall_force_ratio).epsilon(0.05));
    CHECK(m[1].d_tt[q] / m[0].d_tt[q] == doctest::Approx(m[0].wall_force_ratio).epsilon(0.05));
  }
}

// Why the coarser packing misses Kirsch (docs/validation.md "Kirsch"): at R_min 0.6 mm the
// 4 mm wellbore polygon has 17 wall discs, and the disc layer between the pressure line (the
// polygon through the wall discs' centres, r = a) and 1.5 a carries 1.3 x the Lame hoop force
// P a (1 - 1/1.5) (measured along 72 rays from the contact forces themselves), so less radial
// stress reaches the ring: 0.77 / 0.80 x Kirsch (radial / hoop) at seed 1. Radial equilibrium of
// the layer, d(r sigma_rr)/dr = sigma_tt, closes the budget: r sigma_rr at 1.5 a (from the ring's
// Lame shape) = the wall push per radian + the layer's hoop force, so the deficit is carried by
// the wall layer, not lost by the averaging. Asserted (a recorded regression, P = 10 MPa): the
// layer carries more than 1.2 x the Lame hoop force, the ring 0.70-0.85 x Kirsch.
TEST_CASE("Kirsch at R_min 0.6 mm: the wall disc layer carries the missing hoop force") {
  const std::vector<double> P = {10e6};
  const auto m = measure_kirsch(P, 0.6e-3, 1);
  const double a = m[0].a, g = 2 * std::log(4 / 1.5) / (16 - 2.25);
  const double layer = -m[0].d_layer[0] / (P[0] * a / 3), rr = m[0].d_rr[0] / (g * P[0]), tt = -m[0].d_tt[0] / (g * P[0]);
  MESSAGE("R_min 0.6 mm, a " << a * 1e3 << " mm: ring " << rr << " / " << tt << " x Kirsch (radial / hoop), wall layer "
                             << layer << " x the Lame hoop force");
  CHECK(m[0].cracks == 0);
  CHECK(layer > 1.2);
  CHECK(rr > 0.70);
  CHECK(rr < 0.85);
  CHECK(tt > 0.70);
  CHECK(tt < 0.85);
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
