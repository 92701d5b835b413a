// SPDX-License-Identifier: MIT
// nf_lab (SPEC.md §5, R4; issue 20 item 5): the seven laboratory tests of hydraulic fractures
// meeting natural fractures, each a hydraulic_fracture run of its scenario file
// examples/scenarios/r4_test<N>.toml (docs/natural_fractures.md "R4 placement": two fractures
// through the specimen crossing the sigma_H axis a quarter of the side from the wellbore
// centre; test 4's, parallel to sigma_H, a quarter of the side from it along sigma_h; two
// orthogonal pairs of notches).
//
//   build/examples/nf_lab --test 1..7|all --out DIR [--scenarios DIR] [--quiet] [--overwrite]
//       [--classifier-<key> V ...] [--classify-only SAVED_DIR]
//       [-- further hydraulic_fracture flags, e.g. --resolution spec]
//
// Each test runs (child_process.hpp: fork/execv, no shell) `hydraulic_fracture --scenario r4_test<N>.toml --out DIR/test<N>
// --no-specimen-tension` (the executable next to this one) and its summary.json gets the keys
// test (1-7), filling and angle_deg (read from the scenario: the fractures' filling, the angle
// between the hydraulic fracture, along sigma_H, and the fractures); the per-wing classes are
// hydraulic_fracture's `wings` (examples/hydraulic_fracture/nf_output.hpp). DIR/summary.json
// lists every test run (test, filling, angle_deg, side_m, sigma_h_MPa, wings' classes,
// breakdown and rebound pressures, picture path, exit status); DIR/nf_lab.csv the same table.
// Exit status: 0 when every test ran; else the first failing test's status (exit_codes.hpp).
//
// --classifier-<key> V (common/classifier_options.hpp) sets an interaction-classifier threshold
// of every test's run. `nf_lab --classify-only DIR --out OUT [--test ...] [--classifier-<key> V]`
// simulates nothing: it classifies each DIR/test<N>/classifier_input.json (the input the run
// classified, common/classifier_input_file.hpp) with the thresholds given and writes
// OUT/summary.json (tests: [{test, wings, pressure_rebound_MPa, run_classes_equal}], the
// `classifier` thresholds) and OUT/classes.csv; run_classes_equal says whether every wing's
// class and `also` equal those in DIR/test<N>/summary.json (expected when the thresholds are
// the run's).
#include <CLI/CLI.hpp>

#include <hfdem/io/pictures.hpp>

#include "child_process.hpp"
#include "classifier_input_file.hpp"
#include "classifier_options.hpp"
#include "exit_codes.hpp"
#include "json_output.hpp"
#include "output_folder.hpp"
#include "scenario_file.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

using example_json::json;
namespace fs = std::filesystem;

namespace {

/// The angle between the hydraulic fracture (along sigma_H, +x) and the scenario's first
/// fracture, in [0, 90] degrees.
double hf_nf_angle(const hfdem::examples::scenario& s) {
  double a = 0;
  if (!s.fractures.empty()) a = s.fractures.front().angle_deg;
  else if (!s.fracture_pairs.empty()) a = 90 - s.fracture_pairs.front().alpha_deg;
  else if (!s.fracture_sets.empty()) a = s.fracture_sets.front().angle_deg;
  a = std::fmod(std::fmod(a, 180.0) + 180.0, 180.0);
  return a > 90 ? 180 - a : a;
}

std::string filling_of(const hfdem::examples::scenario& s) {
  if (!s.fractures.empty()) return s.fractures.front().filling;
  if (!s.fracture_pairs.empty()) return s.fracture_pairs.front().filling;
  if (!s.fracture_sets.empty()) return s.fracture_sets.front().filling;
  return "";
}

json read_json(const fs::path& p) {
  std::ifstream in(p);
  if (!in) return json();
  return json::parse(in, nullptr, false);
}

fs::path default_scenarios_dir() {
#ifdef HFDEM_SOURCE_DIR
  return fs::path(HFDEM_SOURCE_DIR) / "examples" / "scenarios";
#else
  return "examples/scenarios";
#endif
}

/// The wings' classes as "class(also+also)" per wing, "plus_x / minus_x" order (the csv's form).
std::string classes_text(const json& wings) {
  std::string t;
  for (const auto& w : wings) {
    if (!t.empty()) t += " / ";
    t += w.value("class", std::string("?"));
    std::string a;
    for (const auto& x : w.value("also", json::array())) {
      if (!a.empty()) a.push_back('+');
      a.append(x.get<std::string>());
    }
    if (!a.empty()) t += "(" + a + ")";
  }
  return t;
}

/// --classify-only: the classes of saved runs with the thresholds of `prm` (file comment).
int classify_only(const std::string& dir, const std::vector<int>& tests, const std::string& out, bool overwrite,
                  const hfdem::analysis::interaction_params& prm) {
  std::vector<hfdem::analysis::interaction_input> inputs;  // all read before anything is written
  for (int k : tests)
    inputs.push_back(example_classifier::read_input(fs::path(dir) / ("test" + std::to_string(k)) / "classifier_input.json"));
  const example_output::output_folder folder(out, "nf_lab", {.overwrite = overwrite});
  json table = json::array();
  std::ofstream csv(out + "/classes.csv");
  csv << "test,plus_x_class,plus_x_also,plus_x_offset_mm,minus_x_class,minus_x_also,minus_x_offset_mm,run_classes_equal\n";
  for (std::size_t n = 0; n < tests.size(); ++n) {
    const auto w = hfdem::analysis::classify_interactions(inputs[n], prm);
    const json wings = example_classifier::wings_json(w);
    const json run = read_json(fs::path(dir) / ("test" + std::to_string(tests[n])) / "summary.json");
    const bool equal = run.is_object() && run.contains("wings") && classes_text(run["wings"]) == classes_text(wings);
    table.push_back({{"test", tests[n]}, {"wings", wings}, {"pressure_rebound_MPa", example_classifier::rebound_json(w)},
                     {"run_classes_equal", equal}});
    csv << tests[n];
    for (const auto& r : w) {
      std::string a;
      for (auto c : r.also) {
        if (!a.empty()) a.push_back('+');
        a.append(hfdem::analysis::to_string(c));
      }
      csv << "," << hfdem::analysis::to_string(r.primary) << "," << a << ","
          << (std::isfinite(r.offset) ? std::to_string(r.offset * 1e3) : std::string());
    }
    csv << "," << (equal ? 1 : 0) << "\n";
  }
  json j = json::object();
  j["classify_only"] = dir;
  j["classifier"] = example_classifier::to_json(prm);
  j["tests"] = table;
  example_json::write_json_atomic(folder.draft_summary(), j);
  folder.commit_summary();
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"SPEC R4: the seven natural-fracture laboratory tests (hydraulic_fracture per scenario)"};
  std::string test = "all", out, scen_dir = default_scenarios_dir().string();
  bool quiet = false, overwrite = false;
  std::vector<std::string> extra;
  app.add_option("--test", test, "1..7 or all");
  app.add_option("--out", out, "output directory (one test<N> folder per test)")->required();
  app.add_option("--scenarios", scen_dir, "folder of r4_test<N>.toml (default: the source tree's examples/scenarios)");
  app.add_flag("--quiet,-q", quiet, "no progress output");
  app.add_flag("--overwrite", overwrite, "clear a non-empty --out of an earlier run first (docs/failure.md)");
  std::string classify_dir;
  app.add_option("--classify-only", classify_dir,
                 "classify the saved runs DIR/test<N> (their classifier_input.json) again; simulates nothing");
  example_classifier::classifier_flags classifier_flags;  // --classifier-* (common/classifier_options.hpp)
  classifier_flags.add(app);
  app.add_option("extra", extra, "further hydraulic_fracture flags (after --)");
  if (const int rc = example_exit::parse(app, argc, argv); rc != example_exit::go_on) return rc;
  try {
    std::vector<int> tests;
    if (test == "all") {
      for (int k = 1; k <= 7; ++k) tests.push_back(k);
    } else if (test.size() == 1 && test[0] >= '1' && test[0] <= '7') {
      tests.push_back(test[0] - '0');
    } else {
      throw hfdem::invalid_parameter("hfdem: parameter '--test' = '" + test + "' is not a test; valid: 1, 2, ..., 7, all");
    }
    const auto classifier = classifier_flags.apply_to();  // checked, naming the flag
    if (!classify_dir.empty()) return classify_only(classify_dir, tests, out, overwrite, classifier);
    // every scenario read and checked before anything is written
    std::vector<hfdem::examples::scenario> scen;
    for (int k : tests)
      scen.push_back(hfdem::examples::read_scenario(fs::path(scen_dir) / ("r4_test" + std::to_string(k) + ".toml"),
                                                   "--scenarios"));
    const fs::path exe = example_process::sibling_executable("hydraulic_fracture");
    if (!fs::exists(exe)) throw hfdem::io::io_error("hfdem: nf_lab: '" + exe.string() + "' not found (build the hydraulic_fracture target)");
    const example_output::output_folder folder(out, "nf_lab", {.overwrite = overwrite});
    json table = json::array();
    std::ofstream csv(out + "/nf_lab.csv");
    csv << "test,filling,angle_deg,side_m,sigma_h_MPa,exit_status,breakdown_pressure_MPa,pressure_rebound_MPa,"
           "plus_x_class,plus_x_also,minus_x_class,minus_x_also,wall_time_s,picture\n";
    int status = 0;
    for (std::size_t n = 0; n < tests.size(); ++n) {
      const int k = tests[n];
      const auto& s = scen[n];
      const std::string dir = out + "/test" + std::to_string(k);
      const fs::path file = fs::path(scen_dir) / ("r4_test" + std::to_string(k) + ".toml");
      std::vector<std::string> cmd = {exe.string(), "--scenario", file.string(), "--out", dir, "--no-specimen-tension"};
      if (quiet) cmd.push_back("--quiet");
      for (const auto& a : classifier_flags.arguments()) cmd.push_back(a);
      cmd.insert(cmd.end(), extra.begin(), extra.end());
      if (!quiet) {
        std::string shown;
        for (const auto& a : cmd) shown += (shown.empty() ? "" : " ") + hfdem::io::detail::shell_quote(a);
        std::fprintf(stderr, "nf_lab: test %d: %s\n", k, shown.c_str());
      }
      const int rc = example_process::wait_exit(example_process::spawn(cmd), example_exit::io_failure);
      if (rc != 0 && status == 0) status = rc;
      json row = json::object();
      row["test"] = k;
      row["filling"] = filling_of(s);
      row["angle_deg"] = hf_nf_angle(s);
      row["side_m"] = s.specimen.side_m ? json(*s.specimen.side_m) : json();
      row["sigma_h_MPa"] = s.stress.sigma_h_Pa ? json(*s.stress.sigma_h_Pa / 1e6) : json();
      row["exit_status"] = rc;
      row["folder"] = dir;
      json sum = rc == 0 ? read_json(fs::path(dir) / "summary.json") : json();
      std::string cls[2], also[2];
      if (sum.is_object()) {
        sum["test"] = k;
        sum["filling"] = row["filling"];
        sum["angle_deg"] = row["angle_deg"];
        example_json::write_json_atomic(dir + "/summary.json", sum);
        row["breakdown_pressure_MPa"] = sum["breakdown_pressure_MPa"];
        row["pressure_rebound_MPa"] = sum["pressure_rebound_MPa"];
        row["wings"] = sum["wings"];
        row["wall_time_s"] = sum["wall_time_s"];
        for (const auto& w : sum["wings"]) {
          const int q = w["wing"] == "plus_x" ? 0 : 1;
          cls[q] = w["class"].get<std::string>();
          for (const auto& a : w["also"]) also[q] += (also[q].empty() ? "" : "+") + a.get<std::string>();
        }
      }
      row["picture"] = dir + "/frames/end/specimen.png";
      table.push_back(row);
      auto num = [](const json& v) { return v.is_number() ? std::to_string(v.get<double>()) : std::string(); };
      csv << k << "," << row["filling"].get<std::string>() << "," << row["angle_deg"].get<double>() << ","
          << num(row["side_m"]) << "," << num(row["sigma_h_MPa"]) << "," << rc << ","
          << num(row.value("breakdown_pressure_MPa", json())) << "," << num(row.value("pressure_rebound_MPa", json()))
          << "," << cls[0] << "," << also[0] << "," << cls[1] << "," << also[1] << ","
          << num(row.value("wall_time_s", json())) << "," << row["picture"].get<std::string>() << "\n";
      csv.flush();
      if (!quiet) std::fprintf(stderr, "nf_lab: test %d: exit %d, wings %s / %s\n", k, rc, cls[0].c_str(), cls[1].c_str());
    }
    json j = json::object();
    j["tests"] = table;
    j["scenarios"] = scen_dir;
    example_json::write_json_atomic(folder.draft_summary(), j);
    folder.commit_summary();
    return status;
  } catch (...) {
    return example_exit::status_of_current_exception("nf_lab");
  }
}
