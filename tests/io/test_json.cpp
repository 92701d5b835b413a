// SPDX-License-Identifier: MIT
#include <doctest/doctest.h>

#include <hfdem/io/json.hpp>

#include "io_test_util.hpp"

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>

using hfdem::io::json_error;
using hfdem::io::json_value;
using hfdem::io::parse_json;
using hfdem::io::to_json;

TEST_CASE("json: nested values round-trip through text, pretty and compact") {
  json_value v;
  v["name"] = "R3 \"mortar\"\n\ttab\\slash";
  v["seed"] = 42;
  v["ok"] = true;
  v["missing"] = nullptr;
  v["pressures_MPa"] = json_value::array_of(std::vector<double>{0.1, 1.0 / 3.0, -2.5e-300, 6.02214076e23});
  json_value runs = json_value::array();
  for (int i = 0; i < 3; ++i) {
    json_value r;
    r["id"] = i;
    r["nested"] = json_value::array({json_value::object(), json_value::array(), "x"});
    runs.push_back(r);
  }
  v["runs"] = runs;
  v["unicode"] = "\xC3\xA9 \xE2\x82\xAC \xF0\x9F\x98\x80";  // é € 😀 as UTF-8
  v["control"] = std::string("a\x01" "b", 3);

  for (int indent : {2, -1, 0}) {
    const json_value back = parse_json(to_json(v, indent));
    CHECK(back == v);
  }
  // Key order is insertion order.
  const json_value back = parse_json(to_json(v));
  REQUIRE(back.keys().size() == 8);
  CHECK(back.keys()[0] == "name");
  CHECK(back.keys()[7] == "control");
  CHECK(back.at("runs")[2].at("id").as_int() == 2);
  CHECK(to_json(v["control"]) == "\"a\\u0001b\"");
  CHECK(to_json(json_value("q\"b\\")) == "\"q\\\"b\\\\\"");
}

TEST_CASE("json: numbers are bit-exact after a round trip") {
  std::mt19937_64 gen(7);
  for (int i = 0; i < 2000; ++i) {
    std::uint64_t bits = gen();
    double x = std::bit_cast<double>(bits);
    if (!std::isfinite(x)) continue;
    const double y = parse_json(to_json(json_value(x))).as_number();
    CHECK(std::bit_cast<std::uint64_t>(y) == bits);
  }
  for (double x : {0.0, -0.0, 5e-324, std::numeric_limits<double>::max(), 0.1, 9007199254740993.0}) {
    CHECK(std::bit_cast<std::uint64_t>(parse_json(to_json(json_value(x))).as_number()) ==
          std::bit_cast<std::uint64_t>(x));
  }
  CHECK(to_json(json_value(12345)) == "12345");
  CHECK(parse_json("1E2").as_number() == 100.0);
  CHECK(parse_json("-0.5e-1").as_number() == -0.05);
}

TEST_CASE("json: NaN and infinities are written as null") {
  json_value v = json_value::array({std::nan(""), std::numeric_limits<double>::infinity(), 1.5});
  CHECK(to_json(v, -1) == "[null,null,1.5]");
}

TEST_CASE("json: escapes and surrogate pairs decode to UTF-8") {
  CHECK(parse_json(R"("\u00e9\u20AC\ud83d\ude00\/\b\f\n\r\t")").as_string() ==
        "\xC3\xA9\xE2\x82\xAC\xF0\x9F\x98\x80/\b\f\n\r\t");
}

TEST_CASE("json: malformed input is refused with its position") {
  struct bad {
    const char* text;
    std::size_t line, column;
    const char* what;
  };
  const bad cases[] = {
      {"{\"a\": 1,\n \"b\" 2}", 2, 6, "expected ':'"},
      {"[1, 2,, 3]", 1, 7, "expected a value"},
      {"{\"a\": tru}", 1, 7, "invalid literal"},
      {"[1 2]", 1, 4, "expected ',' or ']'"},
      {"01", 1, 2, "leading zeros"},
      {"\"abc", 1, 1, "unterminated string"},
      {"{\"k\": 1, \"k\": 2}", 1, 10, "duplicate member name 'k'"},
      {"[1.]", 1, 4, "after the decimal point"},
      {"\"\\x\"", 1, 3, "invalid escape"},
      {"\"\\ud800\"", 1, 8, "surrogate"},
      {"1e999", 1, 1, "out of the range"},
      {"{} x", 1, 4, "after the JSON value"},
      {"", 1, 1, "unexpected end of input"},
      {"\"a\nb\"", 1, 3, "control character"},
  };
  for (const auto& c : cases) {
    CAPTURE(c.text);
    try {
      (void)parse_json(c.text);
      FAIL("accepted malformed JSON");
    } catch (const json_error& e) {
      CHECK(e.line() == c.line);
      CHECK(e.column() == c.column);
      CHECK(std::string(e.what()).find(c.what) != std::string::npos);
      CHECK(std::string(e.what()).find("line " + std::to_string(c.line)) != std::string::npos);
    }
  }
  CHECK_THROWS_AS(parse_json(std::string(300, '[') + std::string(300, ']')), json_error);  // depth limit
}

TEST_CASE("json: wrong-kind access and missing members name the problem") {
  const json_value v = parse_json(R"({"a": "text", "n": 1.5})");
  CHECK_THROWS_WITH_AS(v.at("a").as_number(), doctest::Contains("string, expected number"), json_error);
  CHECK_THROWS_WITH_AS(v.at("zz"), doctest::Contains("'zz'"), json_error);
  CHECK_THROWS_AS(v.at("n").as_int(), json_error);
  CHECK(v.find("zz") == nullptr);
}

TEST_CASE("json: write_json_atomic replaces the file whole and read_json_file reads it back") {
  hfdem_test::scratch_dir d("json");
  const std::string path = d / "summary.json";
  json_value v;
  v["breakdown_pressure_MPa"] = 21.75;
  hfdem::io::write_json_atomic(path, v);
  CHECK(hfdem::io::read_json_file(path) == v);
  CHECK_FALSE(std::filesystem::exists(path + ".tmp"));
  v["breakdown_pressure_MPa"] = 22.0;
  hfdem::io::write_json_atomic(path, v);
  CHECK(hfdem::io::read_json_file(path).at("breakdown_pressure_MPa").as_number() == 22.0);
  hfdem_test::spit(path, "{\"a\": }");
  CHECK_THROWS_WITH_AS(hfdem::io::read_json_file(path), doctest::Contains("summary.json"), json_error);
}
