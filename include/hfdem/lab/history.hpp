// SPDX-License-Identifier: MIT
/// \file The record of a laboratory-test twin and its stopping rule (MODEL.md §7): one sample
/// per recording interval (step, axial and lateral strain, axial and lateral stress, crack
/// counts by mode), the running peak, and the decision to stop once the stress has fallen to
/// a set fraction of the peak after it (or the strain or step cap was reached). Sign
/// convention of the compression tests (uniaxial, biaxial, Brazilian): stresses and strains
/// compression +, lateral strain negative when the specimen widens; the direct tension test
/// records tension + (see direct_tension.hpp).
///
/// Checkpoint / restart of the tests (issue 3 item 5): `loading_checkpoint` is the hook every
/// test twin takes (asked after each recorded sample of its loading loop, at a clean loop
/// boundary, with a writer of the test's own "test.*" sections; or the checkpoint to resume
/// from), put_history / get_history store a record in checkpoint sections.
#pragma once
#include <hfdem/core/error.hpp>
#include <hfdem/io/binary_archive.hpp>
#include <hfdem/lab/guards.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <vector>

namespace hfdem::lab {

/// One recorded state of a test.
struct test_sample {
  std::uint64_t step = 0;        ///< cycles since the loading started [-]
  double axial_strain = 0;       ///< epsilon_1 since the loading started [-]
  double lateral_strain = 0;     ///< epsilon_2 since the loading started, widening - [-]
  double axial_stress = 0;       ///< sigma_1 (Brazilian: 2F/(pi D t); tension test: F/(W t)) [Pa]
  double lateral_stress = 0;     ///< sigma_3 measured on the lateral walls (0 without walls) [Pa]
  double force = 0;              ///< mean loading force (platens or grips) [N]
  std::size_t cracks_tension = 0;  ///< bonds broken in tension since the loading started [-]
  std::size_t cracks_shear = 0;    ///< bonds broken in shear since the loading started [-]
};

/// Why a test stopped.
enum class stop_reason { post_peak_drop, strain_cap, step_cap };  // post_peak_drop includes post_peak_strain

inline const char* to_string(stop_reason r) {
  switch (r) {
    case stop_reason::post_peak_drop: return "post_peak_drop";
    case stop_reason::strain_cap: return "strain_cap";
    case stop_reason::step_cap: return "step_cap";
  }
  return "?";
}

/// When a test stops and how often it records (MODEL.md §7: "stop when sigma_1 drops below a
/// fraction (e.g. 0.7-0.8) of the peak").
struct stop_params {
  /// Stop when the loading stress (sigma_1 - sigma_3 in a confined test) has fallen below this
  /// fraction of its peak after the peak [-] in (0, 1).
  double post_peak_fraction = 0.8;
  /// The drop counts only once the peak (of sigma_1 - sigma_3) exceeds this stress [Pa], >= 0
  /// (ignores seating noise; the confined tests raise it to at least sigma_3).
  double min_peak = 1e6;
  /// Also stop once the strain exceeds (1 + this) x the strain at the peak without a new peak
  /// [-], > 0 (a confined specimen may soften slowly; only its peak is needed); inf disables.
  double post_peak_strain = std::numeric_limits<double>::infinity();
  /// The fraction rule counts a drop only once at least this many bonds broke since the peak
  /// sample [-], >= 0 (0: any drop). A Brazilian disc's split breaks a crack's worth of bonds;
  /// a disc giving way under a platen drops the load as far with two or three.
  std::uint64_t min_breaks_in_drop = 0;
  double max_strain = 0.05;            ///< strain cap [-], > 0
  std::uint64_t max_steps = 400000;    ///< cycle cap of the loading stage [-], >= 1
  std::uint64_t record_interval = 10;  ///< cycles between samples [-], >= 1
  /// Divergence guards checked at every sample (guards.hpp); defaults no normal test reaches.
  guard_limits divergence{};

  void validate() const {
    require_open("post_peak_fraction", post_peak_fraction, 0, 1);
    require_non_negative("min_peak", min_peak);
    if (!(post_peak_strain > 0)) throw_invalid("post_peak_strain", post_peak_strain, "(0, inf]");
    require_positive("max_strain", max_strain);
    if (max_steps < 1) throw_invalid("max_steps", double(max_steps), "[1, inf)");
    if (record_interval < 1) throw_invalid("record_interval", double(record_interval), "[1, inf)");
    divergence.validate();
  }
};

/// The samples of one test, the running peak and the stopping rule.
struct test_history {
  std::vector<test_sample> samples;
  double peak = 0;              ///< largest loading stress so far (sigma_1 - reference) [Pa]
  std::size_t peak_index = 0;   ///< sample of the peak
  double reference = 0;         ///< subtracted from sigma_1 for the peak test (confinement sigma_3) [Pa]

  /// Appends a sample and updates the peak of sigma_1 - reference.
  void add(const test_sample& s) {
    samples.push_back(s);
    const double d = s.axial_stress - reference;
    if (samples.size() == 1 || d > peak) {
      peak = d;
      peak_index = samples.size() - 1;
    }
  }
  /// Peak of sigma_1 itself [Pa].
  double peak_axial_stress() const { return samples.empty() ? 0.0 : samples[peak_index].axial_stress; }
  /// True once the loading stress fell below fraction x peak after a peak above min_peak.
  bool dropped(const stop_params& p) const {
    if (samples.empty() || !(peak > p.min_peak)) return false;
    const auto& last = samples.back();
    const auto& top = samples[peak_index];
    const std::uint64_t breaks = (last.cracks_tension + last.cracks_shear) - (top.cracks_tension + top.cracks_shear);
    if (last.axial_stress - reference < p.post_peak_fraction * peak && breaks >= p.min_breaks_in_drop) return true;
    return top.axial_strain > 0 && last.axial_strain > (1.0 + p.post_peak_strain) * top.axial_strain;
  }
  /// Column extractors (for analysis::elastic_moduli and CSV output).
  std::vector<double> axial_strain() const { return column(&test_sample::axial_strain); }
  std::vector<double> lateral_strain() const { return column(&test_sample::lateral_strain); }
  std::vector<double> axial_stress() const { return column(&test_sample::axial_stress); }
  /// Bonds broken per sample, tension + shear (for elastic_moduli's crack-free window).
  std::vector<double> cracks() const {
    std::vector<double> out;
    out.reserve(samples.size());
    for (const auto& s : samples) out.push_back(double(s.cracks_tension + s.cracks_shear));
    return out;
  }

 private:
  std::vector<double> column(double test_sample::*m) const {
    std::vector<double> out;
    out.reserve(samples.size());
    for (const auto& s : samples) out.push_back(s.*m);
    return out;
  }
};

/// Smooth start of a platen or grip: speed factor 0.5 (1 - cos(pi k / n)) for k < n, then 1
/// (MODEL.md §5: "prescribed velocity ramped up smoothly").
inline double ramp_factor(std::uint64_t k, std::uint64_t n) {
  if (n == 0 || k >= n) return 1.0;
  constexpr double pi = 3.14159265358979323846;
  return 0.5 * (1.0 - std::cos(pi * double(k) / double(n)));
}

/// Loading speed of a test, as strain per cycle (density-scaled runs, MODEL.md §1.5: dt = 1,
/// so time has no meaning and the rate is set per cycle).
struct loading_params {
  /// Axial strain increment per cycle once the ramp is over [-/cycle] in (0, 1e-3]
  /// (each platen moves half of it times the specimen length).
  double strain_rate = 5e-6;
  std::uint64_t ramp_steps = 500;  ///< cycles of the half-cosine speed ramp [-], >= 0
  /// The rate is this many times strain_rate until the first bond breaks during loading [-],
  /// >= 1 (1: one constant rate). The crack-free branch is linear elastic and rate-insensitive;
  /// the peak is reached at strain_rate. A rate check halves both.
  double elastic_speedup = 1.0;
  /// Strain-controlled loading with equilibrium holds (honoured by the UCS and biaxial twins,
  /// uniaxial_test.hpp; the direct tension and Brazilian twins always load continuously)
  /// [-] in [0, 1e-2]. 0: continuous loading at the rate above. > 0: the platens close by this
  /// axial strain at the rate above, stop, and the specimen is cycled until the network force
  /// ratio (specimen::network_force_ratio) is below hold_ufr or hold_cycles have passed; one
  /// sample is recorded per increment, at the end of its hold.
  double increment = 0;
  double hold_ufr = 1e-2;              ///< a hold ends below this network force ratio [-] in (0, 1)
  std::uint64_t hold_cycles = 20000;   ///< cycle cap of one hold [-], >= 1
  std::uint64_t hold_check = 10;       ///< cycles between force-ratio checks in a hold [-], >= 1

  /// Peak-strain scaling of the rate after the first crack (docs/calibration.md "Rate scaled by
  /// the expected peak strain") [cycles] >= 0; 0: off. When the test knows the deviator it
  /// expects at its peak (uniaxial_params::expected_peak_deviator), the rate after the first
  /// crack is strain_rate x peak_rate_factor(): the platens then need at least this many cycles
  /// to reach the expected peak strain, as a test peaking at cycles_to_peak x strain_rate does at
  /// the plain rate. The dynamic overstress relative to the peak stress is ~ rate x (wave transit
  /// cycles) / peak strain, and the transit takes a material-independent number of cycles in a
  /// density-scaled run (MODEL.md §1.5, dt ~ sqrt(m / k)), so a soft rock loaded this way is as
  /// quasi-static as a stiff one at the plain rate.
  double cycles_to_peak = 0;
  double max_rate_factor = 3;  ///< cap of peak_rate_factor() [-] >= 1

  /// \brief The rate factor after the first crack: the expected peak strain over
  /// cycles_to_peak x strain_rate, clamped to [1, max_rate_factor]; 1 when the scaling is off or
  /// an input is not positive. Expected peak strain by Hooke's law: expected deviator / secant
  /// modulus, the secant being deviator / strain at the first recorded sample with a crack.
  double peak_rate_factor(double expected_deviator, double deviator, double strain) const {
    if (!(cycles_to_peak > 0) || !(expected_deviator > 0) || !(deviator > 0) || !(strain > 0)) return 1.0;
    const double peak_strain = expected_deviator * strain / deviator;
    return std::clamp(peak_strain / (cycles_to_peak * strain_rate), 1.0, max_rate_factor);
  }
  /// True when the loading is strain-controlled with holds (increment > 0).
  bool incremental() const { return increment > 0; }
  /// Rate for this cycle: ramp x (elastic_speedup before the first crack) x strain_rate.
  double rate(std::uint64_t k, bool cracked) const {
    return ramp_factor(k, ramp_steps) * (cracked ? 1.0 : elastic_speedup) * strain_rate;
  }
  void validate() const {
    require_open("strain_rate", strain_rate, 0, 1e-3 + 1e-15);
    require_at_least("elastic_speedup", elastic_speedup, 1.0);
    require_closed("increment", increment, 0, 1e-2);
    require_open("hold_ufr", hold_ufr, 0, 1);
    if (hold_cycles < 1) throw_invalid("hold_cycles", double(hold_cycles), "[1, inf)");
    if (hold_check < 1) throw_invalid("hold_check", double(hold_check), "[1, inf)");
    require_non_negative("cycles_to_peak", cycles_to_peak);
    require_at_least("max_rate_factor", max_rate_factor, 1.0);
  }
};

/// \brief Checkpoint hook of a test twin's loading loop (file comment).
struct loading_checkpoint {
  /// Writes the test's state ("test.*" sections) into a checkpoint being assembled.
  using state_writer = std::function<void(io::archive_writer&)>;
  /// Called after each recorded sample that does not end the test, with the loading cycles
  /// so far and the writer of the test's state; the caller saves the simulation (io/checkpoint.hpp)
  /// with these sections when it wants a checkpoint. Empty: never called.
  std::function<void(std::uint64_t cycles, const state_writer& state)> at_sample{};
  /// Resume the loading loop from this checkpoint (written through at_sample), whose "sim.*"
  /// sections the caller has already restored into the simulation; the preparation stage is
  /// skipped. nullptr: a fresh test.
  const io::archive_reader* resume = nullptr;
};

/// A test's record in checkpoint sections `name.*`.
inline void put_history(io::archive_writer& w, const std::string& name, const test_history& h) {
  w.put(name + ".samples", h.samples);
  w.put(name + ".values", std::vector<double>{h.peak, double(h.peak_index), h.reference});
}
inline test_history get_history(const io::archive_reader& r, const std::string& name) {
  test_history h;
  h.samples = r.get<test_sample>(name + ".samples");
  const auto v = r.get<double>(name + ".values");
  if (v.size() != 3 || !(v[1] >= 0) || (!h.samples.empty() && std::size_t(v[1]) >= h.samples.size()))
    throw io::checkpoint_error("hfdem: checkpoint '" + r.path() + "' refused: bad '" + name + "'");
  h.peak = v[0];
  h.peak_index = std::size_t(v[1]);
  h.reference = v[2];
  return h;
}

}  // namespace hfdem::lab
