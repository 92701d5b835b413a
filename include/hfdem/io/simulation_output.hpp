// SPDX-License-Identifier: MIT
/// \file Adaptors from a simulation<M> to the generic writers: VTK PolyData layers for
/// particles, contacts/bonds, cracks and walls (docs/outputs.md), a time-series helper that
/// keeps one .pvd per layer, and the CSV files the plotting tools read (particles, cracks,
/// joints). Templates on the simulation type, so this header does not include model/.
#pragma once
#include <hfdem/core/contact_kinematics.hpp>
#include <hfdem/core/scalar.hpp>
#include <hfdem/io/csv.hpp>
#include <hfdem/io/pvd.hpp>
#include <hfdem/io/vtk.hpp>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

namespace hfdem::io {

namespace detail {
template <class V>
void push3(std::vector<double>& out, const V& v) {
  out.push_back(double(v[0]));
  out.push_back(double(v[1]));
  out.push_back(v.size() > 2 ? double(v[2]) : 0.0);
}
}  // namespace detail

/// Per-particle average stress sigma_p = -(1/V_p) sum_c (x_c - x_p) (x) f_c over the particle's
/// contacts (compression +), as a row-major 3x3 tensor per particle [Pa].
template <class Sim>
std::vector<double> particle_stress(const Sim& sim) {
  using D = typename Sim::dimension;
  constexpr int d = D::value;
  const auto& ps = sim.particles;
  std::vector<double> s(ps.size() * 9, 0.0);
  auto add = [&](std::size_t p, const auto& lever, const auto& f) {
    for (int a = 0; a < d; ++a)
      for (int b = 0; b < d; ++b) s[p * 9 + a * 3 + b] -= double(lever[a] * f[b]);
  };
  auto pairs = [&](const auto& arr) {
    for (std::size_t c = 0; c < arr.size(); ++c) {
      const auto [i, j] = arr.pair[c];
      const auto k = sim.pair_kinematics(i, j, 0);
      add(j, (k.point - ps.position[j]).eval(), arr.force[c]);
      add(i, (k.point - ps.position[i]).eval(), (-arr.force[c]).eval());
    }
  };
  pairs(sim.contacts);
  pairs(sim.joints);
  for (std::size_t c = 0; c < sim.wall_contacts.size(); ++c) {
    const auto [w, p] = sim.wall_contacts.pair[c];
    const auto k = sim.wall_kinematics(w, p, 0);
    add(p, (k.point - ps.position[p]).eval(), sim.wall_contacts.force[c]);
  }
  for (std::size_t p = 0; p < ps.size(); ++p) {
    const double vol = d == 2 ? 3.14159265358979323846 * ps.radius[p] * ps.radius[p] * ps.thickness
                              : 4.0 / 3.0 * 3.14159265358979323846 * std::pow(ps.radius[p], 3);
    for (int q = 0; q < 9; ++q) s[p * 9 + q] /= vol;
  }
  return s;
}

/// Particles: one vertex each with radius_m, velocity_m_per_s, displacement_m, force_N,
/// spin_rad_per_s, stress_Pa (9), id, fixity.
template <class Sim>
vtk_polydata particles_polydata(const Sim& sim) {
  const auto& ps = sim.particles;
  std::vector<double> pts, vel, disp, frc, spin;
  std::vector<std::int64_t> id;
  std::vector<std::int32_t> fix;
  for (std::size_t i = 0; i < ps.size(); ++i) {
    detail::push3(pts, ps.position[i]);
    detail::push3(vel, ps.velocity[i]);
    detail::push3(disp, (ps.position[i] - ps.reference[i]).eval());
    detail::push3(frc, (ps.force[i] + ps.applied_force[i]).eval());
    spin.push_back(double(rot_norm(ps.spin[i])));
    id.push_back(ps.id[i]);
    fix.push_back(ps.fixity[i]);
  }
  vtk_polydata vp;
  vp.set_points(std::span<const double>(pts), 3);
  vp.set_verts_all();
  vp.add_point_array("radius_m", std::span<const double>(ps.radius.data(), ps.size()), 1);
  vp.add_point_array("velocity_m_per_s", std::span<const double>(vel), 3);
  vp.add_point_array("displacement_m", std::span<const double>(disp), 3);
  vp.add_point_array("force_N", std::span<const double>(frc), 3);
  vp.add_point_array("spin_rad_per_s", std::span<const double>(spin), 1);
  const auto stress = particle_stress(sim);
  vp.add_point_array("stress_Pa", std::span<const double>(stress), 9);
  vp.add_point_array("id", std::span<const std::int64_t>(id), 1);
  vp.add_point_array("fixity", std::span<const std::int32_t>(fix), 1);
  return vp;
}

/// Contacts and bonds: one line (centre to centre) per force-carrying or bonded disc–disc
/// contact and per joint contact; cell arrays normal_force_N, shear_force_N, bond_state
/// (0 intact bond, 1 no bond), kind (0 disc–disc, 1 smooth joint), slip (joints).
template <class Sim>
vtk_polydata contacts_polydata(const Sim& sim) {
  using law = typename Sim::contact_law;
  const auto& ps = sim.particles;
  std::vector<std::int64_t> seg;
  std::vector<double> fn, fs;
  std::vector<std::int32_t> state, kind;
  for (std::size_t c = 0; c < sim.contacts.size(); ++c) {
    bool bonded = false;
    if constexpr (requires { law::intact(sim.contacts.state[c]); }) bonded = law::intact(sim.contacts.state[c]);
    if (!bonded && sim.contacts.force[c].squaredNorm() == 0) continue;
    const auto [i, j] = sim.contacts.pair[c];
    seg.push_back(i);
    seg.push_back(j);
    fn.push_back(double(sim.contacts.fn[c]));
    const auto n = (ps.position[j] - ps.position[i]).normalized().eval();
    fs.push_back(double((sim.contacts.force[c] - sim.contacts.force[c].dot(n) * n).norm()));
    state.push_back(bonded ? 0 : 1);
    kind.push_back(0);
  }
  for (std::size_t c = 0; c < sim.joints.size(); ++c) {
    const auto [i, j] = sim.joints.pair[c];
    seg.push_back(i);
    seg.push_back(j);
    fn.push_back(double(sim.joints.state[c].fn));
    fs.push_back(double(sim.joints.state[c].fs.norm()));
    state.push_back(sim.joints.state[c].bonded ? 0 : 1);
    kind.push_back(1);
  }
  std::vector<double> pts;
  for (std::size_t i = 0; i < ps.size(); ++i) detail::push3(pts, ps.position[i]);
  vtk_polydata vp;
  vp.set_points(std::span<const double>(pts), 3);
  std::vector<std::int64_t> offsets, conn = seg;
  for (std::size_t k = 0; k < seg.size() / 2; ++k) offsets.push_back(std::int64_t(2 * (k + 1)));
  vp.set_lines(std::span<const std::int64_t>(offsets), std::span<const std::int64_t>(conn));
  vp.add_cell_array("normal_force_N", std::span<const double>(fn), 1);
  vp.add_cell_array("shear_force_N", std::span<const double>(fs), 1);
  vp.add_cell_array("bond_state", std::span<const std::int32_t>(state), 1);
  vp.add_cell_array("kind", std::span<const std::int32_t>(kind), 1);
  return vp;
}

/// Cracks: a short segment across each broken bond (centred on the bond, perpendicular to its
/// normal, the bond's width long); cell arrays time_s, mode (crack_mode: 0 tensile, 1 shear under
/// compression, 2 shear on the tensile side), on_joint.
template <class Sim>
vtk_polydata cracks_polydata(const Sim& sim) {
  std::vector<double> pts, t;
  std::vector<std::int32_t> mode, joint;
  std::vector<std::int64_t> offsets, conn;
  for (const auto& e : sim.cracks.events) {
    const double nx = double(e.normal[0]), ny = double(e.normal[1]);
    const double h = 0.5 * double(e.size);
    pts.insert(pts.end(), {double(e.position[0]) - ny * h, double(e.position[1]) + nx * h, 0.0,
                           double(e.position[0]) + ny * h, double(e.position[1]) - nx * h, 0.0});
    conn.push_back(std::int64_t(conn.size()));
    conn.push_back(std::int64_t(conn.size()));
    offsets.push_back(std::int64_t(conn.size()));
    t.push_back(double(e.time));
    mode.push_back(std::int32_t(mode_of(e)));
    joint.push_back(e.on_joint ? 1 : 0);
  }
  vtk_polydata vp;
  vp.set_points(std::span<const double>(pts), 3);
  vp.set_lines(std::span<const std::int64_t>(offsets), std::span<const std::int64_t>(conn));
  vp.add_cell_array("time_s", std::span<const double>(t), 1);
  vp.add_cell_array("mode", std::span<const std::int32_t>(mode), 1);
  vp.add_cell_array("on_joint", std::span<const std::int32_t>(joint), 1);
  return vp;
}

/// Walls (2D segments): cell arrays normal_force_N and stress_Pa (servo-measured, or force/length).
template <class Sim>
vtk_polydata walls_polydata(const Sim& sim) {
  std::vector<double> pts, fn, stress;
  std::vector<std::int64_t> offsets, conn;
  for (std::size_t w = 0; w < sim.walls.size(); ++w) {
    const auto& wl = sim.walls[w];
    detail::push3(pts, wl.p0);
    detail::push3(pts, wl.p1);
    conn.push_back(std::int64_t(2 * w));
    conn.push_back(std::int64_t(2 * w + 1));
    offsets.push_back(std::int64_t(2 * w + 2));
    fn.push_back(double(wl.normal_force));
    double s = wl.length() > 0 ? double(wl.normal_force / (wl.length() * sim.particles.thickness)) : 0.0;
    for (const auto& sv : sim.servos)
      if (sv.wall_index == w) s = double(sv.stress);
    stress.push_back(s);
  }
  vtk_polydata vp;
  vp.set_points(std::span<const double>(pts), 3);
  vp.set_lines(std::span<const std::int64_t>(offsets), std::span<const std::int64_t>(conn));
  vp.add_cell_array("normal_force_N", std::span<const double>(fn), 1);
  vp.add_cell_array("stress_Pa", std::span<const double>(stress), 1);
  return vp;
}

/// A VTK time series of a run: each snapshot writes particles, contacts, cracks and walls
/// files (name_NNNNNN.vtp) and appends them to one .pvd per layer in `dir`.
class vtk_series {
 public:
  /// Where a restarted run continues a series: after `snapshots` files, keeping the .pvd
  /// entries up to `time_s` (later ones were written by the interrupted run after its checkpoint).
  struct resume_point {
    std::size_t snapshots = 0;
    double time_s = 0;
  };

  explicit vtk_series(std::filesystem::path dir, encoding enc = encoding::binary_appended)
      : vtk_series(std::move(dir), enc, nullptr) {}
  /// The series of an interrupted run, continued at `at` (io/checkpoint.hpp restarts).
  vtk_series(std::filesystem::path dir, resume_point at, encoding enc = encoding::binary_appended)
      : vtk_series(std::move(dir), enc, &at) {}

  template <class Sim>
  void write(const Sim& sim, double time) {
    char tag[32];
    std::snprintf(tag, sizeof tag, "_%06zu.vtp", count_++);
    auto put = [&](vtk_polydata vp, const char* name, pvd_writer& pvd) {
      vp.set_time(time);
      // the .vtp's own path (as the process sees it), which pvd_writer::add stores relative
      // to the .pvd's folder (dir_): a bare name would be taken relative to the working directory
      const std::string file = (dir_ / (std::string(name) + tag)).string();
      vp.write(file, enc_);
      pvd.add(time, file);
    };
    put(particles_polydata(sim), "particles", particles_);
    put(contacts_polydata(sim), "contacts", contacts_);
    put(cracks_polydata(sim), "cracks", cracks_);
    if (!sim.walls.empty()) put(walls_polydata(sim), "walls", walls_);
  }
  std::size_t snapshots() const { return count_; }

 private:
  vtk_series(std::filesystem::path dir, encoding enc, const resume_point* at)
      : dir_(std::move(dir)), enc_(enc),
        particles_(pvd_at("particles", at)), contacts_(pvd_at("contacts", at)),
        cracks_(pvd_at("cracks", at)), walls_(pvd_at("walls", at)), count_(at ? at->snapshots : 0) {}
  pvd_writer pvd_at(const char* name, const resume_point* at) const {
    const std::string path = (dir_ / (std::string(name) + ".pvd")).string();
    return at ? pvd_writer(path, pvd_options{.resume = true, .keep_until_s = at->time_s}) : pvd_writer(path);
  }

  std::filesystem::path dir_;
  encoding enc_;
  pvd_writer particles_, contacts_, cracks_, walls_;
  std::size_t count_ = 0;
};

/// CSVs for the plotting tools: particles.csv (x_m,y_m,radius_m), cracks.csv
/// (time_s,x_m,y_m,mode,x1_m,y1_m,x2_m,y2_m; mode = crack_mode 0 tensile, 1 shear under
/// compression, 2 shear on the tensile side), joints.csv (x1_m,y1_m,x2_m,y2_m per joint contact,
/// drawn across the contact like a crack).
template <class Sim>
void write_picture_csvs(const Sim& sim, const std::filesystem::path& dir) {
  {
    csv_writer w((dir / "particles.csv").string(), {"x_m", "y_m", "radius_m"});
    for (std::size_t i = 0; i < sim.particles.size(); ++i)
      w.row(double(sim.particles.position[i][0]), double(sim.particles.position[i][1]),
            double(sim.particles.radius[i]));
  }
  {
    csv_writer w((dir / "cracks.csv").string(), {"time_s", "x_m", "y_m", "mode", "x1_m", "y1_m", "x2_m", "y2_m"});
    for (const auto& e : sim.cracks.events) {
      const double nx = double(e.normal[0]), ny = double(e.normal[1]), h = 0.5 * double(e.size);
      const double x = double(e.position[0]), y = double(e.position[1]);
      w.row(double(e.time), x, y, double(mode_of(e)), x - ny * h, y + nx * h,
            x + ny * h, y - nx * h);
    }
  }
  {
    csv_writer w((dir / "joints.csv").string(), {"x1_m", "y1_m", "x2_m", "y2_m"});
    for (std::size_t c = 0; c < sim.joints.size(); ++c) {
      const auto [i, j] = sim.joints.pair[c];
      const auto k = sim.pair_kinematics(i, j, 0);
      const auto& nj = sim.joint_sets[sim.joint_set_of[c]].joint_normal;
      const double tx = double(-nj[1]), ty = double(nj[0]);
      const double h = double(std::min(sim.particles.radius[i], sim.particles.radius[j]));
      const double x = double(k.point[0]), y = double(k.point[1]);
      w.row(x - tx * h, y - ty * h, x + tx * h, y + ty * h);
    }
  }
}

}  // namespace hfdem::io
