// SPDX-License-Identifier: MIT
/// \file One run's scenario (SCENARIO.md): the base scenario file with the run's column values
/// written into it (docs/sweep.md "Columns and scenario keys"):
///
/// | column | scenario key | conversion |
/// |---|---|---|
/// | b_cm | [[fracture_pair]] distance_m | / 100 |
/// | l_cm | [[fracture_pair]] length_m | / 100 |
/// | alpha_deg | [[fracture_pair]] alpha_deg | as is |
/// | Kn_md | [[fracture_pair]] permeability_md | as is |
/// | sigma_h_MPa | [stress] sigma_h_Pa | x 1e6 |
/// | sigma_H_MPa | [stress] sigma_H_Pa | x 1e6 |
/// | side_cm | [specimen] side_m | / 100 |
/// | seed | [specimen] seed | as is (integer) |
/// | t_max_s | [run] t_max_s | as is |
///
/// A fracture_pair column needs exactly one [[fracture_pair]] in the base (its filling and any
/// column the table lacks come from there). The base is read and each run's file written with
/// the scenario reader and writer of examples/common/scenario_file.hpp. A unit change is done on the decimal text of the
/// value (shortest round-trip form, then the power of ten in the exponent), so 6.89 MPa becomes
/// exactly the double nearest 6.89e6 Pa, not 6.89 * 1e6 with its extra rounding.
#pragma once
#include "../common/toml_config.hpp"

#include <nlohmann/json.hpp>

#include <hfdem/core/error.hpp>
#include <hfdem/io/atomic_file.hpp>

#include "run_table.hpp"
#include "scenario_file.hpp"

#include <cstdint>
#include <cstdlib>
#include <sstream>
#include <string>
#include <string_view>

namespace sweep {

/// Where a column goes: the table ("specimen", "stress", "run", or "fracture_pair" for the one
/// [[fracture_pair]]), the key, and the power of ten of the unit change (value x 10^shift).
struct column_target {
  std::string_view column, table, key;
  int shift;
  bool integer = false;
};

inline constexpr column_target column_targets[] = {
    {"b_cm", "fracture_pair", "distance_m", -2},  {"l_cm", "fracture_pair", "length_m", -2},
    {"alpha_deg", "fracture_pair", "alpha_deg", 0}, {"Kn_md", "fracture_pair", "permeability_md", 0},
    {"sigma_h_MPa", "stress", "sigma_h_Pa", 6},   {"sigma_H_MPa", "stress", "sigma_H_Pa", 6},
    {"side_cm", "specimen", "side_m", -2},        {"seed", "specimen", "seed", 0, true},
    {"t_max_s", "run", "t_max_s", 0},
};

inline const column_target& target_of(std::string_view column) {
  for (const auto& t : column_targets)
    if (t.column == column) return t;
  throw hfdem::invalid_parameter("hfdem: column '" + std::string(column) + "' has no scenario key");
}

/// value x 10^shift, through the decimal text (see the file comment).
inline double scaled(double value, int shift) {
  if (shift == 0) return value;
  const std::string s = hfdem::detail::format_value(value);
  const auto e = s.find_first_of("eE");
  const long exp10 = (e == std::string::npos ? 0 : std::strtol(s.c_str() + e + 1, nullptr, 10)) + shift;
  const std::string text = s.substr(0, e) + "e" + std::to_string(exp10);
  return std::strtod(text.c_str(), nullptr);
}

/// The base scenario file, read strictly (scenario_file.hpp: unknown keys, types and ranges
/// refused, naming the file and key).
inline hfdem::examples::scenario read_base(const std::string& path) { return hfdem::examples::read_scenario(path, "--base"); }

/// The scenario of `row`: `base` with the row's values written in (invalid_parameter naming the
/// base file when a fracture_pair column has no single [[fracture_pair]] to go to).
inline hfdem::examples::scenario run_scenario(const hfdem::examples::scenario& base, const std::string& base_path,
                                              const run_row& row) {
  hfdem::examples::scenario s = base;
  for (const auto& [column, value] : row.values) {
    const column_target& t = target_of(column);
    const double v = scaled(value, t.shift);
    if (t.table == "fracture_pair") {
      if (s.fracture_pairs.size() != 1)
        throw hfdem::invalid_parameter("hfdem: base scenario '" + base_path + "' needs exactly one [[fracture_pair]] for column '" +
                                       std::string(column) + "' (it has " + std::to_string(s.fracture_pairs.size()) + ")");
      auto& f = s.fracture_pairs[0];
      if (t.key == "distance_m") f.distance_m = v;
      else if (t.key == "length_m") f.length_m = v;
      else if (t.key == "alpha_deg") f.alpha_deg = v;
      else f.permeability_md = v;
    } else if (t.key == "sigma_h_Pa") {
      s.stress.sigma_h_Pa = v;
    } else if (t.key == "sigma_H_Pa") {
      s.stress.sigma_H_Pa = v;
    } else if (t.key == "side_m") {
      s.specimen.side_m = v;
    } else if (t.key == "seed") {
      s.specimen.seed = std::uint64_t(v);
    } else {
      s.run.t_max_s = v;
    }
  }
  return s;
}

/// The scenario file of one run: scenario_toml (scenario_file.hpp) under a comment naming the
/// run and its values; checked by reading it back (parse_scenario) as hydraulic_fracture will.
/// No paths in the file: a sweep resumed from another working directory makes the same text
/// (sweep.json names the table and the base).
inline std::string run_scenario_text(const hfdem::examples::scenario& s, const run_row& row) {
  std::string comment = "sweep run " + std::to_string(row.index) + ":";
  for (const auto& [k, v] : row.values) comment += " " + k + " = " + hfdem::detail::format_value(v);
  const std::string text = hfdem::examples::scenario_toml(s, comment);
  if (!(hfdem::examples::parse_scenario(text, "run " + std::to_string(row.index)) == s))
    throw hfdem::invalid_parameter("hfdem: run " + std::to_string(row.index) + ": the scenario does not read back equal");
  return text;
}

/// A TOML node as JSON (the manifest's copy of the scenario).
inline nlohmann::ordered_json to_json(const toml::node& n) {
  using J = nlohmann::ordered_json;
  if (const auto* t = n.as_table()) {
    J o = J::object();
    for (const auto& [k, v] : *t) o[std::string(k.str())] = to_json(v);
    return o;
  }
  if (const auto* a = n.as_array()) {
    J o = J::array();
    for (const auto& v : *a) o.push_back(to_json(v));
    return o;
  }
  if (const auto* v = n.as_string()) return v->get();
  if (const auto* v = n.as_integer()) return v->get();
  if (const auto* v = n.as_floating_point()) return v->get();
  if (const auto* v = n.as_boolean()) return v->get();
  std::ostringstream os;  // dates and times as their TOML text
  n.visit([&](const auto& x) { os << x; });
  return os.str();
}

/// The scenario text as JSON (the manifest's copy).
inline nlohmann::ordered_json scenario_json(const std::string& text) { return to_json(toml::parse(text)); }

/// The seed of a scenario ([specimen] seed; hydraulic_fracture's default 1).
inline std::uint64_t scenario_seed(const hfdem::examples::scenario& s) { return s.specimen.seed.value_or(1); }

}  // namespace sweep
