// SPDX-License-Identifier: MIT
// The interaction classifier's thresholds (analysis/interaction_classifier.hpp,
// interaction_params; docs/natural_fractures.md "Classifier thresholds") as the user writes
// them: one key per field, with the unit in its suffix as the scenario files do (`_d` mean
// particle diameters, `_deg` degrees, `_Pa` pascal; min_cracks a whole number). The same key is
//   - the scenario file's [classifier] table key (`reach_d = 1.5`),
//   - the flag --classifier-<key with dashes> of hydraulic_fracture and nf_lab
//     (`--classifier-reach-d 1.5`),
//   - the key of summary.json's `classifier` object (every threshold the run used).
// The lengths stay in mean diameters d rather than metres because the rules compare crack
// positions whose spacing is set by the packing: a threshold in d means the same at every
// resolution, one in metres would not (coarse R4 packings have d = 1.9-2.8 mm, the SPEC
// resolution 0.76 mm). A bad value throws invalid_parameter naming the key or flag, the value
// and the allowed range (the library's range, interaction_fields).
#pragma once
#include <CLI/CLI.hpp>

#include <hfdem/analysis/interaction_classifier.hpp>
#include <hfdem/core/error.hpp>

#include "json_output.hpp"

#include <array>
#include <cmath>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

namespace example_classifier {

namespace an = hfdem::analysis;

/// One threshold: its library field (interaction_fields' name), its user key and what it means.
struct threshold_key {
  std::string_view field;
  std::string_view key;
  std::string_view help;
  double an::interaction_params::*member = nullptr;  ///< null for min_cracks (an int)
};

inline constexpr std::size_t n_thresholds = an::interaction_fields.size();

/// In interaction_fields order.
inline const std::array<threshold_key, n_thresholds> threshold_keys = {{
    {"reach", "reach_d", "a crack this close to a trace has reached it [d]", &an::interaction_params::reach},
    {"link", "link_d", "cracks this close are connected [d]", &an::interaction_params::link},
    {"approach_length", "approach_length_d", "near-side cracks this close fit the approach line [d]",
     &an::interaction_params::approach_length},
    {"reinitiation_band", "reinitiation_band_d", "a continuation starts within this of the trace [d]",
     &an::interaction_params::reinitiation_band},
    {"continuation_length", "continuation_length_d", "a continuation reaches this far beyond the trace [d]",
     &an::interaction_params::continuation_length},
    {"min_cracks", "min_cracks", "cracks of a continuation, tip cluster or band chain (whole number)", nullptr},
    {"offset_threshold", "offset_threshold_d", "larger start offsets are offset crosses [d]",
     &an::interaction_params::offset_threshold},
    {"tip_radius", "tip_radius_d", "cracks this close to a tip belong to it [d]", &an::interaction_params::tip_radius},
    {"parallel_min_length", "parallel_min_length_d", "growth along the trace for parallel propagation [d]",
     &an::interaction_params::parallel_min_length},
    {"slip_threshold", "slip_threshold_d", "slip of a slipped joint [d]", &an::interaction_params::slip_threshold},
    {"slip_min_length", "slip_min_length_d", "slipped length for shear slippage [d]",
     &an::interaction_params::slip_min_length},
    {"min_line_angle", "min_line_angle_deg", "smallest angle of a fitted line to the trace that is intersected [deg]",
     &an::interaction_params::min_line_angle},
    {"pressure_threshold", "pressure_threshold_Pa", "a pipe above this pressure is pressurised [Pa]",
     &an::interaction_params::pressure_threshold},
}};

/// "--classifier-" + key with '_' as '-'.
inline std::string flag_of(std::string_view key) {
  std::string f = "--classifier-";
  for (char c : key) f.push_back(c == '_' ? '-' : c);
  return f;
}

/// Per threshold: the value given (a flag or a file key), unset = keep.
using threshold_values = std::array<std::optional<double>, n_thresholds>;

inline double get(const an::interaction_params& p, std::size_t k) {
  return threshold_keys[k].member ? p.*(threshold_keys[k].member) : double(p.min_cracks);
}

/// p with the set values of v; every field then checked, a bad one named `name_of(k)`.
template <class NameOf>
an::interaction_params apply(const threshold_values& v, NameOf&& name_of, an::interaction_params p = {}) {
  for (std::size_t k = 0; k < n_thresholds; ++k) {
    if (!v[k]) continue;
    if (threshold_keys[k].member) {
      p.*(threshold_keys[k].member) = *v[k];
    } else {
      const double x = *v[k];
      if (!(x >= 1 && x <= 1e9 && x == std::floor(x)))
        hfdem::throw_invalid(name_of(k), x, "[1, 1e9], a whole number");
      p.min_cracks = int(x);
    }
  }
  for (std::size_t k = 0; k < n_thresholds; ++k) an::interaction_fields[k].check(p, name_of(k));
  return p;
}

/// Flags of a CLI11 app: one --classifier-<key> per threshold (file comment).
struct classifier_flags {
  std::array<double, n_thresholds> value{};
  std::array<CLI::Option*, n_thresholds> option{};

  void add(CLI::App& app) {
    const an::interaction_params d{};
    for (std::size_t k = 0; k < n_thresholds; ++k) {
      value[k] = get(d, k);
      option[k] = app.add_option(flag_of(threshold_keys[k].key), value[k],
                                 std::string("interaction classifier: ") + std::string(threshold_keys[k].help) +
                                     " (default " + hfdem::detail::format_value(get(d, k)) + ")")
                      ->group("Interaction classifier");
    }
  }
  /// The flags given.
  threshold_values given() const {
    threshold_values v;
    for (std::size_t k = 0; k < n_thresholds; ++k)
      if (option[k] && option[k]->count() > 0) v[k] = value[k];
    return v;
  }
  /// The flags given as command-line arguments (to pass on to a child run).
  std::vector<std::string> arguments() const {
    std::vector<std::string> a;
    const auto v = given();
    for (std::size_t k = 0; k < n_thresholds; ++k)
      if (v[k]) {
        a.push_back(flag_of(threshold_keys[k].key));
        a.push_back(hfdem::detail::format_value(*v[k]));
      }
    return a;
  }
  /// base with the flags given applied and checked (a bad value names its flag).
  an::interaction_params apply_to(const an::interaction_params& base = {}) const {
    const auto v = given();
    return example_classifier::apply(v, [&](std::size_t k) { return flag_of(threshold_keys[k].key); }, base);
  }
};

/// summary.json's `classifier` object: every threshold by its key.
inline example_json::json to_json(const an::interaction_params& p) {
  example_json::json j = example_json::json::object();
  for (std::size_t k = 0; k < n_thresholds; ++k) {
    if (threshold_keys[k].member) j[std::string(threshold_keys[k].key)] = get(p, k);
    else j[std::string(threshold_keys[k].key)] = p.min_cracks;
  }
  return j;
}

}  // namespace example_classifier
