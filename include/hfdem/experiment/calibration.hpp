// SPDX-License-Identifier: MIT
/// \file The rock calibration suite (SPEC.md §2 R1, MODEL.md §7): for each packing seed one
/// specimen (specimen::generate) and on copies of it the direct tension, UCS, biaxial
/// (sigma_3 = 10, 15, 20, 25 MPa) and Brazilian twins; then the macro-properties per seed
/// (E and nu from the linear part of the UCS curve, UCS, tensile strength, Brazilian
/// strength, cohesion and friction angle from the Mohr–Coulomb fit of the UCS and biaxial
/// peaks) and their mean ± sample standard deviation over the seeds. Seeds and tests run as
/// independent jobs on `threads` std::threads (each simulation single-threaded inside); every
/// job depends only on its seed and test, so results do not depend on the thread count.
#pragma once
#include <hfdem/analysis/macro_properties.hpp>
#include <hfdem/core/error.hpp>
#include <hfdem/experiment/brazilian_test.hpp>
#include <hfdem/experiment/direct_tension.hpp>
#include <hfdem/experiment/history.hpp>
#include <hfdem/experiment/uniaxial_test.hpp>
#include <hfdem/model/simulation.hpp>
#include <hfdem/specimen/genesis.hpp>
#include <hfdem/specimen/materials.hpp>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <exception>
#include <functional>
#include <limits>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace hfdem::experiment {

/// Which tests and how (defaults: SPEC.md §2 suite at SPEC specimen size, 5 seeds).
struct calibration_params {
  bool tension = true;     ///< direct tension
  bool ucs = true;         ///< uniaxial compression (E, nu, UCS)
  bool biaxial = true;     ///< confined compression at every `confinements` value
  bool brazilian = true;   ///< Brazilian disc
  std::vector<double> confinements = {10e6, 15e6, 20e6, 25e6};  ///< sigma_3 [Pa], > 0 each
  std::vector<std::uint64_t> seeds = {1, 2, 3, 4, 5};           ///< packing seeds, >= 1 of them
  double size_factor = 1.0;  ///< specimen width and height x this [-] in (0, 10] (small runs)
  double r_min = 0;          ///< smallest radius [m], >= 0 (0: the material's, SPEC 0.3 mm)
  /// Platen / grip loading. 1e-7 per cycle with 2x before the first crack (continuous; set
  /// loading.increment for strain-controlled UCS / biaxial loading with equilibrium holds).
  /// The rate dependence of the peak is measured in docs/calibration.md "Quasi-static loading".
  loading_params loading{.strain_rate = 1e-7, .ramp_steps = 500, .elastic_speedup = 2.0};
  stop_params ucs_stop{};                                    ///< UCS: stop at 0.8 x peak
  stop_params biaxial_stop{.post_peak_strain = 0.25};        ///< biaxial: only the peak is needed
  stop_params tension_stop{};
  stop_params brazilian_stop{.post_peak_fraction = 0.95};    ///< the split (brazilian_test.hpp)
  analysis::elastic_fit_params fit{};  ///< E/nu window 20-60 % of the UCS peak; plane convention
  unsigned threads = 2;                ///< worker threads [-], >= 1

  void validate() const {
    if (!(tension || ucs || biaxial || brazilian)) throw_invalid("tests (number selected)", 0, "[1, 4]");
    if (seeds.empty()) throw_invalid("seeds (count)", 0, "[1, inf)");
    if (biaxial) {
      if (confinements.empty()) throw_invalid("confinements (count)", 0, "[1, inf)");
      for (double c : confinements) require_positive("confinements", c);
    }
    require_open("size_factor", size_factor, 0, 10.0 + 1e-12);
    require_non_negative("r_min", r_min);
    loading.validate();
    ucs_stop.validate();
    biaxial_stop.validate();
    tension_stop.validate();
    brazilian_stop.validate();
    fit.validate();
    if (threads < 1) throw_invalid("threads", 0, "[1, inf)");
  }
};

/// The tests of one seed.
struct seed_run {
  std::uint64_t seed = 0;
  specimen::genesis_report genesis{};
  std::optional<direct_tension_result> tension;
  std::optional<uniaxial_result> ucs;
  std::vector<uniaxial_result> biaxial;  ///< in the order of calibration_params::confinements
  std::optional<brazilian_result> brazilian;
  // Macro-properties of this seed (NaN where the test was not run or the fit failed).
  double young = std::numeric_limits<double>::quiet_NaN();      ///< E [Pa] (chosen convention)
  double poisson = std::numeric_limits<double>::quiet_NaN();    ///< nu [-]
  double young_2d = std::numeric_limits<double>::quiet_NaN();   ///< E_2D [Pa]
  double poisson_2d = std::numeric_limits<double>::quiet_NaN(); ///< nu_2D [-]
  double ucs_stress = std::numeric_limits<double>::quiet_NaN(); ///< [Pa]
  double tensile = std::numeric_limits<double>::quiet_NaN();    ///< direct tensile strength [Pa]
  double brazilian_strength = std::numeric_limits<double>::quiet_NaN();  ///< [Pa]
  double cohesion = std::numeric_limits<double>::quiet_NaN();   ///< [Pa]
  double friction_angle = std::numeric_limits<double>::quiet_NaN();  ///< [deg]
  double wall_time = 0;  ///< summed wall time of this seed's jobs [s]
};

/// Mean ± sample sd of one property over the seeds where it exists.
struct property_stat {
  double mean = std::numeric_limits<double>::quiet_NaN();
  double sd = std::numeric_limits<double>::quiet_NaN();
  std::size_t n = 0;
};

/// The suite's result.
struct calibration_result {
  std::vector<seed_run> seeds;
  property_stat young, poisson, young_2d, poisson_2d, ucs, tensile, brazilian, cohesion, friction_angle;
  double wall_time = 0;  ///< [s]
};

/// mean ± sd of the finite values (sd 0 for a single value).
inline property_stat stat_of(const std::vector<double>& xs) {
  std::vector<double> f;
  for (double x : xs)
    if (std::isfinite(x)) f.push_back(x);
  property_stat s;
  s.n = f.size();
  if (f.empty()) return s;
  if (f.size() == 1) {
    s.mean = f[0];
    s.sd = 0;
    return s;
  }
  const auto m = analysis::mean_sd(f);
  s.mean = m.mean;
  s.sd = m.sd;
  return s;
}

/// \brief Macro-properties of one seed from its tests (MODEL.md §7).
inline void extract_properties(seed_run& r, const calibration_params& p) {
  if (r.ucs) {
    r.ucs_stress = r.ucs->peak_stress;
    try {
      const auto& h = r.ucs->history;
      const auto f = analysis::elastic_moduli(h.axial_strain(), h.lateral_strain(), h.axial_stress(), p.fit);
      r.young = f.young;
      r.poisson = f.poisson;
      r.young_2d = f.young_2d;
      r.poisson_2d = f.poisson_2d;
    } catch (const invalid_parameter&) {
    }
  }
  if (r.tension) r.tensile = r.tension->tensile_strength;
  if (r.brazilian) r.brazilian_strength = r.brazilian->tensile_strength;
  std::vector<double> s3, s1;
  if (r.ucs) {
    s3.push_back(0);
    s1.push_back(r.ucs->peak_stress);
  }
  for (const auto& b : r.biaxial) {
    s3.push_back(b.confinement);
    s1.push_back(b.peak_stress);
  }
  if (s3.size() >= 2) {
    try {
      const auto mc = analysis::fit_mohr_coulomb(s3, s1);
      r.cohesion = mc.cohesion;
      r.friction_angle = mc.friction_angle_deg;
    } catch (const invalid_parameter&) {
    }
  }
}

/// Progress callback: (jobs done, jobs total, text of the job just finished).
using calibration_progress = std::function<void(std::size_t, std::size_t, const std::string&)>;

namespace detail {
/// Runs jobs 0..n-1 on `threads` threads (single-threaded OpenMP inside each); rethrows the
/// first exception.
inline void run_jobs(std::size_t n, unsigned threads, const std::function<void(std::size_t)>& job) {
  std::atomic<std::size_t> next{0};
  std::exception_ptr error;
  std::mutex m;
  auto worker = [&] {
#ifdef _OPENMP
    omp_set_num_threads(1);
#endif
    for (;;) {
      const std::size_t k = next.fetch_add(1);
      if (k >= n) return;
      {
        std::lock_guard<std::mutex> lock(m);
        if (error) return;
      }
      try {
        job(k);
      } catch (...) {
        std::lock_guard<std::mutex> lock(m);
        if (!error) error = std::current_exception();
      }
    }
  };
  std::vector<std::thread> pool;
  const unsigned t = std::max(1u, std::min<unsigned>(threads, unsigned(n)));
  for (unsigned i = 1; i < t; ++i) pool.emplace_back(worker);
  worker();
  for (auto& th : pool) th.join();
  if (error) std::rethrow_exception(error);
}
}  // namespace detail

/// \brief Runs the calibration suite for a material (micro-parameters as given in `mat`).
template <class M = specimen::genesis_model>
calibration_result run_calibration(const specimen::material& mat, const calibration_params& p,
                                   const calibration_progress& progress = {}) {
  p.validate();
  using clock = std::chrono::steady_clock;
  const auto t_start = clock::now();
  const std::size_t ns = p.seeds.size();
  const specimen::material m = mat;
  specimen::genesis_params gp{.width = m.width * p.size_factor, .height = m.height * p.size_factor,
                              .r_min = p.r_min > 0 ? p.r_min : m.r_min, .ratio = m.ratio};
  gp.validate();
  calibration_result out;
  out.seeds.resize(ns);
  std::vector<simulation<M>> specimens(ns);
  std::vector<specimen::rectangle_vessel> vessels(ns);
  std::vector<double> seconds(ns, 0.0);
  std::mutex mx;
  std::size_t done = 0;
  enum kind { tension, ucs, biaxial, brazilian };
  struct job_t { std::size_t seed; kind k; std::size_t conf; };
  std::vector<job_t> jobs;
  // Longest jobs first (confined tests run furthest), so the threads finish together.
  if (p.biaxial)
    for (std::size_t c = p.confinements.size(); c-- > 0;)
      for (std::size_t s = 0; s < ns; ++s) jobs.push_back({s, biaxial, c});
  for (std::size_t s = 0; s < ns && p.ucs; ++s) jobs.push_back({s, ucs, 0});
  for (std::size_t s = 0; s < ns && p.brazilian; ++s) jobs.push_back({s, brazilian, 0});
  for (std::size_t s = 0; s < ns && p.tension; ++s) jobs.push_back({s, tension, 0});
  const std::size_t total = ns + jobs.size();
  auto report = [&](std::size_t s, double secs, const std::string& what) {
    std::lock_guard<std::mutex> lock(mx);
    seconds[s] += secs;
    ++done;
    if (progress) progress(done, total, what);
  };
  // Phase 1: one specimen per seed.
  detail::run_jobs(ns, p.threads, [&](std::size_t s) {
    const auto t0 = clock::now();
    auto g = gp;
    g.seed = p.seeds[s];
    out.seeds[s].seed = g.seed;
    vessels[s] = specimen::generate(specimens[s], m, g, out.seeds[s].genesis);
    report(s, std::chrono::duration<double>(clock::now() - t0).count(), "genesis seed " + std::to_string(g.seed));
  });
  for (auto& r : out.seeds) r.biaxial.resize(p.biaxial ? p.confinements.size() : 0);
  // Phase 2: every test on its own copy of the seed's specimen.
  detail::run_jobs(jobs.size(), p.threads, [&](std::size_t j) {
    const auto t0 = clock::now();
    const job_t& jb = jobs[j];
    simulation<M> sim = specimens[jb.seed];
    const auto& v = vessels[jb.seed];
    auto g = gp;
    g.seed = p.seeds[jb.seed];
    seed_run& r = out.seeds[jb.seed];
    std::string what;
    switch (jb.k) {
      case ucs:
        r.ucs = run_uniaxial(sim, v, {.confinement = 0, .loading = p.loading, .stop = p.ucs_stop, .equilibrium = g});
        what = "ucs";
        break;
      case biaxial:
        r.biaxial[jb.conf] = run_uniaxial(
            sim, v, {.confinement = p.confinements[jb.conf], .loading = p.loading, .stop = p.biaxial_stop, .equilibrium = g});
        what = "biaxial " + std::to_string(p.confinements[jb.conf] / 1e6) + " MPa";
        break;
      case brazilian:
        r.brazilian = run_brazilian(sim, v, {.loading = p.loading, .stop = p.brazilian_stop, .equilibrium = g});
        what = "brazilian";
        break;
      case tension:
        r.tension = run_direct_tension(sim, v, {.loading = p.loading, .stop = p.tension_stop, .equilibrium = g});
        what = "tension";
        break;
    }
    report(jb.seed, std::chrono::duration<double>(clock::now() - t0).count(),
           what + " seed " + std::to_string(g.seed));
  });
  std::vector<double> e, nu, e2, nu2, u, t, b, c, f;
  for (std::size_t s = 0; s < ns; ++s) {
    auto& r = out.seeds[s];
    r.wall_time = seconds[s];
    extract_properties(r, p);
    e.push_back(r.young);
    nu.push_back(r.poisson);
    e2.push_back(r.young_2d);
    nu2.push_back(r.poisson_2d);
    u.push_back(r.ucs_stress);
    t.push_back(r.tensile);
    b.push_back(r.brazilian_strength);
    c.push_back(r.cohesion);
    f.push_back(r.friction_angle);
  }
  out.young = stat_of(e);
  out.poisson = stat_of(nu);
  out.young_2d = stat_of(e2);
  out.poisson_2d = stat_of(nu2);
  out.ucs = stat_of(u);
  out.tensile = stat_of(t);
  out.brazilian = stat_of(b);
  out.cohesion = stat_of(c);
  out.friction_angle = stat_of(f);
  out.wall_time = std::chrono::duration<double>(clock::now() - t_start).count();
  return out;
}

}  // namespace hfdem::experiment
