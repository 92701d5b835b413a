// SPDX-License-Identifier: MIT
/// \file `sweep collect`: every run's inputs and outputs in OUT/results.json and
/// OUT/results.csv (docs/sweep.md "Results"). Per run: the index, the five R5 quantities
/// (b_cm, l_cm, alpha_deg, sigma_h_MPa, Kn_md: the table's value, else the scenario's), any
/// further table column, the state, exit status and attempts, and from out/summary.json
/// (SCENARIO.md "Results"): the wings with their classes (`wings`, as hydraulic_fracture writes
/// them), breakdown pressure and time, pressure rebound, stop reason, and the wall time (all
/// attempts, from the manifest). A key the summary lacks is null; so is every output of an
/// unfinished run. The CSV has one row per run with the wings flattened (wing1_class, ...).
#pragma once
#include "run_folder.hpp"
#include "run_scenario.hpp"

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

namespace sweep {

/// The five quantities of SPEC R5's table, always in the results.
inline constexpr std::string_view r5_columns[] = {"b_cm", "l_cm", "alpha_deg", "sigma_h_MPa", "Kn_md"};

/// Outputs read from summary.json (SCENARIO.md "Results", plus the R3 initiation).
inline constexpr std::string_view summary_keys[] = {"breakdown_pressure_MPa", "breakdown_time_s", "initiation_pressure_MPa",
                                                    "pressure_rebound_MPa",   "stabilised_pressure_MPa", "reached_boundary_time_s",
                                                    "stop_reason",            "particles",        "flow_steps"};

/// Wing fields of the contract, flattened into the CSV in this order.
inline constexpr std::string_view wing_keys[] = {"wing",
                                                 "class",
                                                 "also",
                                                 "fracture",
                                                 "offset_mm",
                                                 "tip",
                                                 "intersection_time_s",
                                                 "intersection_pressure_MPa",
                                                 "reinitiation_time_s",
                                                 "reinitiation_pressure_MPa",
                                                 "pressure_rebound_MPa"};

/// The value of `column` in a scenario (JSON copy), in the column's unit; null when absent.
inline json scenario_value(const json& scenario, std::string_view column) {
  const column_target& t = target_of(column);
  const json* table = nullptr;
  if (t.table == "fracture_pair") {
    if (scenario.contains("fracture_pair") && scenario["fracture_pair"].is_array() && !scenario["fracture_pair"].empty())
      table = &scenario["fracture_pair"][0];
  } else if (scenario.contains(std::string(t.table))) {
    table = &scenario[std::string(t.table)];
  }
  if (table == nullptr || !table->contains(std::string(t.key)) || !(*table)[std::string(t.key)].is_number()) return nullptr;
  return scaled((*table)[std::string(t.key)].get<double>(), -t.shift);
}

/// One run's entry of results.json.
inline json collect_run(const fs::path& dir, const run_row& row, const std::vector<std::string>& columns) {
  const run_paths r(dir, row.index);
  json e = json::object();
  e["index"] = row.index;
  const auto manifest = read_json_if(r.manifest());
  const json scenario = manifest && manifest->contains("scenario") ? (*manifest)["scenario"] : json::object();
  for (auto c : r5_columns) {
    const auto v = row.value(c);
    e[std::string(c)] = v ? json(*v) : scenario_value(scenario, c);
  }
  for (const auto& c : columns)
    if (!e.contains(c)) e[c] = *row.value(c);
  const run_state st = state_of(r);
  e["state"] = state_name(st);
  e["exit_status"] = manifest && manifest->contains("exit_status") ? (*manifest)["exit_status"] : json();
  e["attempts"] = manifest && manifest->contains("attempts") ? (*manifest)["attempts"].size() : 0;
  const auto summary = (st == run_state::done) ? read_json_if(r.summary()) : std::nullopt;
  e["wings"] = summary && summary->contains("wings") ? (*summary)["wings"] : json::array();
  for (auto k : summary_keys) {
    const std::string key(k);
    e[key] = summary && summary->contains(key) ? (*summary)[key] : json();
  }
  // the manifest's: every attempt's wall time (summary.json's wall_time_s is the last attempt's)
  e["wall_time_s"] = manifest && manifest->contains("wall_time_s") ? (*manifest)["wall_time_s"] : json();
  e["run_folder"] = fs::relative(r.dir, dir).string();
  return e;
}

namespace detail {
/// A CSV field: numbers in round-trip form, null empty, text quoted when it needs it.
inline std::string csv_field(const json& v) {
  if (v.is_null()) return "";
  if (v.is_number_integer()) return std::to_string(v.get<long long>());
  if (v.is_number()) return hfdem::detail::format_value(v.get<double>());
  if (v.is_boolean()) return v.get<bool>() ? "true" : "false";
  std::string s;
  if (v.is_string()) s = v.get<std::string>();
  else if (v.is_array()) {
    for (const auto& x : v) s += (s.empty() ? "" : ";") + (x.is_string() ? x.get<std::string>() : x.dump());
  } else s = v.dump();
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += (c == '"') ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}
}  // namespace detail

/// results.json: {sweep: {...}, runs: [...]}; results.csv with the wings flattened.
inline json collect(const fs::path& dir, const run_table& t) {
  json runs = json::array();
  std::size_t max_wings = 0;
  std::size_t counts[5] = {};
  for (const auto& row : t.rows) {
    json e = collect_run(dir, row, t.columns);
    max_wings = std::max(max_wings, e["wings"].size());
    const std::string s = e["state"];
    for (int k = 0; k < 5; ++k)
      if (s == state_name(run_state(k))) ++counts[k];
    runs.push_back(std::move(e));
  }
  json j = json::object();
  json sw = json::object();
  sw["folder"] = fs::absolute(dir).string();
  sw["table"] = t.source;
  sw["runs"] = t.rows.size();
  for (int k = 0; k < 5; ++k) sw[state_name(run_state(k))] = counts[k];
  j["sweep"] = sw;
  j["runs"] = runs;
  write_json(dir / "results.json", j);

  std::string csv;
  std::vector<std::string> head;
  if (!runs.empty())
    for (const auto& [k, v] : runs[0].items())
      if (k != "wings") head.push_back(k);
  std::string line;
  for (const auto& h : head) line.append(line.empty() ? "" : ",").append(h);
  for (std::size_t w = 0; w < max_wings; ++w)
    for (auto k : wing_keys) {
      // appended piece by piece: g++ 12 warns (-Wrestrict, a false positive) on the chained +
      line.append(",wing").append(std::to_string(w + 1)).append("_").append(k);
    }
  csv.append(line).append("\n");
  for (const auto& e : runs) {
    line.clear();
    for (std::size_t c = 0; c < head.size(); ++c) line.append(c ? "," : "").append(detail::csv_field(e[head[c]]));
    for (std::size_t w = 0; w < max_wings; ++w)
      for (auto k : wing_keys) {
        const std::string key(k);
        line.append(",");
        if (w < e["wings"].size() && e["wings"][w].contains(key)) line.append(detail::csv_field(e["wings"][w][key]));
      }
    csv.append(line).append("\n");
  }
  hfdem::io::write_file_atomic((dir / "results.csv").string(), csv);
  return j;
}

}  // namespace sweep
