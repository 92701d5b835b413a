// SPDX-License-Identifier: MIT
/// \file Which micro-parameters a hydraulic-fracture run uses (issue 19 item 2, "calibrate, then
/// predict"): by default the fitted file of the sample's material, found by name in the fitted
/// folder (examples/calibrate/fitted/<material>.toml, what `calibrate --fit` writes as
/// DIR/fitted.toml), with its fit record <material>.fit.json beside it (the `fit` object of the
/// fit run's summary.json, which `calibrate --fit` also writes as DIR/fit.json: accepted, and
/// per property target, confirmed, error, tolerance). `--params FILE` overrides (its record is
/// FILE with .toml replaced by .fit.json, when present); `--params spec` and `--model study`
/// use the SPEC §2 row; a material with no fitted file uses the SPEC §2 row too. The choice,
/// the file and the fit record go to summary.json (put_micro_summary; docs/hydraulic_fracture.md).
/// Used by hydraulic_fracture and hf_isotropic (their --params / --fitted-dir: hf_options.hpp
/// add_micro_options).
#pragma once
#include "json_output.hpp"
#include "parameter_toml.hpp"

#include <hfdem/core/error.hpp>
#include <hfdem/specimen/materials.hpp>

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

namespace example_params {

/// The fitted folder of the source tree (examples/calibrate/fitted).
inline std::string default_fitted_dir() {
#ifdef HFDEM_SOURCE_DIR
  return std::string(HFDEM_SOURCE_DIR) + "/examples/calibrate/fitted";
#else
  return "examples/calibrate/fitted";
#endif
}

/// The micro-parameters chosen for a run, and why.
struct micro_choice {
  std::optional<hfdem::specimen::material> micro;  ///< empty: the SPEC §2 row of the material
  std::string source;  ///< the file read, or "SPEC §2 table"
  std::string choice;  ///< "fitted", "--params", "spec (...)": why this source
  example_json::json fit = nullptr;  ///< the fit record (accepted, properties), null when none
};

/// The fit record beside a micro-parameter file: `path` with ".toml" replaced by ".fit.json";
/// null if there is none. A record that is not a JSON object with a boolean `accepted` is bad
/// input (invalid_parameter naming the file).
inline example_json::json read_fit_record(const std::string& path) {
  std::string rec = path;
  if (rec.size() >= 5 && rec.compare(rec.size() - 5, 5, ".toml") == 0) rec.resize(rec.size() - 5);
  rec += ".fit.json";
  if (!std::filesystem::is_regular_file(rec)) return nullptr;
  example_json::json j;
  try {
    j = example_json::read_json_file(rec);
  } catch (const std::exception& e) {
    throw invalid_parameter("hfdem: fit record '" + rec + "' cannot be read: " + e.what());
  }
  if (!j.is_object() || !j.contains("accepted") || !j["accepted"].is_boolean())
    throw invalid_parameter("hfdem: fit record '" + rec + "' has no boolean 'accepted' (the `fit` object of calibrate --fit's summary.json)");
  j["file"] = rec;
  return j;
}

/// \brief The micro-parameters of a run on `material`: `params` is the --params value (empty:
/// the default, "spec": the SPEC §2 row, otherwise a material.toml), `fitted_dir` the folder
/// searched by material name, `study` the study preset (SPEC §2 row; a --params file is left
/// to apply_model_preset to refuse). A fitted file whose `material` is another material is bad
/// input.
inline micro_choice choose_micro(std::string_view material, const std::string& params, const std::string& fitted_dir,
                                 bool study) {
  micro_choice c;
  auto load = [&](const std::string& path, std::string_view flag) {
    c.micro = material_from(read_parameter_file(path, flag));
    c.source = path;
    c.fit = read_fit_record(path);
  };
  if (params == "spec") {
    c.source = "SPEC §2 table";
    c.choice = "spec (--params spec)";
  } else if (!params.empty()) {
    load(params, "--params");
    c.choice = "--params";
  } else if (study) {
    c.source = "SPEC §2 table";
    c.choice = "spec (--model study)";
  } else {
    const std::string path = fitted_dir + "/" + std::string(material) + ".toml";
    if (std::filesystem::is_regular_file(path)) {
      load(path, "fitted file");
      if (c.micro->name != material)
        throw invalid_parameter("hfdem: fitted file '" + path + "' is of material '" + std::string(c.micro->name) +
                                "', not '" + std::string(material) + "'");
      c.choice = "fitted";
    } else {
      c.source = "SPEC §2 table";
      c.choice = "spec (no fitted file " + path + ")";
    }
  }
  return c;
}

/// The summary.json keys of a choice (hydraulic_fracture, hf_isotropic): micro_parameters_source
/// (the file, or "SPEC §2 table"), micro_parameters_choice (why) and micro_parameters_fit (the
/// fit record, null when none).
inline void put_micro_summary(example_json::json& j, const micro_choice& c) {
  j["micro_parameters_source"] = c.source;
  j["micro_parameters_choice"] = c.choice;
  j["micro_parameters_fit"] = c.fit;
}

}  // namespace example_params
