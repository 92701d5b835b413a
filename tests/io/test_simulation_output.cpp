// SPDX-License-Identifier: MIT
// The simulation adaptors write VTK layers whose declared sizes match the simulation, and
// the picture CSVs the plotting tool reads.
#include <doctest/doctest.h>
#include <hfdem/io/simulation_output.hpp>
#include <hfdem/model/simulation.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>

using namespace hfdem;

namespace {
std::string slurp(const std::filesystem::path& p) {
  std::ifstream f(p);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}
std::string attr(const std::string& xml, const std::string& name) {
  const auto k = xml.find(name + "=\"");
  if (k == std::string::npos) return {};
  const auto b = k + name.size() + 2;
  return xml.substr(b, xml.find('"', b) - b);
}
}  // namespace

TEST_CASE("simulation VTK layers and picture CSVs carry the simulation's sizes") {
  simulation<default_policies<dim2, double>> sim;
  sim.settings.contact.contact = {.emod = 1e9, .kratio = 1.5};
  sim.settings.contact.bond = {.pb_emod = 1e9, .pb_ten = 1e6, .pb_coh = 1e6, .pb_fa = 30};
  const double r = 1e-3;
  for (int i = 0; i < 5; ++i) sim.particles.add({2 * r * i, 0.0}, r, 2650);
  sim.add_wall(boundary::segment<double>({-r, -r}, {10 * r, -r}, "bottom"));
  rng g(1);
  REQUIRE(sim.install_bonds(g, 1e-9) == 4);
  sim.run(3);
  const auto dir = std::filesystem::temp_directory_path() / "hfdem_simout";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  io::vtk_series series(dir, io::encoding::ascii);
  series.write(sim, 0.0);
  series.write(sim, 1.0);
  CHECK(series.snapshots() == 2);
  const auto particles = slurp(dir / "particles_000001.vtp");
  CHECK(attr(particles, "NumberOfPoints") == "5");
  CHECK(particles.find("Name=\"stress_Pa\" NumberOfComponents=\"9\"") != std::string::npos);
  const auto contacts = slurp(dir / "contacts_000001.vtp");
  CHECK(attr(contacts, "NumberOfLines") == "4");  // the four bonds
  const auto walls = slurp(dir / "walls_000000.vtp");
  CHECK(attr(walls, "NumberOfLines") == "1");
  const auto pvd = slurp(dir / "particles.pvd");
  // entries are relative to the .pvd's own folder (the .vtp files sit beside it), whatever
  // the working directory is
  CHECK(pvd.find("file=\"particles_000001.vtp\"") != std::string::npos);
  CHECK(pvd.find("..") == std::string::npos);
  io::write_picture_csvs(sim, dir);
  const auto table = io::read_csv((dir / "particles.csv").string());
  REQUIRE(table.columns.size() == 3);
  CHECK(table.columns[2].size() == 5);
  CHECK(table.columns[2][0] == doctest::Approx(r));
  std::filesystem::remove_all(dir);
}
