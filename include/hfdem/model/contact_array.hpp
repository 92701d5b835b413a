// SPDX-License-Identifier: MIT
/// \file Structure-of-arrays contact storage for one contact law: the pair, the law's state
/// (history), flags and the last forces. Contacts are kept sorted by pair, so a neighbour-list
/// rebuild merges the new candidates with the old contacts in one linear pass (no map or hash
/// lookup per contact, STYLE C1 / DEVELOPERS "fast by design").
#pragma once
#include <hfdem/core/contact_kinematics.hpp>
#include <hfdem/search/particle_view.hpp>

#include <cstdint>
#include <span>
#include <vector>

namespace hfdem {

/// Per-contact flag bits.
enum contact_flag : std::uint8_t {
  contact_replaced = 1,  ///< the pair is carried by a smooth joint; this contact is inert
  contact_pinned = 2,    ///< kept alive whatever the gap (a flow pipe sits on it)
  contact_formed = 4,    ///< joint contact that formed across a registered joint segment after installation
};

template <class Law, Dimension D, Scalar S>
struct contact_array {
  using state_type = typename Law::state;
  std::vector<search::pair_ij> pair;   ///< (i, j), i < j (walls: (wall, particle))
  std::vector<state_type> state;       ///< the law's history
  std::vector<std::uint8_t> flags;     ///< contact_flag bits
  std::vector<vec<D, S>> force;        ///< last total force on B [N]
  std::vector<rot<D, S>> moment_a;     ///< last total moment on A, lever arm included [N m]
  std::vector<rot<D, S>> moment_b;     ///< last total moment on B [N m]
  std::vector<S> fn;                   ///< last total normal force, compression + [N]
  std::vector<failure_mode> failed;    ///< failure in the last step

  std::size_t size() const noexcept { return pair.size(); }

  void resize(std::size_t n) {
    pair.resize(n);
    state.resize(n);
    flags.resize(n);
    force.resize(n);
    moment_a.resize(n);
    moment_b.resize(n);
    fn.resize(n);
    failed.resize(n);
  }
  void clear() { resize(0); }

  /// Copy contact k of `from` into slot m of this array.
  void copy_from(const contact_array& from, std::size_t k, std::size_t m) {
    pair[m] = from.pair[k];
    state[m] = from.state[k];
    flags[m] = from.flags[k];
    force[m] = from.force[k];
    moment_a[m] = from.moment_a[k];
    moment_b[m] = from.moment_b[k];
    fn[m] = from.fn[k];
    failed[m] = from.failed[k];
  }
  /// A fresh contact in slot m.
  void make_new(search::pair_ij p, std::size_t m) {
    pair[m] = p;
    state[m] = state_type{};
    flags[m] = 0;
    force[m] = vec<D, S>::Zero();
    moment_a[m] = rot_zero<D, S>();
    moment_b[m] = rot_zero<D, S>();
    fn[m] = 0;
    failed[m] = failure_mode::none;
  }

  /// Index of a pair by binary search (outside the step loop only), or size() when absent.
  std::size_t find(search::pair_ij p) const {
    std::size_t lo = 0, hi = pair.size();
    while (lo < hi) {
      const std::size_t mid = (lo + hi) / 2;
      const auto q = pair[mid];
      if (q.i < p.i || (q.i == p.i && q.j < p.j)) lo = mid + 1;
      else hi = mid;
    }
    return lo < pair.size() && pair[lo] == p ? lo : pair.size();
  }
};

/// The default `on_new` of merge_contacts: nothing.
struct ignore_new_contact {
  void operator()(std::size_t) const noexcept {}
};

/// Merge sorted candidates into the sorted contacts of `old`, writing `out`: a candidate that
/// exists keeps its state; an old contact that is no candidate survives only if keep(k);
/// on_new(m) is called with the slot m in `out` of every candidate that is a new contact.
template <class Law, Dimension D, Scalar S, class Keep, class OnNew = ignore_new_contact>
void merge_contacts(const contact_array<Law, D, S>& old, std::span<const search::pair_ij> cand,
                    contact_array<Law, D, S>& out, Keep&& keep, OnNew&& on_new = OnNew{}) {
  out.resize(old.size() + cand.size());
  std::size_t a = 0, b = 0, m = 0;
  auto less = [](search::pair_ij x, search::pair_ij y) { return x.i < y.i || (x.i == y.i && x.j < y.j); };
  while (a < old.size() || b < cand.size()) {
    if (b == cand.size() || (a < old.size() && less(old.pair[a], cand[b]))) {
      if (keep(a)) out.copy_from(old, a, m++);
      ++a;
    } else if (a == old.size() || less(cand[b], old.pair[a])) {
      on_new(m);
      out.make_new(cand[b], m++);
      ++b;
    } else {
      out.copy_from(old, a, m++);
      ++a;
      ++b;
    }
  }
  out.resize(m);
}

}  // namespace hfdem
