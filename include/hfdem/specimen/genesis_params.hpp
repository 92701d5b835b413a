// SPDX-License-Identifier: MIT
/// \file The settings and reports of the specimen genesis (MODEL.md §6, specimen/genesis.hpp):
/// the quasi-static genesis models (`genesis_model`, density scaling; `flat_joint_model`),
/// `genesis_params` with its validation, and what a stage and the whole genesis reached
/// (`stage_report`, `genesis_report`).
#pragma once
#include <hfdem/contact/flat_joint.hpp>
#include <hfdem/core/error.hpp>
#include <hfdem/model/policies.hpp>
#include <hfdem/specimen/radii.hpp>

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>

namespace hfdem::specimen {

/// The default 2D rock model with density scaling (MODEL.md §1.5): the quasi-static genesis model.
struct genesis_model : default_policies<dim2, double> {
  using timestep = integrate::density_scaling;
};

/// genesis_model with flat joints (contact::flat_joint, docs/flat_joint.md) between the discs
/// instead of parallel bonds: what the lab rigs and the calibration run with `--contact flat_joint`.
struct flat_joint_model : genesis_model {
  using contact_law = contact::flat_joint<dim2, double>;
};

/// Every setting of the genesis (MODEL.md §6). Lengths [m], stresses [Pa], compression +.
struct genesis_params {
  double width = 38.1e-3;     ///< vessel width [m], > 0
  double height = 95.25e-3;   ///< vessel height [m], > 0
  double r_min = 0.3e-3;      ///< smallest radius R_min [m], > 0 (SPEC.md §2)
  double ratio = 1.66;        ///< R_max / R_min [-], >= 1 (SPEC.md §2)
  /// Target porosity n_t [-] in (0, 1) (MODEL.md §6 step 1, PFC2D practice 0.16): sets the disc
  /// count and the expansion, and is the target of the interior porosity (porosity_inset). A
  /// frictionless packing ends at its jamming porosity (interior about 0.16 +- 0.005 for this
  /// size range), so targets far from that are not reached (report.porosity_interior says).
  double porosity = 0.16;
  /// Interior region of the porosity measurement: the box less this many R_max on every side
  /// [-], >= 0 (PFC practice: measure away from the walls, whose first layer is loose).
  double porosity_inset = 2.0;
  double porosity_tolerance = 0.005;  ///< accepted |n_interior - n_t| [-], > 0
  int porosity_attempts = 4;          ///< packings drawn at most to meet the tolerance [-], >= 1
  std::uint64_t seed = 1;     ///< seed of the one generator of the whole genesis
  double sigma0 = 0.1e6;      ///< isotropic locked-in stress sigma_0 [Pa], > 0 (MODEL.md §6 step 2)
  /// A disc with fewer contacts within the bond gap (walls included) is a floater n_f [-], >= 1.
  int floater_contacts = 3;
  /// Floater passes [-], >= 0 (0: floaters only counted); see enlarge_floaters and generate.
  int floater_rounds = 2;
  /// Overlap given to each contact of an enlarged floater, as a fraction of the mean overlap of
  /// the loaded contacts at sigma_0 [-], >= 0.
  double floater_overlap = 0.5;
  /// Floating-particle removal: discs with fewer than this many near contacts (walls
  /// included) after the floater stage are deleted [-], >= 0 (0, the default: none removed;
  /// 1: the discs that touch nothing, which no bond could hold — in small boxes near jamming
  /// these rattlers are many, and removing them raises the porosity by several per cent).
  int remove_below_contacts = 0;
  double initial_radius_factor = 0.5;  ///< size at placement / final size [-] in (0, 1] (P&C: 1/2)
  /// The expansion goes to n_t + loose_margin (a loose packing); the sigma_0 radius changes then
  /// bring it to jamming from below [-], >= 0, n_t + loose_margin < 1.
  double loose_margin = 0.0;
  double max_growth = 0.005;           ///< largest radius growth of one sigma_0 iteration [-] in (0, 0.1]
  int stress_iterations = 15;          ///< sigma_0 radius-change iterations [-], >= 0
  int placement_attempts = 200;        ///< random tries per disc before it is placed overlapping [-], >= 1
  int expansion_stages = 4;            ///< the radius expansion is done in this many equal steps [-], >= 1
  double ufr_tolerance = 1e-2;         ///< equilibrium: unbalanced force ratio below this [-] in (0, 1)
  /// Confinement stage (install_confinement): |sigma_w - sigma_req| <= this * sigma_req on every wall [-] in (0, 1).
  double stress_tolerance = 0.005;
  /// sigma_0 stages of the genesis (mean stress, then each wall): the same with this tolerance [-]
  /// in (0, 1). A frictionless packing near jamming has almost no shear stiffness, so the walls
  /// equalise slowly; the small locked-in stress need not be exact.
  double sigma0_tolerance = 0.05;
  std::uint64_t loose_cycles = 1000;  ///< cycles per stage while the packing is loose (expansion) [-], >= 1
  std::uint64_t stress_cycles = 800;  ///< cycle cap of each jammed sigma_0 radius iteration [-], >= 1
  std::uint64_t servo_cycles = 3000;  ///< cycle cap of each sigma_0 wall equalisation (after sigma_0, after a floater pass) [-], >= 1
  /// Cycle cap of the confinement (install_confinement) [-], >= 1.
  std::uint64_t max_cycles = 20000;    ///< cycle cap of each equilibrium stage [-], >= 1
  std::uint64_t check_interval = 25;   ///< cycles between equilibrium checks [-], >= 1
  double servo_alpha = 0.5;            ///< servo relaxation alpha_s [-] in (0, 1] (MODEL.md §5)
  double servo_travel = 2e-3;          ///< servo speed cap: wall travel per cycle / R_min [-], > 0
  double skin = 0.2;                   ///< Verlet skin / R_min [-], >= 0
  double bond_gap = 1e-6;              ///< bonds where the surface gap <= this * R_min [-], >= 0 (MODEL.md §3.2)

  radius_params radii() const { return {.r_min = r_min, .ratio = ratio}; }

  void validate() const {
    require_positive("width", width);
    require_positive("height", height);
    require_positive("r_min", r_min);
    require_at_least("ratio", ratio, 1.0);
    require_open("porosity", porosity, 0, 1);
    require_non_negative("porosity_inset", porosity_inset);
    require_positive("porosity_tolerance", porosity_tolerance);
    if (porosity_attempts < 1) throw_invalid("porosity_attempts", porosity_attempts, "[1, inf)");
    require_positive("sigma0", sigma0);
    if (floater_contacts < 1) throw_invalid("floater_contacts", floater_contacts, "[1, inf)");
    if (floater_rounds < 0) throw_invalid("floater_rounds", floater_rounds, "[0, inf)");
    require_non_negative("floater_overlap", floater_overlap);
    if (remove_below_contacts < 0) throw_invalid("remove_below_contacts", remove_below_contacts, "[0, inf)");
    require_open("initial_radius_factor", initial_radius_factor, 0, 1.0 + 1e-12);
    require_non_negative("loose_margin", loose_margin);
    if (!(porosity + loose_margin < 1)) throw_invalid("porosity + loose_margin", porosity + loose_margin, "(0, 1)");
    require_open("max_growth", max_growth, 0, 0.1 + 1e-12);
    if (stress_iterations < 0) throw_invalid("stress_iterations", stress_iterations, "[0, inf)");
    if (placement_attempts < 1) throw_invalid("placement_attempts", placement_attempts, "[1, inf)");
    if (expansion_stages < 1) throw_invalid("expansion_stages", expansion_stages, "[1, inf)");
    require_open("ufr_tolerance", ufr_tolerance, 0, 1);
    require_open("stress_tolerance", stress_tolerance, 0, 1);
    require_open("sigma0_tolerance", sigma0_tolerance, 0, 1);
    if (max_cycles < 1) throw_invalid("max_cycles", double(max_cycles), "[1, inf)");
    if (loose_cycles < 1) throw_invalid("loose_cycles", double(loose_cycles), "[1, inf)");
    if (stress_cycles < 1) throw_invalid("stress_cycles", double(stress_cycles), "[1, inf)");
    if (servo_cycles < 1) throw_invalid("servo_cycles", double(servo_cycles), "[1, inf)");
    if (check_interval < 1) throw_invalid("check_interval", double(check_interval), "[1, inf)");
    require_open("servo_alpha", servo_alpha, 0, 1.0 + 1e-12);
    require_positive("servo_travel", servo_travel);
    require_non_negative("skin", skin);
    require_non_negative("bond_gap", bond_gap);
    // The box must hold a few of the largest discs across.
    if (std::min(width, height) < 4 * ratio * r_min)
      throw_invalid("width, height (smaller side)", std::min(width, height), "[4 ratio r_min, inf)");
    if (std::min(width, height) <= 2 * porosity_inset * ratio * r_min)
      throw_invalid("porosity_inset", porosity_inset, "[0, min(width, height) / (2 ratio r_min))");
  }
};

/// Outcome of one equilibrium stage.
struct stage_report {
  std::uint64_t cycles = 0;
  double ufr = 0;                    ///< unbalanced force ratio at the end [-]
  std::array<double, 4> stress{};    ///< wall stresses at the end (bottom, right, top, left) [Pa]
  bool converged = false;
};

/// What the genesis did and reached.
struct genesis_report {
  std::size_t particles = 0;
  std::size_t overlapping_placements = 0;  ///< discs placed overlapping after placement_attempts tries
  double initial_porosity = 0;             ///< n_0 at the reduced size
  double expansion_multiplier = 0;         ///< m_R (MODEL.md §6 step 1)
  double radius_multiplier = 1;            ///< product of the sigma_0 radius changes (undone by scaling the assembly)
  double porosity_expanded = 0;            ///< after expansion, fixed vessel
  double porosity_sigma0 = 0;              ///< whole vessel after sigma_0, before the floaters
  double porosity_interior_sigma0 = 0;     ///< interior (porosity_inset R_max in from the walls) after sigma_0
  double porosity = 0;                     ///< whole vessel after sigma_0 and floater elimination
  double porosity_interior = 0;            ///< interior, after floater elimination: the porosity compared with n_t
  int attempts = 1;                        ///< packing attempt kept (1: the first met the porosity tolerance)
  std::size_t floaters_initial = 0;        ///< before elimination
  std::size_t floaters = 0;                ///< after elimination
  std::size_t floaters_enlarged = 0;       ///< enlargements done (a disc may count in several rounds)
  std::size_t floaters_too_big = 0;        ///< last pass: floaters whose cage needs a disc > R_max
  std::size_t floaters_stuck = 0;          ///< last pass: floaters with no 3-contact circle nearby
  std::size_t floaters_removed = 0;        ///< discs deleted by floating-particle removal
  std::size_t lost = 0;                    ///< discs found outside the vessel and removed
  std::size_t bonds = 0;
  std::uint64_t cycles = 0;                ///< all genesis cycles
  stage_report packing, stress;            ///< last packing stage, last sigma_0 stage
};

}  // namespace hfdem::specimen
