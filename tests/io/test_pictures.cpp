// SPDX-License-Identifier: MIT
#include <doctest/doctest.h>

#include <hfdem/io/pictures.hpp>

#include "io_test_util.hpp"

TEST_CASE("pictures: a missing Python is reported, not fatal, a present one makes the PNG") {
  hfdem_test::scratch_dir d("pic");
  const std::string out = d / "p.png";
  const std::string data = std::string(HFDEM_SOURCE_DIR) + "/tests/python/data/pressure.csv";
  CHECK_FALSE(hfdem::io::make_picture({"pressure-time", data, "--out", out},
                                      {.python = "/nonexistent/python3", .quiet = true}));
  CHECK_FALSE(std::filesystem::exists(out));
  CHECK(hfdem::io::detail::shell_quote("it's") == "'it'\\''s'");
  if (!hfdem::io::python_has_matplotlib(HFDEM_PYTHON)) return;  // nothing more to check here
  CHECK(hfdem::io::make_picture({"pressure-time", data, "--out", out}, {.quiet = true}));
  const std::string png = hfdem_test::slurp(out);
  REQUIRE(png.size() > 24);
  auto be32 = [&](std::size_t at) {
    return (unsigned(static_cast<unsigned char>(png[at])) << 24) | (unsigned(static_cast<unsigned char>(png[at + 1])) << 16) |
           (unsigned(static_cast<unsigned char>(png[at + 2])) << 8) | unsigned(static_cast<unsigned char>(png[at + 3]));
  };
  CHECK(png.substr(12, 4) == "IHDR");
  CHECK(be32(16) == 800);  // hfdem_plots.FIGURE_SIZES["pressure-time"]
  CHECK(be32(20) == 600);
}
