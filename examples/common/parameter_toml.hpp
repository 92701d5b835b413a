// SPDX-License-Identifier: MIT
/// \file The examples' parameter files, TOML read and written with toml++ (application code:
/// the scenarios' hfdem_scenarios/parameter_file.hpp holds the fields and targets these files carry,
/// with no file format). Every defect is an invalid_parameter naming the file, the line, the
/// key, the value and what was expected: a TOML syntax error (toml++'s description and source
/// position, with the key of that line), a key given twice, a missing required key, a string
/// where a number belongs, an unknown key, a value out of range, an unknown material.
///
/// targets.toml: `material = "mortar"` (the row whose specimen size and micro-parameters are
/// the start), then `[targets]` with E_GPa, nu, UCS_MPa, cohesion_MPa, friction_deg
/// (required) and tensile_MPa, brazilian_MPa (optional).
/// material.toml: `material = "NAME"` (the base row), then `[micro]` with any of the PFC names
/// of experiment::micro_fields (SI units: Pa, kg/m^3, degrees).
/// aperture.toml (calibrate_permeability, read by hydraulic_fracture --aperture): the search's
/// setting at the top level, `[aperture]` with residual_aperture [m], half_closure_force [N],
/// tension_multiplier [-] of the residual-closure law (MODEL.md §8.3).
/// Numbers are written in the shortest form that reads back bit-identical (std::to_chars), so a
/// value read from a file equals the one computed.
#pragma once
#include "toml_config.hpp"

#include <hfdem/core/error.hpp>
#include <hfdem_scenarios/parameter_file.hpp>
#include <hfdem/flow/aperture/residual_closure.hpp>
#include <hfdem/specimen/materials.hpp>


#include <algorithm>
#include <cstdint>
#include <fstream>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

namespace example_params {

using hfdem::invalid_parameter;

/// A parsed parameter file: the TOML table and the file name for messages.
struct parameter_file {
  toml::table table;
  std::string source = "<text>";

  /// The node at a dotted key ("targets.E_GPa"), or nullptr.
  const toml::node* find(std::string_view key) const { return table.at_path(key).node(); }
  bool has(std::string_view key) const { return find(key) != nullptr; }

  /// " in FILE line N" for the node at `key` (" in FILE" when it has no position).
  std::string where(std::string_view key) const {
    const toml::node* n = find(key);
    if (n && n->source().begin.line > 0) return " in " + source + " line " + std::to_string(n->source().begin.line);
    return " in " + source;
  }

  /// Number under `key` (a TOML integer or float); invalid_parameter when absent or of another type.
  double number(std::string_view key) const {
    const toml::node* n = find(key);
    if (!n) throw invalid_parameter("hfdem: parameter '" + std::string(key) + "' is missing in " + source);
    if (const auto* i = n->as_integer()) return double(i->get());
    if (const auto* f = n->as_floating_point()) return f->get();
    if (const auto* s = n->as_string())
      throw invalid_parameter("hfdem: parameter '" + std::string(key) + "'" + where(key) +
                              " must be a number, not the string \"" + s->get() + "\"");
    throw invalid_parameter("hfdem: parameter '" + std::string(key) + "'" + where(key) + " must be a number, not " +
                            type_name(*n));
  }
  /// String under `key`; invalid_parameter when absent or of another type.
  std::string text(std::string_view key) const {
    const toml::node* n = find(key);
    if (!n) throw invalid_parameter("hfdem: parameter '" + std::string(key) + "' is missing in " + source);
    if (const auto* s = n->as_string()) return s->get();
    throw invalid_parameter("hfdem: parameter '" + std::string(key) + "'" + where(key) + " must be a string, not " +
                            type_name(*n));
  }
  /// Every key of a value (not of a table), dotted, in file order within each table.
  std::vector<std::string> keys() const {
    std::vector<std::string> out;
    collect(table, "", out);
    return out;
  }
  /// invalid_parameter naming the first key that is not in `known`.
  void refuse_unknown(const std::vector<std::string>& known) const {
    for (const auto& k : keys())
      if (std::find(known.begin(), known.end(), k) == known.end())
        throw invalid_parameter("hfdem: parameter '" + k + "'" + where(k) + " is not a known key");
  }
  /// Runs check(): an invalid_parameter it throws (a value out of range) gets " in FILE line N" appended.
  template <class F>
  void located(std::string_view key, F&& check) const {
    try {
      check();
    } catch (const invalid_parameter& e) {
      throw invalid_parameter(std::string(e.what()) + where(key));
    }
  }

 private:
  static std::string type_name(const toml::node& n) {
    switch (n.type()) {
      case toml::node_type::table: return "a table";
      case toml::node_type::array: return "an array";
      case toml::node_type::string: return "a string";
      case toml::node_type::integer:
      case toml::node_type::floating_point: return "a number";
      case toml::node_type::boolean: return "a boolean";
      case toml::node_type::date:
      case toml::node_type::time:
      case toml::node_type::date_time: return "a date or time";
      default: return "a value of another type";
    }
  }
  static void collect(const toml::table& t, const std::string& prefix, std::vector<std::string>& out) {
    for (auto&& [k, v] : t) {
      const std::string name = prefix + std::string(k.str());
      if (const auto* sub = v.as_table()) collect(*sub, name + ".", out);
      else out.push_back(name);
    }
  }
};

namespace detail {
inline std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t' || s.front() == '\r')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}
/// " (key 'table.key'): 'line text'" for line `line_no` (1-based) of `text`: the key written
/// on that line under the last [table] header above it, so a syntax error names its key.
inline std::string line_context(std::string_view text, std::size_t line_no) {
  std::string table, line_text;
  std::size_t pos = 0;
  for (std::size_t n = 1; pos <= text.size() && n <= line_no; ++n) {
    const std::size_t eol = std::min(text.find('\n', pos), text.size());
    const std::string_view line = trim(text.substr(pos, eol - pos));
    if (n < line_no && !line.empty() && line.front() == '[') {
      const std::size_t close = line.find(']');
      table = std::string(trim(line.substr(1, close == std::string_view::npos ? line.size() - 1 : close - 1)));
    }
    if (n == line_no) line_text = std::string(line);
    pos = eol + 1;
  }
  std::string out;
  const std::size_t eq = line_text.find('=');
  if (eq != std::string::npos && !line_text.empty() && line_text.front() != '[') {
    const std::string key(trim(std::string_view(line_text).substr(0, eq)));
    if (!key.empty()) out += " (key '" + (table.empty() ? key : table + "." + key) + "')";
  }
  return out + ": '" + line_text + "'";
}
}  // namespace detail

/// Parses TOML text; a syntax error (also a key given twice) becomes an invalid_parameter
/// with the source, line, column, toml++'s description, the key and the line.
inline parameter_file parse_parameter_file(std::string_view text, std::string source = "<text>") {
  parameter_file f;
  f.source = std::move(source);
  example_toml::require_ascii(text, f.source);  // toml++ 3.3.0 UB (toml_ascii.hpp)
  try {
    f.table = toml::parse(text, f.source);
  } catch (const toml::parse_error& e) {
    const auto& at = e.source().begin;
    throw invalid_parameter("hfdem: " + f.source + " line " + std::to_string(at.line) + ", column " +
                            std::to_string(at.column) + ": " + std::string(e.description()) +
                            detail::line_context(text, at.line));
  }
  return f;
}

/// Reads and parses a file (invalid_parameter naming `flag`, the option that gave the path, if
/// it cannot be read).
inline parameter_file read_parameter_file(const std::string& path, std::string_view flag = "file") {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw invalid_parameter("hfdem: parameter '" + std::string(flag) + "' = '" + path + "' cannot be read");
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_parameter_file(ss.str(), path);
}

/// \brief Targets from a parsed targets.toml (see the file comment); validates every value and
/// refuses unknown keys.
inline hfdem::experiment::calibration_targets targets_from(const parameter_file& d) {
  hfdem::experiment::calibration_targets t;
  t.material = d.text("material");
  d.located("material", [&] { (void)hfdem::specimen::material_by_name(t.material); });  // lists the names
  auto num = [&](const char* k) { return d.number(std::string("targets.") + k); };
  auto check = [&](const char* k, auto&& f) { d.located(std::string("targets.") + k, f); };
  t.young = num("E_GPa") * 1e9;
  check("E_GPa", [&] { hfdem::require_positive("targets.E_GPa", t.young / 1e9); });
  t.poisson = num("nu");
  check("nu", [&] { hfdem::require_open("targets.nu", t.poisson, 0, 0.5); });
  t.ucs = num("UCS_MPa") * 1e6;
  check("UCS_MPa", [&] { hfdem::require_positive("targets.UCS_MPa", t.ucs / 1e6); });
  t.cohesion = num("cohesion_MPa") * 1e6;
  check("cohesion_MPa", [&] { hfdem::require_positive("targets.cohesion_MPa", t.cohesion / 1e6); });
  t.friction_angle = num("friction_deg");
  check("friction_deg", [&] { hfdem::require_open("targets.friction_deg", t.friction_angle, 0, 90); });
  if (d.has("targets.tensile_MPa")) {
    t.tensile = num("tensile_MPa") * 1e6;
    check("tensile_MPa", [&] { hfdem::require_positive("targets.tensile_MPa", t.tensile / 1e6); });
  }
  if (d.has("targets.brazilian_MPa")) {
    t.brazilian = num("brazilian_MPa") * 1e6;
    check("brazilian_MPa", [&] { hfdem::require_positive("targets.brazilian_MPa", t.brazilian / 1e6); });
  }
  d.refuse_unknown({"material", "targets.E_GPa", "targets.nu", "targets.UCS_MPa", "targets.cohesion_MPa",
                    "targets.friction_deg", "targets.tensile_MPa", "targets.brazilian_MPa"});
  return t;
}

/// \brief A material from a parsed material.toml: the base row named by `material`, with the
/// `[micro]` values replacing its micro-parameters; validated through contact_params.
inline hfdem::specimen::material material_from(const parameter_file& d) {
  hfdem::specimen::material m;
  const std::string name = d.text("material");
  d.located("material", [&] { m = hfdem::specimen::material_by_name(name); });
  std::vector<std::string> known = {"material"};
  for (const auto& f : hfdem::experiment::micro_fields) {
    const std::string key = "micro." + std::string(f.name);
    known.push_back(key);
    if (!d.has(key)) continue;
    const double v = d.number(key);
    d.located(key, [&] {
      if (f.positive) hfdem::require_positive(key, v);
      else hfdem::require_non_negative(key, v);
    });
    m.*(f.member) = v;
  }
  d.refuse_unknown(known);
  d.located("micro", [&] { (void)hfdem::specimen::contact_params(m); });  // validates the combination
  return m;
}

/// material.toml text of a material's micro-parameters (readable by material_from), numbers in
/// shortest round-trip form (read back bit-identical); `comment` (may be several lines) is
/// written as `#` lines after the first line (e.g. how a fitted.toml was fitted).
inline std::string material_toml(const hfdem::specimen::material& m, std::string_view comment = {}) {
  std::ostringstream os;
  os << "# hfdem micro-parameters (PFC names, SI units: Pa, kg/m^3, deg)\n";
  for (std::size_t pos = 0; pos < comment.size();) {
    const std::size_t eol = std::min(comment.find('\n', pos), comment.size());
    os << "# " << comment.substr(pos, eol - pos) << "\n";
    pos = eol + 1;
  }
  os << "material = \"" << m.name << "\"\n\n[micro]\n";  // material names are plain identifiers
  for (const auto& f : hfdem::experiment::micro_fields)
    os << f.name << " = " << hfdem::detail::format_value(m.*(f.member)) << "\n";
  return os.str();
}

/// What calibrate_permeability found and the setting it searched in (aperture.toml).
struct aperture_record {
  std::string material;
  double target_md = 0;    ///< target permeability [md]
  double measured_md = 0;  ///< permeability of the accepted apertures [md]
  double r_min = 0;        ///< smallest disc radius [m]
  double side = 0;         ///< specimen side [m]
  double sigma_x = 0;      ///< confinement of the left/right walls [Pa]
  double sigma_y = 0;      ///< confinement of the bottom/top walls [Pa]
  std::uint64_t seed = 1;  ///< packing seed
  hfdem::flow::residual_closure::params law{};  ///< w0 [m], F0 [N], m_w [-] (MODEL.md §8.3)
};

/// aperture.toml text (toml++; keys in alphabetical order within each table): each value read
/// back by read_aperture equals the computed one bit for bit.
inline std::string aperture_toml(const aperture_record& a) {
  if (a.seed > std::uint64_t(INT64_MAX)) hfdem::throw_invalid("seed", double(a.seed), "[0, 2^63)");
  toml::table law{{"residual_aperture", a.law.residual_aperture},
                  {"half_closure_force", a.law.half_closure_force},
                  {"tension_multiplier", a.law.tension_multiplier}};
  toml::table t{{"material", a.material},         {"target_md", a.target_md}, {"measured_md", a.measured_md},
                {"r_min", a.r_min},               {"side", a.side},           {"sigma_x", a.sigma_x},
                {"sigma_y", a.sigma_y},           {"seed", std::int64_t(a.seed)}, {"aperture", std::move(law)}};
  std::ostringstream os;
  os << "# hfdem aperture calibration (calibrate_permeability, MODEL.md §8.9)\n"
     << "# [aperture]: residual_aperture w0 [m], half_closure_force F0 [N], tension_multiplier m_w [-]\n"
     << toml::toml_formatter(t) << "\n";
  return os.str();
}

/// \brief The residual-closure parameters of an aperture.toml (validated; tension_multiplier 1
/// if absent). Strict as the other readers: residual_aperture and half_closure_force are
/// required, every value must have its type (numbers; `material` a string; `seed` a whole
/// number >= 0), and a key that aperture_toml does not write (a misspelt one) is refused, each
/// naming the file, the line and the key. The search's record (material, target_md, ...) is
/// optional (a hand-written file may carry only [aperture]).
inline hfdem::flow::residual_closure::params aperture_from(const parameter_file& d) {
  if (!d.find("aperture") || !d.find("aperture")->is_table())
    throw invalid_parameter("hfdem: parameter 'aperture' file '" + d.source + "' has no [aperture] table");
  d.refuse_unknown({"material", "target_md", "measured_md", "r_min", "side", "sigma_x", "sigma_y", "seed",
                    "aperture.residual_aperture", "aperture.half_closure_force", "aperture.tension_multiplier"});
  if (d.has("material")) (void)d.text("material");
  for (const char* k : {"target_md", "measured_md", "r_min", "side", "sigma_x", "sigma_y"})
    if (d.has(k)) {
      const double v = d.number(k);
      d.located(k, [&] {
        hfdem::require_finite(k, v);
        hfdem::require_non_negative(k, v);
      });
    }
  if (d.has("seed") && !(d.find("seed")->is_integer() && d.find("seed")->value<std::int64_t>().value_or(-1) >= 0))
    throw invalid_parameter("hfdem: parameter 'seed'" + d.where("seed") + " must be a whole number >= 0");
  hfdem::flow::residual_closure::params p{};
  p.residual_aperture = d.number("aperture.residual_aperture");
  p.half_closure_force = d.number("aperture.half_closure_force");
  p.tension_multiplier = d.has("aperture.tension_multiplier") ? d.number("aperture.tension_multiplier") : 1.0;
  d.located("aperture", [&] { p.validate(); });
  return p;
}
inline hfdem::flow::residual_closure::params read_aperture(const std::string& path,
                                                          std::string_view flag = "--aperture") {
  return aperture_from(read_parameter_file(path, flag));
}

}  // namespace example_params
