// SPDX-License-Identifier: MIT
/// \file Numerical twin of the aluminium lap-shear test that calibrates the natural-fracture
/// fillings (MODEL.md §4.4; SPEC.md §5; docs/lap_shear.md). Two plates of bonded discs,
/// stiff and strong enough to stay elastic, overlap over a length L; every contact across the
/// interface inside the overlap is a bonded smooth joint (MODEL.md §4.3) with the filling's
/// parameters; the grips at the plates' outer ends are pulled apart along the interface at a
/// slow constant rate (density-scaled, quasi-static, MODEL.md §1.5). The shear strength is
/// tau = F_max / A with A = L t the overlap area (2D: t = the disc thickness, 1 m).
///
/// Geometry (x along the interface, y across it):
///
///                            +---------------------------------------+ |->  right grip, moves +x
///                            |                                       |
///     +----------------------+======== overlap L =======+------------+
/// <-|  |                         bottom plate             |
///     +--------------------------------------------------+
///     left grip, moves -x
///
/// One packing is generated for the whole box (specimen::generate, MODEL.md §6) with the
/// plate material, the two corners outside the plates are carved away, the contacts whose
/// centre line crosses the interface line become smooth joints, and the rest stays bonded.
/// The loading speed is the rate times u_ref = sj_coh / sj_ks per cycle (the joint's elastic
/// slip at its strength), so a test takes the same number of cycles to its peak whatever the
/// strength; doubling every strength and u_ref doubles every force at the same cycle, and tau
/// is linear in the strengths up to the small normal forces carried over at installation.
#pragma once
#include <hfdem/contact/smooth_joint.hpp>
#include <hfdem/core/crack_log.hpp>
#include <hfdem/core/error.hpp>
#include <hfdem/lab/history.hpp>
#include <hfdem/lab/rig.hpp>
#include <hfdem/model/simulation.hpp>
#include <hfdem/specimen/genesis.hpp>
#include <hfdem/specimen/joints.hpp>
#include <hfdem/specimen/materials.hpp>
#include <hfdem/specimen/vessel.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace hfdem::lab {

/// Settings of a lap-shear twin. Lengths [m], stresses [Pa].
struct lap_shear_params {
  double overlap_length = 12.7e-3;   ///< L, overlap of the plates [m] > 0 (ASTM D1002: 12.7 mm)
  double plate_length = 30e-3;       ///< length of each plate [m] > overlap_length + grip_length
  double plate_thickness = 4e-3;     ///< thickness h of each plate (across the interface) [m] > 0
  double grip_length = 3e-3;         ///< gripped band at each plate's outer end [m] > 0
  double r_min = 0.3e-3;             ///< smallest disc radius [m] > 0 (SPEC.md §2, the matrix's)
  double ratio = 1.66;               ///< R_max / R_min [-] >= 1 (SPEC.md §2)
  std::uint64_t seed = 1;            ///< packing seed [-]
  /// Disc and bond modulus of the plates, emod = pb_emod [Pa] > 0. Far stiffer than the joints
  /// (about 550 x the mortar's), so the shear along the overlap is nearly uniform (docs/lap_shear.md).
  double plate_emod = 1e13;
  double plate_strength = 1e12;      ///< pb_ten = pb_coh of the plate bonds [Pa] > 0 (never reached)
  double plate_density = 2700;       ///< [kg/m^3] > 0 (aluminium; density scaling sets the inertia)
  double sigma0 = 1e4;               ///< locked-in stress of the packing genesis [Pa] > 0 (MODEL.md §6)
  /// Grip separation per cycle over u_ref = sj_coh / sj_ks [1/cycle] in (0, 0.01]: the joint
  /// alone reaches its strength in 1 / rate cycles (halving it changes tau by < 2 %, docs/lap_shear.md).
  double rate = 1e-4;
  std::uint64_t ramp_steps = 200;    ///< half-cosine speed ramp [cycles] >= 0 (MODEL.md §5)
  double post_peak_fraction = 0.5;   ///< stop once F < this x F_max after a joint broke [-] in (0, 1)
  double max_separation = 20;        ///< stop once the grip separation exceeds this x u_ref [-] > 0
  std::uint64_t max_steps = 1000000; ///< cycle cap of the loading [-] >= 1
  std::uint64_t record_interval = 10;  ///< cycles between samples [-] >= 1
  std::uint64_t release_cycles = 3000;  ///< cycle cap of the relaxations after carving and joining [-] >= 1

  void validate() const {
    require_positive("overlap_length", overlap_length);
    require_positive("plate_thickness", plate_thickness);
    require_positive("grip_length", grip_length);
    require_positive("plate_length", plate_length);
    if (!(plate_length > overlap_length + grip_length))
      throw_invalid("plate_length", plate_length, "(overlap_length + grip_length, inf)");
    require_positive("r_min", r_min);
    require_at_least("ratio", ratio, 1.0);
    if (!(plate_thickness >= 4 * ratio * r_min))
      throw_invalid("plate_thickness", plate_thickness, "[4 ratio r_min, inf) (two of the largest discs across)");
    if (!(overlap_length >= 4 * ratio * r_min))
      throw_invalid("overlap_length", overlap_length, "[4 ratio r_min, inf) (two of the largest discs along)");
    require_positive("plate_emod", plate_emod);
    require_positive("plate_strength", plate_strength);
    require_positive("plate_density", plate_density);
    require_positive("sigma0", sigma0);
    require_open("rate", rate, 0, 0.01 + 1e-15);
    require_open("post_peak_fraction", post_peak_fraction, 0, 1);
    require_positive("max_separation", max_separation);
    if (max_steps < 1) throw_invalid("max_steps", double(max_steps), "[1, inf)");
    if (record_interval < 1) throw_invalid("record_interval", double(record_interval), "[1, inf)");
    if (release_cycles < 1) throw_invalid("release_cycles", double(release_cycles), "[1, inf)");
  }

  /// Width of the generated box: the two plates end to end less the overlap [m].
  double box_width() const { return 2 * plate_length - overlap_length; }
  /// Genesis settings of the packing of the whole box (MODEL.md §6).
  specimen::genesis_params genesis() const {
    return {.width = box_width(), .height = 2 * plate_thickness, .r_min = r_min, .ratio = ratio, .seed = seed,
            .sigma0 = sigma0};
  }
  /// The plate material: the mortar row of SPEC.md §2 with the plate modulus, strength and density.
  specimen::material plate_material() const {
    specimen::material m = specimen::material_by_name("mortar");
    m.name = "lap_shear_plate";
    m.density = plate_density;
    m.emod = m.pb_emod = plate_emod;
    m.pb_ten = m.pb_coh = plate_strength;
    m.pb_ten_sd = m.pb_coh_sd = 0;
    m.r_min = r_min;
    m.ratio = ratio;
    return m;
  }
};

/// A prepared lap-shear specimen (build_lap_shear): where everything is.
struct lap_shear_specimen {
  std::vector<std::uint32_t> grip_left;   ///< bottom plate's gripped discs (pulled to -x)
  std::vector<std::uint32_t> grip_right;  ///< top plate's gripped discs (pulled to +x)
  std::size_t joint_set = 0;              ///< index in simulation::joint_sets
  std::size_t joint_contacts = 0;         ///< smooth-joint contacts across the overlap [-]
  double joint_area = 0;                  ///< sum of the joint areas A^j = 2 R^j t (MODEL.md §4.1) [m^2]
  double overlap_area = 0;                ///< A = L t [m^2]
  double interface_y = 0;                 ///< y of the interface line [m]
  double overlap_x0 = 0, overlap_x1 = 0;  ///< ends of the overlap [m]
  std::size_t discs_bottom = 0, discs_top = 0;
  std::size_t plate_bonds = 0;            ///< intact plate bonds after preparation [-]
  specimen::genesis_report genesis{};
  specimen::stage_report release{};
};

/// \brief Builds the specimen in an empty simulation: genesis of the box, carving of the two
/// plates, release from the vessel, the bonded smooth joints `joint` (its joint_normal is set
/// to +y) on every bonded contact across the interface, grips fixed in every degree of freedom.
template <class M>
lap_shear_specimen build_lap_shear(simulation<M>& sim, const lap_shear_params& p,
                                   typename simulation<M>::joint_law::params joint) {
  static_assert(std::is_same_v<typename M::dimension, dim2>, "build_lap_shear: 2D only");
  using R = specimen::rectangle_vessel;
  p.validate();
  joint.joint_normal = typename simulation<M>::vec_t(0, 1);
  joint.validate();
  // A lap-shear test measures a bonded interface; its loading speed needs u_ref = sj_coh / sj_ks.
  if (!joint.sj_bonded) throw_invalid("sj_bonded", 0, "[1, 1] (the lap-shear joint is bonded)");
  require_positive("sj_coh", joint.sj_coh);
  lap_shear_specimen s;
  const specimen::material plate = p.plate_material();
  const auto gp = p.genesis();
  const auto v = specimen::generate(sim, plate, gp, s.genesis);
  const auto box = specimen::box_of(sim, v);
  specimen::freeze_vessel(sim, v);
  for (std::size_t side : {R::bottom, R::right, R::top, R::left}) park_wall(sim, v, side, box.height());

  // Carve: the bottom plate is below the interface and left of the overlap's right end, the
  // top plate above it and right of the overlap's left end (disc centres decide).
  const double xc = 0.5 * (box.x0 + box.x1);
  s.interface_y = 0.5 * (box.y0 + box.y1);
  s.overlap_x0 = xc - 0.5 * p.overlap_length;
  s.overlap_x1 = xc + 0.5 * p.overlap_length;
  std::vector<bool> keep(sim.particles.size(), true);
  for (std::size_t i = 0; i < sim.particles.size(); ++i) {
    const double x = sim.particles.position[i].x(), y = sim.particles.position[i].y();
    const bool top = y > s.interface_y;
    keep[i] = top ? x >= s.overlap_x0 : x <= s.overlap_x1;
  }
  sim.remove_particles(keep);

  // Joints on every bonded contact whose centre line crosses the interface line (the line
  // extends beyond the box, so the joints end where the plates do), installed before anything
  // moves: the contacts within the bond gap are exactly the bonded ones.
  const double reach = box.width();
  const auto rep = specimen::install_joint_segment(sim, {box.x0 - reach, s.interface_y},
                                                   {box.x1 + reach, s.interface_y}, joint,
                                                   gp.bond_gap * gp.r_min);
  s.joint_set = rep.set;
  s.joint_contacts = rep.contacts;
  if (s.joint_contacts == 0) throw_invalid("joint contacts across the overlap", 0, "[1, inf)");
  for (std::size_t c = 0; c < sim.joints.size(); ++c) {
    if (sim.joint_set_of[c] != s.joint_set) continue;
    const auto [i, j] = sim.joints.pair[c];
    s.joint_area += double(simulation<M>::joint_law::area(sim.joint_sets[s.joint_set], sim.pair_kinematics(i, j, 0)));
  }
  s.release = relax(sim, v, gp, p.release_cycles);
  s.overlap_area = p.overlap_length * double(sim.particles.thickness);

  // Grips: the outer grip_length of each plate (disc surfaces reaching into the band).
  for (std::uint32_t i = 0; i < sim.particles.size(); ++i) {
    const double x = sim.particles.position[i].x(), y = sim.particles.position[i].y(), r = sim.particles.radius[i];
    const bool top = y > s.interface_y;
    (top ? s.discs_top : s.discs_bottom) += 1;
    if (!top && x - r < box.x0 + p.grip_length) s.grip_left.push_back(i);
    if (top && x + r > box.x1 - p.grip_length) s.grip_right.push_back(i);
  }
  if (s.grip_left.empty() || s.grip_right.empty()) throw_invalid("discs in a grip band", 0, "[1, inf)");
  for (auto* g : {&s.grip_left, &s.grip_right})
    for (auto i : *g) {
      sim.particles.fixity[i] |= std::uint8_t(fix_x | fix_y | fix_rotation);
      sim.particles.velocity[i].setZero();
      sim.particles.spin[i] = 0;
    }
  s.plate_bonds = sim.bond_count();
  return s;
}

/// One recorded state of a lap-shear test.
struct lap_shear_sample {
  std::uint64_t step = 0;       ///< loading cycles so far [-]
  double displacement = 0;      ///< grip separation since the loading started [m]
  double force = 0;             ///< mean pull on the two grips [N]
  double shear_stress = 0;      ///< F / A [Pa]
  double joint_force = 0;       ///< x-force the joints exert on the top plate, sign of F [N]
  double interface_force = 0;   ///< the same for every contact across the interface, joints and discs [N] (= force when quasi-static)
  std::size_t joints_broken = 0;   ///< joint bonds broken since the loading started [-]
  std::size_t joints_slipping = 0; ///< joints at the Coulomb limit in the last step [-]
};

/// Why a lap-shear test stopped.
enum class lap_shear_stop { post_peak_drop, separation_cap, step_cap };

inline const char* to_string(lap_shear_stop r) {
  switch (r) {
    case lap_shear_stop::post_peak_drop: return "post_peak_drop";
    case lap_shear_stop::separation_cap: return "separation_cap";
    case lap_shear_stop::step_cap: return "step_cap";
  }
  return "?";
}

/// Outcome of a lap-shear test.
struct lap_shear_result {
  std::vector<lap_shear_sample> history;
  std::size_t peak_index = 0;
  double peak_force = 0;          ///< F_max [N]
  double shear_strength = 0;      ///< tau = F_max / A [Pa]
  double peak_displacement = 0;   ///< grip separation at F_max [m]
  double stiffness = 0;           ///< slope dF/d(separation) of the record below the first joint break [N/m] (NaN if < 3 samples)
  double u_ref = 0;               ///< sj_coh / sj_ks [m]
  double speed = 0;               ///< grip separation per cycle after the ramp [m]
  std::size_t joint_breaks_shear = 0;
  std::size_t joint_breaks_tension = 0;
  std::size_t plate_breaks = 0;   ///< plate bonds broken during the loading [-] (0: the plates stayed elastic)
  /// Where the first joint bond broke, as (x - overlap_x0) / L [-] (NaN if none broke): near 0
  /// or 1 when the shear concentrates at the overlap ends (shear lag, docs/lap_shear.md).
  double first_break_along = std::numeric_limits<double>::quiet_NaN();
  lap_shear_stop reason = lap_shear_stop::step_cap;
  std::uint64_t steps = 0;
};

/// \brief Least-squares slope of force against separation over the samples before the first
/// joint break with F in [lo, hi] x F_max [N/m]; NaN with fewer than 3 such samples.
inline double elastic_stiffness(const std::vector<lap_shear_sample>& h, double f_max, double lo = 0.1,
                                double hi = 0.6) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  std::size_t n = 0;
  for (const auto& s : h) {
    if (s.joints_broken > 0) break;
    if (s.force < lo * f_max || s.force > hi * f_max) continue;
    sx += s.displacement, sy += s.force, sxx += s.displacement * s.displacement, sxy += s.displacement * s.force;
    ++n;
  }
  if (n < 3) return std::numeric_limits<double>::quiet_NaN();
  const double d = double(n) * sxx - sx * sx;
  return d > 0 ? (double(n) * sxy - sx * sy) / d : std::numeric_limits<double>::quiet_NaN();
}

/// \brief Pulls the grips of a prepared specimen apart along x (left grip -x, right grip +x,
/// half the speed each) and records force and separation; the strengths are those of
/// sim.joint_sets[s.joint_set] now (sj_coh > 0 sets u_ref). The simulation is consumed.
template <class M>
lap_shear_result run_lap_shear(simulation<M>& sim, const lap_shear_specimen& s, const lap_shear_params& p) {
  using vec_t = typename simulation<M>::vec_t;
  p.validate();
  if (s.joint_set >= sim.joint_sets.size()) throw_invalid("joint_set", double(s.joint_set), "[0, number of joint sets)");
  const auto& jp = sim.joint_sets[s.joint_set];
  jp.validate();
  require_positive("sj_coh", jp.sj_coh);
  lap_shear_result out;
  out.u_ref = double(jp.sj_coh / jp.sj_ks);
  out.speed = p.rate * out.u_ref;
  const std::size_t cracks0 = sim.cracks.size();
  auto mean_x = [&](const std::vector<std::uint32_t>& ids) {
    double x = 0;
    for (auto i : ids) x += double(sim.particles.position[i].x());
    return x / double(ids.size());
  };
  const double sep0 = mean_x(s.grip_right) - mean_x(s.grip_left);
  auto broken = [&] {
    std::size_t n = 0;
    for (std::size_t e = cracks0; e < sim.cracks.size(); ++e) n += sim.cracks.events[e].on_joint;
    return n;
  };
  auto sample = [&](std::uint64_t k) {
    lap_shear_sample r;
    r.step = k;
    r.displacement = mean_x(s.grip_right) - mean_x(s.grip_left) - sep0;
    double fr = 0, fl = 0;
    for (auto i : s.grip_right) fr -= double(sim.particles.force[i].x());  // the specimen pulls the right grip back
    for (auto i : s.grip_left) fl += double(sim.particles.force[i].x());
    r.force = 0.5 * (fr + fl);
    r.shear_stress = r.force / s.overlap_area;  // tau = F / A (MODEL.md §4.4)
    r.joints_broken = broken();
    // x-force on the top plate from contacts whose particles are on opposite sides (force[c]
    // acts on the pair's second particle); the top plate is pulled +x, so it is held along -x.
    auto across = [&](const auto& arr, std::size_t c) {
      const auto [i, j] = arr.pair[c];
      const bool ti = sim.particles.position[i].y() > s.interface_y, tj = sim.particles.position[j].y() > s.interface_y;
      return ti == tj ? 0.0 : (tj ? -1.0 : 1.0) * double(arr.force[c].x());
    };
    for (std::size_t c = 0; c < sim.joints.size(); ++c) {
      if (sim.joint_set_of[c] != s.joint_set) continue;
      r.joints_slipping += sim.joints.state[c].slip;
      r.joint_force += across(sim.joints, c);
    }
    r.interface_force = r.joint_force;
    for (std::size_t c = 0; c < sim.contacts.size(); ++c)
      if (!(sim.contacts.flags[c] & contact_replaced)) r.interface_force += across(sim.contacts, c);
    return r;
  };
  out.history.push_back(sample(0));
  double peak = out.history[0].force;
  std::uint64_t k = 0;
  out.reason = lap_shear_stop::step_cap;
  while (k < p.max_steps) {
    const double dt = double(sim.dt > 0 ? sim.dt : 1);
    const double vel = 0.5 * out.speed * ramp_factor(k, p.ramp_steps) / dt;  // each grip half
    for (auto i : s.grip_right) sim.particles.velocity[i] = vec_t(vel, 0);
    for (auto i : s.grip_left) sim.particles.velocity[i] = vec_t(-vel, 0);
    sim.step();
    ++k;
    if (k % p.record_interval != 0) continue;
    out.history.push_back(sample(k));
    const auto& last = out.history.back();
    if (last.force > peak) {
      peak = last.force;
      out.peak_index = out.history.size() - 1;
    }
    if (last.joints_broken > 0 && last.force < p.post_peak_fraction * peak) {
      out.reason = lap_shear_stop::post_peak_drop;
      break;
    }
    if (last.displacement > p.max_separation * out.u_ref) {
      out.reason = lap_shear_stop::separation_cap;
      break;
    }
  }
  for (auto* g : {&s.grip_left, &s.grip_right})
    for (auto i : *g) sim.particles.velocity[i].setZero();
  out.steps = k;
  const auto& top = out.history[out.peak_index];
  out.peak_force = top.force;
  out.shear_strength = top.shear_stress;
  out.peak_displacement = top.displacement;
  out.stiffness = elastic_stiffness(out.history, out.peak_force);
  for (std::size_t e = cracks0; e < sim.cracks.size(); ++e) {
    const auto& ev = sim.cracks.events[e];
    if (ev.on_joint && std::isnan(out.first_break_along))
      out.first_break_along = (double(ev.position.x()) - s.overlap_x0) / (s.overlap_x1 - s.overlap_x0);
    if (!ev.on_joint) ++out.plate_breaks;
    else if (ev.mode == failure_mode::tension) ++out.joint_breaks_tension;
    else ++out.joint_breaks_shear;
  }
  return out;
}

/// \brief A whole test: a specimen built in an empty `sim` with the joint parameters `joint`, then loaded.
template <class M>
lap_shear_result lap_shear_test(simulation<M>& sim, const lap_shear_params& p,
                                const typename simulation<M>::joint_law::params& joint,
                                lap_shear_specimen* specimen_out = nullptr) {
  const auto s = build_lap_shear(sim, p, joint);
  if (specimen_out) *specimen_out = s;
  return run_lap_shear(sim, s, p);
}

}  // namespace hfdem::lab
