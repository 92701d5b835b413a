// SPDX-License-Identifier: MIT
/// \file Joints and notches in a specimen (MODEL.md §4.3; SPEC.md §4): a straight joint segment
/// a-b becomes a smooth-joint set whose normal is the segment's, installed on every contact
/// whose centre line crosses the segment (simulation::install_joint); a notch is such a
/// segment through a wellbore centre along a direction, strength-free by default (thesis: the
/// notch contacts get an unbonded smooth joint). Default joint stiffness after MODEL.md §4.4:
/// sj_kn = the matrix bond stiffness pb_Ec / (2 R_mean), sj_ks = sj_kn / pb_kratio.
#pragma once
#include <hfdem/core/error.hpp>
#include <hfdem/model/simulation.hpp>
#include <hfdem/specimen/materials.hpp>

#include <cmath>
#include <cstddef>

namespace hfdem::specimen {

/// Unit normal of the segment a-b (the segment direction turned +90 degrees).
inline vec<dim2, double> segment_normal(const vec<dim2, double>& a, const vec<dim2, double>& b) {
  const vec<dim2, double> d = b - a;
  const double len = d.norm();
  if (!(len > 0)) throw_invalid("joint segment length", len, "(0, inf)");
  return {-d.y() / len, d.x() / len};
}

/// Strength-free, unbonded smooth joint with the matrix bond stiffness (MODEL.md §4.4 suggestion)
/// and the material's particle friction; the normal is set when installed.
template <Scalar S = double>
typename contact::smooth_joint<dim2, S>::params notch_joint_params(const material& m) {
  typename contact::smooth_joint<dim2, S>::params p{};
  const double r_mean = 0.5 * (m.r_min + m.ratio * m.r_min);
  p.sj_kn = S(m.pb_emod / (2 * r_mean));  // MODEL.md §4.4: k_n^j ~ bond kn_bar = E_bar / (R_A + R_B)
  p.sj_ks = S(p.sj_kn / m.pb_kratio);
  p.sj_fric = S(m.fric);
  p.sj_bonded = false;
  return p;
}

/// Result of a joint installation.
struct joint_report {
  std::size_t set = 0;       ///< joint-set index in simulation::joint_sets
  std::size_t contacts = 0;  ///< contacts turned into smooth joints
};

/// \brief Smooth joint along the segment a-b [m] with params `jp` (its joint_normal is replaced
/// by the segment normal): every contact with surface gap <= gap_tol [m] whose centre line
/// properly crosses a-b (MODEL.md §4.3).
template <class M>
joint_report install_joint_segment(simulation<M>& sim, const vec<dim2, double>& a, const vec<dim2, double>& b,
                                   typename simulation<M>::joint_law::params jp, double gap_tol = 0) {
  static_assert(std::is_same_v<typename M::dimension, dim2>, "install_joint_segment: 2D only");
  require_non_negative("gap_tol", gap_tol);
  jp.joint_normal = segment_normal(a, b).template cast<typename M::scalar>();
  joint_report r;
  r.set = sim.add_joint_set(jp);
  r.contacts = sim.install_joint(r.set, a.template cast<typename M::scalar>(), b.template cast<typename M::scalar>(),
                                 typename M::scalar(gap_tol));
  return r;
}

struct notch_params {
  double x = 0;              ///< wellbore centre x [m]
  double y = 0;              ///< wellbore centre y [m]
  double wellbore_radius = 3e-3;  ///< R_w [m], >= 0
  double length = 1e-3;      ///< notch length beyond the wellbore wall [m], > 0
  double angle = 0;          ///< direction from +x, counter-clockwise [deg]
  bool both_wings = true;    ///< also the opposite wing (one segment through the centre)
  double gap_tol = 0;        ///< contacts with surface gap <= this are cut [m], >= 0

  void validate() const {
    require_finite("x", x);
    require_finite("y", y);
    require_non_negative("wellbore_radius", wellbore_radius);
    require_positive("length", length);
    require_finite("angle", angle);
    require_non_negative("gap_tol", gap_tol);
  }
};

/// \brief A notch (SPEC.md §4): a joint segment from the wellbore centre (or, with both wings,
/// from the opposite wing's tip) to R_w + length along `angle`. Starting at the centre means
/// every contact of the hole rim on that line is cut, whatever the rim's roughness.
template <class M>
joint_report install_notch(simulation<M>& sim, const notch_params& p, typename simulation<M>::joint_law::params jp) {
  p.validate();
  const double t = p.angle * hfdem::pi / 180.0;
  const vec<dim2, double> c(p.x, p.y), d(std::cos(t), std::sin(t));
  const double reach = p.wellbore_radius + p.length;
  const vec<dim2, double> a = p.both_wings ? vec<dim2, double>(c - reach * d) : c;
  return install_joint_segment(sim, a, vec<dim2, double>(c + reach * d), jp, p.gap_tol);
}

}  // namespace hfdem::specimen
