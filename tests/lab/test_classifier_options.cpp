// SPDX-License-Identifier: MIT
// The interaction classifier's thresholds as flags (examples/common/classifier_options.hpp:
// --classifier-<key>, checked naming the flag and the range) and classifier_input.json
// (examples/common/classifier_input_file.hpp: the saved input reads back equal, so
// re-classifying a saved run gives the run's classes).
#include <doctest/doctest.h>

#include "../../examples/common/classifier_input_file.hpp"
#include "../../examples/common/classifier_options.hpp"
#include "support/invalid_input.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

using namespace hfdem;
namespace ec = example_classifier;

namespace {

/// parse `args` with the classifier flags of an app; returns the thresholds (apply_to).
analysis::interaction_params parsed(std::vector<std::string> args) {
  CLI::App app{"t"};
  ec::classifier_flags f;
  f.add(app);
  args.insert(args.begin(), "prog");
  std::vector<const char*> argv;
  for (const auto& a : args) argv.push_back(a.c_str());
  app.parse(int(argv.size()), argv.data());
  return f.apply_to();
}

/// A hand-built wing meeting a fracture at x = 25 mm and crossing it (noise on the positions),
/// joints along the fracture slipping over part of it, a pressure series.
analysis::interaction_input crossing_input() {
  analysis::interaction_input in;
  in.wellbore_radius = 3.5e-3;
  in.mean_diameter = 2e-3;
  in.fractures.push_back({{25e-3, -50e-3}, {25e-3, 50e-3}, false, false});
  in.fractures.push_back({{-25e-3, -50e-3}, {-25e-3, 50e-3}, false, false});
  std::mt19937_64 rng(7);
  std::normal_distribution<double> noise(0, 0.3e-3);
  double t = 10;
  for (double x = 4e-3; x < 48e-3; x += 1.2e-3, t += 1) in.cracks.push_back({t, {x + noise(rng), noise(rng)}});
  for (double y = -40e-3; y <= 40e-3; y += 1.6e-3)
    in.joints.push_back({0, {25e-3, y}, std::abs(y) < 8e-3 ? 1e-4 : 0.0, std::abs(y) < 4e-3, 0.0, false,
                         std::abs(y) < 6e-3 ? 2e6 : 0.0});
  for (int k = 0; k <= 100; ++k) {
    in.time.push_back(k);
    in.pressure.push_back(1e6 * (k < 40 ? 0.5 * k : 20 - 0.1 * (k - 40)));
  }
  return in;
}

}  // namespace

TEST_CASE("classifier options: one flag per threshold, defaults are the library's, values reach the thresholds") {
  const auto d = parsed({});
  for (std::size_t k = 0; k < ec::n_thresholds; ++k) {
    CAPTURE(ec::threshold_keys[k].key);
    CHECK(ec::get(d, k) == ec::get(analysis::interaction_params{}, k));
    CHECK(ec::threshold_keys[k].field == analysis::interaction_fields[k].name);
  }
  const auto p = parsed({"--classifier-reach-d", "0.5", "--classifier-min-cracks", "5", "--classifier-min-line-angle-deg",
                         "40", "--classifier-tip-radius-d", "6"});
  CHECK(p.reach == 0.5);
  CHECK(p.min_cracks == 5);
  CHECK(p.min_line_angle == 40);
  CHECK(p.tip_radius == 6);
  CHECK(p.link == analysis::interaction_params{}.link);
  CHECK(ec::flag_of("approach_length_d") == "--classifier-approach-length-d");
  // the summary.json echo names every threshold by its key
  const auto j = ec::to_json(p);
  CHECK(j.size() == ec::n_thresholds);
  CHECK(j["reach_d"].get<double>() == 0.5);
  CHECK(j["min_cracks"].get<int>() == 5);
}

TEST_CASE("classifier options: a bad value names the flag, the value and the allowed range") {
  auto msg = [](std::vector<std::string> a) { return test::message_of([&] { (void)parsed(a); }); };
  std::string m = msg({"--classifier-reach-d", "0"});
  CHECK(m.find("'--classifier-reach-d' = 0 is outside the allowed range (0, inf)") != std::string::npos);
  m = msg({"--classifier-link-d", "-1"});
  CHECK(m.find("'--classifier-link-d' = -1 is outside the allowed range (0, inf)") != std::string::npos);
  m = msg({"--classifier-approach-length-d", "0.5"});  // must exceed reach (1)
  CHECK(m.find("'--classifier-approach-length-d' = 0.5 is outside the allowed range (reach, inf)") != std::string::npos);
  m = msg({"--classifier-reach-d", "4"});  // reach above the default re-initiation band (3): that one is named
  CHECK(m.find("'--classifier-reinitiation-band-d' = 3 is outside the allowed range (reach, inf)") != std::string::npos);
  m = msg({"--classifier-min-cracks", "2.5"});
  CHECK(m.find("'--classifier-min-cracks' = 2.5 is outside the allowed range [1, 1e9], a whole number") != std::string::npos);
  m = msg({"--classifier-min-line-angle-deg", "90"});
  CHECK(m.find("'--classifier-min-line-angle-deg' = 90 is outside the allowed range (0, 90)") != std::string::npos);
  // a flag passed on to a child run reads back as the same value
  CLI::App app{"t"};
  ec::classifier_flags f;
  f.add(app);
  const char* argv[] = {"prog", "--classifier-offset-threshold-d", "0.1"};
  app.parse(3, argv);
  const auto args = f.arguments();
  REQUIRE(args.size() == 2);
  CHECK(args[0] == "--classifier-offset-threshold-d");
  CHECK(std::stod(args[1]) == 0.1);
}

TEST_CASE("classifier input file: a saved input reads back equal and classifies as the original, at every threshold") {
  const auto in = crossing_input();
  const auto dir = std::filesystem::temp_directory_path() / "hfdem_test_classifier_input";
  std::filesystem::create_directories(dir);
  const auto file = dir / "classifier_input.json";
  example_json::write_json_atomic(file.string(), ec::input_json(in));
  const auto back = ec::read_input(file);
  CHECK(back.wellbore_radius == in.wellbore_radius);
  CHECK(back.mean_diameter == in.mean_diameter);
  REQUIRE(back.cracks.size() == in.cracks.size());
  for (std::size_t k = 0; k < in.cracks.size(); ++k) {
    CHECK(back.cracks[k].time == in.cracks[k].time);
    CHECK(back.cracks[k].position.x == in.cracks[k].position.x);  // bit-identical (round-trip numbers)
    CHECK(back.cracks[k].position.y == in.cracks[k].position.y);
  }
  REQUIRE(back.joints.size() == in.joints.size());
  CHECK(back.joints[3].slip == in.joints[3].slip);
  CHECK(back.joints[25].at_slip_limit == in.joints[25].at_slip_limit);
  CHECK(back.time == in.time);
  CHECK(back.pressure == in.pressure);
  CHECK(back.fractures.size() == 2);
  CHECK(!back.fractures[0].a_is_tip);
  analysis::interaction_params halved;
  halved.reach = 0.5;
  halved.offset_threshold = 1.5;
  for (const auto& prm : {analysis::interaction_params{}, halved}) {
    const auto a = analysis::classify_interactions(in, prm), b = analysis::classify_interactions(back, prm);
    CHECK(ec::wings_json(a).dump() == ec::wings_json(b).dump());
  }
  // this pattern: wing 0 crosses straight and its fracture slipped; wing 1 has no cracks
  const auto w = analysis::classify_interactions(back);
  CHECK(w[0].primary == analysis::interaction_class::straight_cross);
  CHECK(w[0].shows(analysis::interaction_class::shear_slippage));
  CHECK(w[1].primary == analysis::interaction_class::no_intersection);
  // not such a file: named
  {
    std::ofstream(dir / "bad.json") << "{\"wellbore_m\": [0, 0]}";
    const std::string m = test::message_of([&] { (void)ec::read_input(dir / "bad.json"); });
    CHECK(m.find("is not a classifier_input.json") != std::string::npos);
  }
  std::filesystem::remove_all(dir);
}
