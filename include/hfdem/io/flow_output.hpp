// SPDX-License-Identifier: MIT
/// \file VTK layers of the pore-flow network (docs/outputs.md): pore domains as polygons
/// through their disc centres (pressure, pore area, polygon area, held and wellbore flags) and
/// pipes as lines between the discs of their contact (aperture, conductance, flow rate), plus
/// the domains CSV the specimen picture reads (centroid, pressure). Templates on the coupling
/// type (flow::coupled_flow), so this header does not include flow/.
#pragma once
#include <hfdem/io/csv.hpp>
#include <hfdem/io/vtk.hpp>

#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace hfdem::io {

/// Pore domains: one polygon per domain.
template <class Sim, class Coupling>
vtk_polydata domains_polydata(const Sim& sim, const Coupling& cf) {
  const auto& net = cf.network();
  const auto& st = cf.state();
  std::span<const typename Sim::vec_t> x(sim.particles.position);
  vtk_polydata vtp;
  vtp.set_points(sim.particles.position);
  std::vector<std::int64_t> off, conn;
  std::vector<double> p, area, poly;
  std::vector<std::uint8_t> held, well;
  for (std::size_t d = 0; d < net.num_domains(); ++d) {
    for (std::size_t v : net.domain_cycle(d)) conn.push_back(std::int64_t(v));
    off.push_back(std::int64_t(conn.size()));
    p.push_back(double(st.pressure[d]));
    area.push_back(double(net.volume(d) / net.thickness()));
    poly.push_back(double(net.signed_area(net.domain_face(d), x)));
    held.push_back(st.fixed[d]);
    well.push_back(d == net.wellbore() ? 1 : 0);
  }
  vtp.set_polys(off, conn);
  vtp.add_cell_array("pressure_Pa", p);
  vtp.add_cell_array("pore_area_m2", area);
  vtp.add_cell_array("polygon_area_m2", poly);
  vtp.add_cell_array("held", held);
  vtp.add_cell_array("wellbore", well);
  vtp.set_time(double(cf.flow_time()));
  return vtp;
}

/// Pipes: one line per pipe between the two discs of its contact.
template <class Sim, class Coupling>
vtk_polydata pipes_polydata(const Sim& sim, const Coupling& cf) {
  const auto& net = cf.network();
  const auto& st = cf.state();
  vtk_polydata vtp;
  vtp.set_points(sim.particles.position);
  std::vector<std::int64_t> off, conn;
  std::vector<double> w, c, q;
  std::vector<std::uint8_t> boundary;
  const auto pipes = net.pipes();
  for (std::size_t k = 0; k < pipes.size(); ++k) {
    conn.push_back(std::int64_t(pipes[k].i));
    conn.push_back(std::int64_t(pipes[k].j));
    off.push_back(std::int64_t(conn.size()));
    w.push_back(double(st.aperture[k]));
    c.push_back(double(st.conductance[k]));
    q.push_back(double(st.flow_rate[k]));
    boundary.push_back(pipes[k].to_reservoir ? 1 : 0);
  }
  vtp.set_lines(off, conn);
  vtp.add_cell_array("aperture_m", w);
  vtp.add_cell_array("conductance_m3_per_s_Pa", c);
  vtp.add_cell_array("flow_rate_m3_per_s", q);
  vtp.add_cell_array("to_boundary", boundary);
  vtp.set_time(double(cf.flow_time()));
  return vtp;
}

/// domains.csv for the specimen picture: centroid x_m, y_m and pressure_Pa of every domain.
template <class Sim, class Coupling>
void write_domains_csv(const std::string& path, const Sim& sim, const Coupling& cf) {
  const auto& net = cf.network();
  csv_writer out(path, {"x_m", "y_m", "pressure_Pa"});
  for (std::size_t d = 0; d < net.num_domains(); ++d) {
    double cx = 0, cy = 0;
    const auto cyc = net.domain_cycle(d);
    for (std::size_t v : cyc) {
      cx += double(sim.particles.position[v][0]);
      cy += double(sim.particles.position[v][1]);
    }
    const double n = cyc.empty() ? 1.0 : double(cyc.size());
    out.row(cx / n, cy / n, double(cf.state().pressure[d]));
  }
}

}  // namespace hfdem::io
