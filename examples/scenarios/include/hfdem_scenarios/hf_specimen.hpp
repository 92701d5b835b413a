// SPDX-License-Identifier: MIT
/// \file The square specimen of a hydraulic-fracturing sample (SPEC.md §4): a bonded-disc
/// specimen of the sample's SPEC.md §2 material, side x side, generated in a servo vessel
/// (specimen::generate, MODEL.md §6) and confined with sigma_H on the left/right walls and
/// sigma_h on the bottom/top walls (specimen::install_confinement). The model is quasi-static:
/// density scaling (MODEL.md §1.5) with local damping, the same for genesis and injection.
/// Resolutions: `spec` = R_min 0.3 mm (SPEC.md §2); `coarse` = R_min = 0.0075 side (0.75 mm on
/// the 10 cm samples, 0.375 mm on the 5 cm ones), same physics, larger particles; a
/// rectangular specimen (hf_sample::height) uses the side of the square of the same area,
/// sqrt(width height), so its coarse packing has as many discs as a square coarse one.
#pragma once
#include <hfdem/core/error.hpp>
#include <hfdem_scenarios/hydraulic_fracture_samples.hpp>
#include <hfdem/specimen/genesis.hpp>

#include <algorithm>
#include <cmath>
#include <string>
#include <string_view>

namespace hfdem::experiment {

/// Default 2D rock model with density scaling: quasi-static mechanics (MODEL.md §1.5, §8.8).
using hf_model = specimen::genesis_model;
using hf_simulation = simulation<hf_model>;

/// Where the joints of hf_params::install_joints go: the wellbore centre and radius, the side
/// (extent along x), R_min, the measured mean radius of the packing and the extent along y
/// (0 = side: square) [m].
struct hf_site {
  double x = 0, y = 0, wellbore_radius = 0, side = 0, r_min = 0, mean_radius = 0, height = 0;
  double extent_y() const { return height > 0 ? height : side; }
};

enum class hf_resolution { coarse, spec };

inline hf_resolution hf_resolution_by_name(std::string_view s) {
  if (s == "coarse") return hf_resolution::coarse;
  if (s == "spec") return hf_resolution::spec;
  throw invalid_parameter("hfdem: parameter 'resolution' = '" + std::string(s) + "' must be coarse or spec");
}

/// R_min [m] of a resolution for a specimen of side `side` [m] (and extent `height` along y; 0 =
/// square): coarse = 0.0075 sqrt(side height), the square of the same area (file comment).
inline double hf_r_min(hf_resolution r, double side, double height = 0) {
  return r == hf_resolution::spec ? 0.3e-3 : 0.0075 * (height > 0 ? std::sqrt(side * height) : side);
}

/// Smallest confining stress the servos install [Pa]: a 0 MPa sample is held at this, so the
/// servo stage has a relative tolerance to meet (half the genesis' locked-in 0.1 MPa).
inline constexpr double hf_min_confinement = 0.05e6;

/// What the specimen builder did.
struct hf_specimen_report {
  specimen::genesis_report genesis{};
  specimen::stage_report confinement{};
  double sigma_x = 0, sigma_y = 0;  ///< installed [Pa]
};

/// Genesis params of a specimen of `side` x `height` [m] (0 = square; the rest as genesis_params defaults).
inline specimen::genesis_params hf_genesis_params(double side, double r_min, std::uint64_t seed, double height = 0) {
  specimen::genesis_params g{.width = side, .height = height > 0 ? height : side, .r_min = r_min, .seed = seed};
  g.validate();
  return g;
}

/// \brief Generates and confines the sample's specimen in an empty simulation (file comment).
template <class M, class Progress>
specimen::rectangle_vessel build_hf_specimen(simulation<M>& sim, const specimen::material& mat,
                                             const specimen::genesis_params& g, double sigma_H, double sigma_h,
                                             hf_specimen_report& rep, Progress&& progress) {
  require_non_negative("sigma_H", sigma_H);
  require_non_negative("sigma_h", sigma_h);
  auto v = specimen::generate(sim, mat, g, rep.genesis, [&](std::string_view, const simulation<M>& s) { progress(s); });
  rep.sigma_x = std::max(sigma_H, hf_min_confinement);
  rep.sigma_y = std::max(sigma_h, hf_min_confinement);
  rep.confinement = specimen::install_confinement(sim, v, rep.sigma_x, rep.sigma_y, g, progress);
  return v;
}

}  // namespace hfdem::experiment
