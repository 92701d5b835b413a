// SPDX-License-Identifier: MIT
// The examples' JSON files (examples/common/json_output.hpp, nlohmann::ordered_json): what a
// summary.json promises its readers — members in insertion order, numbers bit-exact after a
// round trip, NaN and infinities as null, the file replaced whole.
#include <doctest/doctest.h>

#include "io_test_util.hpp"
#include "json_output.hpp"

#include <bit>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <random>
#include <string>
#include <vector>

using example_json::json;

TEST_CASE("json: members keep insertion order, nested values round-trip through the text") {
  json v = json::object();
  v["zeta"] = "R3 \"mortar\"\n\ttab\\slash";
  v["seed"] = 42;
  v["alpha"] = true;
  v["missing"] = nullptr;
  v["pressures_MPa"] = std::vector<double>{0.1, 1.0 / 3.0, -2.5e-300, 6.02214076e23};
  json runs = json::array();
  for (int i = 0; i < 3; ++i) runs.push_back({{"id", i}, {"nested", json::array({json::object(), json::array(), "x"})}});
  v["runs"] = runs;
  v["unicode"] = "\xC3\xA9 \xE2\x82\xAC \xF0\x9F\x98\x80";  // é € 😀 as UTF-8
  const json back = json::parse(v.dump(2));
  CHECK(back == v);
  std::vector<std::string> keys;
  for (const auto& [k, x] : back.items()) keys.push_back(k);
  CHECK(keys == std::vector<std::string>{"zeta", "seed", "alpha", "missing", "pressures_MPa", "runs", "unicode"});
  CHECK(back.at("runs")[2].at("id").get<int>() == 2);
}

TEST_CASE("json: numbers are bit-exact after a round trip") {
  std::mt19937_64 gen(7);
  for (int i = 0; i < 2000; ++i) {
    const std::uint64_t bits = gen();
    const double x = std::bit_cast<double>(bits);
    if (!std::isfinite(x)) continue;
    const double y = json::parse(json(x).dump()).get<double>();
    CHECK(std::bit_cast<std::uint64_t>(y) == bits);
  }
  for (double x : {0.0, -0.0, 5e-324, std::numeric_limits<double>::max(), 0.1, 9007199254740993.0})
    CHECK(std::bit_cast<std::uint64_t>(json::parse(json(x).dump()).get<double>()) == std::bit_cast<std::uint64_t>(x));
  CHECK(json(0.1).dump() == "0.1");  // shortest form: a figure reads as it was computed
  CHECK(json(12345).dump() == "12345");
}

TEST_CASE("json: NaN and infinities are written as null") {
  const json v = json::array({std::nan(""), std::numeric_limits<double>::infinity(), 1.5});
  CHECK(v.dump() == "[null,null,1.5]");
}

TEST_CASE("json: write_json_atomic replaces the file whole and read_json_file reads it back") {
  hfdem_test::scratch_dir d("json");
  const std::string path = d / "summary.json";
  json v = json::object();
  v["breakdown_pressure_MPa"] = 21.75;
  example_json::write_json_atomic(path, v);
  CHECK(example_json::read_json_file(path) == v);
  CHECK_FALSE(std::filesystem::exists(path + ".tmp"));
  v["breakdown_pressure_MPa"] = 22.0;
  example_json::write_json_atomic(path, v);
  CHECK(example_json::read_json_file(path).at("breakdown_pressure_MPa").get<double>() == 22.0);
  hfdem_test::spit(path, "{\"a\": }");
  CHECK_THROWS_WITH_AS(example_json::read_json_file(path), doctest::Contains("line 1, column 7"), json::parse_error);
}
