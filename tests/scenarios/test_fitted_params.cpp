// SPDX-License-Identifier: MIT
// Calibrate, then predict (issue 19 item 2; examples/common/fitted_params.hpp): which
// micro-parameters a hydraulic-fracture run uses, found by material name in the fitted folder,
// with the fit record beside the file; --params overrides, 'spec' and the study preset take the
// SPEC §2 row, a material without a fitted file too.
#include <doctest/doctest.h>

#include "fitted_params.hpp"  // examples/common

#include <hfdem_scenarios/hydraulic_fracture_samples.hpp>

#include <filesystem>
#include <fstream>
#include <string>

namespace ep = example_params;

namespace {
const std::string fitted_dir = std::string(HFDEM_SOURCE_DIR) + "/examples/calibrate/fitted";
}

TEST_CASE("fitted micro-parameters by material name: the R3 samples' materials, the record, the fallbacks") {
  // mortar and sandstone 1 have accepted fits (docs/calibration.md "Fitted micro-parameters")
  const auto m = ep::choose_micro(hfdem::experiment::hf_sample_by_name("mortar").material, "", fitted_dir, false);
  CHECK(m.choice == "fitted");
  CHECK(m.source == fitted_dir + "/mortar.toml");
  REQUIRE(m.micro);
  CHECK(m.micro->name == "mortar");
  CHECK(m.micro->pb_coh == 57296921.293797545);  // the file's value, bit-identical
  CHECK(m.micro->pb_coh != hfdem::specimen::material_by_name("mortar").pb_coh);
  REQUIRE(m.fit.is_object());
  CHECK(m.fit["accepted"] == true);
  CHECK(m.fit["properties"]["E_GPa"]["error"].get<double>() == doctest::Approx(27.7829 / 27.7 - 1).epsilon(1e-9));
  CHECK(m.fit["properties"]["UCS_MPa"]["accepted"] == true);
  CHECK(m.fit["properties"]["brazilian_MPa"]["fitted"] == false);
  for (const char* s : {"sandstone1.1", "sandstone1.2"}) {
    const auto c = ep::choose_micro(hfdem::experiment::hf_sample_by_name(s).material, "", fitted_dir, false);
    CHECK(c.choice == "fitted");
    REQUIRE(c.micro);
    CHECK(c.micro->rr_fric == 0.7);  // the rolling-resistance fit
    CHECK(c.fit["accepted"] == true);
  }
  // sandstone 2 (samples 2.5, 2.7) has no fitted file: the SPEC §2 row, and the summary says why
  const auto s2 = ep::choose_micro(hfdem::experiment::hf_sample_by_name("sandstone2.7").material, "", fitted_dir, false);
  CHECK_FALSE(s2.micro);
  CHECK(s2.source == "SPEC §2 table");
  CHECK(s2.choice.find("no fitted file") != std::string::npos);
  CHECK(s2.choice.find("sandstone2.toml") != std::string::npos);
  CHECK(s2.fit.is_null());
  // --params spec and the study preset: the SPEC row even where a fit exists
  CHECK_FALSE(ep::choose_micro("mortar", "spec", fitted_dir, false).micro);
  const auto st = ep::choose_micro("mortar", "", fitted_dir, true);
  CHECK_FALSE(st.micro);
  CHECK(st.choice == "spec (--model study)");
}

TEST_CASE("--params overrides the fitted file; its fit record is read beside it; a foreign fitted file is refused") {
  const auto dir = std::filesystem::temp_directory_path() / "hfdem_test_fitted_params";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  {
    std::ofstream(dir / "mine.toml") << "material = \"mortar\"\n[micro]\npb_coh = 5e7\n";
    const auto c = ep::choose_micro("mortar", (dir / "mine.toml").string(), fitted_dir, false);
    CHECK(c.choice == "--params");
    REQUIRE(c.micro);
    CHECK(c.micro->pb_coh == 5e7);
    CHECK(c.fit.is_null());  // no mine.fit.json
    std::ofstream(dir / "mine.fit.json") << R"({"accepted": false, "properties": {"UCS_MPa": {"error": -0.168}}})";
    const auto r = ep::choose_micro("mortar", (dir / "mine.toml").string(), fitted_dir, false);
    CHECK(r.fit["accepted"] == false);
    CHECK(r.fit["properties"]["UCS_MPa"]["error"].get<double>() == -0.168);
    std::ofstream(dir / "mine.fit.json") << R"({"properties": {}})";
    CHECK_THROWS_WITH_AS(ep::choose_micro("mortar", (dir / "mine.toml").string(), fitted_dir, false),
                         doctest::Contains("accepted"), hfdem::invalid_parameter);
  }
  {  // a fitted folder whose sandstone1.toml is a mortar file
    std::ofstream(dir / "sandstone1.toml") << "material = \"mortar\"\n[micro]\n";
    CHECK_THROWS_WITH_AS(ep::choose_micro("sandstone1", "", dir.string(), false), doctest::Contains("not 'sandstone1'"),
                         hfdem::invalid_parameter);
  }
  CHECK_THROWS_WITH_AS(ep::choose_micro("mortar", (dir / "missing.toml").string(), fitted_dir, false),
                       doctest::Contains("--params"), hfdem::invalid_parameter);
  std::filesystem::remove_all(dir);
}

TEST_CASE("summary keys of the micro-parameter choice (hydraulic_fracture and hf_isotropic write the same)") {
  // the R3b series (hf_isotropic) is mortar: its default is the mortar fit, --params spec the SPEC row
  const auto fitted = ep::choose_micro(hfdem::experiment::hf_sample_by_name("mortar").material, "", fitted_dir, false);
  example_json::json j = example_json::json::object();
  ep::put_micro_summary(j, fitted);
  CHECK(j["micro_parameters_source"] == fitted_dir + "/mortar.toml");
  CHECK(j["micro_parameters_choice"] == "fitted");
  REQUIRE(j["micro_parameters_fit"].is_object());
  CHECK(j["micro_parameters_fit"]["accepted"] == true);
  CHECK(j["micro_parameters_fit"]["file"] == fitted_dir + "/mortar.fit.json");
  example_json::json s = example_json::json::object();
  ep::put_micro_summary(s, ep::choose_micro("mortar", "spec", fitted_dir, false));
  CHECK(s["micro_parameters_source"] == "SPEC §2 table");
  CHECK(s["micro_parameters_choice"] == "spec (--params spec)");
  CHECK(s["micro_parameters_fit"].is_null());
}
