// SPDX-License-Identifier: MIT
// The worked example of docs/architecture.md "Adding a contact law": PFC's contact bond.
// Linear springs that carry tension while bonded; the bond breaks when the tensile normal
// force reaches cb_tenf or the shear force reaches cb_shearf (PFC 4.0 contact-bond model),
// after which the contact behaves like `linear`.
#pragma once
#include <hfdem/contact/concepts.hpp>
#include <hfdem/contact/linear.hpp>
#include <hfdem/core/error.hpp>

#include <string_view>

namespace example {

template <hfdem::Dimension D = hfdem::dim2, hfdem::Scalar S = double>
struct contact_bond {
  static constexpr std::string_view name() noexcept { return "contact_bond"; }  ///< recorded in checkpoints (model_tag)
  using lin = hfdem::contact::linear<D, S>;
  struct params {
    typename lin::params contact{};  ///< springs and friction of the unbonded contact
    S cb_tenf = 0;                   ///< tensile strength as a force [N]
    S cb_shearf = 0;                 ///< shear strength as a force [N]
    void validate() const {
      contact.validate();
      hfdem::require_non_negative("cb_tenf", cb_tenf);
      hfdem::require_non_negative("cb_shearf", cb_shearf);
    }
  };
  struct state {
    typename lin::state contact{};
    S fn = 0;  ///< normal spring force while bonded, compression + [N]
    bool bonded = false;
    hfdem::failure_mode broke = hfdem::failure_mode::none;
  };

  static hfdem::contact_stiffness<S> stiffness(const params& p, const state& s,
                                               const hfdem::contact_kinematics<D, S>& k) {
    return s.bonded ? lin::springs(p.contact, k) : lin::stiffness(p.contact, s.contact, k);
  }
  static hfdem::contact_force<D, S> compute(const params& p, state& s, const hfdem::contact_kinematics<D, S>& k) {
    s.broke = hfdem::failure_mode::none;
    if (!s.bonded) return lin::compute(p.contact, s.contact, k);
    const auto st = lin::springs(p.contact, k);  // loaded or not: the bond holds the gap
    s.fn -= st.kn * k.dnormal;  // incremental normal spring, may go tensile while bonded
    hfdem::rotate_into_plane<D, S>(s.contact.fs, k.normal);
    s.contact.fs -= st.ks * k.dshear;
    if (-s.fn >= p.cb_tenf) s.broke = hfdem::failure_mode::tension;
    else if (s.contact.fs.norm() >= p.cb_shearf) s.broke = hfdem::failure_mode::shear;
    hfdem::contact_force<D, S> out;
    if (s.broke != hfdem::failure_mode::none) {
      s.bonded = false;
      s.contact = {};
      out = lin::compute(p.contact, s.contact, k);
      out.failure = s.broke;
      return out;
    }
    out.fn = out.fn_bond = s.fn;
    out.fs = s.contact.fs.norm();
    out.force = s.fn * k.normal + s.contact.fs;
    return out;
  }
  static void install(const params&, state& s, const hfdem::contact_kinematics<D, S>& k, hfdem::rng&) {
    s.bonded = true;
    s.fn = 0;
    (void)k;
  }
  static bool intact(const state& s) { return s.bonded; }
  static hfdem::failure_mode failure(const state& s) { return s.broke; }
  static bool keep_alive(const state& s) { return s.bonded; }
};

}  // namespace example
