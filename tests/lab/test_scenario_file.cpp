// SPDX-License-Identifier: MIT
// Scenario files (examples/common/scenario_file.hpp, the SCENARIO contract): a written scenario
// reads back equal (read -> write -> read), the study's files in examples/scenarios parse, and
// every defect (syntax, unknown key, wrong type, out of range, missing required key, unknown
// name) is an invalid_parameter naming the file and the key.
#include <doctest/doctest.h>

#include "../../examples/common/scenario_file.hpp"
#include "support/invalid_input.hpp"

#include <filesystem>
#include <string>

using namespace hfdem;

namespace {

const char* full_text = R"(
[specimen]
sample = "mortar"
side_m = 0.15
wellbore_diameter_m = 0.01
open_length_m = 0.04
resolution = "coarse"
seed = 3
notch = "orthogonal_pairs"

[stress]
sigma_H_Pa = 13.79e6
sigma_h_Pa = 6.89e6

[run]
t_max_s = 5000
reach_pressure_drop = 0.2

[[fracture]]
x_m = 0.0375
angle_deg = 90
through = true
filling = "cement"
permeability_md = 2.0

[[fracture]]
x_m = -0.03
y_m = 0.001
angle_deg = 60.5
length_m = 0.03
filling = "white_glue"

[[fracture_pair]]
distance_m = 0.03
length_m = 0.03
alpha_deg = 15
filling = "brown_glue"
permeability_md = 0.02

[[fracture_set]]
angle_deg = 30
spacing_m = 0.02
offset_m = 0.001
length_m = 0.02
length_law = "lognormal"
length_sd_m = 0.005
random_centre = true
seed = 9
filling = "black_glue"
permeability_md = 200
)";

std::string error_of(const std::string& text) {
  return test::message_of([&] { (void)examples::parse_scenario(text, "bad.toml"); });
}

/// The message names the file and the key, and contains `what`.
void check_error(const std::string& text, const std::string& key, const std::string& what) {
  const std::string m = error_of(text);
  CAPTURE(m);
  CHECK(m.find("'bad.toml'") != std::string::npos);
  CHECK(m.find("'" + key + "'") != std::string::npos);
  CHECK(m.find(what) != std::string::npos);
}

}  // namespace

TEST_CASE("scenario file: every key reads as written, and read -> write -> read is equal") {
  const auto s = examples::parse_scenario(full_text, "full.toml");
  CHECK(*s.specimen.sample == "mortar");
  CHECK(*s.specimen.side_m == 0.15);
  CHECK(*s.specimen.seed == 3);
  CHECK(*s.specimen.notch == "orthogonal_pairs");
  CHECK(*s.stress.sigma_H_Pa == 13.79e6);
  CHECK(*s.run.t_max_s == 5000.0);  // a TOML integer for a float key
  CHECK(*s.run.reach_pressure_drop == 0.2);
  REQUIRE(s.fractures.size() == 2);
  CHECK(s.fractures[0].through);
  CHECK(!s.fractures[0].length_m);
  CHECK(*s.fractures[0].permeability_md == 2.0);
  CHECK(s.fractures[1].y_m == 0.001);
  CHECK(*s.fractures[1].length_m == 0.03);
  CHECK(!s.fractures[1].permeability_md);
  REQUIRE(s.fracture_pairs.size() == 1);
  CHECK(s.fracture_pairs[0].alpha_deg == 15.0);
  CHECK(s.fracture_pairs[0].filling == "brown_glue");
  REQUIRE(s.fracture_sets.size() == 1);
  CHECK(s.fracture_sets[0].length_law == "lognormal");
  CHECK(s.fracture_sets[0].seed == 9);
  CHECK(s.fracture_sets[0].count == 0);
  CHECK(s.has_natural_fractures());

  const std::string text = examples::scenario_toml(s, "written by the test\nsecond line");
  CHECK(text.rfind("# written by the test\n# second line\n", 0) == 0);
  const auto back = examples::parse_scenario(text, "back.toml");
  CHECK(back == s);
  // values not exact in decimal survive the round trip bit for bit
  auto odd = s;
  odd.fracture_pairs[0].distance_m = 0.1 / 3;
  odd.stress.sigma_h_Pa = 2.0 / 3.0 * 1e7;
  CHECK(examples::parse_scenario(examples::scenario_toml(odd)) == odd);
  // write_scenario -> read_scenario
  const auto path = std::filesystem::temp_directory_path() / "hfdem_test_scenario" / "s.toml";
  examples::write_scenario(path, odd);
  CHECK(examples::read_scenario(path) == odd);
  std::filesystem::remove_all(path.parent_path());
  // an empty scenario is valid and has no natural fracture
  const auto empty = examples::parse_scenario("", "empty.toml");
  CHECK(!empty.has_natural_fractures());
  CHECK(examples::parse_scenario(examples::scenario_toml(empty)) == empty);
}

TEST_CASE("scenario file: the study's scenarios in examples/scenarios parse and round-trip") {
  const auto dir = std::filesystem::path(HFDEM_SOURCE_DIR) / "examples" / "scenarios";
  int n = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    if (e.path().extension() != ".toml") continue;
    CAPTURE(e.path().string());
    const auto s = examples::read_scenario(e.path());
    CHECK(s.has_natural_fractures() == (e.path().stem() != "r5b_none"));  // R5b's specimen without fractures
    CHECK(examples::parse_scenario(examples::scenario_toml(s)) == s);
    ++n;
  }
  CHECK(n >= 11);  // r4_test1..7, r5_base, r5b_none, r5b_one_set, r5b_two_sets
}

TEST_CASE("scenario file: a rectangular specimen (height_m) and R5b's fracture sets") {
  const auto s = examples::read_scenario(std::filesystem::path(HFDEM_SOURCE_DIR) / "examples" / "scenarios" /
                                         "r5b_two_sets.toml");
  CHECK(*s.specimen.side_m == 0.22);
  CHECK(*s.specimen.height_m == 0.11);
  REQUIRE(s.fracture_sets.size() == 2);
  CHECK(s.fracture_sets[0].angle_deg == 60);    // 30 deg to sigma_h
  CHECK(s.fracture_sets[1].angle_deg == 140);   // -50 deg to sigma_h
  CHECK(*s.fracture_sets[0].permeability_md == 200);
  CHECK(*s.fracture_sets[1].permeability_md == 20);
  CHECK(s.fracture_sets[0].random_centre);
  CHECK(examples::parse_scenario(examples::scenario_toml(s)) == s);
  check_error("[specimen]\nheight_m = 0\n", "specimen.height_m", "outside the allowed range (0, 10]");
  check_error("[specimen]\nheight_m = 0.05\nwellbore_diameter_m = 0.06\n", "specimen.wellbore_diameter_m",
              "(0, height_m)");
}

TEST_CASE("scenario file: defects name the file and the key") {
  check_error("[specimen]\nside_m = 0.1\ncolour = 1\n", "specimen.colour", "not a known key");
  check_error("[specimens]\n", "specimens", "not a known key");
  check_error("[specimen]\nside_m = \"0.1\"\n", "specimen.side_m", "must be a number, not a string");
  check_error("[specimen]\nside_m = -0.1\n", "specimen.side_m", "outside the allowed range (0, 10]");
  check_error("[specimen]\nside_m = 0.1\nwellbore_diameter_m = 0.2\n", "specimen.wellbore_diameter_m", "(0, side_m)");
  check_error("[specimen]\nseed = 1.5\n", "specimen.seed", "must be an integer, not a float");
  check_error("[specimen]\nseed = -1\n", "specimen.seed", "outside the allowed range");
  check_error("[specimen]\nsample = \"granite\"\n", "specimen.sample", "not a valid name");
  check_error("[specimen]\nnotch = \"diagonal\"\n", "specimen.notch", "not a valid name");
  check_error("[specimen]\nresolution = \"fine\"\n", "specimen.resolution", "not a valid name");
  check_error("specimen = 3\n", "specimen", "must be a table");
  check_error("[stress]\nsigma_h_Pa = -1.0\n", "stress.sigma_h_Pa", "outside the allowed range [0, 1e+09]");
  check_error("[run]\nt_max_s = 0\n", "run.t_max_s", "outside the allowed range (0");
  check_error("[run]\nreach_pressure_drop = 1\n", "run.reach_pressure_drop", "outside the allowed range [0, 0.99]");
  check_error("[[fracture]]\nlength_m = 0.03\n", "fracture[0].filling", "is missing");
  check_error("[[fracture]]\nfilling = \"cement\"\n", "fracture[0].length_m", "required unless through");
  check_error("[[fracture]]\nlength_m = 0.03\nfilling = \"epoxy\"\n", "fracture[0].filling", "not a known filling");
  check_error("[[fracture]]\nlength_m = 0.03\nfilling = \"cement\"\n[[fracture]]\nlength_m = 0.03\nfilling = \"cement\"\n"
              "through = 1\n",
              "fracture[1].through", "must be a boolean");
  check_error("[[fracture]]\nlength_m = 0.03\nfilling = \"cement\"\npermeability_md = 0\n", "fracture[0].permeability_md",
              "outside the allowed range (0");
  check_error("fracture = 1\n", "fracture", "array of tables");
  check_error("[[fracture_pair]]\ndistance_m = 0.03\nlength_m = 0.03\nfilling = \"cement\"\npermeability_md = 2\n",
              "fracture_pair[0].alpha_deg", "is missing (required)");
  check_error("[[fracture_pair]]\ndistance_m = 0.03\nlength_m = 0.03\nalpha_deg = 95\nfilling = \"cement\"\n"
              "permeability_md = 2\n",
              "fracture_pair[0].alpha_deg", "[-90, 90]");
  check_error("[[fracture_set]]\nlength_m = 0.02\nfilling = \"cement\"\n", "fracture_set[0].spacing_m", "> 0");
  check_error("[[fracture_set]]\ncount = 2\nlength_m = 0.02\nlength_law = \"weibull\"\nfilling = \"cement\"\n",
              "fracture_set[0].length_law", "not a valid name");
  check_error("[[fracture_set]]\ncount = 2.0\nlength_m = 0.02\nfilling = \"cement\"\n", "fracture_set[0].count",
              "must be an integer");
  // a syntax error names the file and the line
  const std::string m = error_of("[specimen]\nside_m = = 1\n");
  CHECK(m.find("'bad.toml' line 2") != std::string::npos);
  // an unreadable file names the flag
  const std::string r = test::message_of([] { (void)examples::read_scenario("/nonexistent/s.toml"); });
  CHECK(r.find("'--scenario'") != std::string::npos);
}

TEST_CASE("scenario file: [classifier] thresholds read, round-trip and reach the classifier, and defects name key and range") {
  const auto s = examples::parse_scenario("[classifier]\nreach_d = 1.5\nlink_d = 2.5\nmin_cracks = 4\n"
                                          "min_line_angle_deg = 30\npressure_threshold_Pa = 1e5\n",
                                          "cl.toml");
  const auto p = examples::classifier_params(s);
  CHECK(p.reach == 1.5);
  CHECK(p.link == 2.5);
  CHECK(p.min_cracks == 4);
  CHECK(p.min_line_angle == 30);
  CHECK(p.pressure_threshold == 1e5);
  CHECK(p.approach_length == analysis::interaction_params{}.approach_length);  // unset keys keep the default
  CHECK(examples::parse_scenario(examples::scenario_toml(s)) == s);
  // without the table: exactly the library's defaults
  const auto d = examples::classifier_params(examples::parse_scenario("", "empty.toml"));
  for (std::size_t k = 0; k < example_classifier::n_thresholds; ++k)
    CHECK(example_classifier::get(d, k) == example_classifier::get(analysis::interaction_params{}, k));
  // every key of the table is accepted (one per field of interaction_fields)
  std::string all = "[classifier]\n";
  for (std::size_t k = 0; k < example_classifier::n_thresholds; ++k) {
    CHECK(example_classifier::threshold_keys[k].field == analysis::interaction_fields[k].name);
    const std::string key(example_classifier::threshold_keys[k].key);
    all += key + " = " + (key == "reach_d" ? "1.5" : example_classifier::threshold_keys[k].member ? "9.5" : "9") + "\n";
  }
  const auto every = examples::classifier_params(examples::parse_scenario(all));
  CHECK(every.reach == 1.5);
  CHECK(every.pressure_threshold == 9.5);
  CHECK(every.min_cracks == 9);
  check_error("[classifier]\nreach = 1\n", "classifier.reach", "not a known key");
  check_error("[classifier]\nreach_d = 0\n", "classifier.reach_d", "= 0 is outside the allowed range (0, inf)");
  check_error("[classifier]\nreach_d = 2\napproach_length_d = 1.5\n", "classifier.approach_length_d",
              "= 1.5 is outside the allowed range (reach, inf)");
  check_error("[classifier]\nmin_cracks = 2.5\n", "classifier.min_cracks", "must be an integer");
  check_error("[classifier]\nmin_cracks = 0\n", "classifier.min_cracks", "outside the allowed range [1,");
  check_error("[classifier]\nmin_line_angle_deg = 90\n", "classifier.min_line_angle_deg", "(0, 90)");
  check_error("[classifier]\nslip_threshold_d = \"small\"\n", "classifier.slip_threshold_d", "must be a number");
}

TEST_CASE("scenario file: permeability_md = matrix is the matrix aperture law (= unset), other names are refused") {
  const auto s = examples::parse_scenario("[[fracture]]\nthrough = true\nfilling = \"cement\"\npermeability_md = \"matrix\"\n"
                                          "[[fracture_set]]\ncount = 2\nlength_m = 0.02\nfilling = \"cement\"\n"
                                          "permeability_md = \"matrix\"\n");
  REQUIRE(s.fractures.size() == 1);
  CHECK(!s.fractures[0].permeability_md);
  CHECK(!s.fracture_sets.at(0).permeability_md);
  CHECK(s == examples::parse_scenario("[[fracture]]\nthrough = true\nfilling = \"cement\"\n"
                                      "[[fracture_set]]\ncount = 2\nlength_m = 0.02\nfilling = \"cement\"\n"));
  check_error("[[fracture]]\nthrough = true\nfilling = \"cement\"\npermeability_md = \"glue\"\n",
              "fracture[0].permeability_md", "not a permeability; valid: a number in (0, 1e+09] md or 'matrix'");
}
