// SPDX-License-Identifier: MIT
/// \file Calibration input and output files in a small TOML subset (`[table]` headers,
/// `key = number`, `key = "string"`, `#` comments): the target macro-properties of a rock
/// (targets.toml) and a material's micro-parameters (fitted.toml, read back by the examples).
/// Every defect is an invalid_parameter naming the file, the line or key, the value and what
/// was expected: a missing required key, a non-positive modulus, an unknown material, a
/// malformed line.
///
/// targets.toml: `material = "mortar"` (the row whose specimen size and micro-parameters are
/// the start), then `[targets]` with E_GPa, nu, UCS_MPa, cohesion_MPa, friction_deg
/// (required) and tensile_MPa, brazilian_MPa (optional).
/// material.toml: `material = "NAME"` (the base row), then `[micro]` with any of the PFC names
/// density, emod, fric, kratio, pb_rmul, pb_emod, pb_ten, pb_ten_sd, pb_mcf, pb_coh, pb_coh_sd,
/// pb_fa, pb_kratio, rr_fric (SI units: Pa, kg/m^3, degrees). `micro_fields` is the one list of these
/// names, in this order, with their specimen::material members: material_from, material_toml,
/// the calibrate example's `fitted_parameters` JSON and hf_params::params_text all loop over it.
#pragma once
#include <hfdem/core/error.hpp>
#include <hfdem/specimen/materials.hpp>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <string>
#include <string_view>

namespace hfdem::experiment {

/// One micro-parameter of specimen::material: its PFC name (the material.toml key under
/// `[micro]`, the JSON key), the member, and whether material_from requires it > 0 (true) or
/// >= 0 (false).
struct micro_field {
  std::string_view name;
  double specimen::material::*member;
  bool positive;
};

/// Every micro-parameter a material.toml may set, in file order (file comment).
inline constexpr std::array<micro_field, 14> micro_fields = {{
    {"density", &specimen::material::density, true},     // [kg/m^3]
    {"emod", &specimen::material::emod, true},           // [Pa]
    {"fric", &specimen::material::fric, false},          // [-]
    {"kratio", &specimen::material::kratio, true},       // [-]
    {"pb_rmul", &specimen::material::pb_rmul, true},     // [-]
    {"pb_emod", &specimen::material::pb_emod, true},     // [Pa]
    {"pb_ten", &specimen::material::pb_ten, false},      // [Pa]
    {"pb_ten_sd", &specimen::material::pb_ten_sd, false},  // [Pa]
    {"pb_mcf", &specimen::material::pb_mcf, false},      // [-]
    {"pb_coh", &specimen::material::pb_coh, false},      // [Pa]
    {"pb_coh_sd", &specimen::material::pb_coh_sd, false},  // [Pa]
    {"pb_fa", &specimen::material::pb_fa, false},        // [deg]
    {"pb_kratio", &specimen::material::pb_kratio, true},  // [-]
    {"rr_fric", &specimen::material::rr_fric, false},    // [-] rolling resistance (0: none)
}};

/// Flat view of a TOML-subset document: "table.key" -> raw value text (strings unquoted).
struct toml_subset {
  std::map<std::string, std::string> values;
  std::map<std::string, bool> is_string;
  std::string source = "<text>";  ///< file name for messages

  bool has(const std::string& key) const { return values.count(key) > 0; }
  /// Number under `key`; invalid_parameter when absent (if required) or not a number.
  double number(const std::string& key) const {
    auto it = values.find(key);
    if (it == values.end())
      throw invalid_parameter("hfdem: parameter '" + key + "' is missing in " + source);
    if (is_string.at(key))
      throw invalid_parameter("hfdem: parameter '" + key + "' in " + source + " must be a number, not the string \"" +
                              it->second + "\"");
    double v = 0;
    const char* b = it->second.data();
    const char* e = b + it->second.size();
    const auto r = std::from_chars(b, e, v);
    if (r.ec != std::errc() || r.ptr != e)
      throw invalid_parameter("hfdem: parameter '" + key + "' in " + source + " = '" + it->second +
                              "' is not a number");
    return v;
  }
  std::string text(const std::string& key) const {
    auto it = values.find(key);
    if (it == values.end()) throw invalid_parameter("hfdem: parameter '" + key + "' is missing in " + source);
    return it->second;
  }
};

namespace detail {
inline std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t' || s.front() == '\r')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}
}  // namespace detail

/// Parses TOML-subset text; invalid_parameter with the line number on a malformed line.
inline toml_subset parse_toml_subset(std::string_view text, std::string source = "<text>") {
  toml_subset doc;
  doc.source = source;
  std::string table;
  std::size_t line_no = 0, pos = 0;
  while (pos <= text.size()) {
    const std::size_t eol = std::min(text.find('\n', pos), text.size());
    std::string_view line = text.substr(pos, eol - pos);
    pos = eol + 1;
    ++line_no;
    bool in_str = false;
    for (std::size_t i = 0; i < line.size(); ++i) {  // strip comments outside strings
      if (line[i] == '"') in_str = !in_str;
      if (line[i] == '#' && !in_str) {
        line = line.substr(0, i);
        break;
      }
    }
    line = detail::trim(line);
    auto bad = [&](const std::string& why) {
      throw invalid_parameter("hfdem: " + source + " line " + std::to_string(line_no) + ": " + why + ": '" +
                              std::string(line) + "'");
    };
    if (line.empty()) {
      if (eol == text.size()) break;
      continue;
    }
    if (line.front() == '[') {
      if (line.back() != ']' || line.size() < 3) bad("malformed table header");
      table = std::string(detail::trim(line.substr(1, line.size() - 2)));
      continue;
    }
    const std::size_t eq = line.find('=');
    if (eq == std::string_view::npos) bad("expected 'key = value'");
    const std::string key(detail::trim(line.substr(0, eq)));
    std::string_view val = detail::trim(line.substr(eq + 1));
    if (key.empty() || val.empty()) bad("expected 'key = value'");
    bool str = false;
    if (val.front() == '"') {
      if (val.size() < 2 || val.back() != '"') bad("unterminated string");
      val = val.substr(1, val.size() - 2);
      str = true;
    }
    const std::string full = table.empty() ? key : table + "." + key;
    if (doc.values.count(full)) bad("key '" + full + "' given twice");
    doc.values[full] = std::string(val);
    doc.is_string[full] = str;
    if (eol == text.size()) break;
  }
  return doc;
}

/// Reads a file into a toml_subset (invalid_parameter if it cannot be read).
inline toml_subset read_toml_subset(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw invalid_parameter("hfdem: parameter 'file' = '" + path + "' cannot be read");
  std::stringstream ss;
  ss << f.rdbuf();
  return parse_toml_subset(ss.str(), path);
}

/// Target macro-properties of a calibration (SI units; NaN for optional ones not given).
struct calibration_targets {
  std::string material;          ///< base material (specimen size, first guess)
  double young = 0;              ///< E [Pa] > 0
  double poisson = 0;            ///< nu [-] in (0, 0.5)
  double ucs = 0;                ///< [Pa] > 0
  double cohesion = 0;           ///< [Pa] > 0
  double friction_angle = 0;     ///< [deg] in (0, 90)
  double tensile = std::numeric_limits<double>::quiet_NaN();    ///< [Pa] (optional)
  double brazilian = std::numeric_limits<double>::quiet_NaN();  ///< [Pa] (optional)
};

/// \brief Targets from a parsed targets.toml (see the file comment); validates every value.
inline calibration_targets targets_from(const toml_subset& d) {
  calibration_targets t;
  t.material = d.text("material");
  (void)specimen::material_by_name(t.material);  // unknown material -> invalid_parameter listing the names
  auto num = [&](const char* k) { return d.number(std::string("targets.") + k); };
  t.young = num("E_GPa") * 1e9;
  require_positive("targets.E_GPa", t.young / 1e9);
  t.poisson = num("nu");
  require_open("targets.nu", t.poisson, 0, 0.5);
  t.ucs = num("UCS_MPa") * 1e6;
  require_positive("targets.UCS_MPa", t.ucs / 1e6);
  t.cohesion = num("cohesion_MPa") * 1e6;
  require_positive("targets.cohesion_MPa", t.cohesion / 1e6);
  t.friction_angle = num("friction_deg");
  require_open("targets.friction_deg", t.friction_angle, 0, 90);
  if (d.has("targets.tensile_MPa")) {
    t.tensile = num("tensile_MPa") * 1e6;
    require_positive("targets.tensile_MPa", t.tensile / 1e6);
  }
  if (d.has("targets.brazilian_MPa")) {
    t.brazilian = num("brazilian_MPa") * 1e6;
    require_positive("targets.brazilian_MPa", t.brazilian / 1e6);
  }
  return t;
}

/// Targets of a SPEC.md §2 row (NaN targets of the table stay NaN; mortar's tensile figure is Brazilian).
inline calibration_targets targets_of(const specimen::material& m) {
  calibration_targets t;
  t.material = std::string(m.name);
  t.young = m.targets.young_modulus.value;
  t.poisson = m.targets.poisson_ratio.value;
  t.ucs = m.targets.ucs.value;
  t.cohesion = m.targets.cohesion.value;
  t.friction_angle = m.targets.friction_angle.value;
  if (m.name == "mortar") t.brazilian = m.targets.tensile_strength.value;
  else t.tensile = m.targets.tensile_strength.value;
  return t;
}

/// \brief A material from a parsed material.toml: the base row named by `material`, with the
/// `[micro]` values replacing its micro-parameters; validated through contact_params.
inline specimen::material material_from(const toml_subset& d) {
  specimen::material m = specimen::material_by_name(d.text("material"));
  for (const auto& f : micro_fields) {
    const std::string key = "micro." + std::string(f.name);
    if (!d.has(key)) continue;
    const double v = d.number(key);
    if (f.positive) require_positive(key, v);
    else require_non_negative(key, v);
    m.*(f.member) = v;
  }
  for (const auto& [k, v] : d.values) {
    if (k == "material") continue;
    bool known = false;
    for (const auto& f : micro_fields) known = known || k == "micro." + std::string(f.name);
    if (!known) throw invalid_parameter("hfdem: parameter '" + k + "' in " + d.source + " is not a known key");
  }
  (void)specimen::contact_params(m);  // validates the combination
  return m;
}

/// material.toml text of a material's micro-parameters (readable by material_from), numbers in
/// shortest round-trip form (read back bit-identical); `comment` (may be several lines) is
/// written as `#` lines after the first line (e.g. how a fitted.toml was fitted).
inline std::string material_toml(const specimen::material& m, std::string_view comment = {}) {
  std::ostringstream os;
  auto num = [](double v) { return hfdem::detail::format_value(v); };
  os << "# hfdem micro-parameters (PFC names, SI units: Pa, kg/m^3, deg)\n";
  for (std::size_t pos = 0; pos < comment.size();) {
    const std::size_t eol = std::min(comment.find('\n', pos), comment.size());
    os << "# " << comment.substr(pos, eol - pos) << "\n";
    pos = eol + 1;
  }
  os << "material = \"" << m.name << "\"\n\n[micro]\n";
  for (const auto& f : micro_fields) os << f.name << " = " << num(m.*(f.member)) << "\n";
  return os.str();
}

}  // namespace hfdem::experiment
