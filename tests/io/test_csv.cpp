// SPDX-License-Identifier: MIT
#include <doctest/doctest.h>

#include <hfdem/io/csv.hpp>

#include "io_test_util.hpp"

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>

using hfdem::io::csv_options;
using hfdem::io::csv_writer;
using hfdem::io::read_csv;

TEST_CASE("csv: a round trip gives bit-identical doubles and exact integers") {
  hfdem_test::scratch_dir d("csv");
  const std::string path = d / "history.csv";
  std::mt19937_64 gen(11);
  std::vector<std::vector<double>> rows;
  {
    csv_writer w(path, {"time_s", "wellbore_pressure_MPa", "cracks"});
    for (int i = 0; i < 500; ++i) {
      double x = 0;
      do x = std::bit_cast<double>(gen()); while (!std::isfinite(x));
      const std::vector<double> r = {i * 0.1, x, double(i * 7)};
      rows.push_back(r);
      if (i % 2 == 0) w.row(std::span<const double>(r));
      else w.row(r[0], r[1], std::int64_t(i * 7));  // integers written as integers
    }
    w.row(std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(), -0.0);
    CHECK(w.rows_written() == 501);
  }
  const auto t = read_csv(path);
  REQUIRE(t.header == std::vector<std::string>{"time_s", "wellbore_pressure_MPa", "cracks"});
  REQUIRE(t.rows() == 501);
  for (std::size_t i = 0; i < 500; ++i)
    for (std::size_t c = 0; c < 3; ++c)
      CHECK(std::bit_cast<std::uint64_t>(t.columns[c][i]) == std::bit_cast<std::uint64_t>(rows[i][c]));
  CHECK(std::isnan(t.column("time_s")[500]));
  CHECK(t.column("wellbore_pressure_MPa")[500] == std::numeric_limits<double>::infinity());
  CHECK(std::signbit(t.column("cracks")[500]));
  const std::string text = hfdem_test::slurp(path);
  CHECK(text.rfind("time_s,wellbore_pressure_MPa,cracks\n0,", 0) == 0);
  CHECK(text.find("\n0.1,") != std::string::npos);  // shortest form, not 0.10000000000000001
  CHECK(text.find(",7\n") != std::string::npos);
  CHECK_THROWS_WITH_AS(t.column("nope"), doctest::Contains("time_s,wellbore_pressure_MPa,cracks"),
                       hfdem::invalid_parameter);
}

TEST_CASE("csv: rows reach the disk every N rows or T seconds, never later") {
  hfdem_test::scratch_dir d("csvflush");
  const std::string path = d / "h.csv";
  double now = 0.0;
  csv_writer w(path, {"a_s", "b_m"},
               csv_options{.flush_every_rows = 4, .flush_every_seconds = 10.0, .clock = [&] { return now; }});
  auto lines_on_disk = [&] {
    const std::string s = hfdem_test::slurp(path);
    return std::count(s.begin(), s.end(), '\n');
  };
  CHECK(lines_on_disk() == 1);  // the header at once
  for (int i = 0; i < 3; ++i) w.row(i, 2.0 * i);
  CHECK(lines_on_disk() == 1);  // buffered: 3 < 4 rows, 0 s < 10 s
  w.row(3, 6.0);
  CHECK(lines_on_disk() == 5);  // 4th row: flushed
  w.row(4, 8.0);
  now = 9.9;
  w.row(5, 10.0);
  CHECK(lines_on_disk() == 5);
  now = 10.0;
  w.row(6, 12.0);
  CHECK(lines_on_disk() == 8);  // 10 s since the last flush
  w.close();
  CHECK(read_csv(path).rows() == 7);
  CHECK_THROWS_AS(w.row(7, 1.0), hfdem::io::io_error);
}

TEST_CASE("csv: append continues a file with the same header and cuts a partial last line") {
  hfdem_test::scratch_dir d("csvappend");
  const std::string path = d / "h.csv";
  { csv_writer w(path, {"t_s", "p_Pa"}); w.row(0.0, 1.0); w.row(1.0, 2.0); }
  { std::FILE* f = std::fopen(path.c_str(), "ab"); std::fputs("2,3.00", f); std::fclose(f); }  // crash mid-row
  { csv_writer w(path, {"t_s", "p_Pa"}, csv_options{.append = true}); w.row(2.0, 5.0); }
  const auto t = read_csv(path);
  REQUIRE(t.rows() == 3);
  CHECK(t.column("p_Pa") == std::vector<double>{1.0, 2.0, 5.0});
  CHECK_THROWS_WITH_AS(csv_writer(path, {"t_s", "q_Pa"}, csv_options{.append = true}),
                       doctest::Contains("differs"), hfdem::io::io_error);
}

TEST_CASE("csv: bad columns, rows and files are refused with the parameter named") {
  hfdem_test::scratch_dir d("csvbad");
  CHECK_THROWS_WITH_AS(csv_writer(d / "a.csv", {}), doctest::Contains("'columns'"), hfdem::invalid_parameter);
  CHECK_THROWS_WITH_AS(csv_writer(d / "a.csv", {"t_s", ""}), doctest::Contains("'columns'"), hfdem::invalid_parameter);
  CHECK_THROWS_WITH_AS(csv_writer(d / "a.csv", {"t_s", "t_s"}), doctest::Contains("repeats"), hfdem::invalid_parameter);
  CHECK_THROWS_WITH_AS(csv_writer(d / "a.csv", {"a,b"}), doctest::Contains("comma"), hfdem::invalid_parameter);
  CHECK_THROWS_WITH_AS(csv_writer(d / "a.csv", {"a"}, csv_options{.flush_every_seconds = -1}),
                       doctest::Contains("flush_every_seconds"), hfdem::invalid_parameter);
  CHECK_THROWS_AS(csv_writer(d / "no/such/dir/a.csv", {"a"}), hfdem::io::io_error);
  csv_writer w(d / "b.csv", {"x_m", "y_m"});
  CHECK_THROWS_WITH_AS(w.row(1.0), doctest::Contains("'row' has 1 values for the 2 columns"),
                       hfdem::invalid_parameter);
  hfdem_test::spit(d / "c.csv", "x_m,y_m\n1,2\n3,abc\n");
  CHECK_THROWS_WITH_AS(read_csv(d / "c.csv"), doctest::Contains("line 3 column 2 ('y_m'): 'abc'"),
                       hfdem::invalid_parameter);
  hfdem_test::spit(d / "e.csv", "x_m,y_m\r\n1, 2\r\n4\r\n");
  CHECK_THROWS_WITH_AS(read_csv(d / "e.csv"), doctest::Contains("line 3 has 1 fields"), hfdem::invalid_parameter);
}
