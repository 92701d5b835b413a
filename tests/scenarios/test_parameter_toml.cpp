// SPDX-License-Identifier: MIT
// The examples' TOML parameter files (examples/common/parameter_toml.hpp, toml++): aperture.toml
// read back equals what calibrate_permeability computed, bit for bit; a defect in any file
// names the file, the line and the key.
#include <doctest/doctest.h>
#include "support/invalid_input.hpp"

#include "parameter_toml.hpp"  // examples/common

#include <bit>
#include <cmath>
#include <cstdint>
#include <random>
#include <string>

using namespace example_params;
using hfdem::test::message_of;

namespace {
bool same_bits(double a, double b) { return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b); }
}  // namespace

TEST_CASE("parameter file: aperture.toml read back equals the computed values bit for bit") {
  std::mt19937_64 gen(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int i = 0; i < 200; ++i) {
    aperture_record a;
    a.material = "sandstone2";
    // values with no short decimal form, over the ranges a calibration produces
    a.law.residual_aperture = 1e-7 * (1 + 99 * u(gen));   // w0 [m]
    a.law.half_closure_force = 1e-2 * (1 + 999 * u(gen));  // F0 [N]
    a.law.tension_multiplier = u(gen);                     // m_w [-] in [0, 1]
    a.target_md = 0.02 / 3;
    a.measured_md = a.target_md * (1 + 1e-3 * u(gen));
    a.r_min = 1.0 / 3.0 * 1e-3;
    a.side = 0.1;
    a.sigma_x = 13.79e6 + u(gen);
    a.sigma_y = 6.89e6 + u(gen);
    a.seed = gen();  // up to 2^64 - 1: refused above 2^63 - 1, TOML integers are signed 64-bit
    if (a.seed > std::uint64_t(INT64_MAX)) {
      CHECK(message_of([&] { (void)aperture_toml(a); }).find("seed") != std::string::npos);
      a.seed >>= 1;
    }
    const std::string text = aperture_toml(a);
    const parameter_file f = parse_parameter_file(text, "aperture.toml");
    const auto law = aperture_from(f);
    CAPTURE(text);
    CHECK(same_bits(law.residual_aperture, a.law.residual_aperture));
    CHECK(same_bits(law.half_closure_force, a.law.half_closure_force));
    CHECK(same_bits(law.tension_multiplier, a.law.tension_multiplier));
    CHECK(same_bits(f.number("target_md"), a.target_md));
    CHECK(same_bits(f.number("measured_md"), a.measured_md));
    CHECK(same_bits(f.number("r_min"), a.r_min));
    CHECK(same_bits(f.number("side"), a.side));
    CHECK(same_bits(f.number("sigma_x"), a.sigma_x));
    CHECK(same_bits(f.number("sigma_y"), a.sigma_y));
    CHECK(f.find("seed")->value<std::int64_t>() == std::int64_t(a.seed));
    CHECK(f.text("material") == "sandstone2");
  }
  // the shortest form: a round figure reads as it was computed
  aperture_record round;
  round.side = 0.05;
  round.law = {.residual_aperture = 3.6e-6, .half_closure_force = 72.9, .tension_multiplier = 1};
  const std::string text = aperture_toml(round);
  CHECK(text.find("\nside = 0.05\n") != std::string::npos);
  CHECK(text.find("\nresidual_aperture = 3.6e-06\n") != std::string::npos);
  // a file without [aperture], or with a law out of range, is refused naming it
  CHECK(message_of([] { (void)aperture_from(parse_parameter_file("material = \"mortar\"\n", "a.toml")); })
            .find("[aperture]") != std::string::npos);
  const std::string neg = message_of([] {
    (void)aperture_from(parse_parameter_file("[aperture]\nresidual_aperture = -1e-6\nhalf_closure_force = 1\n", "a.toml"));
  });
  CHECK(neg.find("residual_aperture") != std::string::npos);
  CHECK(neg.find("a.toml") != std::string::npos);
}

TEST_CASE("parameter file: duplicates, wrong types and unknown keys name the file, line and key") {
  const std::string head = "material = \"mortar\"\n[targets]\nE_GPa = 27.7\nnu = 0.2\nUCS_MPa = 79.5\n"
                           "cohesion_MPa = 17.4\nfriction_deg = 44.3\n";
  auto err = [](const std::string& text) {
    return message_of([&] { (void)targets_from(parse_parameter_file(text, "t.toml")); });
  };
  CHECK_NOTHROW((void)targets_from(parse_parameter_file(head, "t.toml")));
  // a key given twice: toml++'s error at the second one, with its line and key
  const std::string twice = err(head + "nu = 0.25\n");
  CHECK(twice.find("t.toml line 8") != std::string::npos);
  CHECK(twice.find("targets.nu") != std::string::npos);
  // a string where a number belongs
  const std::string str = err("material = \"mortar\"\n[targets]\nE_GPa = \"27.7\"\n");
  CHECK(str.find("targets.E_GPa") != std::string::npos);
  CHECK(str.find("t.toml line 3") != std::string::npos);
  CHECK(str.find("not the string") != std::string::npos);
  // a misspelt optional key is not silently ignored
  const std::string typo = err(head + "tensile_Mpa = 3\n");
  CHECK(typo.find("targets.tensile_Mpa") != std::string::npos);
  CHECK(typo.find("t.toml line 8") != std::string::npos);
  CHECK(typo.find("not a known key") != std::string::npos);
  // a value out of range: the range error, then where the value is
  const std::string range = err("material = \"mortar\"\n[targets]\nE_GPa = 27.7\nnu = 0.7\n");
  CHECK(range.find("targets.nu") != std::string::npos);
  CHECK(range.find("0.7") != std::string::npos);
  CHECK(range.find("t.toml line 4") != std::string::npos);
  // a material name that is not a string
  CHECK(err("material = 3\n").find("must be a string") != std::string::npos);
  // a material file: a micro-parameter given as an array
  const std::string arr =
      message_of([] { (void)material_from(parse_parameter_file("material = \"mortar\"\n[micro]\nemod = [1e9]\n", "m.toml")); });
  CHECK(arr.find("micro.emod") != std::string::npos);
  CHECK(arr.find("an array") != std::string::npos);
}

TEST_CASE("TOML check before toml++: a table header without a key is refused with line and column") {
  using example_toml::require_ascii;
  // '[' then a character that cannot start a key (toml++ 3.3.0 asserts in parse_key on it)
  for (const char* bad : {"[ = \"mortar\"\n", "a = 1\n  [[ +x]]\n", "[\t#]\n", "[\r\n"}) {
    const std::string m = message_of([&] { require_ascii(bad, "f.toml"); });
    CHECK_MESSAGE(m.find("a table header needs a key") != std::string::npos, bad);
    CHECK_MESSAGE(m.find("f.toml line ") != std::string::npos, bad);
  }
  CHECK(message_of([] { require_ascii("a = 1\n  [[ +x]]\n", "f.toml"); }).find("line 2, column 6") != std::string::npos);
  // valid TOML with lines that start with '[' inside values, strings and comments is accepted
  const std::string ok =
      "a = [\n  [1, 2],\n  [ {x = 1} ],\n  [+1.5],\n]\n[b]\nc = \"\"\"\n[ = not a header\n\"\"\"\n"
      "e = '''\n[ #\n'''\nd = \"[\" # [ =\n[ \"q\" ]\n[ 'r'.s ]\n[[ t ]]\n[-u]\n";
  CHECK_NOTHROW(require_ascii(ok, "f.toml"));
  CHECK_NOTHROW((void)toml::parse(ok));  // and it is valid TOML
}
