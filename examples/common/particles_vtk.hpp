// SPDX-License-Identifier: MIT
/// \file Example helper: write the particles of a 2D simulation as a VTK PolyData file (one
/// vertex per disc) with PointData radius [m], velocity [m/s], displacement [m] and id, using
/// hfdem/io/vtk.hpp. Open in ParaView; "Point Gaussian" with scale array radius draws the discs.
#pragma once
#include <hfdem/io/vtk.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace hfdem::examples {

template <class Sim>
void write_particles_vtp(const Sim& sim, const std::string& path) {
  const auto& ps = sim.particles;
  io::vtk_polydata vtp;
  vtp.set_points(ps.position);
  vtp.set_verts_all();
  std::vector<double> radius(ps.radius.begin(), ps.radius.end());
  vtp.add_point_array("radius", radius);
  vtp.add_point_vectors("velocity", std::span(ps.velocity.data(), ps.velocity.size()));
  std::vector<typename Sim::vec_t> disp(ps.size());
  for (std::size_t i = 0; i < ps.size(); ++i) disp[i] = ps.displacement(i);
  vtp.add_point_vectors("displacement", std::span<const typename Sim::vec_t>(disp));
  std::vector<std::uint32_t> id(ps.id.begin(), ps.id.end());
  vtp.add_point_array("id", id);
  vtp.set_time(double(sim.time));
  vtp.write(path);
}

}  // namespace hfdem::examples
