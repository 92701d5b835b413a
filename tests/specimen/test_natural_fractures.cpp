// SPDX-License-Identifier: MIT
// Natural fractures (SPEC §5-6, MODEL.md §4.3; docs/natural_fractures.md): clipping to the
// specimen with analytic ends, set spacing and counts, seeded length distributions, joints on
// exactly the pairs whose centre line crosses a trace (against a brute-force check over all
// pairs), pairs that come together across the plane later, the checkpoint, and named errors.
#include <doctest/doctest.h>
#include "support/invalid_input.hpp"
#include "support/mech_rigs.hpp"

#include <hfdem/io/checkpoint.hpp>
#include <hfdem/specimen/natural_fractures.hpp>

#include <cmath>
#include <filesystem>
#include <set>
#include <string>
#include <utility>
#include <vector>

using namespace hfdem;
using namespace hfdem::specimen;
using test::throws_named;
using test::mech::vec2;

namespace {

struct nf_model : default_policies<dim2, double> {
  using damping = integrate::no_damping;
  using timestep = integrate::fixed_timestep;
};
using nf_sim = simulation<nf_model>;

constexpr double tol = 1e-12;

bool near(const vec2& a, const vec2& b, double t = 1e-12) { return (a - b).norm() <= t; }

contact::smooth_joint<dim2, double>::params filling(bool bonded = true) {
  return {.sj_kn = 5e11, .sj_ks = 2.5e11, .sj_ten = 1e6, .sj_coh = 1e6, .sj_fric = 0.698, .sj_bonded = bonded};
}

/// Perpendicular coordinate of a trace's line along the normal of direction `angle_deg`.
double line_coordinate(const fracture_trace& t, double angle_deg) {
  const double a = angle_deg * pi / 180;
  return t.a.dot(vec2(-std::sin(a), std::cos(a)));
}

}  // namespace

TEST_CASE("natural fractures: lines and segments clipped to the specimen have the analytic ends") {
  const auto box = rectangle_outline(0, 0, 0.1, 0.1, vec2(0.05, 0.05), 3.5e-3);
  const std::vector<natural_fracture> f = {
      {.x = 0.075, .y = 0.03, .angle = 90, .through = true},             // vertical line x = 0.075
      {.x = 0.075, .y = 0.05, .angle = 30, .through = true},             // y = 0.05 + tan30 (x - 0.075)
      {.x = 0.09, .y = 0.02, .angle = 0, .length = 0.04},                // sticks out of the right side
      {.x = 0.02, .y = 0.08, .angle = 45, .length = 0.02},               // inside
      {.x = 0.09, .y = 0.09, .angle = -45, .through = true},             // x + y = 0.18, a corner cut
  };
  const auto t = fracture_traces(box, f);
  REQUIRE(t.size() == 5);
  CHECK(near(t[0].a, vec2(0.075, 0)));
  CHECK(near(t[0].b, vec2(0.075, 0.1)));
  CHECK(!t[0].a_is_tip);
  CHECK(!t[0].b_is_tip);
  const double k = std::tan(pi / 6);
  CHECK(near(t[1].a, vec2(0, 0.05 - 0.075 * k)));
  CHECK(near(t[1].b, vec2(0.1, 0.05 + 0.025 * k)));
  CHECK(near(t[2].a, vec2(0.07, 0.02)));
  CHECK(near(t[2].b, vec2(0.1, 0.02)));
  CHECK(t[2].a_is_tip);
  CHECK(!t[2].b_is_tip);
  const vec2 d45(std::sqrt(0.5), std::sqrt(0.5));
  CHECK(near(t[3].a, vec2(0.02, 0.08) - 0.01 * d45));
  CHECK(near(t[3].b, vec2(0.02, 0.08) + 0.01 * d45));
  CHECK((t[3].a_is_tip && t[3].b_is_tip));
  CHECK(t[3].length() == doctest::Approx(0.02).epsilon(tol));
  CHECK(near(t[4].a, vec2(0.08, 0.1)));
  CHECK(near(t[4].b, vec2(0.1, 0.08)));
  for (std::size_t i = 0; i < t.size(); ++i) {
    CHECK(t[i].source == i);
    CHECK(t[i].set == -1);
  }
  // The normal is the direction turned +90 degrees (joints.hpp segment_normal).
  CHECK(near(t[0].normal(), vec2(-1, 0)));

  // A non-convex outline (an L) cuts the line x + y = 0.13 into two traces of one fracture.
  specimen_outline ell{{vec2(0, 0), vec2(0.1, 0), vec2(0.1, 0.05), vec2(0.05, 0.05), vec2(0.05, 0.1), vec2(0, 0.1)}};
  const std::vector<natural_fracture> g = {{.x = 0.065, .y = 0.065, .angle = 135, .through = true}};
  const auto u = fracture_traces(ell, g);
  REQUIRE(u.size() == 2);
  CHECK(u[0].source == 0);
  CHECK(u[1].source == 0);
  std::vector<std::pair<vec2, vec2>> expect = {{vec2(0.1, 0.03), vec2(0.08, 0.05)}, {vec2(0.05, 0.08), vec2(0.03, 0.1)}};
  for (const auto& tr : u) {
    bool found = false;
    for (const auto& [a, b] : expect) found = found || (near(tr.a, a) && near(tr.b, b));
    CHECK(found);
  }
}

TEST_CASE("fracture sets: spacing and count give the expected members and perpendicular spacing") {
  const double side = 0.15;
  const auto box = rectangle_outline(0, 0, side, side);
  // Extent of the square along the normal (-sin 30, cos 30): side (sin 30 + cos 30).
  const double s30 = 0.5, c30 = std::sqrt(3.0) / 2, extent = side * (s30 + c30);
  const double p_min = -side * s30, p_mid = p_min + 0.5 * extent;

  SUBCASE("spacing only: every line inside, one through the middle") {
    const fracture_set s{.angle = 30, .spacing = 0.02, .through = true};
    const auto t = fracture_traces(box, {}, std::span(&s, 1));
    const int expected = 2 * int(std::floor(0.5 * extent / 0.02)) + 1;
    REQUIRE(int(t.size()) == expected);
    for (std::size_t k = 0; k < t.size(); ++k) {
      CHECK(t[k].set == 0);
      CHECK(line_coordinate(t[k], 30) == doctest::Approx(p_mid + (double(k) - (expected - 1) / 2) * 0.02).epsilon(1e-9));
      const vec2 d = (t[k].b - t[k].a).normalized();
      CHECK(std::abs(d.x() - c30) < 1e-12);
      CHECK(std::abs(d.y() - s30) < 1e-12);
      CHECK((!t[k].a_is_tip && !t[k].b_is_tip));
    }
    for (std::size_t k = 1; k < t.size(); ++k)
      CHECK(line_coordinate(t[k], 30) - line_coordinate(t[k - 1], 30) == doctest::Approx(0.02).epsilon(1e-9));
  }
  SUBCASE("count only: members at the centres of equal strips") {
    const fracture_set s{.angle = 30, .count = 5, .through = true};
    const auto t = fracture_traces(box, {}, std::span(&s, 1));
    REQUIRE(t.size() == 5);
    for (std::size_t k = 0; k < 5; ++k)
      CHECK(line_coordinate(t[k], 30) == doctest::Approx(p_min + (k + 0.5) * extent / 5).epsilon(1e-9));
  }
  SUBCASE("count and spacing: centred on the middle, shifted by the offset") {
    const fracture_set s{.angle = 30, .spacing = 0.01, .count = 4, .offset = 0.003, .length = 0.05};
    const auto t = fracture_traces(box, {}, std::span(&s, 1));
    REQUIRE(t.size() == 4);
    for (std::size_t k = 0; k < 4; ++k) {
      CHECK(line_coordinate(t[k], 30) == doctest::Approx(p_mid + 0.003 + (k - 1.5) * 0.01).epsilon(1e-9));
      CHECK(t[k].length() == doctest::Approx(0.05).epsilon(1e-12));  // chords are longer than 5 cm
      CHECK((t[k].a_is_tip && t[k].b_is_tip));
    }
  }
  SUBCASE("two sets and single fractures: order and set index") {
    const std::vector<fracture_set> s = {{.angle = 30, .count = 2, .through = true}, {.angle = -50, .count = 3, .through = true}};
    const std::vector<natural_fracture> f = {{.x = 0.02, .y = 0.02, .angle = 10, .length = 0.01}};
    const auto t = fracture_traces(box, f, s);  // the two sets cross: allowed
    REQUIRE(t.size() == 6);
    CHECK(t[0].set == -1);
    for (std::size_t k = 1; k < 3; ++k) CHECK(t[k].set == 0);
    for (std::size_t k = 3; k < 6; ++k) CHECK(t[k].set == 1);
    for (std::size_t k = 0; k < 6; ++k) CHECK(t[k].source == k);
  }
}

TEST_CASE("fracture sets: distributed lengths follow their law and are reproducible by seed") {
  // A 10 m x 1 m strip with a set along it: no member is clipped.
  const auto strip = rectangle_outline(0, 0, 10, 1);
  const int n = 2000;
  for (auto law : {length_law::uniform, length_law::normal, length_law::lognormal}) {
    CAPTURE(int(law));
    fracture_set s{.angle = 0, .count = n, .length = 0.5, .law = law, .length_sd = 0.15, .seed = 42};
    const auto t1 = fracture_traces(strip, {}, std::span(&s, 1));
    const auto t2 = fracture_traces(strip, {}, std::span(&s, 1));
    REQUIRE(t1.size() == std::size_t(n));
    double sum = 0, sum2 = 0, lo = 1e9, hi = 0;
    bool same = true;
    for (std::size_t k = 0; k < t1.size(); ++k) {
      same = same && t1[k].a == t2[k].a && t1[k].b == t2[k].b;
      const double l = t1[k].length();
      sum += l;
      sum2 += l * l;
      lo = std::min(lo, l);
      hi = std::max(hi, l);
    }
    CHECK(same);
    const double mean = sum / n, sd = std::sqrt(sum2 / n - mean * mean);
    CHECK(std::abs(mean - 0.5) < 4 * 0.15 / std::sqrt(double(n)));  // 4 standard errors
    CHECK(std::abs(sd - 0.15) < 0.1 * 0.15);
    CHECK(lo > 0);
    if (law == length_law::uniform) {
      CHECK(lo >= 0.5 - std::sqrt(3.0) * 0.15);
      CHECK(hi <= 0.5 + std::sqrt(3.0) * 0.15);
    }
    s.seed = 43;
    const auto t3 = fracture_traces(strip, {}, std::span(&s, 1));
    std::size_t differ = 0;
    for (std::size_t k = 0; k < t1.size(); ++k) differ += t1[k].length() != t3[k].length();
    CHECK(differ > std::size_t(n) * 9 / 10);
  }
  // Random centres lie along the chord, the same for the same seed.
  fracture_set s{.angle = 0, .count = 50, .length = 0.2, .random_centre = true, .seed = 5};
  const auto t = fracture_traces(strip, {}, std::span(&s, 1));
  const auto t_again = fracture_traces(strip, {}, std::span(&s, 1));
  double xmin = 10, xmax = 0;
  for (std::size_t k = 0; k < t.size(); ++k) {
    const auto& tr = t[k];
    CHECK((tr.a == t_again[k].a && tr.b == t_again[k].b));
    const double xc = 0.5 * (tr.a.x() + tr.b.x());
    xmin = std::min(xmin, xc);
    xmax = std::max(xmax, xc);
    if (tr.a_is_tip && tr.b_is_tip) {
      CHECK(tr.length() == doctest::Approx(0.2).epsilon(1e-12));  // fixed law
    } else {  // a member centred near an end of the strip is clipped there
      CHECK(tr.length() < 0.2);
      CHECK((std::abs(tr.a.x()) < 1e-12 || std::abs(tr.b.x() - 10) < 1e-12));
    }
  }
  CHECK(xmax - xmin > 5);  // spread over the 10 m chord
}

TEST_CASE("natural fractures: a joint on exactly the pairs whose centre line crosses a trace, bonded where they touch") {
  // A jittered hexagonal block: touching, slightly overlapping and slightly separated pairs,
  // and second neighbours within the contact margin.
  nf_sim sim;
  const double R = 0.5e-3;
  sim.settings.contact.contact = {.emod = 1e9, .kratio = 1.0, .fric = 0.5};
  sim.settings.contact.bond = {.pb_emod = 1e9, .pb_ten = 1e7, .pb_coh = 1e7, .pb_fa = 30};
  sim.settings.timestep.dt = 1e-8;
  sim.settings.search.skin = 0.2 * R;
  sim.settings.contact_margin = 1.5 * R;
  test::mech::hex_block(sim, 24, 20, R);
  rng g(9);
  for (auto& x : sim.particles.position) x += vec2(uniform(g, -0.04, 0.04) * R, uniform(g, -0.04, 0.04) * R);
  const double gap_tol = 0.02 * R;
  const std::size_t bonds = sim.install_bonds(g, gap_tol);
  REQUIRE(bonds > 500);

  const double w = 48 * R, h = 20 * std::sqrt(3.0) * R;
  const auto box = rectangle_outline(-R, -R, w - R, h - R);
  const std::vector<natural_fracture> f = {{.x = 0.3 * w, .y = 0.4 * h, .angle = 70, .through = true},
                                           {.x = 0.7 * w, .y = 0.5 * h, .angle = -20, .length = 0.4 * h}};
  const auto traces = fracture_traces(box, f);
  REQUIRE(traces.size() == 2);
  const auto rep = install_natural_fractures(sim, traces, filling(true), gap_tol);
  REQUIRE(rep.size() == 2);

  // Brute force over all pairs: surface gap <= margin + skin (the contact list; the search
  // takes the settings' skin at the first step, skin 0 before) and a centre segment that
  // crosses a trace.
  const auto& x = sim.particles.position;
  const double cut = sim.settings.contact_margin + sim.search().skin();
  std::set<std::pair<std::uint32_t, std::uint32_t>> touching[2], reach[2];
  for (std::uint32_t i = 0; i < x.size(); ++i)
    for (std::uint32_t j = i + 1; j < x.size(); ++j) {
      const double gap = (x[i] - x[j]).norm() - sim.particles.radius[i] - sim.particles.radius[j];
      if (gap > cut) continue;
      for (int q = 0; q < 2; ++q)
        if (test::mech::segments_cross(x[i], x[j], traces[q].a, traces[q].b)) {
          (gap <= gap_tol ? touching[q] : reach[q]).insert({i, j});
          break;
        }
    }
  std::set<std::pair<std::uint32_t, std::uint32_t>> joined[2], bonded[2], dormant[2];
  for (std::size_t c = 0; c < sim.joints.size(); ++c) {
    const auto [i, j] = sim.joints.pair[c];
    const auto set = sim.joint_set_of[c];
    const int q = set == rep[0].set ? 0 : set == rep[1].set ? 1 : -1;
    REQUIRE(q >= 0);
    joined[q].insert({i, j});
    if (sim.joints.state[c].bonded) bonded[q].insert({i, j});
    if (contact::smooth_joint<dim2, double>::dormant(sim.joints.state[c])) {
      dormant[q].insert({i, j});
      CHECK(sim.joints.flags[c] == contact_formed);
    }
  }
  for (int q = 0; q < 2; ++q) {
    CAPTURE(q);
    CHECK(touching[q].size() > 10);
    CHECK(reach[q].size() > 10);
    CHECK(bonded[q] == touching[q]);    // the filling's bond where the discs touch
    CHECK(dormant[q] == reach[q]);      // dormant joints on the other pairs in reach
    CHECK(joined[q].size() == touching[q].size() + reach[q].size());
    CHECK(rep[q].contacts == touching[q].size());
    CHECK(rep[q].formed == reach[q].size());
    CHECK(sim.joint_sets[rep[q].set].joint_normal.dot(traces[q].normal()) == doctest::Approx(1.0));
  }
  std::size_t replaced = 0;
  for (std::size_t c = 0; c < sim.contacts.size(); ++c) replaced += (sim.contacts.flags[c] & contact_replaced) != 0;
  CHECK(replaced == sim.joints.size());
  CHECK(sim.joint_segments.size() == 2);
  // The bonds the fractures cut are gone; the rest stay.
  CHECK(sim.bond_count() == bonds - touching[0].size() - touching[1].size());

  // At the first step the search takes the 0.2 R skin: the pairs that enter the list then
  // across a trace become dormant joints of it at that rebuild.
  sim.run(3);
  REQUIRE(sim.search().skin() == doctest::Approx(0.2 * R));
  std::size_t entered = 0;
  for (std::uint32_t i = 0; i < x.size(); ++i)
    for (std::uint32_t j = i + 1; j < x.size(); ++j) {
      if ((x[i] - x[j]).norm() - sim.particles.radius[i] - sim.particles.radius[j] > 1.7 * R) continue;
      for (int q = 0; q < 2; ++q)
        if (test::mech::segments_cross(x[i], x[j], traces[q].a, traces[q].b)) {
          const std::size_t c = sim.joints.find({i, j});
          REQUIRE(c < sim.joints.size());
          CHECK(sim.joint_set_of[c] == rep[q].set);
          entered += !joined[q].count({i, j});
          break;
        }
    }
  CHECK(entered > 0);
  // Dormant joints carry nothing while their discs are apart.
  for (std::size_t c = 0; c < sim.joints.size(); ++c) {
    const auto [i, j] = sim.joints.pair[c];
    if ((x[i] - x[j]).norm() > sim.particles.radius[i] + sim.particles.radius[j] + 1e-3 * R &&
        contact::smooth_joint<dim2, double>::dormant(sim.joints.state[c]))
      CHECK(sim.joints.force[c].norm() == 0);
  }

  // The checkpoint carries the registered segments.
  const auto path = (std::filesystem::temp_directory_path() / "hfdem_nf_checkpoint.hfdem").string();
  io::save_checkpoint(path, sim);
  nf_sim back;
  io::load_checkpoint(path, back);
  REQUIRE(back.joint_segments.size() == 2);
  for (int q = 0; q < 2; ++q) {
    CHECK(back.joint_segments[q].a == sim.joint_segments[q].a);
    CHECK(back.joint_segments[q].b == sim.joint_segments[q].b);
    CHECK(back.joint_segments[q].set == sim.joint_segments[q].set);
  }
  std::filesystem::remove(path);
  std::filesystem::remove(path + ".prev");
}

TEST_CASE("natural fractures: two discs pushed together across the plane after installation meet on a joint") {
  const double R = 1e-3, skn = 5e11, v = 0.5, A = 2 * R;  // joint area 2 R t (sj_rmul 1, t = 1 m)
  const auto box = rectangle_outline(-10 * R, -10 * R, 10 * R, 10 * R);
  const std::vector<natural_fracture> f = {{.x = 0, .y = 0, .angle = 90, .through = true}};  // the plane x = 0
  for (double incline : {0.0, 20.0}) {
    CAPTURE(incline);
    nf_sim sim;
    sim.settings.contact.contact = {.emod = 1e9, .kratio = 1.0, .fric = 0.5};
    sim.settings.timestep.dt = 1e-7;
    sim.settings.search.skin = 0.2 * R;
    // Discs 0 and 1 on either side, centres 4 R apart on a line inclined `incline` to the
    // joint normal (-+x); disc 2 beside disc 1 on the same side, 0.1 R from it.
    const double t = incline * pi / 180, dy = 4 * R * std::sin(t);
    sim.particles.add(vec2(-2 * R * std::cos(t), -0.5 * dy), R, 2650);
    sim.particles.add(vec2(2 * R * std::cos(t), 0.5 * dy), R, 2650);
    sim.particles.add(vec2(2 * R * std::cos(t) + 2.1 * R, 0.5 * dy), R, 2650);
    const auto traces = fracture_traces(box, f);
    const auto rep = install_natural_fractures(sim, traces, filling(false));
    CHECK(rep[0].contacts == 0);
    CHECK(rep[0].formed == 0);  // 2 R apart: not in the contact list yet
    CHECK(sim.joints.size() == 0);
    // Disc 0 moves towards +x, discs 1 and 2 towards -x; the x-separation of 0-1 falls by 2 v dt per step.
    test::mech::prescribe(sim, 0, vec2(v, 0));
    test::mech::prescribe(sim, 1, vec2(-v, 0));
    test::mech::prescribe(sim, 2, vec2(-v, 0));
    bool apart_free = true, opening_ok = true;
    int dormant_steps = 0;
    for (std::size_t steps = 0; steps < 100000; ++steps) {
      sim.step();
      const double dist = (sim.particles.position[1] - sim.particles.position[0]).norm();
      if (dist < 2 * R - 0.02 * R) break;
      // The last forces saw the positions before the step's move; those were apart as well.
      if (dist > 2 * R)
        for (std::size_t c = 0; c < sim.joints.size(); ++c) {
          apart_free = apart_free && sim.joints.force[c].norm() == 0;
          // Dormant: the opening u_n - u_d is the gap along n_j of the positions the step saw.
          const vec2 dpre = sim.particles.position[1] - sim.particles.position[0] + vec2(2 * v * sim.settings.timestep.dt, 0);
          const double gap_nj = (dpre.norm() - 2 * R) / std::abs(dpre.normalized().x());
          const auto& st = sim.joints.state[c];
          opening_ok = opening_ok && std::abs((st.un - st.ud) - gap_nj) <= 1e-9 * R;
          ++dormant_steps;
        }
    }
    CHECK(apart_free);
    CHECK(opening_ok);
    CHECK(dormant_steps > 100);
    REQUIRE(sim.joints.size() == 1);  // formed at a rebuild when the pair came within the skin
    CHECK(sim.joints.pair[0].i == 0);
    CHECK(sim.joints.pair[0].j == 1);
    CHECK(sim.joint_set_of[0] == rep[0].set);
    CHECK(sim.joints.flags[0] == contact_formed);
    CHECK(!sim.joints.state[0].bonded);
    const std::size_t c12 = sim.contacts.find({1, 2});  // same side: an ordinary contact
    REQUIRE(c12 < sim.contacts.size());
    CHECK((sim.contacts.flags[c12] & contact_replaced) == 0);
    // The discs touch when their x-separation is sqrt((2R)^2 - dy^2); from there the joint
    // closes along n_j = -x by the x-motion, F_n = sj_kn A (dx_touch - dx) (MODEL.md §4.2
    // step 1, activated stress-free at first touch). The stored force saw the positions
    // before the last move: dx = dx_now + 2 v dt.
    const double dx_touch = std::sqrt(4 * R * R - dy * dy);
    const double dx = sim.particles.position[1].x() - sim.particles.position[0].x() + 2 * v * sim.settings.timestep.dt;
    const double expected = skn * A * (dx_touch - dx);
    const vec2 fb = sim.joints.force[0];
    CHECK(expected > 0);
    CHECK(std::abs(fb.y()) <= 1e-12 * fb.norm());  // along n_j only, whatever the centre line
    CHECK(fb.x() == doctest::Approx(expected).epsilon(1e-4));  // pushes disc 1 back towards +x
  }
}

TEST_CASE("natural fractures: bad input is a named error and installs nothing") {
  const auto box = rectangle_outline(0, 0, 0.1, 0.1, vec2(0.05, 0.05), 3.5e-3);
  auto traces_of = [&](std::vector<natural_fracture> f, std::vector<fracture_set> s = {}, fracture_options o = {}) {
    return [=] { (void)fracture_traces(box, f, s, o); };
  };
  throws_named(traces_of({{.x = 0.5, .y = 0.5, .angle = 0, .length = 0.01}}), "fractures[0] (length inside the specimen)", "0");
  throws_named(traces_of({{.x = 0.02, .y = 0.02, .angle = 0, .length = 0}}), "fractures[0].length", "0");
  throws_named(traces_of({{.x = 0.02, .y = 0.02, .angle = std::nan(""), .length = 0.01}}), "fractures[0].angle", "nan");
  // The wellbore (binary-exact numbers: a 1 m square, R_w = 0.25 m at its centre).
  const auto big = rectangle_outline(0, 0, 1, 1, vec2(0.5, 0.5), 0.25);
  auto big_traces = [&](std::vector<natural_fracture> f, fracture_options o = {}) {
    return [=] { (void)fracture_traces(big, f, {}, o); };
  };
  CHECK(fracture_traces(big, std::vector<natural_fracture>{{.x = 0.5, .y = 0.875, .angle = 0, .through = true}}).size() == 1);
  throws_named(big_traces({{.x = 0.5, .y = 0.625, .angle = 0, .through = true}}),
               "fractures[0] (distance to the wellbore centre)", "0.125");
  throws_named(big_traces({{.x = 0.25, .y = 0.875, .angle = 0, .length = 0.25}, {.x = 0.625, .y = 0.5, .angle = 90, .length = 0.25}}),
               "fractures[1] (distance to the wellbore centre)", "0.125");
  // A clearance widens the forbidden ring.
  throws_named(big_traces({{.x = 0.5, .y = 0.875, .angle = 0, .through = true}}, {.wellbore_clearance = 0.25}),
               "fractures[0] (distance to the wellbore centre)", "0.375");
  // Overlap: collinear segments sharing a part; parallel within min_separation.
  throws_named(traces_of({{.x = 0.02, .y = 0.02, .angle = 0, .length = 0.02}, {.x = 0.025, .y = 0.02, .angle = 0, .length = 0.02}}),
               "fractures[1] (distance to the parallel fractures[0])", "0");
  throws_named(traces_of({{.x = 0.02, .y = 0.02, .angle = 0, .length = 0.02}, {.x = 0.025, .y = 0.021, .angle = 180, .length = 0.02}},
                         {}, {.min_separation = 0.002}),
               "fractures[1] (distance to the parallel fractures[0])", "0.001");
  // Not errors: parallel apart, crossing at an angle.
  CHECK(fracture_traces(box, std::vector<natural_fracture>{{.x = 0.02, .y = 0.02, .angle = 0, .length = 0.02},
                                                           {.x = 0.025, .y = 0.021, .angle = 0, .length = 0.02}})
            .size() == 2);
  CHECK(fracture_traces(box, std::vector<natural_fracture>{{.x = 0.02, .y = 0.02, .angle = 0, .length = 0.02},
                                                           {.x = 0.02, .y = 0.02, .angle = 60, .length = 0.02}})
            .size() == 2);
  // Bad set parameters.
  throws_named(traces_of({}, {{.angle = 30, .through = true}}), "spacing", "0");
  throws_named(traces_of({}, {{.angle = 30, .count = -2, .through = true}}), "count", "-2");
  throws_named(traces_of({}, {{.angle = 30, .count = 2}}), "length", "0");
  throws_named(traces_of({}, {{.angle = 30, .count = 2, .length = 0.01, .law = length_law::uniform, .length_sd = 0.006}}),
               "length_sd", "0.006");
  throws_named(traces_of({}, {{.angle = 0, .spacing = 0.3, .count = 0, .offset = 0.2, .through = true}}), "sets[0].offset", "0.2");
  throws_named(traces_of({}, {{.angle = 0, .spacing = 0.2, .count = 3, .offset = 0.03, .through = true}}),
               "sets[0][0] (length inside the specimen)", "0");
  throws_named(traces_of({}, {{.angle = 0, .spacing = 1e-9, .through = true}}), "sets[0].spacing", "1e-09");
  // Options and outline.
  throws_named(traces_of({}, {}, {.min_separation = -1}), "min_separation", "-1");
  throws_named([] { (void)fracture_traces(specimen_outline{{vec2(0, 0), vec2(1, 0)}}, {}); }, "outline corners", "2");

  // A bad filling installs nothing.
  nf_sim sim;
  sim.particles.add(vec2(0.049, 0.07), 1e-3, 2650);
  sim.particles.add(vec2(0.051, 0.07), 1e-3, 2650);
  const auto t = fracture_traces(box, std::vector<natural_fracture>{{.x = 0.05, .y = 0.07, .angle = 90, .length = 0.01}});
  auto jp = filling();
  jp.sj_kn = 0;
  throws_named([&] { (void)install_natural_fractures(sim, t, jp); }, "sj_kn", "0");
  CHECK(sim.joint_sets.empty());
  CHECK(sim.joint_segments.empty());
  throws_named([&] { (void)install_natural_fractures(sim, t, filling(), -1.0); }, "gap_tol", "-1");
  CHECK(sim.joints.size() == 0);
}

TEST_CASE("natural fractures: a run restarted from a checkpoint matches the uninterrupted one bit for bit") {
  // Discs 0 and 1 meet across a registered plane (disc 1 free, so the joint force moves it);
  // a restart rebuilds the pair list at once and may form the joint earlier than the
  // uninterrupted run's next rebuild: the dormant joint must not change anything.
  const double R = 1e-3, v = 0.5, t = 20 * pi / 180;
  const auto box = rectangle_outline(-10 * R, -10 * R, 10 * R, 10 * R);
  const std::vector<natural_fracture> f = {{.x = 0, .y = 0, .angle = 90, .through = true}};
  auto make = [&](nf_sim& sim) {
    sim.settings.contact.contact = {.emod = 1e9, .kratio = 1.0, .fric = 0.5};
    sim.settings.timestep.dt = 1e-7;
    sim.settings.search.skin = 0.2 * R;
    sim.particles.add(vec2(-2 * R * std::cos(t), -2 * R * std::sin(t)), R, 2650);
    sim.particles.add(vec2(2 * R * std::cos(t), 2 * R * std::sin(t)), R, 2650);
    sim.particles.add(vec2(2 * R * std::cos(t) + 2.1 * R, 2 * R * std::sin(t)), R, 2650);
    (void)install_natural_fractures(sim, fracture_traces(box, f), filling(false));
    test::mech::prescribe(sim, 0, vec2(v, 0));
    sim.particles.velocity[1] = vec2(-v, 0);
    test::mech::prescribe(sim, 2, vec2(-v, 0));
  };
  const std::uint64_t total = 25000;
  nf_sim ref;
  make(ref);
  ref.run(total);
  REQUIRE(ref.joints.size() == 1);
  REQUIRE(ref.joints.force[0].norm() > 0);  // they met
  const auto path = (std::filesystem::temp_directory_path() / "hfdem_nf_restart.hfdem").string();
  int earlier = 0;
  for (std::uint64_t at : {3000u, 7700u, 11100u, 15400u, 19900u, 21300u, 21700u, 22100u, 22800u}) {
    CAPTURE(at);
    nf_sim a;
    make(a);
    a.run(at);
    io::save_checkpoint(path, a);
    nf_sim b;
    io::load_checkpoint(path, b);
    a.step();
    b.step();
    earlier += b.joints.size() > a.joints.size();  // the restart formed the joint first
    b.run(total - at - 1);
    CHECK(b.step_count == ref.step_count);
    bool same = b.particles.position == ref.particles.position && b.particles.velocity == ref.particles.velocity;
    CHECK(same);
    REQUIRE(b.joints.size() == 1);
    CHECK(b.joints.force[0] == ref.joints.force[0]);
    const auto &x = b.joints.state[0], &y = ref.joints.state[0];
    CHECK((x.fs == y.fs && x.fn0 == y.fn0 && x.un == y.un && x.ud == y.ud && x.fn == y.fn &&
           x.slip_total == y.slip_total && x.side == y.side && x.bonded == y.bonded));
  }
  CHECK(earlier > 0);  // the case the test is about occurred
  std::filesystem::remove(path);
  std::filesystem::remove(path + ".prev");
}
