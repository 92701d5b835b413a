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
/// column the table lacks come from there). A unit change is done on the decimal text of the
/// value (shortest round-trip form, then the power of ten in the exponent), so 6.89 MPa becomes
/// exactly the double nearest 6.89e6 Pa, not 6.89 * 1e6 with its extra rounding.
#pragma once
#ifndef TOML_HEADER_ONLY
#define TOML_HEADER_ONLY 1
#endif
#ifndef TOML_FLOAT_CHARCONV
#define TOML_FLOAT_CHARCONV 1
#endif
#include <toml++/toml.h>

#include <nlohmann/json.hpp>

#include <hfdem/core/error.hpp>
#include <hfdem/io/atomic_file.hpp>

#include "run_table.hpp"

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

/// The base scenario file, parsed (invalid_parameter naming the file and line when it is not TOML).
inline toml::table read_base(const std::string& path) {
  try {
    return toml::parse_file(path);
  } catch (const toml::parse_error& e) {
    throw hfdem::invalid_parameter("hfdem: base scenario '" + path + "' line " +
                                   std::to_string(e.source().begin.line) + ": " + std::string(e.description()));
  }
}

/// The scenario of `row`: `base` with the row's values written in (invalid_parameter naming the
/// base file when a fracture_pair column has no single [[fracture_pair]] to go to).
inline toml::table run_scenario(const toml::table& base, const std::string& base_path, const run_row& row) {
  toml::table s = base;
  for (const auto& [column, value] : row.values) {
    const column_target& t = target_of(column);
    toml::table* dest = nullptr;
    if (t.table == "fracture_pair") {
      toml::array* pairs = s["fracture_pair"].as_array();
      if (pairs == nullptr || pairs->size() != 1 || !(*pairs)[0].is_table())
        throw hfdem::invalid_parameter("hfdem: base scenario '" + base_path + "' needs exactly one [[fracture_pair]] for column '" +
                                       std::string(column) + "' (it has " +
                                       std::to_string(pairs ? pairs->size() : 0) + ")");
      dest = (*pairs)[0].as_table();
    } else {
      if (!s.contains(t.table)) s.insert(t.table, toml::table{});
      dest = s[t.table].as_table();
      if (dest == nullptr)
        throw hfdem::invalid_parameter("hfdem: base scenario '" + base_path + "': '" + std::string(t.table) + "' is not a table");
    }
    if (t.integer) dest->insert_or_assign(t.key, std::int64_t(value));
    else dest->insert_or_assign(t.key, scaled(value, t.shift));
  }
  return s;
}

/// TOML text of a scenario (toml++; floats in shortest round-trip form).
inline std::string scenario_text(const toml::table& s) {
  std::ostringstream os;
  os << s << "\n";
  return os.str();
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

/// The seed of a scenario ([specimen] seed; SCENARIO.md's default 1).
inline std::int64_t scenario_seed(const toml::table& s) { return s["specimen"]["seed"].value_or(std::int64_t(1)); }

}  // namespace sweep
