// SPDX-License-Identifier: MIT
/// \file Checkpoint / restart of a simulation<M> (issue 3 item 5): the whole mechanical state
/// (settings, particles, the three contact arrays with their law histories, joint sets and segments, walls,
/// servos, crack log, clocks and the pending-timestep flag) in one versioned, checksummed
/// archive (io/binary_archive.hpp), written atomically with the previous file kept. Other
/// parts of a run (flow state, RNG, output cursors) add their own sections through the
/// `extra` callbacks. A restarted run is bit-identical to an uninterrupted one: the contact
/// list is rebuilt on the first step after a restart, which changes only force-free
/// candidate pairs (the timestep estimate counts only loaded contacts and bonds).
/// The model is identified by its tag ("sim.model", `Sim::model_tag()`, model/policies.hpp
/// model_tag: the names of its policies), so a file is refused, naming both tags, by a run of
/// another composition and read by the same composition built with any compiler.
#pragma once
#include <hfdem/io/binary_archive.hpp>

#include <cstdint>
#include <cstring>
#include <string>
#include <type_traits>
#include <vector>

namespace hfdem::io {

/// Content version of simulation checkpoints; bump when the layout below changes.
/// 2: linear::state carries the rolling moment; 3: parallel_bond::state its stiffness;
/// 4: "sim.model" holds the model tag (model_tag), not a compiler-specific type name.
inline constexpr std::uint32_t checkpoint_version = 4;

namespace detail {
/// Plain-data values (contact states, params) as raw bytes.
template <class T>
std::vector<unsigned char> to_bytes(const std::vector<T>& v) {
  static_assert(std::is_standard_layout_v<T>, "checkpoint: only plain-data values can be stored as bytes");
  std::vector<unsigned char> b(v.size() * sizeof(T));
  if (!b.empty()) std::memcpy(b.data(), static_cast<const void*>(v.data()), b.size());
  return b;
}
template <class T>
void from_bytes(const std::vector<unsigned char>& b, std::vector<T>& v, const char* what) {
  if (b.size() % sizeof(T) != 0)
    throw checkpoint_error(std::string("hfdem: checkpoint section '") + what + "' has a size that does not match its type");
  v.resize(b.size() / sizeof(T));
  if (!b.empty()) std::memcpy(static_cast<void*>(v.data()), b.data(), b.size());
}
template <class T>
std::vector<unsigned char> one_to_bytes(const T& x) { return to_bytes(std::vector<T>{x}); }
template <class T>
void one_from_bytes(const std::vector<unsigned char>& b, T& x, const char* what) {
  std::vector<T> v;
  from_bytes(b, v, what);
  if (v.size() != 1) throw checkpoint_error(std::string("hfdem: checkpoint section '") + what + "' is not one value");
  x = v[0];
}

template <class Arr>
void put_contacts(archive_writer& w, const std::string& p, const Arr& a) {
  w.put(p + ".pair", to_bytes(a.pair));
  w.put(p + ".state", to_bytes(a.state));
  w.put(p + ".flags", a.flags);
  w.put(p + ".force", a.force);
  w.put(p + ".moment_a", to_bytes(a.moment_a));
  w.put(p + ".moment_b", to_bytes(a.moment_b));
  w.put(p + ".fn", a.fn);
  w.put(p + ".failed", to_bytes(a.failed));
}
template <class Arr>
void get_contacts(const archive_reader& r, const std::string& p, Arr& a) {
  from_bytes(r.get<unsigned char>(p + ".pair"), a.pair, "pair");
  const std::size_t n = a.pair.size();
  a.resize(n);
  from_bytes(r.get<unsigned char>(p + ".state"), a.state, "state");
  a.flags = r.get<std::uint8_t>(p + ".flags");
  auto f = r.get<typename decltype(a.force)::value_type>(p + ".force");
  a.force.assign(f.begin(), f.end());
  from_bytes(r.get<unsigned char>(p + ".moment_a"), a.moment_a, "moment_a");
  from_bytes(r.get<unsigned char>(p + ".moment_b"), a.moment_b, "moment_b");
  auto fn = r.get<typename decltype(a.fn)::value_type>(p + ".fn");
  a.fn.assign(fn.begin(), fn.end());
  from_bytes(r.get<unsigned char>(p + ".failed"), a.failed, "failed");
  if (a.state.size() != n || a.flags.size() != n || a.force.size() != n || a.moment_a.size() != n ||
      a.moment_b.size() != n || a.fn.size() != n || a.failed.size() != n)
    throw checkpoint_error("hfdem: checkpoint contact arrays '" + p + "' have inconsistent lengths");
}
}  // namespace detail

/// Write the state of `sim` to `path` (atomically; `path.prev` keeps the previous checkpoint).
/// `extra(archive_writer&)` may add further sections (names must not start with "sim.").
template <class Sim, class Extra>
void save_checkpoint(const std::string& path, Sim& sim, Extra&& extra) {
  archive_writer w(checkpoint_version);
  w.put_string("sim.model", Sim::model_tag());
  w.put("sim.settings", detail::one_to_bytes(sim.settings));
  auto& ps = sim.particles;
  std::size_t k = 0;
  ps.for_each_array([&](auto& a) { w.put("sim.particles." + std::to_string(k++), detail::to_bytes(a)); });
  w.put_scalar("sim.particles.thickness", ps.thickness);
  w.put_scalar("sim.particles.next_id", ps.next_id);
  detail::put_contacts(w, "sim.contacts", sim.contacts);
  detail::put_contacts(w, "sim.joints", sim.joints);
  detail::put_contacts(w, "sim.wall_contacts", sim.wall_contacts);
  w.put("sim.joint_set_of", sim.joint_set_of);
  w.put("sim.joint_sets", detail::to_bytes(sim.joint_sets));
  w.put("sim.joint_segments", detail::to_bytes(sim.joint_segments));
  // Walls: geometry and motion (names as text, one per line).
  std::vector<typename Sim::vec_t> wp;
  std::string names;
  for (const auto& wl : sim.walls) {
    wp.insert(wp.end(), {wl.p0, wl.p1, wl.normal, wl.velocity});
    names += wl.name + "\n";
  }
  w.put("sim.walls", detail::to_bytes(wp));
  w.put_string("sim.wall_names", names);
  w.put("sim.servos", detail::to_bytes(sim.servos));
  w.put("sim.cracks", detail::to_bytes(sim.cracks.events));
  w.put_scalar("sim.time", sim.time);
  w.put_scalar("sim.dt", sim.dt);
  w.put_scalar("sim.step_count", sim.step_count);
  w.put_scalar("sim.rebuild_count", sim.rebuild_count);
  w.put_scalar("sim.timestep_pending", std::uint8_t(sim.timestep_pending()));
  extra(w);
  w.write(path);
}

template <class Sim>
void save_checkpoint(const std::string& path, Sim& sim) {
  save_checkpoint(path, sim, [](archive_writer&) {});
}

/// Restore `sim` from `path`. Throws checkpoint_error for a truncated, corrupt or
/// wrong-version file, or one written by a model of another tag (the message names both).
/// `extra(archive_reader const&)` reads the caller's sections.
template <class Sim, class Extra>
void load_checkpoint(const std::string& path, Sim& sim, Extra&& extra) {
  archive_reader r(path, checkpoint_version);
  if (const std::string was = r.get_string("sim.model"), is = Sim::model_tag(); was != is)
    throw checkpoint_error("hfdem: checkpoint '" + path + "' refused: it was written by a different model, " + was +
                           "; this run is " + is);
  typename Sim::settings_type settings;
  detail::one_from_bytes(r.get<unsigned char>("sim.settings"), settings, "sim.settings");
  sim.configure(settings);
  auto& ps = sim.particles;
  std::size_t k = 0;
  ps.for_each_array([&](auto& a) {
    detail::from_bytes(r.get<unsigned char>("sim.particles." + std::to_string(k)), a, "particles");
    ++k;
  });
  ps.thickness = r.get_scalar<decltype(ps.thickness)>("sim.particles.thickness");
  ps.next_id = r.get_scalar<decltype(ps.next_id)>("sim.particles.next_id");
  std::size_t n = ps.size();
  bool consistent = true;
  ps.for_each_array([&](auto& a) { consistent = consistent && a.size() == n; });
  if (!consistent) throw checkpoint_error("hfdem: checkpoint '" + path + "': particle arrays have different lengths");
  detail::get_contacts(r, "sim.contacts", sim.contacts);
  detail::get_contacts(r, "sim.joints", sim.joints);
  detail::get_contacts(r, "sim.wall_contacts", sim.wall_contacts);
  sim.joint_set_of = r.get<std::uint32_t>("sim.joint_set_of");
  detail::from_bytes(r.get<unsigned char>("sim.joint_sets"), sim.joint_sets, "sim.joint_sets");
  // Registered joint planes (a file without the section has none: same content version).
  sim.joint_segments.clear();
  if (r.has("sim.joint_segments"))
    detail::from_bytes(r.get<unsigned char>("sim.joint_segments"), sim.joint_segments, "sim.joint_segments");
  std::vector<typename Sim::vec_t> wp;
  detail::from_bytes(r.get<unsigned char>("sim.walls"), wp, "sim.walls");
  const std::string names = r.get_string("sim.wall_names");
  sim.walls.clear();
  std::size_t pos = 0;
  for (std::size_t q = 0; q + 3 < wp.size(); q += 4) {
    typename decltype(sim.walls)::value_type wl;
    wl.p0 = wp[q];
    wl.p1 = wp[q + 1];
    wl.normal = wp[q + 2];
    wl.velocity = wp[q + 3];
    const std::size_t e = names.find('\n', pos);
    wl.name = names.substr(pos, e == std::string::npos ? std::string::npos : e - pos);
    pos = e == std::string::npos ? names.size() : e + 1;
    sim.walls.push_back(wl);
  }
  detail::from_bytes(r.get<unsigned char>("sim.servos"), sim.servos, "sim.servos");
  detail::from_bytes(r.get<unsigned char>("sim.cracks"), sim.cracks.events, "sim.cracks");
  sim.time = r.get_scalar<decltype(sim.time)>("sim.time");
  sim.dt = r.get_scalar<decltype(sim.dt)>("sim.dt");
  sim.step_count = r.get_scalar<decltype(sim.step_count)>("sim.step_count");
  sim.rebuild_count = r.get_scalar<decltype(sim.rebuild_count)>("sim.rebuild_count");
  sim.restored(r.get_scalar<std::uint8_t>("sim.timestep_pending") != 0);
  extra(r);
}

template <class Sim>
void load_checkpoint(const std::string& path, Sim& sim) {
  load_checkpoint(path, sim, [](const archive_reader&) {});
}

}  // namespace hfdem::io
