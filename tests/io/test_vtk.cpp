// SPDX-License-Identifier: MIT
#include <doctest/doctest.h>

#include <hfdem/core/scalar.hpp>
#include <hfdem/io/pvd.hpp>
#include <hfdem/io/vtk.hpp>

#include "io_test_util.hpp"

#include <cstdint>
#include <cstring>

using hfdem::io::encoding;
using hfdem::io::vtk_polydata;

namespace {
std::vector<unsigned char> b64decode(std::string_view s) {
  auto val = [](char c) -> int {
    if (c >= 'A' && c <= 'Z') return c - 'A';
    if (c >= 'a' && c <= 'z') return c - 'a' + 26;
    if (c >= '0' && c <= '9') return c - '0' + 52;
    return c == '+' ? 62 : 63;
  };
  std::vector<unsigned char> out;
  for (std::size_t i = 0; i + 4 <= s.size(); i += 4) {
    const unsigned v = (val(s[i]) << 18) | (val(s[i + 1]) << 12) | ((s[i + 2] == '=' ? 0 : val(s[i + 2])) << 6) |
                       (s[i + 3] == '=' ? 0 : val(s[i + 3]));
    out.push_back((v >> 16) & 255);
    if (s[i + 2] != '=') out.push_back((v >> 8) & 255);
    if (s[i + 3] != '=') out.push_back(v & 255);
  }
  return out;
}
// Decodes the appended block of the DataArray called `name` (first match) from a .vtp text.
template <class T>
std::vector<T> appended_array(const std::string& vtp, const std::string& name) {
  const auto tag = vtp.find("Name=\"" + name + "\"");
  REQUIRE(tag != std::string::npos);
  const auto off_at = vtp.find("offset=\"", tag) + 8;
  const std::size_t offset = std::stoul(vtp.substr(off_at));
  const auto base = vtp.find('_', vtp.find("<AppendedData")) + 1;
  const auto head = b64decode(std::string_view(vtp).substr(base + offset, 12));
  std::uint64_t nbytes = 0;
  std::memcpy(&nbytes, head.data(), 8);
  const auto data = b64decode(std::string_view(vtp).substr(base + offset + 12, 4 * ((nbytes + 2) / 3)));
  REQUIRE(data.size() == nbytes);
  std::vector<T> out(nbytes / sizeof(T));
  std::memcpy(out.data(), data.data(), nbytes);
  return out;
}
}  // namespace

TEST_CASE("vtk: appended base64 arrays decode to the written values at the declared offsets") {
  vtk_polydata pd;
  const std::vector<hfdem::vec<hfdem::dim2>> pos = {{0.0, 0.0}, {1.5e-3, 0.0}, {0.0, 2.5e-3}, {1.0, -1.0}};
  pd.set_points(pos);
  pd.set_verts_all();
  pd.set_line_segments(std::vector<int>{0, 1, 1, 2});
  pd.add_point_array("radius_m", std::vector<double>{1e-3, 2e-3, 3e-3, 4e-3});
  pd.add_point_array("id", std::vector<std::int64_t>{10, 11, 12, -13});
  pd.add_point_array("state", std::vector<std::uint8_t>{0, 1, 255, 7});
  pd.add_point_array("f32", std::vector<float>{0.5f, 1.25f, -2.0f, 3.0f});
  pd.add_cell_array("normal_force_N", std::vector<double>{0, 0, 0, 0, 5.5, -6.5});  // 4 verts + 2 lines
  pd.add_cell_array("bond_state", std::vector<std::int32_t>{0, 0, 0, 0, 1, 2});
  pd.set_time(12.5);
  CHECK(pd.number_of_cells() == 6);
  const std::string x = pd.to_string();
  CHECK(x.find("NumberOfPoints=\"4\" NumberOfVerts=\"4\" NumberOfLines=\"2\"") != std::string::npos);
  CHECK(x.find("header_type=\"UInt64\"") != std::string::npos);
  CHECK(appended_array<double>(x, "Points") ==
        std::vector<double>{0, 0, 0, 1.5e-3, 0, 0, 0, 2.5e-3, 0, 1, -1, 0});  // z = 0 added
  CHECK(appended_array<double>(x, "radius_m") == std::vector<double>{1e-3, 2e-3, 3e-3, 4e-3});
  CHECK(appended_array<std::int64_t>(x, "id") == std::vector<std::int64_t>{10, 11, 12, -13});
  CHECK(appended_array<std::uint8_t>(x, "state") == std::vector<std::uint8_t>{0, 1, 255, 7});
  CHECK(appended_array<float>(x, "f32") == std::vector<float>{0.5f, 1.25f, -2.0f, 3.0f});
  CHECK(appended_array<std::int32_t>(x, "bond_state") == std::vector<std::int32_t>{0, 0, 0, 0, 1, 2});
  CHECK(appended_array<double>(x, "TimeValue") == std::vector<double>{12.5});
  // Verts come first in the file, so the first "connectivity"/"offsets" are the verts'.
  CHECK(appended_array<std::int64_t>(x, "connectivity") == std::vector<std::int64_t>{0, 1, 2, 3});
  CHECK(appended_array<std::int64_t>(x, "offsets") == std::vector<std::int64_t>{1, 2, 3, 4});
}

TEST_CASE("vtk: ascii output holds the values as text") {
  vtk_polydata pd;
  pd.set_points(std::vector<double>{0.0, 1.0}, std::vector<double>{2.0, 3.0});
  pd.set_line_segments(std::vector<std::size_t>{0, 1});
  pd.add_cell_array("aperture_m", std::vector<double>{1e-6});
  pd.add_point_array("v", std::vector<double>{1, 2, 3, 4, 5, 6}, 3);
  const std::string x = pd.to_string(encoding::ascii);
  CHECK(x.find("AppendedData") == std::string::npos);
  CHECK(x.find("0 2 0 1 3 0") != std::string::npos);  // points with z = 0
  CHECK(x.find("1e-06") != std::string::npos);
  CHECK(x.find("Name=\"v\" NumberOfComponents=\"3\" format=\"ascii\"") != std::string::npos);
}

TEST_CASE("vtk: inconsistent input is refused naming the problem") {
  vtk_polydata pd;
  CHECK_THROWS_WITH_AS(pd.set_verts_all(), doctest::Contains("points"), hfdem::invalid_parameter);
  pd.set_points(std::vector<double>{0, 0, 1, 0, 1, 1}, 2);
  CHECK(pd.number_of_points() == 3);
  CHECK_THROWS_WITH_AS(pd.set_points(std::vector<double>{0, 0, 1}, 2), doctest::Contains("'coords'"),
                       hfdem::invalid_parameter);
  CHECK_THROWS_WITH_AS(pd.set_points(std::vector<double>{0}, 4), doctest::Contains("'dim'"), hfdem::invalid_parameter);
  CHECK_THROWS_WITH_AS(pd.add_point_array("r", std::vector<double>{1, 2}), doctest::Contains("2 tuples for 3 points"),
                       hfdem::invalid_parameter);
  pd.add_point_array("r", std::vector<double>{1, 2, 3});
  CHECK_THROWS_WITH_AS(pd.add_point_array("r", std::vector<double>{1, 2, 3}), doctest::Contains("twice"),
                       hfdem::invalid_parameter);
  CHECK_THROWS_WITH_AS(pd.add_point_array("", std::vector<double>{1, 2, 3}), doctest::Contains("'name'"),
                       hfdem::invalid_parameter);
  CHECK_THROWS_WITH_AS(pd.add_point_array("t", std::vector<double>(30), 10), doctest::Contains("'ncomp'"),
                       hfdem::invalid_parameter);
  CHECK_THROWS_WITH_AS(pd.set_line_segments(std::vector<int>{0, 3}), doctest::Contains("outside [0, 3)"),
                       hfdem::invalid_parameter);
  CHECK_THROWS_WITH_AS(pd.set_polys(std::vector<int>{3, 2}, std::vector<int>{0, 1, 2}),
                       doctest::Contains("increase"), hfdem::invalid_parameter);
  pd.set_polys(std::vector<int>{3}, std::vector<int>{0, 1, 2});
  pd.add_cell_array("pressure_Pa", std::vector<double>{1, 2});
  CHECK_THROWS_WITH_AS((void)pd.to_string(), doctest::Contains("2 tuples for 1 cells"), hfdem::invalid_parameter);
}

TEST_CASE("pvd: the collection is rewritten whole after every entry and resumes after a restart") {
  hfdem_test::scratch_dir d("pvd");
  const std::string pvd = d / "run.pvd";
  {
    hfdem::io::pvd_writer w(pvd);
    CHECK(hfdem_test::slurp(pvd).find("<Collection>\n  </Collection>") != std::string::npos);
    for (int i = 0; i < 3; ++i) {
      const std::string f = d / ("particles_" + std::to_string(i) + ".vtp");
      w.add(100.0 * i + 0.5, f);
      const std::string text = hfdem_test::slurp(pvd);
      CHECK(text.find("</VTKFile>") != std::string::npos);  // always complete
      CHECK(text.find("file=\"particles_" + std::to_string(i) + ".vtp\"") != std::string::npos);  // relative
    }
    CHECK(hfdem_test::slurp(pvd).find("timestep=\"200.5\"") != std::string::npos);
    CHECK_THROWS_WITH_AS(w.add(std::nan(""), "x.vtp"), doctest::Contains("'time'"), hfdem::invalid_parameter);
  }
  hfdem::io::pvd_writer r(pvd, {.resume = true, .keep_until_s = 150.0});
  REQUIRE(r.entries().size() == 2);
  CHECK(r.entries()[1].time == 100.5);
  CHECK(r.entries()[1].file == "particles_1.vtp");
  CHECK(hfdem_test::slurp(pvd).find("particles_2.vtp") == std::string::npos);
}
