// SPDX-License-Identifier: MIT
/// \file The five hydraulic-fracturing samples of SPEC.md §4 (R3) in one table: specimen side,
/// wellbore diameter, open wellbore length (for the rate per unit thickness), sigma_H and
/// sigma_h (compression +), notch direction, matrix permeability and porosity, and the SPEC.md
/// §2 material each is made of. Conventions of the experiment: sigma_H acts along x (left and
/// right walls), sigma_h along y, so a fracture along sigma_H runs along x (azimuth 0).
#pragma once
#include <hfdem/core/error.hpp>
#include <hfdem/specimen/materials.hpp>

#include <array>
#include <string>
#include <string_view>

namespace hfdem::experiment {

/// Direction of the starter notch (SPEC.md §4 "notch" column).
enum class notch_direction { none, along_sigma_H, along_sigma_h };

inline std::string_view notch_name(notch_direction n) {
  return n == notch_direction::none ? "none" : n == notch_direction::along_sigma_H ? "along_sigma_H" : "along_sigma_h";
}

/// One row of SPEC.md §4 (square specimens; a scenario may set a rectangle). SI units.
struct hf_sample {
  std::string_view name;
  std::string_view material;      ///< SPEC.md §2 material (specimen::material_by_name)
  double side = 0.1;              ///< square specimen side [m]
  double wellbore_diameter = 7e-3;  ///< [m]
  double open_length = 0.04;      ///< open wellbore length h_open [m] (rate per thickness = Q / h_open)
  double sigma_H = 0;             ///< [Pa], along x
  double sigma_h = 0;             ///< [Pa], along y
  notch_direction notch = notch_direction::none;
  double permeability_md = 0.02;  ///< matrix permeability [md]
  double porosity = 0.15;         ///< [-] (reported; the packing's own pore volume is the storage)
  /// Notch length beyond the wellbore wall [m], the same at every resolution (issue 19 item 3;
  /// SPEC.md §4 gives none, docs/validation.md); 0 = hf_params::notch_diameters mean diameters.
  double notch_length = 0;
  /// Specimen extent along y (sigma_h) [m]; 0 = `side` (square). SPEC §6 R5b's 11 cm x 22 cm
  /// specimen: side = 0.22 (along sigma_H), height = 0.11 (docs/natural_fractures.md, R5b).
  double height = 0;
  constexpr double extent_y() const { return height > 0 ? height : side; }
  constexpr double short_side() const { return extent_y() < side ? extent_y() : side; }
};

namespace detail {
inline constexpr double mpa = 1e6;
}

/// SPEC.md §4 table (sandstone 1.x = SPEC §2 sandstone 1, 2.x = sandstone 2). Notch lengths
/// (SPEC gives none): 3.0 mm on the 10 cm samples and 1.5 mm on the 5 cm sandstone2.7, the
/// 1.5 mean disc diameters of the coarse packings (R_min = 0.75 % of the side), fixed in mm so
/// the geometry does not change with the resolution.
inline constexpr std::array<hf_sample, 5> hf_samples = {{
    {"sandstone1.1", "sandstone1", 0.10, 0.6e-2, 0.04, 13.79 * detail::mpa, 6.89 * detail::mpa,
     notch_direction::along_sigma_H, 3.0, 0.20, 3.0e-3},
    {"sandstone1.2", "sandstone1", 0.10, 0.6e-2, 0.04, 6.89 * detail::mpa, 3.45 * detail::mpa,
     notch_direction::along_sigma_h, 3.0, 0.20, 3.0e-3},
    {"sandstone2.5", "sandstone2", 0.05, 0.65e-2, 0.02, 0.0, 0.0, notch_direction::none, 0.40, 0.12},
    {"sandstone2.7", "sandstone2", 0.05, 0.65e-2, 0.02, 6.89 * detail::mpa, 3.45 * detail::mpa,
     notch_direction::along_sigma_H, 0.40, 0.12, 1.5e-3},
    {"mortar", "mortar", 0.10, 0.7e-2, 0.04, 13.79 * detail::mpa, 6.89 * detail::mpa,
     notch_direction::along_sigma_H, 0.02, 0.15, 3.0e-3},
}};

inline std::string hf_sample_names() {
  std::string s;
  for (const auto& x : hf_samples) {
    if (!s.empty()) s += ", ";
    s += x.name;
  }
  return s;
}

/// The row called `name`; invalid_parameter naming the valid samples otherwise.
inline const hf_sample& hf_sample_by_name(std::string_view name) {
  for (const auto& x : hf_samples)
    if (x.name == name) return x;
  throw invalid_parameter("hfdem: parameter 'sample' = '" + std::string(name) +
                          "' is not a SPEC R3 sample; valid names: " + hf_sample_names());
}

/// SPEC.md §4: 0.1 cc/min [m^3/s] (1 cc/min = 1.6667e-8 m^3/s).
inline constexpr double spec_injection_rate = 0.1 * 1.6667e-8;
/// SPEC.md §4: 100 000 cp [Pa s].
inline constexpr double spec_viscosity = 100.0;
/// SPEC.md §4: fluid bulk modulus 1 GPa (the flow-validation value).
inline constexpr double spec_fluid_bulk_modulus = 1e9;

}  // namespace hfdem::experiment
