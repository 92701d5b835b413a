// SPDX-License-Identifier: MIT
// Scenario files (/work/wt/SCENARIO.md contract; docs/natural_fractures.md "Scenario files"):
// one hydraulic-fracture run with its natural fractures, in TOML, read strictly and written
// back with toml++. `hydraulic_fracture --scenario FILE` and `nf_lab` read them; the sweep
// writes one per run with write_scenario. SI units unless the key's suffix says otherwise
// (`_md` millidarcy, `_deg` degrees). Every key is optional but those marked (required):
//
//   [specimen]  sample (SPEC R3 row), side_m (extent along x = sigma_H), height_m (extent along
//               y = sigma_h; unset: side_m, a square), wellbore_diameter_m, open_length_m,
//               resolution (coarse | spec), seed (integer), notch (sample | none | sigma_H |
//               sigma_h | orthogonal_pairs)
//   [stress]    sigma_H_Pa (along +x), sigma_h_Pa (along +y)
//   [run]       t_max_s (flow-time cap before the fracture reaches a side: hf_params::max_time),
//               reach_pressure_drop (hf_params::reach_pressure_drop, [0, 1); default 0.1 with
//               natural fractures, else 0: common/hf_scenario.hpp)
//   [[fracture]]       x_m, y_m (centre relative to the wellbore centre), angle_deg (trace
//                      direction from +x), length_m (required unless through), through,
//                      filling (required), permeability_md (md, or "matrix" = unset: the
//                      matrix aperture law, docs/natural_fractures.md "Filling permeability")
//   [[fracture_pair]]  distance_m, length_m, alpha_deg, filling, permeability_md (all required)
//   [[fracture_set]]   angle_deg, spacing_m, count (integer), offset_m, through, length_m,
//                      length_law (fixed | uniform | normal | lognormal), length_sd_m,
//                      random_centre, seed (integer), filling (required), permeability_md
//   [classifier]       the interaction classifier's thresholds, keys of common/classifier_options.hpp
//                      (reach_d, link_d, ..., min_cracks (integer), min_line_angle_deg,
//                      pressure_threshold_Pa); unset keys keep the defaults
//
// Float keys accept TOML integers (`t_max_s = 5000`); integer keys refuse floats. Every defect
// is an hfdem::invalid_parameter naming the file, the key (`fracture[1].length_m`) and the
// allowed range or type: a syntax error, an unknown key or table, a wrong type, a value out of
// range, a missing required key, an unknown sample / filling / notch / resolution name.
// scenario_toml writes every field that is set, numbers in toml++'s shortest round-trip form,
// so read -> write -> read gives an equal struct.
#pragma once
#include <hfdem/core/error.hpp>
#include <hfdem/lab/filling.hpp>

#include "classifier_options.hpp"
#include "toml_config.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

namespace hfdem::examples {

/// [specimen]: unset fields take the sample's values (hf_sample) or the flags' defaults.
struct scenario_specimen {
  std::optional<std::string> sample;
  std::optional<double> side_m, height_m, wellbore_diameter_m, open_length_m;
  std::optional<std::string> resolution;
  std::optional<std::uint64_t> seed;
  std::optional<std::string> notch;
  bool operator==(const scenario_specimen&) const = default;
};

struct scenario_stress {
  std::optional<double> sigma_H_Pa, sigma_h_Pa;
  bool operator==(const scenario_stress&) const = default;
};

struct scenario_run {
  std::optional<double> t_max_s;
  std::optional<double> reach_pressure_drop;
  bool operator==(const scenario_run&) const = default;
};

/// [[fracture]]: one natural fracture, centre relative to the wellbore centre.
struct scenario_fracture {
  double x_m = 0, y_m = 0, angle_deg = 0;
  std::optional<double> length_m;
  bool through = false;
  std::string filling;
  std::optional<double> permeability_md;  ///< unset (or "matrix" in the file): the fracture's pipes use the matrix law
  bool operator==(const scenario_fracture&) const = default;
};

/// [[fracture_pair]] (SPEC.md §6, R5): centres at (+b, 0) and (-b, 0), both traces at alpha
/// from the sigma_h (y) direction, i.e. trace direction 90 - alpha degrees from +x (parallel).
struct scenario_fracture_pair {
  double distance_m = 0, length_m = 0, alpha_deg = 0;
  std::string filling;
  double permeability_md = 0;
  bool operator==(const scenario_fracture_pair&) const = default;
};

/// [[fracture_set]]: the fields of specimen::fracture_set (natural_fractures.hpp) + filling.
struct scenario_fracture_set {
  double angle_deg = 0, spacing_m = 0;
  std::int64_t count = 0;
  double offset_m = 0;
  bool through = false;
  double length_m = 0;
  std::string length_law = "fixed";
  double length_sd_m = 0;
  bool random_centre = false;
  std::uint64_t seed = 1;
  std::string filling;
  std::optional<double> permeability_md;
  bool operator==(const scenario_fracture_set&) const = default;
};

struct scenario {
  scenario_specimen specimen;
  scenario_stress stress;
  scenario_run run;
  std::vector<scenario_fracture> fractures;
  std::vector<scenario_fracture_pair> fracture_pairs;
  std::vector<scenario_fracture_set> fracture_sets;
  example_classifier::threshold_values classifier{};  ///< [classifier]: unset = the default
  bool has_natural_fractures() const { return !fractures.empty() || !fracture_pairs.empty() || !fracture_sets.empty(); }
  bool operator==(const scenario&) const = default;
};

/// Names the [specimen] keys accept (checked by the reader).
inline const std::set<std::string>& scenario_notch_names() {
  static const std::set<std::string> s = {"sample", "none", "sigma_H", "sigma_h", "orthogonal_pairs"};
  return s;
}
inline const std::set<std::string>& scenario_length_laws() {
  static const std::set<std::string> s = {"fixed", "uniform", "normal", "lognormal"};
  return s;
}
inline const std::set<std::string>& scenario_sample_names() {
  static const std::set<std::string> s = {"sandstone1.1", "sandstone1.2", "sandstone2.5", "sandstone2.7", "mortar"};
  return s;
}

/// Largest length a scenario accepts [m] (a laboratory block is decimetres).
inline constexpr double scenario_max_length = 10.0;
/// Largest stress / permeability / time a scenario accepts.
inline constexpr double scenario_max_stress = 1e9;          // [Pa]
inline constexpr double scenario_max_permeability_md = 1e9;  // [md]
inline constexpr double scenario_max_time = 1e9;            // [s]

namespace detail {

struct scenario_reader {
  std::string file;

  [[noreturn]] void fail(const std::string& key, const std::string& what) const {
    throw invalid_parameter("hfdem: scenario file '" + file + "': parameter '" + key + "' " + what);
  }
  static std::string type_of(const toml::node& n) {
    return n.is_integer() ? "integer" : n.is_floating_point() ? "float" : n.is_string() ? "string"
         : n.is_boolean() ? "boolean" : n.is_table() ? "table" : n.is_array() ? "array" : "date/time";
  }
  void only(const toml::table& t, const std::set<std::string>& allowed, const std::string& prefix) const {
    for (const auto& [k, v] : t) {
      (void)v;
      const std::string key(k.str());
      if (!allowed.count(key)) {
        std::string list;
        for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
        fail(prefix + key, "is not a known key; valid: " + list);
      }
    }
  }
  /// A float key (a TOML integer is accepted) in [lo, hi] (open ends when lo_open / hi_open).
  std::optional<double> number(const toml::table& t, const std::string& key, const std::string& prefix, double lo,
                               double hi, bool lo_open = false) const {
    const toml::node* n = t.get(key);
    if (!n) return std::nullopt;
    double v = 0;
    if (n->is_floating_point()) v = n->as_floating_point()->get();
    else if (n->is_integer()) v = double(n->as_integer()->get());
    else fail(prefix + key, "must be a number, not a " + type_of(*n));
    const bool ok = std::isfinite(v) && (lo_open ? v > lo : v >= lo) && v <= hi;
    if (!ok)
      fail(prefix + key, "= " + hfdem::detail::format_value(v) + " is outside the allowed range " + (lo_open ? "(" : "[") +
                             hfdem::detail::format_value(lo) + ", " + hfdem::detail::format_value(hi) + "]");
    return v;
  }
  double required_number(const toml::table& t, const std::string& key, const std::string& prefix, double lo, double hi,
                         bool lo_open = false) const {
    const auto v = number(t, key, prefix, lo, hi, lo_open);
    if (!v) fail(prefix + key, "is missing (required)");
    return *v;
  }
  std::optional<std::int64_t> integer(const toml::table& t, const std::string& key, const std::string& prefix,
                                      std::int64_t lo, std::int64_t hi) const {
    const toml::node* n = t.get(key);
    if (!n) return std::nullopt;
    if (!n->is_integer()) fail(prefix + key, "must be an integer, not a " + type_of(*n));
    const std::int64_t v = n->as_integer()->get();
    if (v < lo || v > hi)
      fail(prefix + key, "= " + std::to_string(v) + " is outside the allowed range [" + std::to_string(lo) + ", " +
                             std::to_string(hi) + "]");
    return v;
  }
  std::optional<bool> boolean(const toml::table& t, const std::string& key, const std::string& prefix) const {
    const toml::node* n = t.get(key);
    if (!n) return std::nullopt;
    if (!n->is_boolean()) fail(prefix + key, "must be a boolean (true or false), not a " + type_of(*n));
    return n->as_boolean()->get();
  }
  std::optional<std::string> name(const toml::table& t, const std::string& key, const std::string& prefix,
                                  const std::set<std::string>& valid) const {
    const toml::node* n = t.get(key);
    if (!n) return std::nullopt;
    if (!n->is_string()) fail(prefix + key, "must be a string, not a " + type_of(*n));
    const std::string v = n->as_string()->get();
    if (!valid.empty() && !valid.count(v)) {
      std::string list;
      for (const auto& a : valid) list += (list.empty() ? "" : ", ") + a;
      fail(prefix + key, "= '" + v + "' is not a valid name; valid: " + list);
    }
    return v;
  }
  std::string filling(const toml::table& t, const std::string& prefix) const {
    const toml::node* n = t.get("filling");
    if (!n) fail(prefix + "filling", "is missing (required)");
    if (!n->is_string()) fail(prefix + "filling", "must be a string, not a " + type_of(*n));
    const std::string v = n->as_string()->get();
    try {
      (void)lab::filling_by_name(v);
    } catch (const invalid_parameter&) {
      fail(prefix + "filling", "= '" + v + "' is not a known filling; valid: " + lab::filling_names());
    }
    return v;
  }
  /// permeability_md of a fracture: a number (0, max] [md], or "matrix" (docs/natural_fractures.md
  /// "Filling permeability": the fracture's pipes take the matrix aperture law; = unset).
  std::optional<double> permeability(const toml::table& t, const std::string& prefix) const {
    const toml::node* n = t.get("permeability_md");
    if (n && n->is_string()) {
      if (n->as_string()->get() != "matrix")
        fail(prefix + "permeability_md", "= '" + n->as_string()->get() + "' is not a permeability; valid: a number in (0, " +
                                             hfdem::detail::format_value(scenario_max_permeability_md) + "] md or 'matrix'");
      return std::nullopt;
    }
    return number(t, "permeability_md", prefix, 0, scenario_max_permeability_md, true);
  }
  const toml::table* table(const toml::table& doc, const std::string& key) const {
    const toml::node* n = doc.get(key);
    if (!n) return nullptr;
    if (!n->is_table()) fail(key, "must be a table ([" + key + "]), not a " + type_of(*n));
    return n->as_table();
  }
  /// The tables of an array of tables [[key]].
  std::vector<const toml::table*> tables(const toml::table& doc, const std::string& key) const {
    std::vector<const toml::table*> out;
    const toml::node* n = doc.get(key);
    if (!n) return out;
    if (!n->is_array_of_tables()) fail(key, "must be an array of tables ([[" + key + "]]), not a " + type_of(*n));
    for (const auto& e : *n->as_array()) out.push_back(e.as_table());
    return out;
  }
};

}  // namespace detail

/// \brief Parses scenario text (`file` names it in messages); strict (file comment).
inline scenario parse_scenario(std::string_view text, const std::string& file = "<text>") {
  example_toml::require_ascii(text, "scenario file '" + file + "'");  // toml++ 3.3.0 UB (toml_ascii.hpp)
  toml::table doc;
  try {
    doc = toml::parse(text, file);
  } catch (const toml::parse_error& e) {
    std::ostringstream os;
    os << "hfdem: scenario file '" << file << "' line " << e.source().begin.line << ": " << e.description();
    throw invalid_parameter(os.str());
  }
  const detail::scenario_reader rd{file};
  rd.only(doc, {"specimen", "stress", "run", "fracture", "fracture_pair", "fracture_set", "classifier"}, "");
  scenario s;
  const double L = scenario_max_length;
  if (const auto* t = rd.table(doc, "specimen")) {
    const std::string p = "specimen.";
    rd.only(*t, {"sample", "side_m", "height_m", "wellbore_diameter_m", "open_length_m", "resolution", "seed", "notch"}, p);
    auto& o = s.specimen;
    o.sample = rd.name(*t, "sample", p, scenario_sample_names());
    o.side_m = rd.number(*t, "side_m", p, 0, L, true);
    o.height_m = rd.number(*t, "height_m", p, 0, L, true);
    o.wellbore_diameter_m = rd.number(*t, "wellbore_diameter_m", p, 0, L, true);
    o.open_length_m = rd.number(*t, "open_length_m", p, 0, L, true);
    o.resolution = rd.name(*t, "resolution", p, {"coarse", "spec"});
    if (const auto v = rd.integer(*t, "seed", p, 0, std::numeric_limits<std::int64_t>::max())) o.seed = std::uint64_t(*v);
    o.notch = rd.name(*t, "notch", p, scenario_notch_names());
    if (o.side_m && o.wellbore_diameter_m && !(*o.wellbore_diameter_m < *o.side_m))
      rd.fail(p + "wellbore_diameter_m", "= " + hfdem::detail::format_value(*o.wellbore_diameter_m) +
                                             " is outside the allowed range (0, side_m)");
    if (o.height_m && o.wellbore_diameter_m && !(*o.wellbore_diameter_m < *o.height_m))
      rd.fail(p + "wellbore_diameter_m", "= " + hfdem::detail::format_value(*o.wellbore_diameter_m) +
                                             " is outside the allowed range (0, height_m)");
  }
  if (const auto* t = rd.table(doc, "stress")) {
    const std::string p = "stress.";
    rd.only(*t, {"sigma_H_Pa", "sigma_h_Pa"}, p);
    s.stress.sigma_H_Pa = rd.number(*t, "sigma_H_Pa", p, 0, scenario_max_stress);
    s.stress.sigma_h_Pa = rd.number(*t, "sigma_h_Pa", p, 0, scenario_max_stress);
  }
  if (const auto* t = rd.table(doc, "run")) {
    rd.only(*t, {"t_max_s", "reach_pressure_drop"}, "run.");
    s.run.t_max_s = rd.number(*t, "t_max_s", "run.", 0, scenario_max_time, true);
    s.run.reach_pressure_drop = rd.number(*t, "reach_pressure_drop", "run.", 0, 0.99);
  }
  const auto tables = rd.tables(doc, "fracture");
  for (std::size_t k = 0; k < tables.size(); ++k) {
    const auto& t = *tables[k];
    const std::string p = "fracture[" + std::to_string(k) + "].";
    rd.only(t, {"x_m", "y_m", "angle_deg", "length_m", "through", "filling", "permeability_md"}, p);
    scenario_fracture f;
    f.x_m = rd.number(t, "x_m", p, -L, L).value_or(0);
    f.y_m = rd.number(t, "y_m", p, -L, L).value_or(0);
    f.angle_deg = rd.number(t, "angle_deg", p, -360, 360).value_or(0);
    f.length_m = rd.number(t, "length_m", p, 0, L, true);
    f.through = rd.boolean(t, "through", p).value_or(false);
    if (!f.through && !f.length_m) rd.fail(p + "length_m", "is missing (required unless through = true)");
    f.filling = rd.filling(t, p);
    f.permeability_md = rd.permeability(t, p);
    s.fractures.push_back(f);
  }
  const auto pairs = rd.tables(doc, "fracture_pair");
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    const auto& t = *pairs[k];
    const std::string p = "fracture_pair[" + std::to_string(k) + "].";
    rd.only(t, {"distance_m", "length_m", "alpha_deg", "filling", "permeability_md"}, p);
    scenario_fracture_pair f;
    f.distance_m = rd.required_number(t, "distance_m", p, 0, L, true);
    f.length_m = rd.required_number(t, "length_m", p, 0, L, true);
    f.alpha_deg = rd.required_number(t, "alpha_deg", p, -90, 90);
    f.filling = rd.filling(t, p);
    f.permeability_md = rd.required_number(t, "permeability_md", p, 0, scenario_max_permeability_md, true);
    s.fracture_pairs.push_back(f);
  }
  const auto sets = rd.tables(doc, "fracture_set");
  for (std::size_t k = 0; k < sets.size(); ++k) {
    const auto& t = *sets[k];
    const std::string p = "fracture_set[" + std::to_string(k) + "].";
    rd.only(t, {"angle_deg", "spacing_m", "count", "offset_m", "through", "length_m", "length_law", "length_sd_m",
                "random_centre", "seed", "filling", "permeability_md"},
            p);
    scenario_fracture_set f;
    f.angle_deg = rd.number(t, "angle_deg", p, -360, 360).value_or(0);
    f.spacing_m = rd.number(t, "spacing_m", p, 0, L).value_or(0);
    f.count = rd.integer(t, "count", p, 0, 100000).value_or(0);
    if (f.count == 0 && !(f.spacing_m > 0)) rd.fail(p + "spacing_m", "must be > 0 when count is 0 or unset");
    f.offset_m = rd.number(t, "offset_m", p, -L, L).value_or(0);
    f.through = rd.boolean(t, "through", p).value_or(false);
    const auto len = rd.number(t, "length_m", p, 0, L, true);
    if (!f.through && !len) rd.fail(p + "length_m", "is missing (required unless through = true)");
    f.length_m = len.value_or(0);
    f.length_law = rd.name(t, "length_law", p, scenario_length_laws()).value_or("fixed");
    f.length_sd_m = rd.number(t, "length_sd_m", p, 0, L).value_or(0);
    f.random_centre = rd.boolean(t, "random_centre", p).value_or(false);
    f.seed = std::uint64_t(rd.integer(t, "seed", p, 0, std::numeric_limits<std::int64_t>::max()).value_or(1));
    f.filling = rd.filling(t, p);
    f.permeability_md = rd.permeability(t, p);
    s.fracture_sets.push_back(f);
  }
  if (const auto* t = rd.table(doc, "classifier")) {
    const std::string p = "classifier.";
    std::set<std::string> keys;
    for (const auto& k : example_classifier::threshold_keys) keys.insert(std::string(k.key));
    rd.only(*t, keys, p);
    for (std::size_t k = 0; k < example_classifier::n_thresholds; ++k) {
      const std::string key(example_classifier::threshold_keys[k].key);
      if (example_classifier::threshold_keys[k].member) {
        s.classifier[k] = rd.number(*t, key, p, -std::numeric_limits<double>::max(), std::numeric_limits<double>::max());
      } else if (const auto v = rd.integer(*t, key, p, 1, 1000000000)) {
        s.classifier[k] = double(*v);
      }
    }
    try {  // the library's ranges (interaction_fields), named by the file's key
      (void)example_classifier::apply(s.classifier, [&](std::size_t k) { return p + std::string(example_classifier::threshold_keys[k].key); });
    } catch (const invalid_parameter& e) {
      std::string m = e.what();
      const std::string head = "hfdem: ";
      if (m.rfind(head, 0) == 0) m = m.substr(head.size());
      throw invalid_parameter("hfdem: scenario file '" + file + "': " + m);
    }
  }
  return s;
}

/// The classifier thresholds of a scenario (its [classifier] keys over the defaults; checked by
/// the reader).
inline analysis::interaction_params classifier_params(const scenario& s) {
  return example_classifier::apply(s.classifier, [](std::size_t k) { return "classifier." + std::string(example_classifier::threshold_keys[k].key); });
}

/// Reads a scenario file (invalid_parameter naming `flag` when it cannot be read).
inline scenario read_scenario(const std::filesystem::path& path, const std::string& flag = "--scenario") {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw invalid_parameter("hfdem: parameter '" + flag + "' = '" + path.string() + "' cannot be read");
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_scenario(ss.str(), path.string());
}

/// Scenario text of s (parse_scenario reads it back equal). `comment` lines go first as `#` lines.
inline std::string scenario_toml(const scenario& s, std::string_view comment = {}) {
  toml::table doc;
  toml::table sp;
  const auto& o = s.specimen;
  if (o.sample) sp.insert("sample", *o.sample);
  if (o.side_m) sp.insert("side_m", *o.side_m);
  if (o.height_m) sp.insert("height_m", *o.height_m);
  if (o.wellbore_diameter_m) sp.insert("wellbore_diameter_m", *o.wellbore_diameter_m);
  if (o.open_length_m) sp.insert("open_length_m", *o.open_length_m);
  if (o.resolution) sp.insert("resolution", *o.resolution);
  if (o.seed) sp.insert("seed", std::int64_t(*o.seed));
  if (o.notch) sp.insert("notch", *o.notch);
  if (!sp.empty()) doc.insert("specimen", sp);
  toml::table st;
  if (s.stress.sigma_H_Pa) st.insert("sigma_H_Pa", *s.stress.sigma_H_Pa);
  if (s.stress.sigma_h_Pa) st.insert("sigma_h_Pa", *s.stress.sigma_h_Pa);
  if (!st.empty()) doc.insert("stress", st);
  toml::table run;
  if (s.run.t_max_s) run.insert("t_max_s", *s.run.t_max_s);
  if (s.run.reach_pressure_drop) run.insert("reach_pressure_drop", *s.run.reach_pressure_drop);
  if (!run.empty()) doc.insert("run", run);
  if (!s.fractures.empty()) {
    toml::array a;
    for (const auto& f : s.fractures) {
      toml::table t{{"x_m", f.x_m}, {"y_m", f.y_m}, {"angle_deg", f.angle_deg}, {"through", f.through}, {"filling", f.filling}};
      if (f.length_m) t.insert("length_m", *f.length_m);
      if (f.permeability_md) t.insert("permeability_md", *f.permeability_md);
      a.push_back(t);
    }
    doc.insert("fracture", a);
  }
  if (!s.fracture_pairs.empty()) {
    toml::array a;
    for (const auto& f : s.fracture_pairs)
      a.push_back(toml::table{{"distance_m", f.distance_m}, {"length_m", f.length_m}, {"alpha_deg", f.alpha_deg},
                              {"filling", f.filling}, {"permeability_md", f.permeability_md}});
    doc.insert("fracture_pair", a);
  }
  if (!s.fracture_sets.empty()) {
    toml::array a;
    for (const auto& f : s.fracture_sets) {
      toml::table t{{"angle_deg", f.angle_deg},   {"spacing_m", f.spacing_m},       {"count", f.count},
                    {"offset_m", f.offset_m},     {"through", f.through},           {"length_law", f.length_law},
                    {"length_sd_m", f.length_sd_m}, {"random_centre", f.random_centre}, {"seed", std::int64_t(f.seed)},
                    {"filling", f.filling}};
      if (!f.through || f.length_m > 0) t.insert("length_m", f.length_m);
      if (f.permeability_md) t.insert("permeability_md", *f.permeability_md);
      a.push_back(t);
    }
    doc.insert("fracture_set", a);
  }
  toml::table cl;
  for (std::size_t k = 0; k < example_classifier::n_thresholds; ++k)
    if (const auto& v = s.classifier[k]) {
      if (example_classifier::threshold_keys[k].member) cl.insert(std::string(example_classifier::threshold_keys[k].key), *v);
      else cl.insert(std::string(example_classifier::threshold_keys[k].key), std::int64_t(*v));
    }
  if (!cl.empty()) doc.insert("classifier", cl);
  return example_toml::toml_text(doc, comment);
}

/// Writes scenario_toml(s, comment) to `path` (directories created; invalid_parameter when it cannot).
inline void write_scenario(const std::filesystem::path& path, const scenario& s, std::string_view comment = {}) {
  const std::string text = scenario_toml(s, comment);
  if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path());
  std::ofstream out(path, std::ios::binary);
  if (!out) throw invalid_parameter("hfdem: parameter 'scenario file' = '" + path.string() + "' cannot be written");
  out << text;
}

}  // namespace hfdem::examples
