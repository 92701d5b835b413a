// SPDX-License-Identifier: MIT
// Filling files (examples/common/filling_file.hpp): the four fitted files load by name and
// pass their checks; a written file reads back bit-identical; every defect names file and key.
#include <doctest/doctest.h>

#include "../../examples/common/filling_file.hpp"
#include "support/invalid_input.hpp"

#include <cmath>
#include <string>

using namespace hfdem;

namespace {

lab::filling sample() {
  lab::filling f;
  f.name = "cement";
  f.joint.sj_kn = 22556390977443.609;
  f.joint.sj_ks = 0.1 * 3;  // not representable exactly in decimal: tests the round trip
  f.joint.sj_ten = 1.0 / 3.0 * 1e6;
  f.joint.sj_coh = 2.0 / 3.0 * 1e6;
  f.joint.sj_fa = 0;
  f.joint.sj_fric = 0.698;
  f.joint.sj_da = 0;
  f.joint.sj_rmul = 1;
  f.joint.sj_bonded = true;
  f.target = 2e6;
  f.shear_strength = 2.0123456789012345e6;
  f.relative_error = (f.shear_strength - f.target) / f.target;
  f.seed = 7;
  f.per_seed = {2.0e6, 2.0246913578024690e6};
  f.shear_strength = 0.5 * (f.per_seed[0] + f.per_seed[1]);
  f.relative_error = (f.shear_strength - f.target) / f.target;
  return f;
}

std::string text_of(const lab::filling& f) { return examples::filling_toml(f, "a comment\nsecond line"); }

std::string error_of(const std::string& text) {
  return test::message_of([&] { (void)examples::parse_filling(text, "bad.toml"); });
}

std::string replace(std::string s, const std::string& from, const std::string& to) {
  const auto at = s.find(from);
  REQUIRE(at != std::string::npos);
  return s.replace(at, from.size(), to);
}

}  // namespace

TEST_CASE("filling file: the four fitted filling files load by name, valid and within 5 % of tau_0") {
  for (const auto& row : lab::filling_rows) {
    CAPTURE(row.name);
    const auto f = examples::load_filling(row.name);
    CHECK(f.name == row.name);
    CHECK(f.target == doctest::Approx(row.target).epsilon(1e-15));
    CHECK(std::abs(f.relative_error) <= 0.05);
    CHECK(f.relative_error == doctest::Approx((f.shear_strength - f.target) / f.target).epsilon(1e-9));
    CHECK(f.joint.sj_fric == lab::interface_friction);  // SPEC.md §5
    CHECK(f.joint.sj_bonded);
    CHECK(f.joint.sj_coh > 0);
    CHECK(f.per_seed.size() >= 3);  // a mean over packings, not one packing
  }
  // Stronger fillings have stronger joints.
  CHECK(examples::load_filling("brown_glue").joint.sj_coh < examples::load_filling("black_glue").joint.sj_coh);
  CHECK(examples::load_filling("black_glue").joint.sj_coh < examples::load_filling("cement").joint.sj_coh);
  CHECK(examples::load_filling("cement").joint.sj_coh < examples::load_filling("white_glue").joint.sj_coh);
}

TEST_CASE("filling file: a filling file reads back bit-identical") {
  const auto f = sample();
  const auto g = examples::parse_filling(text_of(f), "round.toml");
  CHECK(g.name == f.name);
  CHECK(g.joint.sj_kn == f.joint.sj_kn);
  CHECK(g.joint.sj_ks == f.joint.sj_ks);
  CHECK(g.joint.sj_ten == f.joint.sj_ten);
  CHECK(g.joint.sj_coh == f.joint.sj_coh);
  CHECK(g.joint.sj_fric == f.joint.sj_fric);
  CHECK(g.joint.sj_rmul == f.joint.sj_rmul);
  CHECK(g.joint.sj_bonded == f.joint.sj_bonded);
  CHECK(g.seed == f.seed);
  CHECK(g.relative_error == f.relative_error);
  CHECK(g.shear_strength == doctest::Approx(f.shear_strength).epsilon(1e-15));  // stored in MPa
  REQUIRE(g.per_seed.size() == 2);
  CHECK(g.per_seed[1] == doctest::Approx(f.per_seed[1]).epsilon(1e-15));
  CHECK(text_of(g) == text_of(f));  // and writes the same text again
}

TEST_CASE("filling file: filling-file defects name the file and the key") {
  const std::string good = text_of(sample());
  CHECK_NOTHROW((void)examples::parse_filling(good, "good.toml"));
  auto has = [](const std::string& msg, std::initializer_list<const char*> parts) {
    CAPTURE(msg);
    for (const char* p : parts) CHECK(msg.find(p) != std::string::npos);
  };
  // unknown keys, top level and in a table
  has(error_of("colour = \"brown\"\n" + good), {"bad.toml", "'colour'", "not a known key"});
  has(error_of(good + "colour = \"brown\"\n"), {"bad.toml", "'smooth_joint.colour'", "not a known key"});
  has(error_of(replace(good, "sj_coh =", "sj_cohesion =")), {"bad.toml", "'smooth_joint.sj_cohesion'", "not a known key"});
  // missing keys
  has(error_of(replace(good, "sj_fric =", "# sj_fric =")), {"bad.toml", "'smooth_joint.sj_fric'", "missing"});
  has(error_of(replace(good, "seed = 7", "")), {"bad.toml", "'lap_shear.seed'", "missing"});
  has(error_of(replace(good, "name = \"cement\"", "")), {"bad.toml", "'name'", "missing"});
  // wrong types
  has(error_of(replace(good, "seed = 7", "seed = 7.5")), {"bad.toml", "'lap_shear.seed'", "integer"});
  has(error_of(replace(good, "sj_bonded = true", "sj_bonded = 1")), {"bad.toml", "'smooth_joint.sj_bonded'", "boolean"});
  has(error_of(replace(good, "sj_da = 0.0", "sj_da = 0")), {"bad.toml", "'smooth_joint.sj_da'", "float", "integer"});
  has(error_of(replace(good, "sj_da = 0.0", "sj_da = \"none\"")), {"bad.toml", "'smooth_joint.sj_da'", "string"});
  has(error_of(replace(good, "per_seed_MPa = [", "per_seed_MPa = [ 1, ")), {"bad.toml", "'lap_shear.per_seed_MPa'", "array of floats"});
  has(error_of(replace(good, "per_seed_MPa = [", "per_seed_MPa = [ 9.0, ")), {"bad.toml", "mean of per_seed"});
  // out-of-range values and unknown names
  has(error_of(replace(good, "sj_fric = ", "sj_fric = -")), {"bad.toml", "'sj_fric'"});
  has(error_of(replace(good, "name = \"cement\"", "name = \"epoxy\"")), {"bad.toml", "'name'", "epoxy", "white_glue"});
  has(error_of(replace(good, "sj_bonded = true", "sj_bonded = false")), {"bad.toml", "'sj_bonded'"});
  // not TOML at all
  has(error_of("name = \n"), {"bad.toml", "line 1"});
  // load_filling: unknown names, missing files
  has(test::message_of([] { (void)examples::load_filling("epoxy"); }), {"'filling'", "epoxy", "brown_glue"});
  has(test::message_of([] { (void)examples::load_filling("cement", "/nonexistent-dir"); }),
      {"/nonexistent-dir/cement.toml", "cannot be read"});
}
