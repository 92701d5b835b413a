// SPDX-License-Identifier: MIT
#include <doctest/doctest.h>

#include <hfdem/io/progress.hpp>

#include <cstdio>
#include <string>

using hfdem::io::progress_params;
using hfdem::io::progress_reporter;
using hfdem::io::progress_unit;

namespace {
std::string contents(std::FILE* f) {
  std::fflush(f);
  std::string s;
  std::rewind(f);
  int c;
  while ((c = std::fgetc(f)) != EOF) s += char(c);
  std::fseek(f, 0, SEEK_END);
  return s;
}
}  // namespace

TEST_CASE("progress: rate and time left follow from a fake clock") {
  double now = 100.0;
  std::FILE* f = std::tmpfile();
  REQUIRE(f);
  progress_reporter p({.total = 1000, .interval_s = 5.0, .stream = f, .terminal = false, .clock = [&] { return now; }});
  p.update(0, 0.0);
  now = 120.0;  // 250 steps in 20 s: 12.5 steps/s, 750 steps left -> 60 s
  const auto e = p.estimate(250, 1.0);
  CHECK(e.fraction == doctest::Approx(0.25));
  CHECK(e.elapsed_s == doctest::Approx(20.0));
  CHECK(e.rate == doctest::Approx(12.5));
  CHECK(e.eta_s == doctest::Approx(60.0));
  CHECK(p.estimate(1000, 4.0).eta_s == 0.0);
  CHECK(p.format(250, 1.0).find("left 1:00") != std::string::npos);
  CHECK(p.format(250, 1.0).find("25.0 %") != std::string::npos);

  // Plain mode: a line every interval_s, not more often.
  p.update(250, 1.0);  // 20 s since start >= 5 s: printed
  now = 122.0;
  p.update(300, 1.2);  // 2 s later: not printed
  now = 125.0;
  p.update(400, 1.6);  // 5 s after the last line: printed
  p.finish();
  const std::string out = contents(f);
  CHECK(std::count(out.begin(), out.end(), '\n') == 3);
  CHECK(out.find('\r') == std::string::npos);
  CHECK(out.find("step 250 ") != std::string::npos);
  CHECK(out.find("step 300 ") == std::string::npos);
  CHECK(out.find("step 400 ") != std::string::npos);
  std::fclose(f);
}

TEST_CASE("progress: simulated-time totals and a restart counted from the first update") {
  double now = 0.0;
  progress_reporter p({.total = 5000.0, .unit = progress_unit::simulated_seconds, .quiet = true,
                       .clock = [&] { return now; }});
  p.update(40000, 2000.0);  // restarted at 40 % done
  now = 30.0;               // 20 % of the run in 30 s, 40 % left -> 60 s
  const auto e = p.estimate(50000, 3000.0);
  CHECK(e.fraction == doctest::Approx(0.6));
  CHECK(e.rate == doctest::Approx(10000.0 / 30.0));
  CHECK(e.eta_s == doctest::Approx(60.0));
  CHECK(hfdem::io::format_duration(3723.4) == "1:02:03");
  CHECK(hfdem::io::format_duration(59.6) == "1:00");
  CHECK(hfdem::io::format_duration(std::nan("")) == "--:--");
}

TEST_CASE("progress: terminal mode redraws one line, quiet prints nothing") {
  double now = 0.0;
  std::FILE* f = std::tmpfile();
  progress_reporter t({.total = 10, .redraw_s = 1.0, .stream = f, .terminal = true, .clock = [&] { return now; }});
  for (int i = 1; i <= 10; ++i) {
    now = i;
    t.update(i, 0.1 * i);
  }
  t.finish();
  t.finish();
  const std::string out = contents(f);
  CHECK(std::count(out.begin(), out.end(), '\r') == 11);
  CHECK(std::count(out.begin(), out.end(), '\n') == 1);
  CHECK(out.back() == '\n');
  std::fclose(f);

  std::FILE* q = std::tmpfile();
  progress_reporter s({.total = 10, .quiet = true, .stream = q, .terminal = false, .clock = [&] { return now; }});
  for (int i = 0; i < 10; ++i) { now += 100; s.update(i, i); }
  s.finish();
  CHECK(contents(q).empty());
  std::fclose(q);

  CHECK_THROWS_WITH_AS(progress_reporter({.total = 0}), doctest::Contains("'total'"), hfdem::invalid_parameter);
  CHECK_THROWS_WITH_AS(progress_reporter({.total = 1, .interval_s = -1}), doctest::Contains("'interval_s'"),
                       hfdem::invalid_parameter);
  const char* argv[] = {"ex", "--seed", "3", "--quiet"};
  CHECK(hfdem::io::quiet_requested(4, argv));
  CHECK_FALSE(hfdem::io::quiet_requested(3, argv));
}
