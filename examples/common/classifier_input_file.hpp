// SPDX-License-Identifier: MIT
// classifier_input.json: everything the interaction classifier read at the end of a
// hydraulic_fracture run with natural fractures (analysis::interaction_input), so that the
// classes can be computed again from a saved run with other thresholds without simulating
// (`nf_lab --classify-only DIR`, docs/natural_fractures.md "Re-classifying saved runs").
// Numbers are written in nlohmann-json's shortest round-trip form, so the input read back is
// equal to the one the run classified and the classes come out identical. Layout (SI units):
//   wellbore_m [x, y], wellbore_radius_m (the notch included), mean_diameter_m,
//   wing_azimuth_rad [2], cracks [[time_s, x_m, y_m]...], fractures [[ax, ay, bx, by,
//   a_is_tip, b_is_tip]...], joints [[fracture, x_m, y_m, slip_m, at_slip_limit, opening_m,
//   bond_broken, pressure_Pa]...], time_s [...], pressure_Pa [...].
#pragma once
#include <hfdem/analysis/interaction_classifier.hpp>
#include <hfdem/core/error.hpp>
#include <hfdem/io/error.hpp>

#include "json_output.hpp"

#include <array>
#include <cmath>
#include <cstddef>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace example_classifier {

namespace an = hfdem::analysis;

inline example_json::json num_or_null(double v, double scale = 1) {
  return std::isfinite(v) ? example_json::json(v * scale) : example_json::json();
}

/// summary.json's `wings` array: per wing its class, the other classes it shows, lengths in mm,
/// pressures in MPa, times in s; null where the classifier has no value. Wing 0 points along +x
/// (sigma_H), wing 1 along -x: "plus_x", "minus_x".
inline example_json::json wings_json(const std::array<an::wing_interaction, 2>& w) {
  using example_json::json;
  json a = json::array();
  for (const auto& r : w) {
    json e = json::object();
    e["wing"] = r.wing == 0 ? "plus_x" : "minus_x";
    e["class"] = an::to_string(r.primary);
    json also = json::array();
    for (auto c : r.also) also.push_back(an::to_string(c));
    e["also"] = also;
    e["fracture"] = r.fracture >= 0 ? json(r.fracture) : json();
    e["offset_mm"] = num_or_null(r.offset, 1e3);
    e["tip"] = r.tip == an::fracture_tip::none ? json() : json(an::to_string(r.tip));
    e["intersection_time_s"] = num_or_null(r.intersection_time);
    e["intersection_pressure_MPa"] = num_or_null(r.intersection_pressure, 1e-6);
    e["reinitiation_time_s"] = num_or_null(r.reinitiation_time);
    e["reinitiation_pressure_MPa"] = num_or_null(r.reinitiation_pressure, 1e-6);
    e["pressure_rebound_MPa"] = num_or_null(r.pressure_rebound, 1e-6);
    e["approach_angle_deg"] = num_or_null(r.approach_angle);
    e["parallel_length_mm"] = r.parallel_length * 1e3;
    e["slipped_length_mm"] = r.slipped_length * 1e3;
    e["opened_length_mm"] = r.opened_length * 1e3;
    e["debonded_length_mm"] = r.debonded_length * 1e3;
    e["pressurised_length_mm"] = r.pressurised_length * 1e3;
    a.push_back(e);
  }
  return a;
}

/// The run's pressure rebound: the larger of the wings' rebounds (null when neither has one).
inline example_json::json rebound_json(const std::array<an::wing_interaction, 2>& w) {
  double r = std::nan("");
  for (const auto& x : w)
    if (std::isfinite(x.pressure_rebound)) r = std::isfinite(r) ? std::max(r, x.pressure_rebound) : x.pressure_rebound;
  return num_or_null(r, 1e-6);
}


inline example_json::json input_json(const hfdem::analysis::interaction_input& in) {
  using example_json::json;
  json j = json::object();
  j["wellbore_m"] = json::array({in.wellbore.x, in.wellbore.y});
  j["wellbore_radius_m"] = in.wellbore_radius;
  j["mean_diameter_m"] = in.mean_diameter;
  j["wing_azimuth_rad"] = json::array({in.wing_azimuth[0], in.wing_azimuth[1]});
  json c = json::array();
  for (const auto& e : in.cracks) c.push_back(json::array({e.time, e.position.x, e.position.y}));
  j["cracks"] = c;
  json f = json::array();
  for (const auto& e : in.fractures) f.push_back(json::array({e.a.x, e.a.y, e.b.x, e.b.y, e.a_is_tip, e.b_is_tip}));
  j["fractures"] = f;
  json s = json::array();
  for (const auto& e : in.joints)
    s.push_back(json::array({e.fracture, e.position.x, e.position.y, e.slip, e.at_slip_limit, e.opening, e.bond_broken,
                             e.pressure}));
  j["joints"] = s;
  j["time_s"] = in.time;
  j["pressure_Pa"] = in.pressure;
  return j;
}

/// Reads classifier_input.json (io_error when it cannot be read, invalid_parameter naming the
/// file when it is not such a file).
inline hfdem::analysis::interaction_input read_input(const std::filesystem::path& path) {
  using example_json::json;
  std::ifstream is(path);
  if (!is) throw hfdem::io::io_error("hfdem: cannot read '" + path.string() + "'");
  const json j = json::parse(is, nullptr, false);
  hfdem::analysis::interaction_input in;
  try {
    if (!j.is_object()) throw std::runtime_error("not a JSON object");
    in.wellbore = {j.at("wellbore_m").at(0).get<double>(), j.at("wellbore_m").at(1).get<double>()};
    in.wellbore_radius = j.at("wellbore_radius_m").get<double>();
    in.mean_diameter = j.at("mean_diameter_m").get<double>();
    in.wing_azimuth = {j.at("wing_azimuth_rad").at(0).get<double>(), j.at("wing_azimuth_rad").at(1).get<double>()};
    for (const auto& e : j.at("cracks")) in.cracks.push_back({e.at(0).get<double>(), {e.at(1).get<double>(), e.at(2).get<double>()}});
    for (const auto& e : j.at("fractures"))
      in.fractures.push_back({{e.at(0).get<double>(), e.at(1).get<double>()},
                              {e.at(2).get<double>(), e.at(3).get<double>()},
                              e.at(4).get<bool>(),
                              e.at(5).get<bool>()});
    for (const auto& e : j.at("joints")) {
      hfdem::analysis::joint_sample s;
      s.fracture = e.at(0).get<std::size_t>();
      s.position = {e.at(1).get<double>(), e.at(2).get<double>()};
      s.slip = e.at(3).get<double>();
      s.at_slip_limit = e.at(4).get<bool>();
      s.opening = e.at(5).get<double>();
      s.bond_broken = e.at(6).get<bool>();
      s.pressure = e.at(7).get<double>();
      in.joints.push_back(s);
    }
    in.time = j.at("time_s").get<std::vector<double>>();
    in.pressure = j.at("pressure_Pa").get<std::vector<double>>();
  } catch (const std::exception& e) {
    throw hfdem::invalid_parameter("hfdem: parameter 'classifier input' = '" + path.string() +
                                   "' is not a classifier_input.json (" + e.what() + ")");
  }
  return in;
}

}  // namespace example_classifier
