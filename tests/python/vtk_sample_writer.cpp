// SPDX-License-Identifier: MIT
// Writes a small set of .vtp/.pvd/.csv/.json files with values given by closed formulas, for
// check_vtp.py to read back with Python's standard library (xml.etree, base64, csv, json).
// Usage: io_vtk_sample_writer OUTDIR
#include <hfdem/core/scalar.hpp>
#include <hfdem/io/csv.hpp>
#include <hfdem/io/pvd.hpp>
#include <hfdem/io/vtk.hpp>

#include <cstdint>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "json_output.hpp"

using example_json::json;
using example_json::write_json_atomic;

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s OUTDIR\n", argv[0]);
    return 2;
  }
  const std::string dir = argv[1];
  constexpr int n = 7;
  std::vector<hfdem::vec<hfdem::dim2>> pos;
  std::vector<hfdem::vec<hfdem::dim2>> vel;
  std::vector<double> radius;
  std::vector<std::int64_t> id;
  std::vector<std::uint8_t> state;
  std::vector<float> f32;
  std::vector<std::int32_t> pairs;
  for (int i = 0; i < n; ++i) {
    pos.push_back({0.001 * i, 0.5 - 0.01 * i * i});
    vel.push_back({0.1 * i, -0.1 * i});
    radius.push_back(1e-4 * (i + 1));
    id.push_back(1000 + i);
    state.push_back(std::uint8_t(i % 3));
    f32.push_back(float(i) / 4.0f);
    if (i + 1 < n) { pairs.push_back(i); pairs.push_back(i + 1); }
  }
  std::vector<double> fn(n + (n - 1), 0.0);  // verts first, then lines
  for (int k = 0; k < n - 1; ++k) fn[n + k] = 1.5 * k;

  hfdem::io::vtk_polydata pd;
  pd.set_points(pos);
  pd.set_verts_all();
  pd.set_line_segments(pairs);
  pd.add_point_array("radius_m", radius);
  pd.add_point_vectors("velocity_m_per_s", std::span<const hfdem::vec<hfdem::dim2>>(vel));
  pd.add_point_array("id", id);
  pd.add_point_array("state", state);
  pd.add_point_array("f32", f32);
  pd.add_cell_array("normal_force_N", fn);
  pd.set_time(2.5);
  pd.write(dir + "/sample_appended.vtp");
  pd.write(dir + "/sample_ascii.vtp", hfdem::io::encoding::ascii);

  hfdem::io::vtk_polydata dom;  // one pore domain polygon
  dom.set_points(std::vector<double>{0, 0, 1e-3, 0, 1e-3, 1e-3, 0, 1e-3}, 2);
  dom.set_polys(std::vector<int>{4}, std::vector<int>{0, 1, 2, 3});
  dom.add_cell_array("pressure_Pa", std::vector<double>{2.5e6});
  dom.add_cell_array("area_m2", std::vector<double>{1e-6});
  dom.write(dir + "/domains.vtp");

  hfdem::io::pvd_writer pvd(dir + "/run.pvd");
  pvd.add(0.0, dir + "/sample_appended.vtp");
  pvd.add(2.5, dir + "/sample_ascii.vtp");

  {
    hfdem::io::csv_writer w(dir + "/history.csv", {"time_s", "wellbore_pressure_MPa"});
    for (int i = 0; i < 10; ++i) w.row(0.1 * i, 1.0 / (i + 1));
  }
  json s;
  s["label"] = "sample \"run\"\n";
  s["breakdown_pressure_MPa"] = 1.0 / 3.0;
  s["nan_value"] = std::numeric_limits<double>::quiet_NaN();
  s["seeds"] = json(std::vector<int>{1, 2, 3});
  write_json_atomic(dir + "/summary.json", s);
  return 0;
}
